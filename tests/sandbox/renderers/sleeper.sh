#!/bin/sh
# Starts a background child and one in its own session (pids in $1, $1.setsid), then
# works for a long time: what an interrupted adsx must end.
(sleep 300; echo late) & echo $! > "$1"
setsid sh -c 'echo $$ > "$1.setsid"; exec sleep 300' sh "$1" &
sleep 300
