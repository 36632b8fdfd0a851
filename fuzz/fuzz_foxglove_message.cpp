// libFuzzer's entry point for ef::fuzz::foxglove_message (harnesses.hpp).
#include "harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ef::fuzz::foxglove_message(data, size);
  return 0;
}
