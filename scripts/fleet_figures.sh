#!/usr/bin/env bash
# The fleet of processes' figures for the README (issue "The fleet over a real middleware"): for fleets of
# N UAV processes (tests/scenarios/fleet32.yaml's area and events, with fleet.count N), each flown for
# SECONDS simulated seconds by `eventfleet fleet` in a private network namespace (unshare -rn), so that the
# loopback's byte counter counts this fleet's DDS traffic alone:
#   N, the real-time factor, the lock-step's round trip p50/p99, event to assignment p50/p99, and the bytes
#   per second per UAV (per simulated second, and per wall second).
#   scripts/fleet_figures.sh BINARY [SECONDS] [N...]      (defaults: 20 s; 4 8 16 24 32)
set -euo pipefail
bin=$(realpath "$1"); seconds=${2:-20}; shift $(( $# >= 2 ? 2 : 1 )) || true
sizes=("$@"); [ ${#sizes[@]} -eq 0 ] && sizes=(4 8 16 24 32)
cd "$(dirname "$0")/.."
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "| UAV processes | real-time factor | round trip p50 / p99 (ms) | event to assignment p50 / p99 (ms) | bytes/s per UAV (simulated s) | bytes/s per UAV (wall s) |"
echo "|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  sed "s/fleet: {count: 32}/fleet: {count: $n}/" tests/scenarios/fleet32.yaml > "$tmp/fleet$n.yaml"
  # /proc/net/dev is the namespace's own (sysfs would show the host's): lo's transmitted bytes, field 10.
  unshare -rn sh -c "ip link set lo up; b0=\$(awk '/lo:/ { print \$10 }' /proc/net/dev);
    '$bin' fleet '$tmp/fleet$n.yaml' --duration $seconds > '$tmp/out$n' 2> '$tmp/err$n';
    b1=\$(awk '/lo:/ { print \$10 }' /proc/net/dev); echo \$((b1 - b0)) > '$tmp/bytes$n'"
  wall=$(sed -n 's/.* simulated in \([0-9.]*\) s (\([0-9.]*\)x real time).*/\1/p' "$tmp/out$n")
  factor=$(sed -n 's/.* simulated in \([0-9.]*\) s (\([0-9.]*\)x real time).*/\2/p' "$tmp/out$n")
  stats=$(grep '^fleet: ' "$tmp/err$n" | tail -1)
  trip=$(echo "$stats" | sed -n 's/.*round trip p50 \([0-9.]*\) ms, p99 \([0-9.]*\) ms.*/\1 \/ \2/p')
  event=$(echo "$stats" | sed -n 's/.*event to assignment ([0-9]* dispatches) p50 \([0-9.]*\) ms, p99 \([0-9.]*\) ms.*/\1 \/ \2/p')
  bytes=$(cat "$tmp/bytes$n")
  per_sim=$(awk -v b="$bytes" -v n="$n" -v s="$seconds" 'BEGIN { printf "%.0f", b / n / s }')
  per_wall=$(awk -v b="$bytes" -v n="$n" -v w="$wall" 'BEGIN { printf "%.0f", b / n / w }')
  echo "| $n | $factor | $trip | $event | $per_sim | $per_wall |"
done
