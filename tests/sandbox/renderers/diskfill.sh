#!/bin/sh
# Writes a file of $1 MiB in its working directory, then exits 0 without an image.
head -c $(($1 * 1048576)) /dev/zero > filler.bin || exit 1
