// libFuzzer's entry point for ef::fuzz::movingai_map (harnesses.hpp).
#include "harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ef::fuzz::movingai_map(data, size);
  return 0;
}
