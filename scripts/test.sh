#!/usr/bin/env bash
# The whole test suite, twice: a Release build, then a Debug build under ASan and UBSan.
# Installs what it needs first (scripts/setup.sh); warnings are errors in both builds.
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
echo "all tests passed (release and asan)" >&2
