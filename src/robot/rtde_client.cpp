#include "lightpaint/robot/rtde_client.hpp"

#include <pthread.h>
#include <sched.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
using clock = std::chrono::steady_clock;
constexpr std::size_t kReadChunk = 1 << 15;

int ms_left(clock::time_point deadline) {
  return static_cast<int>(std::max<long>(
      0, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count()));
}
}  // namespace

std::string ControllerVersion::text() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix) + "." +
         std::to_string(build);
}

RtdeClient::RtdeClient(RtdeClientOptions options) : o_(std::move(options)) {
  ring_.resize(std::max<std::size_t>(1, o_.ring_capacity));
  messages_.reserve(64);
}

RtdeClient::~RtdeClient() {
  stop();
}

void RtdeClient::note(const rtde::TextMessage& m) {
  {
    std::lock_guard lock(mutex_);
    if (messages_.size() >= 1000) messages_.erase(messages_.begin());
    messages_.push_back(m);
  }
  if (on_message) on_message(m);
}

bool RtdeClient::await_reply(std::uint8_t type, std::vector<std::uint8_t>& payload) {
  const auto deadline = clock::now() + o_.reply_timeout;
  std::uint8_t buf[4096];
  for (;;) {
    std::uint8_t t = 0;
    std::span<const std::uint8_t> p;
    while (splitter_.next(t, p)) {
      if (t == rtde::kTextMessage) {
        note(rtde::parse_text_message(p));
        continue;
      }
      if (t == type) {
        payload.assign(p.begin(), p.end());
        return true;
      }
      // Anything else (a data package still in flight from before) is skipped, as UR's clients do.
    }
    const int left = ms_left(deadline);
    if (left <= 0) return false;
    const long n = socket_.receive(buf, sizeof buf, left);
    if (n == 0 || n == -2)
      throw Error("RTDE: the controller at " + o_.host + ":" + std::to_string(o_.port) +
                  " closed the connection during the handshake");
    if (n > 0) splitter_.feed(buf, static_cast<std::size_t>(n));
  }
}

void RtdeClient::handshake() {
  // Names lightpaint cannot decode are refused before anything is sent.
  for (const std::string& n : o_.outputs)
    if (!rtde::output_field(n))
      throw InputError("RTDE output \"" + n + "\" is not one lightpaint reads: check the spelling");
  const std::string where = o_.host + ":" + std::to_string(o_.port);
  socket_ = net::connect_tcp(o_.host, o_.port, static_cast<int>(o_.connect_timeout.count()));
  splitter_.clear();
  std::vector<std::uint8_t> reply;

  socket_.send_all(rtde::request_protocol_version(2));
  if (!await_reply(rtde::kRequestProtocolVersion, reply))
    throw Error("RTDE: no answer from " + where +
                " to the protocol version request: is it a UR "
                "controller's RTDE port (30004)?");
  if (reply.size() != 1 || reply[0] != 1)
    throw Error("RTDE: the controller at " + where +
                " refused protocol version 2: it needs "
                "software 3.3 or newer");

  socket_.send_all(rtde::package(rtde::kGetUrcontrolVersion));
  if (!await_reply(rtde::kGetUrcontrolVersion, reply) || reply.size() != 16)
    throw Error("RTDE: no valid controller version from " + where);
  {
    rtde::Reader r(reply);
    version_.major = r.u32(), version_.minor = r.u32(), version_.bugfix = r.u32(),
    version_.build = r.u32();
  }
  const double max_hz = version_.max_frequency();
  if (!(o_.frequency >= 1 && o_.frequency <= max_hz))
    throw InputError("RTDE: a frequency of " + std::to_string(o_.frequency) +
                     " Hz is out of range "
                     "for this controller (" +
                     version_.text() + "): give 1 to " + std::to_string(static_cast<int>(max_hz)) +
                     " Hz");
  actual_hz_ = max_hz / std::floor(max_hz / o_.frequency);

  socket_.send_all(rtde::setup_outputs(o_.frequency, o_.outputs));
  if (!await_reply(rtde::kSetupOutputs, reply) || reply.empty())
    throw Error("RTDE: no answer to the output recipe from " + where);
  const std::uint8_t id = reply[0];
  const std::vector<std::string> types =
      rtde::split_list(std::string(reply.begin() + 1, reply.end()));
  if (types.size() != o_.outputs.size())
    throw Error("RTDE: the controller answered " + std::to_string(types.size()) + " types for " +
                std::to_string(o_.outputs.size()) + " outputs");
  std::string not_found;
  for (std::size_t i = 0; i < types.size(); ++i)
    if (types[i] == "NOT_FOUND") not_found += (not_found.empty() ? "" : ", ") + o_.outputs[i];
  if (!not_found.empty())
    throw InputError("RTDE: the controller (software " + version_.text() +
                     ") does not know the output(s) " + not_found +
                     " (NOT_FOUND): check the spelling, or the version that introduced them");
  recipe_ = rtde::Recipe(id, o_.outputs);
  const auto expected = recipe_.types();
  for (std::size_t i = 0; i < types.size(); ++i)
    if (types[i] != expected[i])
      throw Error("RTDE: the controller says " + o_.outputs[i] + " is " + types[i] + ", not " +
                  expected[i]);

  socket_.send_all(rtde::package(rtde::kStart));
  if (!await_reply(rtde::kStart, reply) || reply.size() != 1 || reply[0] != 1)
    throw Error("RTDE: the controller at " + where + " did not start the data stream");
  connected_ = true;
}

void RtdeClient::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  handshake();
  thread_ = std::thread([this] { run(); });
}

void RtdeClient::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (socket_.valid()) {
    socket_.send_all(rtde::package(rtde::kPause));
    socket_.close();
  }
  connected_ = false;
}

void RtdeClient::run() {
  if (o_.realtime) {
    // Where the system allows it. A live display's real-time loop waits on this thread's
    // samples: at normal priority, this thread preempted while holding the lock would hold
    // that loop up too (priority inversion).
    sched_param p{};
    p.sched_priority = 20;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  }
  std::vector<std::uint8_t> buf(kReadChunk);
  rtde::RobotState state{};
  double last_ts = -1;
  auto last_package = clock::now();
  const int stall_ms =
      std::max(1, static_cast<int>(std::ceil(o_.stall_periods * 1000.0 / actual_hz_)));
  bool stalled = false;
  while (!stop_) {
    const auto since = clock::now() - last_package;
    const int since_ms =
        static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(since).count());
    // Wait for data until the stall mark, then in steps until the reconnect mark.
    const int reconnect_ms = static_cast<int>(o_.reconnect_after.count());
    const int wait_ms = stalled ? std::max(1, std::min(10, reconnect_ms - since_ms))
                                : std::max(1, stall_ms - since_ms);
    const long n = socket_.receive(buf.data(), buf.size(), wait_ms);
    bool dropped = n == 0 || n == -2;
    if (n == -1) {
      const double silence = std::chrono::duration<double>(clock::now() - last_package).count();
      if (!stalled && silence * 1000 >= stall_ms) {
        stalled = true;
        std::lock_guard lock(mutex_);
        ++stats_.stalls;
        stats_.last_stall_detect_s = silence;
        connected_ = false;     // after the figures, so a reader of connected() sees them
        arrived_.notify_all();  // a waiting reader can judge the silence now
      }
      if (silence >= std::chrono::duration<double>(o_.reconnect_after).count()) dropped = true;
    }
    if (n > 0) {
      splitter_.feed(buf.data(), static_cast<std::size_t>(n));
      std::uint8_t type = 0;
      std::span<const std::uint8_t> payload;
      try {
        while (splitter_.next(type, payload)) {
          if (type == rtde::kDataPackage) {
            if (!recipe_.decode(payload, state)) continue;
            const auto now = clock::now();
            std::lock_guard lock(mutex_);
            stats_.longest_silence_s =
                std::max(stats_.longest_silence_s,
                         std::chrono::duration<double>(now - last_package).count());
            last_package = now;
            if (stalled) stalled = false, connected_ = true;
            if (last_ts >= 0) {
              const double periods = std::round((state.timestamp - last_ts) * actual_hz_);
              if (periods > 1) stats_.skipped += static_cast<std::uint64_t>(periods - 1);
            }
            last_ts = state.timestamp;
            newest_ = state;
            ++sequence_;
            ++stats_.packages;
            ring_[ring_head_] = state;
            ring_head_ = (ring_head_ + 1) % ring_.size();
            if (ring_count_ < ring_.size())
              ++ring_count_;
            else
              ++stats_.overwritten;
            arrived_.notify_all();
          } else if (type == rtde::kTextMessage) {
            note(rtde::parse_text_message(payload));
          }
        }
      } catch (const Error& e) {
        note({std::string("malformed stream: ") + e.what(), "lightpaint", 1});
        dropped = true;
      }
    }
    if (!dropped) continue;
    connected_ = false;
    arrived_.notify_all();
    stalled = false;
    {
      std::lock_guard lock(mutex_);
      ++stats_.drops;
    }
    note({"connection lost; " + std::string(o_.reconnect ? "reconnecting" : "stopping"),
          "lightpaint", 2});
    socket_.close();
    if (!o_.reconnect) break;
    while (!stop_) {
      try {
        handshake();
        std::lock_guard lock(mutex_);
        ++stats_.reconnects;
        last_package = clock::now();
        last_ts = -1;
        break;
      } catch (const Error&) {
        socket_.close();
        for (int i = 0; i < 10 && !stop_; ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
}

bool RtdeClient::newest(rtde::RobotState& out, std::uint64_t* sequence) const {
  std::lock_guard lock(mutex_);
  if (sequence) *sequence = sequence_;
  if (sequence_ == 0) return false;
  out = newest_;
  return true;
}

std::uint64_t RtdeClient::wait_newer(std::uint64_t after, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  arrived_.wait_for(lock, timeout, [&] { return sequence_ > after; });
  return sequence_ > after ? sequence_ : 0;
}

std::size_t RtdeClient::drain(std::vector<rtde::RobotState>& out) {
  std::lock_guard lock(mutex_);
  const std::size_t n = ring_count_;
  const std::size_t start = (ring_head_ + ring_.size() - n) % ring_.size();
  for (std::size_t i = 0; i < n; ++i) out.push_back(ring_[(start + i) % ring_.size()]);
  ring_count_ = 0;
  return n;
}

ControllerVersion RtdeClient::version() const {
  return version_;
}
double RtdeClient::actual_frequency() const {
  return actual_hz_;
}
RtdeStats RtdeClient::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}
std::vector<rtde::TextMessage> RtdeClient::messages() const {
  std::lock_guard lock(mutex_);
  return messages_;
}

// --- dashboard --------------------------------------------------------------------------------

DashboardClient::DashboardClient(const std::string& host, std::uint16_t port,
                                 std::chrono::milliseconds timeout)
    : socket_(net::connect_tcp(host, port, static_cast<int>(timeout.count()))),
      lines_(socket_),
      timeout_(timeout) {
  if (!lines_.read_line(banner_, static_cast<int>(timeout.count())))
    throw Error("dashboard server at " + host + ":" + std::to_string(port) +
                " sent no greeting: is it port 29999 of a UR controller?");
}

std::string DashboardClient::command(const std::string& command) {
  if (!socket_.send_all(command + "\n")) throw Error("dashboard server: connection lost");
  std::string reply;
  if (!lines_.read_line(reply, static_cast<int>(timeout_.count())))
    throw Error("dashboard server: no reply to \"" + command + "\"");
  return reply;
}

void dashboard_expect(DashboardClient& d, const std::string& command, const std::string& prefix) {
  const std::string reply = d.command(command);
  if (reply.rfind(prefix, 0) != 0)
    throw Error("the robot refused \"" + command + "\": " + reply +
                (reply.find("Remote Control") != std::string::npos
                     ? " (switch the robot to Remote Control on the pendant)"
                     : ""));
}

// --- secondary interface --------------------------------------------------------------------

std::string read_urscript_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the program " + path.string() + ": check the path");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    require_urscript_program(ss.str());
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what() + " (lightpaint program writes one)");
  }
  return ss.str();
}

void require_urscript_program(const std::string& script) {
  // UR's rules: the first line a def or sec in the first column, the last an end in the first
  // column, every other line indented.
  std::vector<std::string> lines;
  for (std::size_t a = 0; a < script.size();) {
    const std::size_t b = std::min(script.find('\n', a), script.size());
    std::string l = script.substr(a, b - a);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (!l.empty()) lines.push_back(l);
    a = b + 1;
  }
  if (lines.empty() ||
      !(lines.front().rfind("def ", 0) == 0 || lines.front().rfind("sec ", 0) == 0) ||
      lines.back() != "end")
    throw InputError(
        "a URScript program must start with \"def name():\" (or sec) and end with "
        "\"end\", both in the first column");
}

void require_remote_control(const std::string& host, std::uint16_t dashboard_port) {
  DashboardClient d(host, dashboard_port);
  const std::string reply = d.command("is in remote control");
  if (reply == "false")
    throw InputError(
        "the robot at " + host +
        " is in Local control, so it would ignore the program: on the teach pendant tap the "
        "Local/Remote switch at the top right and choose Remote Control (first enable it under "
        "Settings > System > Remote Control), then run this again");
}

void send_script(const std::string& host, std::uint16_t port, const std::string& script,
                 std::chrono::milliseconds wait) {
  require_urscript_program(script);
  net::Socket s = net::connect_tcp(host, port, 2000);
  std::string text = script;
  if (text.back() != '\n') text += '\n';
  if (!s.send_all(text)) throw Error("the robot closed the script connection while sending");
  // Keep the connection open and listen: the controller reports a rejected program as a
  // runtime-exception robot message (int32 size, uint8 type 20, uint64 time, int8 source,
  // uint8 10, int32 line, int32 column, text).
  const auto deadline = clock::now() + wait;
  std::vector<std::uint8_t> buf;
  std::uint8_t chunk[4096];
  while (ms_left(deadline) > 0) {
    const long n = s.receive(chunk, sizeof chunk, ms_left(deadline));
    if (n <= 0 && n != -1) break;
    if (n > 0) buf.insert(buf.end(), chunk, chunk + n);
    while (buf.size() >= 5) {
      const std::uint32_t size = (std::uint32_t{buf[0]} << 24) | (std::uint32_t{buf[1]} << 16) |
                                 (std::uint32_t{buf[2]} << 8) | buf[3];
      if (size < 5 || size > (1u << 20)) {
        buf.clear();
        break;
      }
      if (buf.size() < size) break;
      if (buf[4] == 20 && size >= 15 + 8 && buf[14] == 10) {
        rtde::Reader r(std::span(buf.data() + 15, size - 15));
        const std::int32_t line = r.i32(), column = r.i32();
        throw Error("the robot rejected the program at line " + std::to_string(line) + ", column " +
                    std::to_string(column) + ": " + r.rest());
      }
      buf.erase(buf.begin(), buf.begin() + size);
    }
  }
}

}  // namespace lightpaint
