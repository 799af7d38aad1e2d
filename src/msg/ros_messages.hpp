// stride's ROS 2 messages: the topic list, the type registry (ROS name, DDS name, ros2msg schema
// text generated from msg/ at build time) and CDR encoders/decoders between stride's core structs
// and those messages. Shared by the MCAP log (src/log/) and the DDS bus (src/bus/).
//
// Every encoder writes one complete serialized message, encapsulation header included (what a DDS
// SerializedPayload and an MCAP Message record's data both hold), into a caller-provided buffer and
// returns its size, or 0 if the buffer is too small. kMaxMessageBytes is enough for every type.
// Nothing allocates. Decoders check bounds and return false on a short or malformed message.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/interfaces.hpp"
#include "core/types.hpp"

namespace stride::msg {

/// The message types stride publishes and logs.
enum class MessageType : std::uint8_t {
  kObservation = 0,  ///< stride_msgs/msg/Observation
  kJointCommand,     ///< stride_msgs/msg/JointCommand
  kJointState,       ///< sensor_msgs/msg/JointState
  kImu,              ///< sensor_msgs/msg/Imu
  kContactState,     ///< stride_msgs/msg/ContactState
  kWalkingState,     ///< stride_msgs/msg/WalkingState
  kSimTruth,         ///< stride_msgs/msg/SimTruth
  kWrenchStamped,    ///< geometry_msgs/msg/WrenchStamped
  /// stride_msgs/msg/ControllerTelemetry and BackendTelemetry: a header, then one float64 per
  /// telemetry name of the run (their schema text comes from telemetry_schema()).
  kControllerTelemetry,
  kBackendTelemetry,
};
inline constexpr int kNumMessageTypes = 10;

struct MessageTypeInfo {
  MessageType type;
  std::string_view ros_name;  ///< "sensor_msgs/msg/JointState" (MCAP schema name, ROS 2 tools)
  std::string_view dds_name;  ///< "sensor_msgs::msg::dds_::JointState_" (DDS type name on the wire)
  std::string_view schema;    ///< ros2msg text: own definition + dependencies, as rosbag2 writes
                              ///< (empty for the telemetry types: see telemetry_schema())
};

/// All types, indexed by MessageType.
std::span<const MessageTypeInfo> message_types();
const MessageTypeInfo& message_type(MessageType type);
/// By ROS name or DDS name; nullptr if unknown.
const MessageTypeInfo* find_message_type(std::string_view name);

/// Which cycle data a topic carries (the encoder to use).
enum class TopicId : std::uint8_t {
  kObservation = 0,      ///< /stride/observation
  kJointCommand,         ///< /stride/joint_command
  kJointStates,          ///< /joint_states: measured position/velocity, effort = motor torque
  kJointTargets,         ///< /stride/joint_targets: q_des, qd_des, tau_ff of the command
  kImu,                  ///< /imu/pelvis
  kContacts,             ///< /stride/contacts
  kWalkingState,         ///< /stride/walking_state
  kSimTruth,             ///< /stride/sim_truth (only with Diagnostics)
  kPushForce,            ///< /stride/push_force (only with Diagnostics)
  kPropellerCommand,     ///< /stride/propeller_command: the requested force (only with Diagnostics)
  kControllerTelemetry,  ///< /stride/controller_telemetry (only if the controller reports any)
  kBackendTelemetry,     ///< /stride/backend_telemetry (only if the back-end reports any)
};
inline constexpr int kNumTopics = 12;

struct TopicInfo {
  TopicId id;
  std::string_view name;  ///< ROS 2 topic name; on DDS it is "rt" + name
  MessageType type;
  bool needs_diagnostics;  ///< published only when the back-end has Diagnostics
  bool telemetry;          ///< fields named by the run's telemetry (empty: not published)
};

/// The topics, indexed by TopicId (same names and types on the bus and in log.mcap).
inline constexpr std::array<TopicInfo, kNumTopics> kTopics = {{
    {TopicId::kObservation, "/stride/observation", MessageType::kObservation, false, false},
    {TopicId::kJointCommand, "/stride/joint_command", MessageType::kJointCommand, false, false},
    {TopicId::kJointStates, "/joint_states", MessageType::kJointState, false, false},
    {TopicId::kJointTargets, "/stride/joint_targets", MessageType::kJointState, false, false},
    {TopicId::kImu, "/imu/pelvis", MessageType::kImu, false, false},
    {TopicId::kContacts, "/stride/contacts", MessageType::kContactState, false, false},
    {TopicId::kWalkingState, "/stride/walking_state", MessageType::kWalkingState, false, false},
    {TopicId::kSimTruth, "/stride/sim_truth", MessageType::kSimTruth, true, false},
    {TopicId::kPushForce, "/stride/push_force", MessageType::kWrenchStamped, true, false},
    {TopicId::kPropellerCommand, "/stride/propeller_command", MessageType::kWrenchStamped, true,
     false},
    {TopicId::kControllerTelemetry, "/stride/controller_telemetry",
     MessageType::kControllerTelemetry, false, true},
    {TopicId::kBackendTelemetry, "/stride/backend_telemetry", MessageType::kBackendTelemetry, false,
     true},
}};
inline constexpr std::string_view kImuFrameId = "pelvis";

/// Large enough for any stride message (the largest, SimTruth and a full telemetry message, are
/// < 450 bytes).
inline constexpr std::size_t kMaxMessageBytes = 1024;

/// builtin_interfaces/Time.
struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
/// Rounds to the nearest nanosecond; nanosec is always in [0, 1e9).
Stamp to_stamp(double time_s);
double to_seconds(Stamp stamp);

/// std_msgs/Header as decoded; frame_id points into the decoded buffer.
struct HeaderData {
  Stamp stamp;
  std::string_view frame_id;
};

// ---- encoders: return bytes written (header included), 0 if `out` is too small ----------------

/// stride_msgs/Observation; header.stamp = obs.time_s.
std::size_t encode_observation(const Observation& obs, std::span<std::uint8_t> out);
/// stride_msgs/JointCommand.
std::size_t encode_joint_command(const JointCommand& cmd, double stamp_s,
                                 std::span<std::uint8_t> out);
/// sensor_msgs/JointState with name = kJointNames; a null array is sent as an empty sequence.
std::size_t encode_joint_state(double stamp_s, const JointArray* position,
                               const JointArray* velocity, const JointArray* effort,
                               std::span<std::uint8_t> out);
/// /joint_states: measured position/velocity; effort = diag->torque_Nm, empty without diag.
std::size_t encode_joint_states(const Observation& obs, const Diagnostics* diag,
                                std::span<std::uint8_t> out);
/// /stride/joint_targets: q_des, qd_des and tau_ff of the command.
std::size_t encode_joint_targets(const JointCommand& cmd, double stamp_s,
                                 std::span<std::uint8_t> out);
/// sensor_msgs/Imu, frame "pelvis": orientation = rotation about +y by pelvis_pitch,
/// angular_velocity = (0, pitch rate, 0), linear_acceleration = pelvis_accel. All three are
/// provided with unknown covariance: all-zero matrices (ROS convention; -1 in element 0 would mean
/// "not provided").
std::size_t encode_imu(const Observation& obs, std::span<std::uint8_t> out);
/// stride_msgs/ContactState.
std::size_t encode_contacts(const Observation& obs, std::span<std::uint8_t> out);
/// stride_msgs/WalkingState.
std::size_t encode_walking_state(const ControllerState& st, double stamp_s,
                                 std::span<std::uint8_t> out);
/// stride_msgs/SimTruth.
std::size_t encode_sim_truth(const Diagnostics& diag, double stamp_s, std::span<std::uint8_t> out);
/// geometry_msgs/WrenchStamped: force = (push_force x, 0, push_force z), torque 0.
std::size_t encode_push_force(const Diagnostics& diag, double stamp_s, std::span<std::uint8_t> out);
/// /stride/propeller_command, geometry_msgs/WrenchStamped: force = (push_request x, 0,
/// push_request z), torque 0 -- the force the disturbance rig is asked for (the message the
/// propeller node takes on the bus).
std::size_t encode_propeller_command(const Diagnostics& diag, double stamp_s,
                                     std::span<std::uint8_t> out);

/// ControllerTelemetry / BackendTelemetry: the header, then each value as float64.
std::size_t encode_telemetry(std::span<const double> values, double stamp_s,
                             std::span<std::uint8_t> out);

/// Encodes the message of `topic` for one cycle; 0 if the topic needs Diagnostics the record
/// lacks, or is a telemetry topic without values.
std::size_t encode_topic(TopicId topic, const CycleRecord& record, std::span<std::uint8_t> out);

// ---- decoders: false on a short, malformed or over-long (more than kNumJoints) message -------

bool decode_observation(std::span<const std::uint8_t> in, Observation& obs,
                        HeaderData* header = nullptr);
bool decode_joint_command(std::span<const std::uint8_t> in, JointCommand& cmd,
                          HeaderData* header = nullptr);

struct JointStateData {
  HeaderData header;
  int name_count = 0;
  std::array<std::string_view, kNumJoints> name{};  ///< point into the decoded buffer
  int position_count = 0;
  int velocity_count = 0;
  int effort_count = 0;
  JointArray position{};
  JointArray velocity{};
  JointArray effort{};
};
bool decode_joint_state(std::span<const std::uint8_t> in, JointStateData& out);

struct ImuData {
  HeaderData header;
  std::array<double, 4> orientation_xyzw{};
  std::array<double, 9> orientation_covariance{};
  std::array<double, 3> angular_velocity{};
  std::array<double, 9> angular_velocity_covariance{};
  std::array<double, 3> linear_acceleration{};
  std::array<double, 9> linear_acceleration_covariance{};
};
bool decode_imu(std::span<const std::uint8_t> in, ImuData& out);
/// Pitch (rotation about +y) of a quaternion, as encode_imu writes it.
double imu_pitch_rad(const ImuData& imu);

struct ContactData {
  HeaderData header;
  bool right = false;
  bool left = false;
};
bool decode_contacts(std::span<const std::uint8_t> in, ContactData& out);
bool decode_walking_state(std::span<const std::uint8_t> in, ControllerState& st,
                          HeaderData* header = nullptr);
bool decode_sim_truth(std::span<const std::uint8_t> in, Diagnostics& diag,
                      HeaderData* header = nullptr);
/// Exactly values.size() float64 after the header (false on any other length).
bool decode_telemetry(std::span<const std::uint8_t> in, std::span<double> values,
                      HeaderData* header = nullptr);
/// The ros2msg schema text of a telemetry message with these field names (std_msgs/Header and
/// its dependency appended, as rosbag2 writes a schema).
std::string telemetry_schema(std::span<const std::string_view> names);

struct WrenchData {
  HeaderData header;
  std::array<double, 3> force{};
  std::array<double, 3> torque{};
};
bool decode_wrench_stamped(std::span<const std::uint8_t> in, WrenchData& out);

}  // namespace stride::msg
