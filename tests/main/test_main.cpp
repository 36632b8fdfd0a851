// The main of every test program: GoogleTest's, except that skipped tests are not reported as passed.
// A run with a skipped test and no failure exits with kSkipped, which ctest shows as "Skipped" (the
// SKIP_RETURN_CODE of each entry); with EVENTFLEET_NO_SKIPS set (scripts/test.sh, when the outside data
// is present) a skip is a failure.
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

namespace {

constexpr int kSkipped = 77;  // tests/CMakeLists.txt: SKIP_RETURN_CODE

void list_skipped() {
  const auto& unit = *testing::UnitTest::GetInstance();
  for (int s = 0; s < unit.total_test_suite_count(); ++s) {
    const auto& suite = *unit.GetTestSuite(s);
    for (int t = 0; t < suite.total_test_count(); ++t) {
      const auto& info = *suite.GetTestInfo(t);
      if (info.result()->Skipped()) std::fprintf(stderr, "  skipped: %s.%s\n", suite.name(), info.name());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  const int skipped = testing::UnitTest::GetInstance()->skipped_test_count();
  if (status != 0 || skipped == 0) return status;
  std::fprintf(stderr, "%d test%s skipped:\n", skipped, skipped == 1 ? "" : "s");
  list_skipped();
  if (std::getenv("EVENTFLEET_NO_SKIPS") != nullptr) {
    std::fprintf(stderr, "EVENTFLEET_NO_SKIPS is set (the outside data is present): a skip is a failure\n");
    return 1;
  }
  return kSkipped;
}
