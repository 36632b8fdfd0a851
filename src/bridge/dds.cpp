// Cyclone DDS's C API, wrapped (dds.hpp).
#include "bridge/dds.hpp"

#include <cerrno>
#include <cstdlib>
#include <string>

#include "core/error.hpp"

namespace ef::bridge {

std::uint32_t ros_domain_id() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (!text || !*text) return 0;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  // DDS domains 0-232 (the RTPS port mapping's limit, which ROS 2 documents as 0-101 on Linux).
  if (errno != 0 || *end != '\0' || value < 0 || value > 232)
    throw InputError(std::string("ROS_DOMAIN_ID: '") + text + "' is not a domain id (0-232)");
  return static_cast<std::uint32_t>(value);
}

Participant::Participant(std::uint32_t domain) : handle_(dds_create_participant(domain, nullptr, nullptr)) {
  if (handle_ < 0)
    throw BridgeError("DDS: cannot create a participant on domain " + std::to_string(domain) + ": " +
                      dds_strretcode(handle_) + " (is CYCLONEDDS_URI valid?)");
}

Participant::~Participant() { dds_delete(handle_); }

dds_qos_t* make_qos(QosProfile profile, const std::string& partition) {
  dds_qos_t* qos = dds_create_qos();
  switch (profile) {
    case QosProfile::ros_default:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
      break;
    case QosProfile::sensor_data:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
      break;
    case QosProfile::heartbeat:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
      break;
    case QosProfile::lock_step:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
      dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
      break;
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  // XCDR1, as ROS 2 puts its messages on the wire.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  if (!partition.empty()) dds_qset_partition1(qos, partition.c_str());
  return qos;
}

void Endpoint::open(const Participant& participant, const dds_topic_descriptor_t* type, const std::string& topic,
                    QosProfile profile, const std::string& partition, bool writer) {
  topic_ = topic;
  const dds_entity_t t = dds_create_topic(participant.handle(), type, topic.c_str(), nullptr, nullptr);
  if (t < 0) throw BridgeError(topic + ": cannot create the topic: " + dds_strretcode(t));
  // A partition is the publisher's and the subscriber's policy: an explicit one carries it.
  dds_entity_t parent = participant.handle();
  if (!partition.empty()) {
    dds_qos_t* group = dds_create_qos();
    dds_qset_partition1(group, partition.c_str());
    parent = writer ? dds_create_publisher(participant.handle(), group, nullptr)
                    : dds_create_subscriber(participant.handle(), group, nullptr);
    dds_delete_qos(group);
    if (parent < 0) throw BridgeError(topic + ": cannot create the partition's publisher or subscriber");
  }
  dds_qos_t* qos = make_qos(profile, "");
  handle_ = writer ? dds_create_writer(parent, t, qos, nullptr) : dds_create_reader(parent, t, qos, nullptr);
  dds_delete_qos(qos);
  if (handle_ < 0) throw BridgeError(topic + ": cannot create the " + (writer ? "writer: " : "reader: ") + dds_strretcode(handle_));
}

Endpoint::~Endpoint() {
  if (handle_ > 0) dds_delete(handle_);
}

}  // namespace ef::bridge
