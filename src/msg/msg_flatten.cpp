#include "msg/msg_flatten.hpp"

#include <array>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/types.hpp"
#include "msg/cdr.hpp"

namespace stride::msg {
namespace {

std::string normalize(std::string_view type) {
  std::string t(type);
  const auto p = t.find("/msg/");
  if (p != std::string::npos) t.erase(p, 4);
  return t;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

bool is_primitive(std::string_view t) {
  static constexpr std::array<std::string_view, 15> kPrimitives = {
      "bool",   "byte",  "char",   "int8",    "uint8",   "int16",  "uint16", "int32",
      "uint32", "int64", "uint64", "float32", "float64", "string", "wstring"};
  for (auto p : kPrimitives) {
    if (t == p) return true;
  }
  return false;
}

// Units as written in stride's msg comments -> column suffix (the CSV convention of cycles.csv).
std::string unit_suffix(std::string_view u) {
  static const std::map<std::string, std::string, std::less<>> kUnits = {
      {"rad", "rad"},
      {"rad/s", "radps"},
      {"m", "m"},
      {"m/s", "mps"},
      {"m/s^2", "mps2"},
      {"N", "N"},
      {"N·m", "Nm"},
      {"N·m/rad", "Nm_per_rad"},
      {"N·m·s/rad", "Nms_per_rad"},
      {"V", "V"},
      {"A", "A"},
      {"s", "s"}};
  std::string token(u.substr(0, u.find_first_of(" ,;(")));
  auto it = kUnits.find(token);
  return it != kUnits.end() ? it->second : "";
}

// Units of standard messages whose public definitions state them in prose (REP 103).
std::string standard_unit(const std::string& type, const std::string& field) {
  static const std::map<std::string, std::string> kUnits = {
      {"sensor_msgs/JointState.position", "rad"},
      {"sensor_msgs/JointState.velocity", "radps"},
      {"sensor_msgs/JointState.effort", "Nm"},
      {"sensor_msgs/Imu.angular_velocity", "radps"},
      {"sensor_msgs/Imu.linear_acceleration", "mps2"},
      {"geometry_msgs/Wrench.force", "N"},
      {"geometry_msgs/Wrench.torque", "Nm"}};
  auto it = kUnits.find(type + "." + field);
  return it != kUnits.end() ? it->second : "";
}

// "(right, left)" in a comment -> {"right", "left"}.
std::vector<std::string> comment_labels(std::string_view comment) {
  std::vector<std::string> out;
  const auto open = comment.find('(');
  const auto close = comment.find(')', open);
  if (open == std::string_view::npos || close == std::string_view::npos) return out;
  std::stringstream ss(std::string(comment.substr(open + 1, close - open - 1)));
  for (std::string item; std::getline(ss, item, ',');) {
    item = trim(item);
    if (item.empty() || item.find(' ') != std::string::npos) return {};
    out.push_back(item);
  }
  return out;
}

MessageFlattener::Definitions parse_schema(const std::string& root, std::string_view text) {
  MessageFlattener::Definitions defs;
  std::string current = root;
  std::vector<MessageFlattener::Field>* fields = &defs[current];
  std::stringstream in{std::string(text)};
  const std::string separator(80, '=');
  for (std::string line; std::getline(in, line);) {
    const std::string t = trim(line);
    if (t == separator) continue;
    if (t.rfind("MSG:", 0) == 0) {
      current = normalize(trim(t.substr(4)));
      fields = &defs[current];
      continue;
    }
    const auto hash = t.find('#');
    const std::string body = trim(t.substr(0, hash));
    const std::string comment = hash == std::string::npos ? "" : trim(t.substr(hash + 1));
    if (body.empty() || body.find('=') != std::string::npos) continue;  // blank, constant
    std::stringstream tokens(body);
    std::string type, name;
    tokens >> type >> name;
    if (name.empty()) throw std::runtime_error(root + ": cannot parse schema line '" + t + "'");
    MessageFlattener::Field f;
    f.name = name;
    const auto bracket = type.find('[');
    if (bracket != std::string::npos) {
      const std::string dim = type.substr(bracket + 1, type.find(']') - bracket - 1);
      f.array = (dim.empty() || dim.rfind("<=", 0) == 0) ? 0 : std::stoi(dim);
      type = type.substr(0, bracket);
    }
    if (type.rfind("string<=", 0) == 0) type = "string";
    if (!is_primitive(type)) {
      if (type == "Header") {
        type = "std_msgs/Header";
      } else if (type.find('/') == std::string::npos) {
        type = current.substr(0, current.find('/')) + "/" + type;
      }
      type = normalize(type);
    }
    f.type = type;
    f.unit = unit_suffix(comment);
    if (f.unit.empty()) f.unit = standard_unit(current, name);
    f.labels = comment_labels(comment);
    fields->push_back(std::move(f));
  }
  return defs;
}

struct Flat {
  const MessageFlattener::Definitions& defs;
  CdrReader& r;
  std::vector<std::string>& names;
  std::vector<std::string>& values;

  static std::string join(const std::string& prefix, const std::string& name) {
    return prefix.empty() ? name : prefix + "_" + name;
  }
  void emit(const std::string& name, const std::string& unit, std::string value) {
    names.push_back(unit.empty() ? name : name + "_" + unit);
    values.push_back(std::move(value));
  }

  // One primitive value as text.
  std::string primitive(const std::string& t) {
    char buf[40];
    if (t == "float64") {
      std::snprintf(buf, sizeof(buf), "%.15g", r.value<double>());
    } else if (t == "float32") {
      std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(r.value<float>()));
    } else if (t == "bool" || t == "byte" || t == "char" || t == "uint8") {
      std::snprintf(buf, sizeof(buf), "%u", static_cast<unsigned>(r.u8()));
    } else if (t == "int8") {
      std::snprintf(buf, sizeof(buf), "%d", static_cast<int>(r.value<std::int8_t>()));
    } else if (t == "int16") {
      std::snprintf(buf, sizeof(buf), "%d", static_cast<int>(r.value<std::int16_t>()));
    } else if (t == "uint16") {
      std::snprintf(buf, sizeof(buf), "%u", static_cast<unsigned>(r.value<std::uint16_t>()));
    } else if (t == "int32") {
      std::snprintf(buf, sizeof(buf), "%d", r.i32());
    } else if (t == "uint32") {
      std::snprintf(buf, sizeof(buf), "%u", r.u32());
    } else if (t == "int64") {
      std::snprintf(buf, sizeof(buf), "%lld", static_cast<long long>(r.value<std::int64_t>()));
    } else if (t == "uint64") {
      std::snprintf(buf, sizeof(buf), "%llu",
                    static_cast<unsigned long long>(r.value<std::uint64_t>()));
    } else if (t == "string") {
      std::string s(r.string());
      // CSV-safe: the few characters that would break a row are replaced.
      for (char& c : s) {
        if (c == ',' || c == '\n' || c == '"') c = ' ';
      }
      return s;
    } else {
      throw std::runtime_error("unsupported field type " + t);
    }
    return buf;
  }

  std::string element_label(const MessageFlattener::Field& f, int i, int n,
                            const std::vector<std::string>& seq_names) {
    if (static_cast<int>(f.labels.size()) == n) return f.labels[i];
    if (f.array == 0 && i < static_cast<int>(seq_names.size())) return seq_names[i];
    if (n == kNumJoints && f.array == kNumJoints) return std::string(kJointNames[i]);
    if (n == 3) return std::string(1, "xyz"[i]);
    return std::to_string(i);
  }

  void value(const MessageFlattener::Field& f, const std::string& type, const std::string& name,
             const std::string& unit) {
    if (is_primitive(type)) {
      emit(name, unit, primitive(type));
    } else {
      message(type, name, unit);
    }
  }

  void message(const std::string& type, const std::string& prefix, const std::string& unit) {
    if (type == "builtin_interfaces/Time" || type == "builtin_interfaces/Duration") {
      const std::int32_t sec = r.i32();
      const std::uint32_t nsec = r.u32();
      char buf[40];
      std::snprintf(buf, sizeof(buf), "%.9f", sec + 1e-9 * nsec);
      emit(prefix, "s", buf);
      return;
    }
    auto it = defs.find(type);
    if (it == defs.end()) throw std::runtime_error("schema has no definition of " + type);
    std::vector<std::string> seq_names;  // a `string[] name` field labels later sequences
    for (const auto& f : it->second) {
      const std::string name = join(prefix, f.name);
      const std::string u = f.unit.empty() ? unit : f.unit;
      if (f.array < 0) {
        value(f, f.type, name, u);
        continue;
      }
      const int n = f.array > 0 ? f.array : static_cast<int>(r.count(1u << 20));
      if (f.array == 0 && f.type == "string" && f.name == "name") {
        seq_names.clear();
        for (int i = 0; i < n && r.ok(); ++i) seq_names.emplace_back(r.string());
        continue;
      }
      for (int i = 0; i < n && r.ok(); ++i) {
        value(f, f.type, join(name, element_label(f, i, n, seq_names)), u);
      }
    }
  }
};

}  // namespace

MessageFlattener::MessageFlattener(std::string_view type_name, std::string_view schema_text)
    : root_(normalize(type_name)),
      defs_(std::make_unique<Definitions>(parse_schema(root_, schema_text))) {
  // Resolve every referenced type now so a broken schema fails before any message.
  for (const auto& [type, fields] : *defs_) {
    for (const auto& f : fields) {
      if (!is_primitive(f.type) && f.type != "builtin_interfaces/Time" &&
          f.type != "builtin_interfaces/Duration" && defs_->count(f.type) == 0) {
        throw std::runtime_error(root_ + ": field " + type + "." + f.name + " has type " + f.type +
                                 ", which the schema does not define");
      }
      if (f.type == "wstring") throw std::runtime_error(root_ + ": wstring fields unsupported");
    }
  }
}

MessageFlattener::~MessageFlattener() = default;
MessageFlattener::MessageFlattener(MessageFlattener&&) noexcept = default;
MessageFlattener& MessageFlattener::operator=(MessageFlattener&&) noexcept = default;

bool MessageFlattener::flatten(std::span<const std::uint8_t> cdr, std::vector<std::string>& names,
                               std::vector<std::string>& values) const {
  names.clear();
  values.clear();
  CdrReader r(cdr);
  if (!r.ok()) return false;
  Flat flat{*defs_, r, names, values};
  flat.message(root_, "", "");
  return r.ok();
}

}  // namespace stride::msg
