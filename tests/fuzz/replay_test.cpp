// The fuzzers' inputs in the ordinary suite: every seed and every regression (an input a fuzzer once
// found crashing, leaking or hanging) goes through the same harness function the fuzzer drives
// (fuzz/harnesses.hpp), built here without libFuzzer. Under the ASan build this is the sanitized replay.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "harnesses.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kSource = EVENTFLEET_SOURCE_DIR;

using Harness = std::function<void(const std::uint8_t*, std::size_t)>;

std::vector<fs::path> files_in(const std::vector<fs::path>& dirs) {
  std::vector<fs::path> out;
  for (const auto& dir : dirs) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename() != ".gitkeep") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

int replay(const Harness& harness, const std::vector<fs::path>& files) {
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(file.string());
    EXPECT_NO_THROW(harness(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size())) << file;
  }
  return static_cast<int>(files.size());
}

std::vector<fs::path> corpus(const std::string& harness, std::vector<fs::path> extra = {}) {
  extra.push_back(kSource / "fuzz/seeds" / harness);
  extra.push_back(kSource / "fuzz/regressions" / harness);
  return files_in(extra);
}

TEST(FuzzReplay, Scenario) {
  const int n = replay(ef::fuzz::scenario, corpus("scenario", {kSource / "tests/core/malformed", kSource / "tests/core/valid",
                                                              kSource / "scenarios", kSource / "tests/scenarios"}));
  EXPECT_GT(n, 80);
}

TEST(FuzzReplay, MovingAiMap) { EXPECT_GE(replay(ef::fuzz::movingai_map, corpus("movingai_map")), 2); }
TEST(FuzzReplay, MovingAiScen) { EXPECT_GE(replay(ef::fuzz::movingai_scen, corpus("movingai_scen")), 2); }
TEST(FuzzReplay, HttpRequest) { EXPECT_GE(replay(ef::fuzz::http_request, corpus("http_request")), 6); }
TEST(FuzzReplay, FoxgloveMessage) { EXPECT_GE(replay(ef::fuzz::foxglove_message, corpus("foxglove_message")), 3); }

}  // namespace
