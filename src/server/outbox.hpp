// What the broadcast protocols send through: one WebSocket client, text or binary frames. The server
// implements it over websocketpp, so that the protocols compile without it.
#pragma once

#include <string>

namespace ef::server {

class Outbox {
 public:
  virtual void text(const std::string& data) = 0;
  virtual void binary(const std::string& data) = 0;

 protected:
  ~Outbox() = default;
};

}  // namespace ef::server
