// A raw deflate stream within a byte budget (see bounded_deflate.hpp).
#include "server/bounded_deflate.hpp"

#include <stdexcept>

#include <zlib.h>

namespace ef::server {

namespace {
// The most that deflate can make of n bytes of text: stored blocks of at most 16383 bytes, 5 bytes of
// head each, and a flush's empty block (RFC 1951 3.2.4; zlib's deflateBound is of the same form).
std::size_t worst_case(std::size_t n) { return n + 5 * (n / 16383 + 1) + 16; }
constexpr std::size_t kTail = 16;
}  // namespace

struct BoundedDeflate::Stream {
  z_stream z{};
};

BoundedDeflate::BoundedDeflate(std::size_t budget) : z_(std::make_unique<Stream>()), budget_(budget) {
  if (deflateInit2(&z_->z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflate: cannot start a stream");
}

BoundedDeflate::~BoundedDeflate() { deflateEnd(&z_->z); }

void BoundedDeflate::run(std::string_view text, int flush) {
  z_stream& z = z_->z;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  char chunk[16384];
  for (;;) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    const int rc = deflate(&z, flush);
    if (rc == Z_STREAM_ERROR) throw std::runtime_error("deflate: stream error");
    out_.append(chunk, sizeof chunk - z.avail_out);
    if (z.avail_out != 0 && z.avail_in == 0) break;  // all taken and all pending output written
    if (rc == Z_STREAM_END) break;
  }
}

bool BoundedDeflate::add(std::string_view text, std::string_view before) {
  const std::size_t size = before.size() + text.size();
  if (out_.size() + worst_case(unflushed_ + size) + kTail > budget_) {
    if (unflushed_ == 0) return false;
    // What is held back may compress well: flush it to know.
    run({}, Z_SYNC_FLUSH);
    unflushed_ = 0;
    if (out_.size() + worst_case(size) + kTail > budget_) return false;
  }
  if (!before.empty()) run(before, Z_NO_FLUSH);
  run(text, Z_NO_FLUSH);
  unflushed_ += size;
  text_bytes_ += size;
  return true;
}

std::string BoundedDeflate::finish(std::string_view tail) {
  run(tail.substr(0, kTail), Z_FINISH);
  text_bytes_ += std::min(tail.size(), kTail);
  return std::move(out_);
}

}  // namespace ef::server
