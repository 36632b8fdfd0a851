// libFuzzer's entry point for ef::fuzz::scenario (harnesses.hpp).
#include "harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ef::fuzz::scenario(data, size);
  return 0;
}
