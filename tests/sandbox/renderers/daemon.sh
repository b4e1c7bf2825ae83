#!/bin/sh
# Leaves a background process behind (its pid in $1), one in a session of its own (its
# pid in $1.setsid), then exits: neither may outlive the run.
(sleep 300; echo late) & echo $! > "$1"
setsid sh -c 'echo $$ > "$1.setsid"; exec sleep 300' sh "$1" &
sleep 0.2
exit 1
