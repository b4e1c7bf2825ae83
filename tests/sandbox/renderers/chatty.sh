#!/bin/sh
# Prints 300 MB to stdout, then fails: adsx's log and memory must stay bounded.
head -c 314572800 /dev/zero | tr '\0' 'x'
echo "chatty: the last line"
exit 1
