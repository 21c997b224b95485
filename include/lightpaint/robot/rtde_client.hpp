#pragma once
// The RTDE client (protocol version 2): negotiates, reads the controller version, sets up an
// output recipe, starts, and reads data packages on its own thread. It keeps the newest sample
// (and a ring of recent ones, for recording) without allocating per package; samples are timed
// by the controller's `timestamp`, never by arrival. Text messages are handled at any time. A
// dropped connection (closed, or silent for two periods) is re-established with a full handshake.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "lightpaint/robot/rtde_protocol.hpp"
#include "lightpaint/robot/socket.hpp"

namespace lightpaint {

struct ControllerVersion {
  std::uint32_t major = 0, minor = 0, bugfix = 0, build = 0;
  bool e_series() const { return major >= 5; }
  double max_frequency() const { return e_series() ? 500.0 : 125.0; }
  std::string text() const;
};

struct RtdeClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 30004;
  double frequency = 125;  ///< requested output rate, Hz (at most 125 on CB3, 500 on e-Series)
  std::vector<std::string> outputs{"timestamp",   "actual_TCP_pose", "target_TCP_pose",
                                   "actual_q",    "robot_mode",      "runtime_state",
                                   "safety_mode", "speed_scaling",   "output_int_register_24"};
  std::chrono::milliseconds connect_timeout{2000};
  std::chrono::milliseconds reply_timeout{2000};  ///< for each handshake reply
  bool reconnect = true;                          ///< after a drop, handshake again until stop()
  /// Silence for this many periods marks the connection as stalled (connected() turns false at
  /// once, so a live display can stop trusting the pose)...
  double stall_periods = 2;
  /// ...and when it lasts this long the connection is dropped and re-established with a full
  /// handshake. A closed connection is re-established at once. (Machines without a real-time
  /// kernel pause threads for a few ms now and then: at 500 Hz, two periods are 4 ms.)
  std::chrono::milliseconds reconnect_after{100};
  std::size_t ring_capacity = 1 << 16;  ///< recent samples kept for drain()
  /// Read at a real-time priority (SCHED_FIFO) where the system allows it (the live display).
  bool realtime = false;
};

struct RtdeStats {
  std::uint64_t packages = 0;
  std::uint64_t skipped = 0;      ///< controller periods with no package (from the timestamps)
  std::uint64_t overwritten = 0;  ///< samples lost from the ring because drain() was late
  std::uint64_t reconnects = 0;
  std::uint64_t drops = 0;         ///< connections lost (closed, or silent past reconnect_after)
  std::uint64_t stalls = 0;        ///< silences of stall_periods or more
  double longest_silence_s = 0;    ///< between two packages, on the same connection
  double last_stall_detect_s = 0;  ///< how long after its last package the last stall was noticed
};

class RtdeClient {
 public:
  explicit RtdeClient(RtdeClientOptions options);
  ~RtdeClient();
  RtdeClient(const RtdeClient&) = delete;
  RtdeClient& operator=(const RtdeClient&) = delete;

  /// Connects and handshakes (protocol 2, version, recipe), then starts the reading thread.
  /// Throws InputError for a recipe the controller refuses (NOT_FOUND names the fields) or a
  /// frequency beyond the controller's, Error when the robot cannot be reached or answers wrong.
  void start();
  /// Pauses the stream (when connected) and stops the thread.
  void stop();

  /// The newest sample; false before the first. `sequence` counts packages received.
  bool newest(rtde::RobotState& out, std::uint64_t* sequence = nullptr) const;
  /// Waits until a package newer than `after` arrives (or timeout); returns its sequence, 0 when
  /// none came.
  std::uint64_t wait_newer(std::uint64_t after, std::chrono::milliseconds timeout) const;
  /// Moves every sample received since the last drain into out (appended).
  std::size_t drain(std::vector<rtde::RobotState>& out);

  ControllerVersion version() const;
  /// The rate the controller will actually send at (CB3: 125 / floor(125 / f)).
  double actual_frequency() const;
  RtdeStats stats() const;
  bool connected() const { return connected_.load(); }
  /// Text messages the controller sent (and protocol notes), oldest first.
  std::vector<rtde::TextMessage> messages() const;
  /// Called on the reader thread for every text message.
  std::function<void(const rtde::TextMessage&)> on_message;

 private:
  void handshake();
  bool await_reply(std::uint8_t type, std::vector<std::uint8_t>& payload);
  void run();
  void note(const rtde::TextMessage& m);

  RtdeClientOptions o_;
  net::Socket socket_;
  rtde::PackageSplitter splitter_;
  rtde::Recipe recipe_;
  ControllerVersion version_;
  double actual_hz_ = 0;

  mutable std::mutex mutex_;
  mutable std::condition_variable arrived_;
  rtde::RobotState newest_{};
  std::uint64_t sequence_ = 0;
  std::vector<rtde::RobotState> ring_;
  std::size_t ring_head_ = 0, ring_count_ = 0;
  RtdeStats stats_;
  std::vector<rtde::TextMessage> messages_;

  std::atomic<bool> stop_{false}, connected_{false};
  std::thread thread_;
};

/// The dashboard server (port 29999): one command, one reply line.
class DashboardClient {
 public:
  /// Connects and reads the banner. Throws Error when the robot cannot be reached.
  DashboardClient(const std::string& host, std::uint16_t port = 29999,
                  std::chrono::milliseconds timeout = std::chrono::seconds(2));
  /// Sends a command and returns the reply line. Throws Error when there is no reply.
  std::string command(const std::string& command);
  const std::string& banner() const { return banner_; }

 private:
  net::Socket socket_;
  net::LineReader lines_;
  std::string banner_;
  std::chrono::milliseconds timeout_;
};

/// The dashboard commands lightpaint uses, each checked against its success reply; throws Error
/// with the robot's reply otherwise.
void dashboard_expect(DashboardClient& d, const std::string& command,
                      const std::string& reply_prefix);

/// Asks the dashboard whether the controller takes programs from outside: an e-Series in Local
/// control ignores whatever comes on the script port. Throws InputError, saying how to switch to
/// Remote Control, when it answers false; a CB3 (or a 5.x before 5.6) does not know the command
/// and passes. Throws Error when the dashboard cannot be reached.
void require_remote_control(const std::string& host, std::uint16_t dashboard_port);

/// Throws InputError when `script` is not a URScript program (def/sec name(): ... end).
void require_urscript_program(const std::string& script);
/// A URScript program from a file: InputError when it cannot be read or is not a program.
std::string read_urscript_file(const std::filesystem::path& path);

/// Sends a URScript program to the secondary interface (port 30002) and listens for `wait` for
/// the controller's answer: a runtime exception (a syntax error, a rejected command) throws Error
/// with its text. Throws InputError when the script is not a def/sec ... end program.
void send_script(const std::string& host, std::uint16_t port, const std::string& script,
                 std::chrono::milliseconds wait = std::chrono::milliseconds(500));

}  // namespace lightpaint
