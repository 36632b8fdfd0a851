#!/usr/bin/env bash
# The libFuzzer harnesses of fuzz/ (fuzz/README.md), each for SECONDS (default 60), under ASan and UBSan.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]
# Builds build/fuzz with clang. Fails, naming the input, on any crash, leak, sanitizer report, input
# slower than 1 s or run over 512 MB; the input is left in build/fuzz/artifacts/HARNESS/ and belongs in
# fuzz/regressions/HARNESS/, which the ordinary suite replays (tests/fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
harnesses=("$@")
if ((${#harnesses[@]} == 0)); then harnesses=(scenario movingai_map movingai_scen http_request foxglove_message); fi
scripts/setup.sh
CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DEVENTFLEET_FUZZ=ON \
  -DEVENTFLEET_MPI=OFF -DEVENTFLEET_PYTHON=OFF -DEVENTFLEET_BENCH=OFF -DEVENTFLEET_EXAMPLES=OFF >/dev/null
cmake --build build/fuzz --parallel "$(nproc)" --target "${harnesses[@]/#/fuzz_}"
data=$(sed -n 's/^EVENTFLEET_SHARED_DATA:PATH=//p' build/fuzz/CMakeCache.txt)
status=0
for h in "${harnesses[@]}"; do
  seeds=(fuzz/seeds/"$h" fuzz/regressions/"$h")
  case "$h" in
    scenario) seeds+=(tests/core/malformed tests/core/valid scenarios tests/scenarios) ;;
    # The outside benchmark maps seed the readers where they are present (read in place, never copied).
    movingai_map) for d in "$data"/movingai/*/; do [ -d "$d" ] && ls "$d"*.map >/dev/null 2>&1 && seeds+=("$d"); done ;;
  esac
  corpus="build/fuzz/corpus/$h"
  artifacts="build/fuzz/artifacts/$h"
  mkdir -p "$corpus" "$artifacts"
  log="build/fuzz/$h.log"
  echo "== fuzz $h: ${seconds} s" >&2
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
     "build/fuzz/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=512 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "   $h: ${runs:-?} inputs, no crash, leak, time-out or memory overrun" >&2
  else
    status=1
    tail -n 40 "$log" >&2
    echo "fuzz: $h failed; the input is in $artifacts/ (add it to fuzz/regressions/$h/)" >&2
  fi
done
exit "$status"
