#!/bin/sh
# A bounded fork bomb: a binary tree of processes $1 levels deep (2^$1 - 1 of them), each
# living 5 s; the parents do not wait, so most end up orphans.
level=${1:-8}
[ "$level" -le 0 ] && exit 0
"$0" $((level - 1)) & "$0" $((level - 1)) &
sleep 5
