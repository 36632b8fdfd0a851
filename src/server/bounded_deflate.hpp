// A raw deflate stream (RFC 1951, zlib) that takes text only while the finished stream is sure to stay
// within a byte budget: what the regions' messages are packed with (regions_coding.hpp).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace ef::server {

class BoundedDeflate {
 public:
  explicit BoundedDeflate(std::size_t budget);
  ~BoundedDeflate();
  BoundedDeflate(const BoundedDeflate&) = delete;
  BoundedDeflate& operator=(const BoundedDeflate&) = delete;

  // Adds `before` and `text` (a separator, say: both or neither) when the stream, finished after them (and
  // after a tail of up to 16 bytes), stays within the budget; otherwise adds nothing and says false.
  bool add(std::string_view text, std::string_view before = {});
  // Adds `tail` (at most 16 bytes, always taken) and ends the stream; returns it.
  std::string finish(std::string_view tail);
  std::size_t text_bytes() const { return text_bytes_; }

 private:
  struct Stream;
  void run(std::string_view text, int flush);
  std::unique_ptr<Stream> z_;
  std::string out_;
  std::size_t budget_;
  std::size_t unflushed_ = 0;   // text taken since the output was last flushed
  std::size_t text_bytes_ = 0;  // text taken in all
};

}  // namespace ef::server
