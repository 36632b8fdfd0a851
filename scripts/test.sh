#!/usr/bin/env bash
# The whole test suite, twice: a Release build, then a Debug build under ASan and UBSan; then the parts
# that run threads (the coverage kernel, the fleet's flight stacks, the sweep's pool, the server) under
# ThreadSanitizer (where core/parallel.cpp runs its parts on threads of their own), and each
# libFuzzer harness for a bounded time (EVENTFLEET_FUZZ_SECONDS, default 60; fuzz/README.md).
# Installs what it needs first (scripts/setup.sh); warnings are errors in the gcc builds.
set -euo pipefail
cd "$(dirname "$0")/.."
for config in release asan; do
  echo "== $config: build" >&2
  scripts/build.sh "$config"
  echo "== $config: test" >&2
  # Suites that need the outside data skip without it (ctest lists them as skipped); where the data the
  # build was configured with is present, a skip means a broken test, and fails.
  data=$(sed -n 's/^EVENTFLEET_SHARED_DATA:PATH=//p' "build/$config/CMakeCache.txt")
  if [ -n "$data" ] && [ -d "$data" ]; then export EVENTFLEET_NO_SKIPS=1; else unset EVENTFLEET_NO_SKIPS; fi
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    LSAN_OPTIONS=suppressions="$PWD/scripts/lsan.supp" \
    ctest --test-dir "build/$config" --output-on-failure --parallel "$(nproc)" --timeout 900
done
echo "== tsan: build" >&2
scripts/build.sh tsan test_coverage test_sweep test_server test_sim eventfleet
echo "== tsan: test" >&2
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/scripts/tsan.supp" \
  ctest --test-dir build/tsan --output-on-failure --timeout 900 -R '^(coverage|sweep|server|server_foxglove|sim_threads)$'
echo "== fuzz" >&2
scripts/fuzz.sh "${EVENTFLEET_FUZZ_SECONDS:-60}"
echo "all tests passed (release, asan, tsan, fuzz)" >&2
