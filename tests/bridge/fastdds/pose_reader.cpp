// A second DDS vendor reads our poses (issue: "A second vendor reads our poses"): eProsima Fast DDS, from
// Debian's libfastrtps-dev, subscribes to rt/<id>/pose with the ROS 2 type name and decodes each sample as a
// geometry_msgs/PoseStamped in XCDR1 (CDR: the header's stamp and frame id, then the pose's 7 doubles)
// with its own CDR library, Fast CDR. Nothing of eventfleet is linked in.
//   fastdds_pose_reader DOMAIN TOPIC MIN_SAMPLES TIMEOUT_S
// Prints what it read; exit 0 once MIN_SAMPLES valid poses arrived, 1 otherwise.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

struct PoseStamped {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::string frame_id;
  double position[3] = {0, 0, 0};
  double orientation[4] = {0, 0, 0, 1};
};

// geometry_msgs/msg/PoseStamped's DDS type, by hand (the reader only: serialize is not needed here).
class PoseStampedType : public fdds::TopicDataType {
 public:
  PoseStampedType() {
    setName("geometry_msgs::msg::dds_::PoseStamped_");
    m_typeSize = 4 + 4 + 4 + 4 + 256 + 7 * 8 + 8;  // encapsulation, stamp, frame id (bounded here), pose
    m_isGetKeyDefined = false;
  }
  bool serialize(void*, SerializedPayload_t*) override { return false; }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    auto* p = static_cast<PoseStamped*>(data);
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      cdr.read_encapsulation();
      cdr >> p->sec >> p->nanosec >> p->frame_id;
      for (double& v : p->position) cdr >> v;
      for (double& v : p->orientation) cdr >> v;
    } catch (const std::exception&) {
      return false;
    }
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 4u + 4u + 4u + 4u + 256u + 56u + 8u; };
  }
  void* createData() override { return new PoseStamped(); }
  void deleteData(void* data) override { delete static_cast<PoseStamped*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: fastdds_pose_reader DOMAIN TOPIC MIN_SAMPLES TIMEOUT_S\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const std::string topic_name = argv[2];
  const int wanted = std::atoi(argv[3]);
  const auto timeout = std::chrono::seconds(std::atoi(argv[4]));

  // UDP on loopback only, and the loopback peer: the same host-only discovery as the fleet's Cyclone.
  fdds::DomainParticipantQos pqos;
  pqos.name("fastdds_pose_reader");
  pqos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  pqos.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  pqos.wire_protocol().builtin.initialPeersList.push_back(peer);
  pqos.wire_protocol().builtin.avoid_builtin_multicast = true;
  pqos.wire_protocol().builtin.metatrafficMulticastLocatorList.clear();

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* participant = factory->create_participant(domain, pqos);
  if (!participant) {
    std::fprintf(stderr, "fastdds_pose_reader: cannot create a participant on domain %d\n", domain);
    return 1;
  }
  fdds::TypeSupport type(new PoseStampedType());
  type.register_type(participant);
  fdds::Topic* topic = participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
  rqos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // ROS 2's sensor-data profile, as written
  rqos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rqos.history().depth = 5;
  fdds::DataReader* reader = subscriber->create_datareader(topic, rqos);
  if (!topic || !reader) {
    std::fprintf(stderr, "fastdds_pose_reader: cannot create the topic or the reader\n");
    return 1;
  }

  int valid = 0, invalid = 0;
  double last_time = -1.0;
  PoseStamped pose;
  fdds::SampleInfo info;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (valid < wanted && std::chrono::steady_clock::now() < deadline) {
    if (reader->take_next_sample(&pose, &info) != ReturnCode_t::RETCODE_OK) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (!info.valid_data) continue;
    const double t = pose.sec + 1e-9 * pose.nanosec;
    const double norm = std::sqrt(pose.orientation[0] * pose.orientation[0] + pose.orientation[1] * pose.orientation[1] +
                                  pose.orientation[2] * pose.orientation[2] + pose.orientation[3] * pose.orientation[3]);
    const bool ok = pose.frame_id == "world" && std::abs(norm - 1.0) < 1e-9 && t > last_time &&
                    std::isfinite(pose.position[0]) && std::abs(pose.position[2] - 1.0) < 0.2;
    (ok ? valid : invalid) += 1;
    last_time = t;
    if (valid == 1 || valid == wanted)
      std::printf("pose %d: t = %.3f s, frame '%s', position (%.3f, %.3f, %.3f)\n", valid, t, pose.frame_id.c_str(),
                  pose.position[0], pose.position[1], pose.position[2]);
  }
  std::printf("fastdds_pose_reader: %d valid poses, %d invalid\n", valid, invalid);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return valid >= wanted && invalid == 0 ? 0 : 1;
}
