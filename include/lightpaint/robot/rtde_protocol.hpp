#pragma once
// RTDE, UR's Real-Time Data Exchange (protocol version 2, port 30004), byte by byte as
// ../shared/reference/ur-interfaces.md §1 describes it: big-endian, a 3-byte header (uint16
// total size, uint8 type), the output recipe, data packages. Shared by the client and the
// simulated controller.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/robot/kinematics.hpp"

namespace lightpaint::rtde {

enum Command : std::uint8_t {
  kRequestProtocolVersion = 86,  // 'V'
  kGetUrcontrolVersion = 118,    // 'v'
  kTextMessage = 77,             // 'M'
  kDataPackage = 85,             // 'U'
  kSetupOutputs = 79,            // 'O'
  kSetupInputs = 73,             // 'I'
  kStart = 83,                   // 'S'
  kPause = 80,                   // 'P'
};

enum class Type {
  BOOL,
  UINT8,
  UINT32,
  UINT64,
  INT32,
  DOUBLE,
  VECTOR3D,
  VECTOR6D,
  VECTOR6INT32,
  VECTOR6UINT32
};
std::string_view type_name(Type t);
std::size_t type_size(Type t);
std::optional<Type> parse_type(std::string_view name);

/// What the controller knows and RTDE can output (the fields lightpaint and its simulator use).
struct RobotState {
  double timestamp = 0;  ///< s since the controller started
  URPose actual_TCP_pose{}, target_TCP_pose{}, actual_TCP_speed{}, tcp_offset{};
  Joints actual_q{}, target_q{}, actual_qd{};
  std::int32_t robot_mode = 7;      ///< 7 RUNNING
  std::uint32_t runtime_state = 1;  ///< 1 STOPPED, 2 PLAYING, 4 PAUSED
  std::int32_t safety_mode = 1;     ///< 1 NORMAL, 3 PROTECTIVE_STOP
  std::int32_t safety_status = 1;
  double speed_scaling = 1, target_speed_fraction = 1;
  std::uint32_t script_control_line = 0;
  std::uint64_t actual_digital_output_bits = 0;
  std::array<std::int32_t, 48> output_int_register{};
  std::array<double, 48> output_double_register{};
};

/// An output field: its RTDE type and where it lives in RobotState. Unknown names: nothing
/// (the controller answers NOT_FOUND).
struct Field {
  Type type;
  int id;     ///< internal
  int index;  ///< register number
};
std::optional<Field> output_field(std::string_view name);

/// Big-endian writing and reading.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v);
  void bytes(std::string_view s) { out_.insert(out_.end(), s.begin(), s.end()); }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::size_t left() const { return in_.size() - at_; }
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::uint64_t u64();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  double f64();
  std::string rest();
  std::string str(std::size_t n);

 private:
  void need(std::size_t n) const;
  std::span<const std::uint8_t> in_;
  std::size_t at_ = 0;
};

/// A whole package: header (size, type) and payload.
std::vector<std::uint8_t> package(Command type, std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> package(Command type, std::string_view payload = {});

std::vector<std::uint8_t> request_protocol_version(std::uint16_t version);
std::vector<std::uint8_t> setup_outputs(double frequency, const std::vector<std::string>& names);
std::vector<std::uint8_t> text_message(std::string_view message, std::string_view source,
                                       std::uint8_t level);
std::vector<std::uint8_t> accepted_reply(Command type, bool accepted);
std::vector<std::uint8_t> version_reply(std::uint32_t major, std::uint32_t minor,
                                        std::uint32_t bugfix, std::uint32_t build);
std::vector<std::uint8_t> setup_outputs_reply(std::uint8_t recipe_id,
                                              const std::vector<std::string>& types);

/// The comma-separated names or types of a setup package ("a,b,c"; "" is one empty name).
std::vector<std::string> split_list(std::string_view list);

struct TextMessage {
  std::string message, source;
  std::uint8_t level = 3;  ///< 0 EXCEPTION, 1 ERROR, 2 WARNING, 3 INFO
};
/// Throws Error when the payload is malformed.
TextMessage parse_text_message(std::span<const std::uint8_t> payload);

/// An output recipe: the fields in order, with their offsets in a data package's payload.
class Recipe {
 public:
  Recipe() = default;
  /// Throws InputError naming any field the controller does not know.
  Recipe(std::uint8_t id, const std::vector<std::string>& names);
  std::uint8_t id() const { return id_; }
  const std::vector<std::string>& names() const { return names_; }
  std::vector<std::string> types() const;
  /// Bytes of a data package's payload (recipe id included).
  std::size_t payload_size() const { return size_; }
  /// The data package for a state (header included), into out (reused: no allocation once it
  /// has the capacity).
  void encode(const RobotState& s, std::vector<std::uint8_t>& out) const;
  /// Fills the recipe's fields of s from a data package's payload (recipe id first). False when
  /// the size or id do not match.
  bool decode(std::span<const std::uint8_t> payload, RobotState& s) const;

 private:
  std::uint8_t id_ = 0;
  std::vector<std::string> names_;
  std::vector<Field> fields_;
  std::size_t size_ = 1;
};

/// Splits a byte stream into packages. feed() appends received bytes; next() yields each whole
/// package's type and payload (valid until the next feed()).
class PackageSplitter {
 public:
  PackageSplitter() { buffer_.reserve(1 << 16); }
  void feed(const std::uint8_t* data, std::size_t n);
  /// False when no whole package is buffered. Throws Error on a size under 3.
  bool next(std::uint8_t& type, std::span<const std::uint8_t>& payload);
  void clear() { buffer_.clear(), at_ = 0; }

 private:
  std::vector<std::uint8_t> buffer_;
  std::size_t at_ = 0;
};

}  // namespace lightpaint::rtde
