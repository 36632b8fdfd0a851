// The ground station's wire formats against independent references: brute-force expansion of the
// run-length code, RFC 4648's base64 test vectors, a byte-by-byte reading of the Foxglove frame, and a
// brute-force count of the sliding-window rate limit.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "core/rng.hpp"
#include "server/codec.hpp"

namespace ef::server {
namespace {

TEST(RunLength, RoundTripsAndIsCanonical) {
  for (int trial = 0; trial < 200; ++trial) {
    // One seed per trial: a failure names the seed that regenerates its input alone.
    const std::uint64_t seed = 11000 + static_cast<std::uint64_t>(trial);
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    const std::size_t size = rng.below(400);
    std::vector<std::int32_t> cells(size);
    // Long runs, as regions have, plus some noise.
    std::int32_t value = -1;
    for (auto& c : cells) {
      if (rng.uniform() < 0.1) value = static_cast<std::int32_t>(rng.below(6)) - 1;
      c = value;
    }
    const auto runs = run_length_encode(cells);
    ASSERT_EQ(runs.size() % 2, 0u);
    // Brute-force expansion, independent of run_length_decode.
    std::vector<std::int32_t> expanded;
    for (std::size_t k = 0; k < runs.size(); k += 2) {
      ASSERT_GE(runs[k + 1], 1);
      if (k >= 2) {
        ASSERT_NE(runs[k], runs[k - 2]) << "adjacent runs with the same value";
      }
      for (std::int64_t n = 0; n < runs[k + 1]; ++n) expanded.push_back(static_cast<std::int32_t>(runs[k]));
    }
    EXPECT_EQ(expanded, cells);
    EXPECT_EQ(run_length_decode(runs, cells.size()), cells);
  }
}

TEST(RunLength, DecodeRejectsBadCodes) {
  EXPECT_THROW(run_length_decode({1, 2, 3}, 100), std::invalid_argument);
  EXPECT_THROW(run_length_decode({1, 0}, 100), std::invalid_argument);
  EXPECT_THROW(run_length_decode({1, -5}, 100), std::invalid_argument);
  EXPECT_THROW(run_length_decode({1, 60, 2, 41}, 100), std::invalid_argument);
  EXPECT_EQ(run_length_decode({1, 60, 2, 40}, 100).size(), 100u);
}

TEST(Base64, Rfc4648Vectors) {
  // RFC 4648, section 10.
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64_encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(Foxglove, MessageFrameLayout) {
  const std::uint32_t sub = 0x04030201u;
  const std::uint64_t stamp = 0x0c0b0a0908070605ull;
  const std::string frame = foxglove_message_frame(sub, stamp, "{}");
  ASSERT_EQ(frame.size(), 1u + 4u + 8u + 2u);
  EXPECT_EQ(static_cast<unsigned char>(frame[0]), 0x01);  // opcode Message Data
  std::uint32_t read_sub = 0;
  for (int b = 3; b >= 0; --b) read_sub = (read_sub << 8) | static_cast<unsigned char>(frame[1 + b]);
  std::uint64_t read_stamp = 0;
  for (int b = 7; b >= 0; --b) read_stamp = (read_stamp << 8) | static_cast<unsigned char>(frame[5 + b]);
  EXPECT_EQ(read_sub, sub);
  EXPECT_EQ(read_stamp, stamp);
  EXPECT_EQ(frame.substr(13), "{}");
}

TEST(RateLimiter, NeverMoreThanLimitInAnyWindow) {
  using Clock = RateLimiter::Clock;
  const auto window = std::chrono::milliseconds(1000);
  RateLimiter limiter(20, window);
  Rng rng(5);
  Clock::time_point now{};
  std::vector<Clock::time_point> allowed;
  int refused = 0;
  for (int k = 0; k < 3000; ++k) {
    now += std::chrono::milliseconds(rng.below(60));
    const bool ok = limiter.allow("a", now);
    // Brute force: the requests let through in the window that ends now.
    int recent = 0;
    for (const auto& t : allowed)
      if (now - t < window) ++recent;
    EXPECT_EQ(ok, recent < 20) << "at request " << k;
    if (ok) allowed.push_back(now); else ++refused;
  }
  EXPECT_GT(refused, 0);  // the mean gap of 30 ms asks for ~33 per second
  // Clients are counted apart.
  EXPECT_TRUE(limiter.allow("b", now));
}

TEST(Secrets, ComparesWholeStrings) {
  EXPECT_TRUE(same_secret("abc123", "abc123"));
  EXPECT_FALSE(same_secret("abc123", "abc124"));
  EXPECT_FALSE(same_secret("abc", "abc123"));
  EXPECT_FALSE(same_secret("", "x"));
}

TEST(Query, FindsAndDecodesParameters) {
  EXPECT_EQ(query_parameter("a=1&token=s%20e%2Bt&b=2", "token"), "s e+t");
  EXPECT_EQ(query_parameter("tokens=1&token=x", "token"), "x");
  EXPECT_EQ(query_parameter("a=1", "token"), "");
  EXPECT_EQ(query_parameter("", "token"), "");
  EXPECT_EQ(query_parameter("token", "token"), "");
}

}  // namespace
}  // namespace ef::server
