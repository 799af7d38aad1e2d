// Decodes CDR messages of any type from their ros2msg schema text (as stored in an MCAP Schema
// record) into flat name/value columns, for `stride log export-csv`. Nested fields are joined with
// '_', fixed arrays get element labels (joint names for 4 elements, x/y/z for 3, labels listed in
// the field's comment "(a, b)", else indexes), numeric sequences next to a `string[] name` field
// are labelled by those names (sensor_msgs/JointState), builtin_interfaces/Time becomes one
// column in seconds, and a unit suffix is added where the schema's comment or a standard
// message's documentation gives one (`# rad/s` -> `_radps`).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace stride::msg {

class MessageFlattener {
 public:
  /// Parses `schema_text` (ros2msg) for `type_name` ("pkg/msg/Type" or "pkg/Type"). Throws
  /// std::runtime_error naming the type and field on anything it cannot decode.
  MessageFlattener(std::string_view type_name, std::string_view schema_text);
  ~MessageFlattener();
  MessageFlattener(MessageFlattener&&) noexcept;
  MessageFlattener& operator=(MessageFlattener&&) noexcept;

  /// Decodes one CDR message (with its encapsulation header) into parallel column names and
  /// values (numbers as text). Returns false if the message is short or malformed.
  bool flatten(std::span<const std::uint8_t> cdr, std::vector<std::string>& names,
               std::vector<std::string>& values) const;

  struct Field {
    std::string name;
    std::string type;                 ///< primitive name or "pkg/Type"
    int array = -1;                   ///< -1 scalar, 0 sequence, N fixed array
    std::string unit;                 ///< column suffix ("rad", "mps", ...) or ""
    std::vector<std::string> labels;  ///< element labels from the comment, if any
  };
  using Definitions = std::map<std::string, std::vector<Field>>;

 private:
  std::string root_;
  std::unique_ptr<Definitions> defs_;
};

}  // namespace stride::msg
