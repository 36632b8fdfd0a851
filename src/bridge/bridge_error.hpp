// The middleware seam's own error: a DDS entity that cannot be made, a peer that does not answer, a
// malformed message. The command line maps it to its exit code.
#pragma once

#include <stdexcept>
#include <string>

namespace ef::bridge {

class BridgeError : public std::runtime_error {
 public:
  explicit BridgeError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace ef::bridge
