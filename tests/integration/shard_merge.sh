#!/usr/bin/env bash
# shard_merge.sh ADSX N: `adsx suite --shard K/N` for K = 1 … N, joined by
# `adsx suite merge`, equals one `adsx suite` run: the same units with the same
# outcomes, verdicts and metrics (everything but times and paths), and a JUnit file
# with the same test cases. The negative control: the merge of all shards but the
# last must differ. The reference backend only, so no external renderer is needed.
set -u
adsx=$1; shards=${2:-3}
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

"$adsx" suite --suite builtin --backends reference --out "$dir/one" > "$dir/one.log" 2>&1 || fail "one run: $(tail -1 "$dir/one.log")"
all=() some=()
for k in $(seq "$shards"); do
  "$adsx" suite --suite builtin --backends reference --shard "$k/$shards" --out "$dir/shard$k" > "$dir/shard$k.log" 2>&1 ||
    fail "shard $k/$shards: $(tail -1 "$dir/shard$k.log")"
  all+=("$dir/shard$k")
  [ "$k" -lt "$shards" ] && some+=("$dir/shard$k")
done
"$adsx" suite merge "${all[@]}" --out "$dir/merged" > "$dir/merge.log" 2>&1 || fail "merge: $(cat "$dir/merge.log")"
"$adsx" suite merge "${some[@]}" --out "$dir/partial" > /dev/null 2>&1 || fail "merge of $((shards - 1)) shards"

python3 - "$dir" <<'PY' || exit 1
import json, re, sys, xml.etree.ElementTree as ET
d = sys.argv[1]

def drop(value):
    """The run's facts without its times and paths."""
    if isinstance(value, dict):
        return {k: drop(v) for k, v in value.items()
                if k not in ("seconds", "command", "file_a", "file_b", "images", "comparison",
                             "shard", "shard_report")}
    if isinstance(value, list):
        return [drop(v) for v in value]
    if isinstance(value, str):
        return re.sub(r"[0-9.]+ s\b", "<time>", value)
    return value

def comparisons_of(results_dir):
    return json.load(open(f"{results_dir}/results.json"))["comparisons"]["comparisons"]

def facts(run):
    r = json.load(open(f"{d}/{run}/results.json"))
    units = {}
    for u in r["results"]:
        record = drop(u)
        if "comparison" in u:
            # A merged report keeps each unit's metrics in its shard's results.json.
            source = u.get("shard", f"{d}/{run}")
            record["record"] = drop(comparisons_of(source)[u["comparison"]])
        units[(u["scene"], u["backend"])] = record
    cases = sorted((c.get("classname", ""), c.get("name", ""))
                   for c in ET.parse(f"{d}/{run}/junit.xml").iter("testcase"))
    return r["units"], r["met"], r["all_met"], units, cases

one, merged, partial = facts("one"), facts("merged"), facts("partial")
if one[0] < 20 or one[0] != len(one[3]) or len(one[4]) != one[0]:
    sys.exit(f"FAILED: the one run has {one[0]} units, {len(one[3])} results, {len(one[4])} JUnit cases")
for name, a, b in (("unit count", one[0], merged[0]), ("met", one[1], merged[1]),
                   ("all met", one[2], merged[2]), ("JUnit cases", one[4], merged[4])):
    if a != b:
        sys.exit(f"FAILED: {name} differs: one run {a}, merged {b}")
for key, record in one[3].items():
    if merged[3].get(key) != record:
        sys.exit(f"FAILED: unit {key} differs:\n one run {record}\n merged  {merged[3].get(key)}")
if set(merged[3]) != set(one[3]):
    sys.exit(f"FAILED: merged units {sorted(set(merged[3]) ^ set(one[3]))} differ")
# The negative control: a shard left out must show.
if partial[0] >= one[0] or set(partial[3]) == set(one[3]):
    sys.exit("FAILED: the merge without the last shard looks complete")
print(f"{one[0]} units: the one run and the merged shards agree; "
      f"without the last shard {partial[0]} units")
PY
