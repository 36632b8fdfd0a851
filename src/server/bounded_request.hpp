// The ground station's HTTP request parser: websocketpp's, with a bounded body. C++17 and websocketpp
// only (web_server.cpp and the request fuzzer include it).
#pragma once

#include <websocketpp/http/request.hpp>

#include <charconv>
#include <cstddef>
#include <limits>
#include <string>

#include "server/station.hpp"

namespace ef::server {

// How much of a body over kMaxBodyBytes is read (and thrown away) before the 400 goes out: reading it
// lets an ordinary client see the answer instead of a reset connection; beyond it the request ends early.
inline constexpr std::size_t kMaxDrainBytes = 8 * 1024 * 1024;

// websocketpp's request parser with a bounded body: a body declared over kMaxBodyBytes is counted and
// discarded as it arrives, never stored, so that the API can answer it with cli.md's 400 and a reason
// (websocketpp's own limit answers 413 before any handler runs, and a larger one would buffer the body).
class BoundedRequest : public websocketpp::http::parser::request {
 public:
  using request::request;

  std::size_t consume(const char* buf, std::size_t len) {
    const std::size_t used = request::consume(buf, len);
    read_ += used;
    if (!oversized_) {
      const std::string& declared = get_header("Content-Length");
      // A declared length that does not parse, or overflows, counts as too large to read at all.
      if (!declared.empty()) {
        const auto [end, ec] = std::from_chars(declared.data(), declared.data() + declared.size(), declared_);
        if (ec != std::errc() || end != declared.data() + declared.size()) declared_ = std::numeric_limits<std::size_t>::max();
        oversized_ = declared_ > kMaxBodyBytes;
      }
    }
    // In the body (headers done, not ready) of a request too large to drain: end it now, by handing the
    // parser the one byte it is told is left, rather than wait for bytes that are never read.
    if (oversized_ && !ready() && m_body_bytes_needed > 0 && (declared_ > kMaxDrainBytes || read_ >= kMaxDrainBytes)) {
      static constexpr char kEnd = 0;
      m_body_bytes_needed = 1;
      request::consume(&kEnd, 1);
    }
    if (oversized_) m_body.clear();
    return used;
  }

  // True when the request declared a body over kMaxBodyBytes (what was read of it is gone).
  bool oversized() const { return oversized_; }

 private:
  bool oversized_ = false;
  std::size_t declared_ = 0;  // Content-Length, once parsed
  std::size_t read_ = 0;      // bytes of this request consumed so far
};

}  // namespace ef::server
