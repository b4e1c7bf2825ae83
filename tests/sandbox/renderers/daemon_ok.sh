#!/bin/sh
# daemon_ok.sh PIDFILE RENDERER ARGS...: leaves a background process behind (its pid
# appended to PIDFILE), then becomes a correct renderer: the run is ok, the stray is not.
sleep 300 & echo $! >> "$1"
shift
exec "$@"
