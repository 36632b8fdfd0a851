#!/usr/bin/env bash
# The policy table of README.md and docs/mission.md, with the waiting time split into parts: every policy
# on seeds 1..N of one scenario (each seed set by `seed:` in a copy of the file), pooled over all served
# events of all seeds: mean +- standard error and nearest-rank p95 of the waiting time, then the mean of
# each part of `summary.wait_breakdown` (src/sim/wait_breakdown.hpp), which sum to the mean.
#   scripts/policy_table.sh BINARY SCENARIO [SEEDS [DURATION [POLICIES [QUEUE]]]]
#   e.g. scripts/policy_table.sh build/release/src/eventfleet scenarios/multi-uav.yaml 8 1800
# Defaults: 8 seeds, the scenario's own duration, "paper lloyd static", queue wait. Needs jq (Debian: jq).
# `overlap`: the share of events that appeared while an earlier one was open (before the end of its
# service: time + waiting_time + service_time), a measure of the load.
# POLICY_TABLE_BY_UAVS=1 adds a table of the same parts per event size m (events' `wait_parts`).
# POLICY_TABLE_KEEP=DIR keeps every run's JSON document there (DIR/POLICY-SEED.json).
# The copies live in a temporary folder: a scenario that names other files by relative path is not supported.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: scripts/policy_table.sh BINARY SCENARIO [SEEDS [DURATION [POLICIES [QUEUE]]]]" >&2
  exit 2
fi
bin=$(realpath "$1"); scenario=$2; seeds=${3:-8}; duration=${4:-}; policies=${5:-paper lloyd static}; queue=${6:-wait}
[ -f "$scenario" ] || { echo "policy_table.sh: $scenario: no such file" >&2; exit 2; }
service=$(sed -n 's/^service_time: *\([0-9.]*\).*/\1/p' "$scenario"); service=${service:-0}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for s in $(seq 1 "$seeds"); do
  if grep -q '^seed:' "$scenario"; then sed "s/^seed:.*/seed: $s/" "$scenario" > "$tmp/seed$s.yaml"
  else { echo "seed: $s"; cat "$scenario"; } > "$tmp/seed$s.yaml"; fi
done
args=(--json --quiet --queue "$queue")
[ -n "$duration" ] && args+=(--duration "$duration")
echo "$(basename "$scenario"), seeds 1-$seeds, ${duration:-default} s, queue $queue"
printf '| policy | served | overlap | mean (s) | p95 (s) | bound | queued | straight | accel. | follower accel. | detour | avoidance | final approach | remainder |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for p in $policies; do
  for s in $(seq 1 "$seeds"); do nice -n 10 "$bin" run "$tmp/seed$s.yaml" --policy "$p" "${args[@]}" > "$tmp/$p-$s.json"; done
  jq -rs --arg p "$p" --argjson service "$service" '
    def f: . * 100 | round / 100 | tostring | if test("\\.") then (if test("\\.[0-9]$") then . + "0" else . end) else . + ".00" end;
    [.[].events[] | select(.served) | .waiting_time] as $w
    | ($w | length) as $n | ($w | add / $n) as $mean
    | (($w | map(. - $mean | . * .) | add) / ($n - 1) / $n | sqrt) as $se
    | ($w | sort | .[([((0.95 * $n) | ceil), 1] | max) - 1]) as $p95
    | ([.[] | [.events[] | select(.served)] | . as $e | range(1; length) as $k
         | select(any($e[0:$k][]; .time + .waiting_time + $service > $e[$k].time))] | length) as $open
    | [.[].summary.wait_breakdown] as $b | ($b | map(.events) | add) as $nb
    | def part(k): ($b | map(.[k] * .events) | add) / $nb;
    "| \($p) | \($n)/\([.[].summary.generated] | add) | \($open * 100 / $n | round) % | \($mean | f) ± \($se | f) | \($p95 | f) | \(.[0].summary.coverage_bound | f) | "
    + ([part("queued"), part("straight"), part("acceleration"), part("follower_acceleration"), part("detour"),
        part("avoidance"), part("final_approach"), part("remainder")] | map(f) | join(" | ")) + " |"
  ' "$tmp"/"$p"-*.json
done
if [ -n "${POLICY_TABLE_KEEP:-}" ]; then mkdir -p "$POLICY_TABLE_KEEP"; cp "$tmp"/*-*.json "$POLICY_TABLE_KEEP"/; fi
if [ -n "${POLICY_TABLE_BY_UAVS:-}" ]; then
  printf '\n| policy | m | events | mean (s) | queued | straight | accel. | follower accel. | detour | avoidance | final approach | remainder | filter on in final approach |\n'
  printf '|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
  for p in $policies; do
    jq -rs --arg p "$p" '
      def f: . * 100 | round / 100 | tostring | if test("\\.") then (if test("\\.[0-9]$") then . + "0" else . end) else . + ".00" end;
      [.[].events[] | select(.wait_parts)] | group_by(.uavs)[] | length as $n
      | def part(k): (map(.wait_parts[k]) | add) / $n;
      "| \($p) | \(.[0].uavs) | \($n) | \((map(.waiting_time) | add) / $n | f) | "
      + ([part("queued"), part("straight"), part("acceleration"), part("follower_acceleration"), part("detour"),
          part("avoidance"), part("final_approach"), part("remainder"), part("approach_filtered")] | map(f) | join(" | ")) + " |"
    ' "$tmp"/"$p"-*.json
  done
fi
