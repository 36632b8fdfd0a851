#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh), then configures and builds one configuration.
#   scripts/build.sh [release|asan] [ninja targets...]
# release: build/release, optimised, with the benchmarks.
# asan:    build/asan, a Debug build under AddressSanitizer and UndefinedBehaviorSanitizer.
# tsan:    build/tsan, a Debug build under ThreadSanitizer (give the targets: the threaded parts).
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
shift || true
scripts/setup.sh
case "$config" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release -DEVENTFLEET_SANITIZE=OFF -DEVENTFLEET_BENCH=ON) ;;
  asan)    flags=(-DCMAKE_BUILD_TYPE=Debug -DEVENTFLEET_SANITIZE=ON -DEVENTFLEET_BENCH=OFF) ;;
  tsan)    flags=(-DCMAKE_BUILD_TYPE=Debug -DEVENTFLEET_TSAN=ON -DEVENTFLEET_BENCH=OFF -DEVENTFLEET_MPI=OFF
                  -DEVENTFLEET_PYTHON=OFF -DEVENTFLEET_EXAMPLES=OFF) ;;
  *) echo "usage: scripts/build.sh [release|asan|tsan] [targets...]" >&2; exit 2 ;;
esac
cmake -S . -B "build/$config" -G Ninja "${flags[@]}" >/dev/null
cmake --build "build/$config" --parallel "$(nproc)" -- "$@"
