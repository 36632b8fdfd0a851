// CRC-32 as MCAP uses it (https://mcap.dev/spec: the Chunk's uncompressed_crc, Data End's
// data_section_crc, the Footer's summary_crc): the IEEE 802.3 / zlib polynomial, reflected
// (0xEDB88320), initial value and final XOR 0xFFFFFFFF. crc32("123456789") == 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ef::io::mcap {

// Incremental: update() with the bytes in order, value() at any point (it does not end the sum).
class Crc32 {
 public:
  void update(const void* data, std::size_t size);
  void update(std::string_view bytes) { update(bytes.data(), bytes.size()); }
  std::uint32_t value() const { return ~state_; }
  void reset() { state_ = 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t crc32(std::string_view bytes);

}  // namespace ef::io::mcap
