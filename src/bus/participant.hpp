// A DDS participant configured from a BusConfig (loopback + shared memory unless the user chose a
// network), with raw-CDR writers and readers on ROS 2-named topics.
//
// Payloads are whole serialized ROS 2 messages: the 4-byte encapsulation header (CDR_LE) and the
// XCDR1 body, exactly the bytes of a `cdr` message in log.mcap, so the wire and the log share one
// encoder (src/log/ros_messages.hpp). The DDS type is registered by its ROS 2 wire name
// (`pkg::msg::dds_::Type_`), which is all a ROS 2 reader needs to match.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bus/bus_config.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class DataWriter;
class DataReader;
class Topic;
class DomainParticipantListener;
}  // namespace eprosima::fastdds::dds

namespace stride::bus {

/// One serialized message as it travels: encapsulation header + CDR body.
struct CdrSample {
  std::vector<std::uint8_t> bytes;  ///< capacity reserved once; size() is not the message size
  std::uint32_t size = 0;           ///< bytes in use
  std::int64_t source_time_ns = 0;  ///< writer's timestamp (readers fill it in)
  explicit CdrSample(std::uint32_t capacity = 0) : bytes(capacity) {}
};

/// QoS of a topic, as ROS 2 names them.
enum class Qos {
  kSensorData,  ///< rclcpp SensorDataQoS: best effort, keep last `sensor_depth`, volatile
  kReliable,    ///< reliable, keep last `lockstep_depth`, volatile (the lockstep pair)
};

/// "/joint_states" -> "rt/joint_states" (ROS 2's prefix for topics).
std::string dds_topic_name(std::string_view ros_topic);

/// A discovered endpoint (for `stride topic list`).
struct Endpoint {
  std::string topic;  ///< DDS name, e.g. rt/joint_states
  std::string type;   ///< DDS type, e.g. sensor_msgs::msg::dds_::JointState_
  bool writer = true;
  bool reliable = false;
};

/// Thrown for DDS set-up failures (participant, topic, endpoint creation): what and which topic.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Writer {
 public:
  /// Sends one message; false if DDS refused it (reliable history full past its blocking time).
  bool publish(const CdrSample& sample);
  /// Number of matched readers now.
  int matched() const;
  /// Waits until at least `count` readers matched; false on timeout or when *cancel turns true.
  bool wait_for_match(double timeout_s, int count = 1, const std::atomic<bool>* cancel = nullptr);
  /// Waits until every reliable reader acknowledged everything sent (before closing).
  bool wait_for_acknowledgments(double timeout_s);
  const std::string& topic() const { return topic_; }

 private:
  friend class Participant;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::string topic_;
};

class Reader {
 public:
  /// Takes the oldest unread message into `out`; false if there is none.
  bool take(CdrSample& out);
  /// Waits until a message is unread; false on timeout or when *cancel turns true.
  bool wait(double timeout_s, const std::atomic<bool>* cancel = nullptr);
  int matched() const;
  bool wait_for_match(double timeout_s, int count = 1, const std::atomic<bool>* cancel = nullptr);
  const std::string& topic() const { return topic_; }

 private:
  friend class Participant;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::string topic_;
};

class Participant {
 public:
  /// `node_name` shows up in DDS discovery tools. `on_discovery`, if set, is called (from a DDS
  /// thread) for every remote writer and reader discovered.
  Participant(const BusConfig& config, const std::string& node_name,
              std::function<void(const Endpoint&)> on_discovery = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The writer for a ROS 2 topic ("/joint_states") of a DDS type with at most max_bytes per
  /// message. Owned by the participant. Throws BusError.
  Writer& writer(std::string_view ros_topic, std::string_view dds_type, Qos qos,
                 std::uint32_t max_bytes);
  /// `depth` > 0 overrides the profile's history depth (a tool that must not drop locally).
  Reader& reader(std::string_view ros_topic, std::string_view dds_type, Qos qos,
                 std::uint32_t max_bytes, int depth = 0);
  /// Same with a DDS topic name as discovered ("rt/joint_states"), for tools.
  Reader& reader_dds(const std::string& dds_topic, const std::string& dds_type, Qos qos,
                     std::uint32_t max_bytes, int depth = 0);

  const BusConfig& config() const { return config_; }

 private:
  eprosima::fastdds::dds::Topic* topic(const std::string& dds_topic, const std::string& dds_type,
                                       std::uint32_t max_bytes);
  BusConfig config_;
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::vector<std::unique_ptr<Writer>> writers_;
  std::vector<std::unique_ptr<Reader>> readers_;
};

}  // namespace stride::bus
