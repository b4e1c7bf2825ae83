#!/usr/bin/env bash
# trace_povray.sh ADSX RAYS [--povray-sturm]: runs `adsx trace` on RAYS with the adsx
# and the povray backend and passes when every ray gets the same answer: both miss, or
# both hit with |t_adsx - t_povray| <= 1e-7·(R+r)/|dir| and normals within 1e-6.
# Exit 77 (skipped) when povray is not installed, unless ADSX_REQUIRE_RENDERERS=1.
set -u
adsx=$1; rays=$2; shift 2
if ! command -v povray >/dev/null 2>&1; then
  if [ "${ADSX_REQUIRE_RENDERERS:-0}" = 1 ]; then echo "povray is missing"; exit 1; fi
  echo "povray is missing: skipped"; exit 77
fi
ours=$(mktemp) && theirs=$(mktemp) || exit 1
trap 'rm -f "$ours" "$theirs"' EXIT
"$adsx" trace "$rays" >"$ours" || { echo "adsx trace failed"; exit 1; }
"$adsx" trace "$rays" --backend povray "$@" >"$theirs" || { echo "adsx trace --backend povray failed"; exit 1; }
# POV-Ray's closed form is accurate to ~1e-12·(R+r) on ordinary rays (docs/numerics.md);
# 1e-7 leaves room for its 1e-10 snapping thresholds yet catches any wrong root (≥ 1e-3).
grep -v '^[[:space:]]*\(#\|$\)' "$rays" | paste -d' ' - "$ours" "$theirs" | awk '
  function abs(x) { return x < 0 ? -x : x }
  {
    R = $1; r = $2; d = sqrt($6*$6 + $7*$7 + $8*$8)
    i = 9; while ($i != "hit" && $i != "miss") i++   # skips the optional tmin
    a = $i; j = (a == "hit") ? i + 5 : i + 1; b = $j
    if (a != b) { printf "ray %d: adsx %s, povray %s\n", NR, a, b; bad++; next }
    if (a == "miss") { misses++; next }
    hits++
    dt = abs($(i + 1) - $(j + 1)); tol = 1e-7 * (R + r) / d
    if (dt > tol) { printf "ray %d: t %s vs %s (|dt| %g > %g)\n", NR, $(i + 1), $(j + 1), dt, tol; bad++ }
    for (k = 2; k <= 4; k++) if (abs($(i + k) - $(j + k)) > 1e-6) {
      printf "ray %d: normals differ: %s\n", NR, $0; bad++; break }
  }
  END { printf "%d hits, %d misses, %d disagreements\n", hits, misses, bad; exit (bad > 0 || hits == 0) }'
