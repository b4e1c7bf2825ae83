#!/bin/sh
# Ignores SIGTERM and never ends; a child of its own too (its pid in $1).
trap '' TERM
sleep 300 & echo $! > "$1"
while :; do sleep 1; done
