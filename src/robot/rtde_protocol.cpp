#include "lightpaint/robot/rtde_protocol.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>

#include "lightpaint/core/error.hpp"

namespace lightpaint::rtde {

namespace {
constexpr std::array<std::pair<Type, std::string_view>, 10> kTypes{{
    {Type::BOOL, "BOOL"},
    {Type::UINT8, "UINT8"},
    {Type::UINT32, "UINT32"},
    {Type::UINT64, "UINT64"},
    {Type::INT32, "INT32"},
    {Type::DOUBLE, "DOUBLE"},
    {Type::VECTOR3D, "VECTOR3D"},
    {Type::VECTOR6D, "VECTOR6D"},
    {Type::VECTOR6INT32, "VECTOR6INT32"},
    {Type::VECTOR6UINT32, "VECTOR6UINT32"},
}};

enum FieldId {
  kTimestamp,
  kActualTcpPose,
  kTargetTcpPose,
  kActualTcpSpeed,
  kTcpOffset,
  kActualQ,
  kTargetQ,
  kActualQd,
  kRobotMode,
  kRuntimeState,
  kSafetyMode,
  kSafetyStatus,
  kSpeedScaling,
  kTargetSpeedFraction,
  kScriptControlLine,
  kDigitalOutputs,
  kIntRegister,
  kDoubleRegister,
};

struct Named {
  std::string_view name;
  Type type;
  FieldId id;
};
constexpr std::array<Named, 16> kFields{{
    {"timestamp", Type::DOUBLE, kTimestamp},
    {"actual_TCP_pose", Type::VECTOR6D, kActualTcpPose},
    {"target_TCP_pose", Type::VECTOR6D, kTargetTcpPose},
    {"actual_TCP_speed", Type::VECTOR6D, kActualTcpSpeed},
    {"tcp_offset", Type::VECTOR6D, kTcpOffset},
    {"actual_q", Type::VECTOR6D, kActualQ},
    {"target_q", Type::VECTOR6D, kTargetQ},
    {"actual_qd", Type::VECTOR6D, kActualQd},
    {"robot_mode", Type::INT32, kRobotMode},
    {"runtime_state", Type::UINT32, kRuntimeState},
    {"safety_mode", Type::INT32, kSafetyMode},
    {"safety_status", Type::INT32, kSafetyStatus},
    {"speed_scaling", Type::DOUBLE, kSpeedScaling},
    {"target_speed_fraction", Type::DOUBLE, kTargetSpeedFraction},
    {"script_control_line", Type::UINT32, kScriptControlLine},
    {"actual_digital_output_bits", Type::UINT64, kDigitalOutputs},
}};

std::optional<int> register_number(std::string_view name, std::string_view prefix) {
  if (!name.starts_with(prefix)) return std::nullopt;
  const std::string_view digits = name.substr(prefix.size());
  int n = -1;
  const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc{} || p != digits.data() + digits.size() || digits.empty() || n < 0 ||
      n > 47 || (digits.size() > 1 && digits[0] == '0'))
    return std::nullopt;
  return n;
}

template <std::size_t N>
void put(Writer& w, const std::array<double, N>& v) {
  for (double x : v) w.f64(x);
}
template <std::size_t N>
void get(Reader& r, std::array<double, N>& v) {
  for (double& x : v) x = r.f64();
}
}  // namespace

std::string_view type_name(Type t) {
  for (const auto& [type, name] : kTypes)
    if (type == t) return name;
  return "?";
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::BOOL:
    case Type::UINT8:
      return 1;
    case Type::UINT32:
    case Type::INT32:
      return 4;
    case Type::UINT64:
    case Type::DOUBLE:
      return 8;
    case Type::VECTOR3D:
    case Type::VECTOR6INT32:
    case Type::VECTOR6UINT32:
      return 24;
    case Type::VECTOR6D:
      return 48;
  }
  return 0;
}

std::optional<Type> parse_type(std::string_view name) {
  for (const auto& [type, n] : kTypes)
    if (n == name) return type;
  return std::nullopt;
}

std::optional<Field> output_field(std::string_view name) {
  for (const Named& f : kFields)
    if (f.name == name) return Field{f.type, f.id, 0};
  if (auto n = register_number(name, "output_int_register_"))
    return Field{Type::INT32, kIntRegister, *n};
  if (auto n = register_number(name, "output_double_register_"))
    return Field{Type::DOUBLE, kDoubleRegister, *n};
  return std::nullopt;
}

void Writer::u16(std::uint16_t v) {
  u8(static_cast<std::uint8_t>(v >> 8)), u8(static_cast<std::uint8_t>(v));
}
void Writer::u32(std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) u8(static_cast<std::uint8_t>(v >> s));
}
void Writer::u64(std::uint64_t v) {
  for (int s = 56; s >= 0; s -= 8) u8(static_cast<std::uint8_t>(v >> s));
}
void Writer::f64(double v) {
  u64(std::bit_cast<std::uint64_t>(v));
}

void Reader::need(std::size_t n) const {
  if (left() < n)
    throw Error("RTDE: a package ended " + std::to_string(n - left()) +
                " bytes early (malformed or truncated)");
}
std::uint8_t Reader::u8() {
  need(1);
  return in_[at_++];
}
std::uint16_t Reader::u16() {
  need(2);
  const std::uint16_t v = static_cast<std::uint16_t>((in_[at_] << 8) | in_[at_ + 1]);
  at_ += 2;
  return v;
}
std::uint32_t Reader::u32() {
  need(4);
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | in_[at_++];
  return v;
}
std::uint64_t Reader::u64() {
  need(8);
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | in_[at_++];
  return v;
}
double Reader::f64() {
  return std::bit_cast<double>(u64());
}
std::string Reader::str(std::size_t n) {
  need(n);
  std::string s(reinterpret_cast<const char*>(in_.data() + at_), n);
  at_ += n;
  return s;
}
std::string Reader::rest() {
  return str(left());
}

std::vector<std::uint8_t> package(Command type, std::span<const std::uint8_t> payload) {
  if (payload.size() + 3 > 0xFFFF) throw InputError("RTDE: a package cannot exceed 65535 bytes");
  std::vector<std::uint8_t> out;
  out.reserve(payload.size() + 3);
  Writer w(out);
  w.u16(static_cast<std::uint16_t>(payload.size() + 3));
  w.u8(type);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

std::vector<std::uint8_t> package(Command type, std::string_view payload) {
  return package(type,
                 std::span(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()));
}

std::vector<std::uint8_t> request_protocol_version(std::uint16_t version) {
  std::vector<std::uint8_t> p;
  Writer(p).u16(version);
  return package(kRequestProtocolVersion, p);
}

std::vector<std::uint8_t> setup_outputs(double frequency, const std::vector<std::string>& names) {
  std::vector<std::uint8_t> p;
  Writer w(p);
  w.f64(frequency);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  if (list.size() > 2048)
    throw InputError("RTDE: the output names take " + std::to_string(list.size()) +
                     " bytes, over the controller's 2048: ask for fewer outputs");
  w.bytes(list);
  return package(kSetupOutputs, p);
}

std::vector<std::uint8_t> text_message(std::string_view message, std::string_view source,
                                       std::uint8_t level) {
  std::vector<std::uint8_t> p;
  Writer w(p);
  message = message.substr(0, 255), source = source.substr(0, 255);
  w.u8(static_cast<std::uint8_t>(message.size()));
  w.bytes(message);
  w.u8(static_cast<std::uint8_t>(source.size()));
  w.bytes(source);
  w.u8(level);
  return package(kTextMessage, p);
}

std::vector<std::uint8_t> accepted_reply(Command type, bool accepted) {
  const std::uint8_t b = accepted ? 1 : 0;
  return package(type, std::span(&b, 1));
}

std::vector<std::uint8_t> version_reply(std::uint32_t major, std::uint32_t minor,
                                        std::uint32_t bugfix, std::uint32_t build) {
  std::vector<std::uint8_t> p;
  Writer w(p);
  w.u32(major), w.u32(minor), w.u32(bugfix), w.u32(build);
  return package(kGetUrcontrolVersion, p);
}

std::vector<std::uint8_t> setup_outputs_reply(std::uint8_t id,
                                              const std::vector<std::string>& types) {
  std::vector<std::uint8_t> p;
  Writer w(p);
  w.u8(id);
  std::string list;
  for (const std::string& t : types) list += (list.empty() ? "" : ",") + t;
  w.bytes(list);
  return package(kSetupOutputs, p);
}

std::vector<std::string> split_list(std::string_view list) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a <= list.size();) {
    const std::size_t b = std::min(list.find(',', a), list.size());
    out.emplace_back(list.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

TextMessage parse_text_message(std::span<const std::uint8_t> payload) {
  Reader r(payload);
  TextMessage m;
  m.message = r.str(r.u8());
  m.source = r.str(r.u8());
  m.level = r.u8();
  return m;
}

Recipe::Recipe(std::uint8_t id, const std::vector<std::string>& names) : id_(id), names_(names) {
  for (const std::string& n : names) {
    const auto f = output_field(n);
    if (!f) throw InputError("RTDE: the controller has no output named \"" + n + "\"");
    fields_.push_back(*f);
    size_ += type_size(f->type);
  }
}

std::vector<std::string> Recipe::types() const {
  std::vector<std::string> t;
  for (const Field& f : fields_) t.emplace_back(type_name(f.type));
  return t;
}

void Recipe::encode(const RobotState& s, std::vector<std::uint8_t>& out) const {
  out.clear();
  Writer w(out);
  w.u16(static_cast<std::uint16_t>(size_ + 3));
  w.u8(kDataPackage);
  w.u8(id_);
  for (const Field& f : fields_) {
    switch (f.id) {
      case kTimestamp:
        w.f64(s.timestamp);
        break;
      case kActualTcpPose:
        put(w, s.actual_TCP_pose);
        break;
      case kTargetTcpPose:
        put(w, s.target_TCP_pose);
        break;
      case kActualTcpSpeed:
        put(w, s.actual_TCP_speed);
        break;
      case kTcpOffset:
        put(w, s.tcp_offset);
        break;
      case kActualQ:
        put(w, s.actual_q);
        break;
      case kTargetQ:
        put(w, s.target_q);
        break;
      case kActualQd:
        put(w, s.actual_qd);
        break;
      case kRobotMode:
        w.i32(s.robot_mode);
        break;
      case kRuntimeState:
        w.u32(s.runtime_state);
        break;
      case kSafetyMode:
        w.i32(s.safety_mode);
        break;
      case kSafetyStatus:
        w.i32(s.safety_status);
        break;
      case kSpeedScaling:
        w.f64(s.speed_scaling);
        break;
      case kTargetSpeedFraction:
        w.f64(s.target_speed_fraction);
        break;
      case kScriptControlLine:
        w.u32(s.script_control_line);
        break;
      case kDigitalOutputs:
        w.u64(s.actual_digital_output_bits);
        break;
      case kIntRegister:
        w.i32(s.output_int_register[static_cast<std::size_t>(f.index)]);
        break;
      case kDoubleRegister:
        w.f64(s.output_double_register[static_cast<std::size_t>(f.index)]);
        break;
    }
  }
}

bool Recipe::decode(std::span<const std::uint8_t> payload, RobotState& s) const {
  if (payload.size() != size_ || payload[0] != id_) return false;
  Reader r(payload.subspan(1));
  for (const Field& f : fields_) {
    switch (f.id) {
      case kTimestamp:
        s.timestamp = r.f64();
        break;
      case kActualTcpPose:
        get(r, s.actual_TCP_pose);
        break;
      case kTargetTcpPose:
        get(r, s.target_TCP_pose);
        break;
      case kActualTcpSpeed:
        get(r, s.actual_TCP_speed);
        break;
      case kTcpOffset:
        get(r, s.tcp_offset);
        break;
      case kActualQ:
        get(r, s.actual_q);
        break;
      case kTargetQ:
        get(r, s.target_q);
        break;
      case kActualQd:
        get(r, s.actual_qd);
        break;
      case kRobotMode:
        s.robot_mode = r.i32();
        break;
      case kRuntimeState:
        s.runtime_state = r.u32();
        break;
      case kSafetyMode:
        s.safety_mode = r.i32();
        break;
      case kSafetyStatus:
        s.safety_status = r.i32();
        break;
      case kSpeedScaling:
        s.speed_scaling = r.f64();
        break;
      case kTargetSpeedFraction:
        s.target_speed_fraction = r.f64();
        break;
      case kScriptControlLine:
        s.script_control_line = r.u32();
        break;
      case kDigitalOutputs:
        s.actual_digital_output_bits = r.u64();
        break;
      case kIntRegister:
        s.output_int_register[static_cast<std::size_t>(f.index)] = r.i32();
        break;
      case kDoubleRegister:
        s.output_double_register[static_cast<std::size_t>(f.index)] = r.f64();
        break;
    }
  }
  return true;
}

void PackageSplitter::feed(const std::uint8_t* data, std::size_t n) {
  if (at_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(at_));
    at_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + n);
}

bool PackageSplitter::next(std::uint8_t& type, std::span<const std::uint8_t>& payload) {
  const std::size_t left = buffer_.size() - at_;
  if (left < 3) return false;
  const std::size_t size = (static_cast<std::size_t>(buffer_[at_]) << 8) | buffer_[at_ + 1];
  if (size < 3)
    throw Error("RTDE: a package declares " + std::to_string(size) +
                " bytes, fewer than its 3-byte header (the stream is corrupt)");
  if (left < size) return false;
  type = buffer_[at_ + 2];
  payload = std::span<const std::uint8_t>(buffer_.data() + at_ + 3, size - 3);
  at_ += size;
  return true;
}

}  // namespace lightpaint::rtde
