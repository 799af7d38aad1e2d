#include "bus/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <thread>

namespace stride::bus {
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// A DDS type whose samples are already-serialized messages (CdrSample): serialization is a copy.
class CdrType : public dds::TopicDataType {
 public:
  CdrType(const std::string& name, std::uint32_t max_bytes) {
    setName(name.c_str());
    m_typeSize = max_bytes;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto* s = static_cast<const CdrSample*>(data);
    if (s->size < 4 || s->size > payload->max_size || s->size > s->bytes.size()) return false;
    std::memcpy(payload->data, s->bytes.data(), s->size);
    payload->length = s->size;
    // Byte 1 of the encapsulation header: 0x01 little-endian CDR, 0x00 big-endian.
    payload->encapsulation = s->bytes[1] == 0x01 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<CdrSample*>(data);
    if (payload->length > s->bytes.size()) s->bytes.resize(payload->length);
    std::memcpy(s->bytes.data(), payload->data, payload->length);
    s->size = payload->length;
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* s = static_cast<const CdrSample*>(data);
    return [s]() { return s->size; };
  }
  void* createData() override { return new CdrSample(m_typeSize); }
  void deleteData(void* data) override { delete static_cast<CdrSample*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

class DiscoveryListener : public dds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::function<void(const Endpoint&)> f) : f_(std::move(f)) {}
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    f_({info.info.topicName().to_string(), info.info.typeName().to_string(), true,
        info.info.m_qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS});
  }
  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    f_({info.info.topicName().to_string(), info.info.typeName().to_string(), false,
        info.info.m_qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS});
  }

 private:
  std::function<void(const Endpoint&)> f_;
};

eprosima::fastrtps::Duration_t duration(double s) {
  const auto sec = static_cast<std::int32_t>(s);
  return {sec, static_cast<std::uint32_t>((s - sec) * 1e9)};
}

// Polls `done` until it holds, the timeout passes or *cancel turns true. Matching is an event of
// the discovery thread; a short poll keeps the code free of listener plumbing.
template <typename F>
bool poll_until(F done, double timeout_s, const std::atomic<bool>* cancel) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (cancel != nullptr && cancel->load()) return false;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace

std::string dds_topic_name(std::string_view ros_topic) {
  if (ros_topic.starts_with('/')) ros_topic.remove_prefix(1);
  return "rt/" + std::string(ros_topic);
}

bool Writer::publish(const CdrSample& sample) {
  return writer_->write(const_cast<CdrSample*>(&sample));
}

int Writer::matched() const {
  dds::PublicationMatchedStatus st;
  writer_->get_publication_matched_status(st);
  return st.current_count;
}

bool Writer::wait_for_match(double timeout_s, int count, const std::atomic<bool>* cancel) {
  return poll_until([&] { return matched() >= count; }, timeout_s, cancel);
}

bool Writer::wait_for_acknowledgments(double timeout_s) {
  return writer_->wait_for_acknowledgments(duration(timeout_s)) == ReturnCode_t::RETCODE_OK;
}

bool Reader::take(CdrSample& out) {
  dds::SampleInfo info;
  while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;  // instance state changes carry no payload
    out.source_time_ns = static_cast<std::int64_t>(info.source_timestamp.seconds()) * 1000000000 +
                         info.source_timestamp.nanosec();
    return true;
  }
  return false;
}

bool Reader::wait(double timeout_s, const std::atomic<bool>* cancel) {
  // Slices keep Ctrl-C responsive; an arriving message ends the wait at once.
  constexpr double kSliceS = 0.05;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (reader_->get_unread_count() > 0) return true;
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) return false;
    if (cancel != nullptr && cancel->load()) return false;
    if (reader_->wait_for_unread_message(duration(std::min(left, kSliceS)))) return true;
  }
}

int Reader::matched() const {
  dds::SubscriptionMatchedStatus st;
  reader_->get_subscription_matched_status(st);
  return st.current_count;
}

bool Reader::wait_for_match(double timeout_s, int count, const std::atomic<bool>* cancel) {
  return poll_until([&] { return matched() >= count; }, timeout_s, cancel);
}

Participant::Participant(const BusConfig& config, const std::string& node_name,
                         std::function<void(const Endpoint&)> on_discovery)
    : config_(config) {
  dds::DomainParticipantQos qos;
  qos.name(node_name);
  // Never Fast-DDS's builtin transports: they bind every interface and multicast out of each.
  qos.transport().use_builtin_transports = false;
  const bool udp = config.transport != Transport::kShm;
  if (udp) {
    auto t = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    if (config.transport == Transport::kUdp) {
      t->interfaceWhiteList = config.udp_interfaces;
    } else {
      t->interfaceWhiteList = {"127.0.0.1"};
    }
    t->maxInitialPeersRange = static_cast<std::uint32_t>(config.max_peer_participants);
    qos.transport().user_transports.push_back(t);
    for (const Peer& p : config.initial_peers) {
      rtps::Locator_t loc;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, p.address);
      loc.port = p.port;  // 0: Fast-DDS expands it to the domain's participant ports
      qos.wire_protocol().builtin.initialPeersList.push_back(loc);
    }
  }
  if (config.transport == Transport::kShm || config.transport == Transport::kLoopbackShm) {
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      duration(config.announcement_period_s);
  if (on_discovery) listener_ = std::make_unique<DiscoveryListener>(std::move(on_discovery));
  auto* factory = dds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(config.domain_id), qos,
                                             listener_.get(), dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw BusError("cannot create a DDS participant on domain " + std::to_string(config.domain_id) +
                   " with transport " + std::string(name(config.transport)));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw BusError("cannot create a DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::topic(const std::string& dds_topic, const std::string& dds_type,
                               std::uint32_t max_bytes) {
  if (auto it = topics_.find(dds_topic); it != topics_.end()) {
    if (it->second->get_type_name() != dds_type) {
      throw BusError(dds_topic + ": already used with type " + it->second->get_type_name() +
                     ", not " + dds_type);
    }
    return it->second;
  }
  if (participant_->find_type(dds_type).empty()) {
    dds::TypeSupport ts(new CdrType(dds_type, max_bytes));
    if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw BusError(dds_type + ": cannot register the DDS type");
    }
  }
  dds::Topic* t = participant_->create_topic(dds_topic, dds_type, dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw BusError(dds_topic + ": cannot create the DDS topic");
  topics_[dds_topic] = t;
  return t;
}

Writer& Participant::writer(std::string_view ros_topic, std::string_view dds_type, Qos q,
                            std::uint32_t max_bytes) {
  const std::string name = dds_topic_name(ros_topic);
  dds::Topic* t = topic(name, std::string(dds_type), max_bytes);
  dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
  wq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  if (q == Qos::kSensorData) {
    wq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    wq.history().depth = config_.sensor_depth;
  } else {
    wq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    wq.history().depth = config_.lockstep_depth;
    // A sample sent before the reader knew this writer is repaired at the next heartbeat: the
    // default period (3 s) would stall the first lockstep cycle that long.
    wq.reliable_writer_qos().times.heartbeatPeriod = duration(0.05);
  }
  wq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  auto w = std::make_unique<Writer>();
  w->writer_ = publisher_->create_datawriter(t, wq);
  if (w->writer_ == nullptr) throw BusError(name + ": cannot create a DDS writer");
  w->topic_ = name;
  writers_.push_back(std::move(w));
  return *writers_.back();
}

Reader& Participant::reader(std::string_view ros_topic, std::string_view dds_type, Qos q,
                            std::uint32_t max_bytes, int depth) {
  return reader_dds(dds_topic_name(ros_topic), std::string(dds_type), q, max_bytes, depth);
}

Reader& Participant::reader_dds(const std::string& name, const std::string& dds_type, Qos q,
                                std::uint32_t max_bytes, int depth) {
  dds::Topic* t = topic(name, dds_type, max_bytes);
  dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
  rq.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  if (q == Qos::kSensorData) {
    rq.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    rq.history().depth = config_.sensor_depth;
  } else {
    rq.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    rq.history().depth = config_.lockstep_depth;
  }
  if (depth > 0) rq.history().depth = depth;
  rq.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  auto r = std::make_unique<Reader>();
  r->reader_ = subscriber_->create_datareader(t, rq);
  if (r->reader_ == nullptr) throw BusError(name + ": cannot create a DDS reader");
  r->topic_ = name;
  readers_.push_back(std::move(r));
  return *readers_.back();
}

}  // namespace stride::bus
