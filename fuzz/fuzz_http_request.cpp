// libFuzzer's entry point for ef::fuzz::http_request (harnesses.hpp).
#include "harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ef::fuzz::http_request(data, size);
  return 0;
}
