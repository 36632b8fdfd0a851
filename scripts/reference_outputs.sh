#!/usr/bin/env bash
# Runs a fixed set of commands on one build and keeps their outputs, so that two builds can be compared
# with `diff -r`: the check that a restructuring changed no result.
#   scripts/reference_outputs.sh BINARY OUTDIR
# JSON documents are kept with their timing keys removed; files written by --out are kept as sha256 sums.
# The Moving AI query needs ../shared/data (skipped without it); the script needs jq (Debian: jq).
set -uo pipefail
if [ $# -ne 2 ]; then echo "usage: scripts/reference_outputs.sh BINARY OUTDIR" >&2; exit 2; fi
bin=$(realpath "$1"); out=$2
cd "$(dirname "$0")/.."
S=scenarios; D=../shared/data/movingai
mkdir -p "$out"; rm -f "$out"/*
strip() { jq -S 'del(.. | .seconds?, .real_time_factor?, .wall_seconds?)'; }
j() { local name=$1; shift; "$bin" "$@" --json 2>/dev/null | strip > "$out/$name.json"; echo "rc=${PIPESTATUS[0]}" >> "$out/$name.json"; }
j cov-fig3 coverage $S/paper-fig3.yaml
j cov-multi coverage $S/multi-uav.yaml --starts 2
j cov-fleet20 coverage $S/fleet20-obstacles.yaml --starts 1
j plan-fig6 plan $S/paper-fig6.yaml --to 80,90
j plan-fig6-one plan $S/paper-fig6.yaml --from 5,5 --to 80,90
if [ -d "$D" ]; then j plan-arena plan --map $D/maps/dao/arena.map --scen $D/scen/dao/arena.map.scen; fi
j track-fig10 track $S/paper-fig10.yaml
j track-fig11 track $S/paper-fig11.yaml
j run-default run
for p in paper lloyd static; do
  j run-multi-$p run $S/multi-uav.yaml --policy $p
  j run-fleet20-$p run $S/fleet20-obstacles.yaml --policy $p
done
j run-multi-hold run $S/multi-uav.yaml --queue hold --duration 600
tmp=$(mktemp -d); "$bin" run --out "$tmp/run" >/dev/null 2>&1; "$bin" track $S/paper-fig11.yaml --out "$tmp/t11" >/dev/null 2>&1
( cd "$tmp" && sha256sum run/summary.json run/trajectory.csv run/events.csv t11/trajectory.csv ) > "$out/files.sha"
rm -rf "$tmp"
