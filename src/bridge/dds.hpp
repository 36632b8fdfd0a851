// Eclipse Cyclone DDS (its C API) as the few RAII pieces the bridge needs: a participant on a domain,
// and typed writers and readers on ROS 2-named topics with ROS 2's QoS profiles.
//
// ROS 2's conventions (design.ros2.org, "Topic and Service name mapping to DDS"; rmw_cyclonedds): a ROS
// topic /a/b is the DDS topic rt/a/b; a message pkg/msg/T is the DDS type pkg::msg::dds_::T_, @final,
// in XCDR1; the default QoS is reliable, volatile, keep-last 10, and the sensor-data profile (poses) is
// best effort, volatile, keep-last 5 (rmw/qos_profiles.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <dds/dds.h>

#include "bridge/bridge_error.hpp"

namespace ef::bridge {

// ROS_DOMAIN_ID from the environment (ROS 2's), default 0; a bad value throws InputError.
std::uint32_t ros_domain_id();

enum class QosProfile : std::uint8_t {
  ros_default,  // reliable, volatile, keep-last 10
  sensor_data,  // best effort, volatile, keep-last 5
  lock_step,    // reliable, volatile, keep-all: the lock-step messages, none of which may be lost
  // best effort, volatile, keep-all: heartbeats. One keyless topic for the whole fleet is one instance, so
  // keep-last n would keep the last n of all the UAVs' together and drop the others'.
  heartbeat,
};

class Participant {
 public:
  explicit Participant(std::uint32_t domain);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t handle() const { return handle_; }

 private:
  dds_entity_t handle_;
};

// A reader or writer's QoS for a profile; `partition` (empty: none) keeps one fleet's lock-step apart
// from another's on the same domain.
dds_qos_t* make_qos(QosProfile profile, const std::string& partition);

// The DDS entity for one topic's writer or reader (deleted with it). T is the idlc-generated C type.
class Endpoint {
 public:
  Endpoint() = default;
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;
  ~Endpoint();

 protected:
  void open(const Participant& participant, const dds_topic_descriptor_t* type, const std::string& topic,
            QosProfile profile, const std::string& partition, bool writer);
  dds_entity_t handle_ = 0;
  std::string topic_;
};

template <class T>
class Writer : public Endpoint {
 public:
  Writer(const Participant& participant, const dds_topic_descriptor_t* type, const std::string& topic,
         QosProfile profile, const std::string& partition = "") {
    open(participant, type, topic, profile, partition, true);
  }
  void write(const T& sample) {
    const dds_return_t rc = dds_write(handle_, &sample);
    if (rc < 0) throw BridgeError(topic_ + ": write failed: " + dds_strretcode(rc));
  }
  // The writer's handle, as readers see it in dds_sample_info_t::publication_handle.
  dds_instance_handle_t publication_handle() const {
    dds_instance_handle_t h = 0;
    dds_get_instance_handle(handle_, &h);
    return h;
  }
  // Readers matched so far.
  int matched() const {
    dds_publication_matched_status_t s;
    return dds_get_publication_matched_status(handle_, &s) < 0 ? 0 : static_cast<int>(s.current_count);
  }
};

template <class T>
class Reader : public Endpoint {
 public:
  Reader(const Participant& participant, const dds_topic_descriptor_t* type, const std::string& topic,
         QosProfile profile, const std::string& partition = "") {
    open(participant, type, topic, profile, partition, false);
    waitset_ = dds_create_waitset(participant.handle());
    condition_ = dds_create_readcondition(handle_, DDS_ANY_STATE);
    if (waitset_ < 0 || condition_ < 0 || dds_waitset_attach(waitset_, condition_, 0) < 0)
      throw BridgeError(topic_ + ": cannot wait on the reader");
  }
  ~Reader() {
    if (waitset_ > 0) dds_delete(waitset_);
  }
  // Takes every sample waiting; calls f(const T&) on each valid one, and returns how many.
  template <class F>
  int take(F&& f) {
    return take_with_info([&](const T& sample, const dds_sample_info_t&) { f(sample); });
  }
  // The same, with each sample's info (its writer: publication_handle).
  template <class F>
  int take_with_info(F&& f) {
    int taken = 0;
    for (;;) {
      void* samples[32] = {};
      dds_sample_info_t infos[32];
      const dds_return_t n = dds_take(handle_, samples, infos, 32, 32);
      if (n < 0) throw BridgeError(topic_ + ": take failed: " + dds_strretcode(n));
      for (dds_return_t k = 0; k < n; ++k)
        if (infos[k].valid_data) {
          f(*static_cast<const T*>(samples[k]), infos[k]);
          ++taken;
        }
      if (n > 0) dds_return_loan(handle_, samples, n);
      if (n < 32) return taken;
    }
  }
  // Waits until a sample is there, or the timeout passes (false).
  bool wait(std::chrono::nanoseconds timeout) {
    const dds_return_t rc = dds_waitset_wait(waitset_, nullptr, 0, timeout.count());
    if (rc < 0) throw BridgeError(topic_ + ": wait failed: " + dds_strretcode(rc));
    return rc > 0;
  }
  int matched() const {
    dds_subscription_matched_status_t s;
    return dds_get_subscription_matched_status(handle_, &s) < 0 ? 0 : static_cast<int>(s.current_count);
  }

 private:
  dds_entity_t waitset_ = 0;
  dds_entity_t condition_ = 0;
};

}  // namespace ef::bridge
