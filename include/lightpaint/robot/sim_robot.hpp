#pragma once
// A simulated UR controller on loopback (docs/robot.md): RTDE (port 30004) byte-exactly as the
// reference describes, the secondary interface (30002) taking URScript programs, and the
// dashboard server (29999). Programs run with the arm's real kinematics and the controller's
// clock (125 Hz CB3, 500 Hz e-Series); the resulting poses stream over RTDE. Faults on demand:
// jitter, dropped packages, closed or silent connections, a protective stop.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "lightpaint/core/seconds.hpp"
#include "lightpaint/robot/kinematics.hpp"
#include "lightpaint/robot/rtde_protocol.hpp"
#include "lightpaint/robot/socket.hpp"
#include "lightpaint/robot/urscript_program.hpp"

namespace lightpaint {

struct SimRobotOptions {
  std::string arm = "ur10";
  std::string host = "127.0.0.1";
  /// 0 takes a free port (see the port accessors): tests run many simulators side by side.
  std::uint16_t rtde_port = 30004, script_port = 30002, dashboard_port = 29999;
  double jitter_ms = 0;  ///< each data package is sent up to this late (its timestamp is not)
  double drop_rate = 0;  ///< probability that a data package is skipped
  unsigned seed = 1;
  Joints home{0, -1.5708, 1.5708, -1.5708, -1.5708, 0};
  bool powered = true;             ///< start RUNNING (powered, brakes released); else POWER_OFF
  bool text_in_handshake = false;  ///< fault: a text message before the version reply
  /// Outputs this controller does not have (as an older software version): NOT_FOUND.
  std::vector<std::string> missing_outputs;
  std::filesystem::path programs_dir = ".";     ///< where dashboard `load` finds programs
  std::function<void(const std::string&)> log;  ///< every event, as a line
};

class SimRobot {
 public:
  explicit SimRobot(SimRobotOptions options);
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  /// Binds the three ports and starts the controller clock. Throws InputError (port in use).
  void start();
  void stop();

  std::uint16_t rtde_port() const { return rtde_port_; }
  std::uint16_t script_port() const { return script_port_; }
  std::uint16_t dashboard_port() const { return dashboard_port_; }
  const URArm& arm() const { return arm_; }

  /// Runs a program as if it came on the secondary interface. False (and the error) when it
  /// does not compile or the robot is not ready.
  bool run_program(const std::string& text, urscript::CompileError* error = nullptr);
  bool program_running() const;
  /// Waits until no program runs; false on timeout.
  bool wait_idle(double timeout_s) const;

  // Faults.
  void close_rtde_connections();
  void stall_rtde(double seconds);  ///< send nothing for a while, keep the connections open
  void protective_stop(const std::string& why = "protective stop requested");
  void set_jitter_ms(double ms);
  void set_drop_rate(double p);

  rtde::RobotState state() const;
  std::vector<std::string> events() const;

 private:
  struct Session;
  void tick_loop();
  void step();  // one controller period, mutex held
  void accept_loop(net::Listener& listener, int kind);
  void rtde_session(net::Socket socket);
  struct RtdeSession;  // one RTDE connection's state
  // Answers one package of the client's; false when the connection is lost.
  bool rtde_package(RtdeSession& session, std::uint8_t type, std::span<const std::uint8_t> p);
  // Sends the data packages due since the last (waiting up to two periods); false when lost.
  bool rtde_stream(RtdeSession& session);
  void script_session(net::Socket socket);
  void dashboard_session(net::Socket socket);
  std::string dashboard_reply(const std::string& command, bool& quit);
  bool start_program_locked(const std::string& text, urscript::CompileError* error);
  void fault_locked(const std::string& why);
  void event(const std::string& line);
  void update_state_locked();
  bool begin_statement_locked();

  SimRobotOptions o_;
  URArm arm_;
  double dt_;
  std::uint16_t rtde_port_ = 0, script_port_ = 0, dashboard_port_ = 0;
  std::unique_ptr<net::Listener> listeners_[3];
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> close_generation_{0};

  mutable std::mutex mutex_;
  mutable std::condition_variable ticked_;
  std::uint64_t tick_ = 0;
  std::vector<rtde::RobotState> history_;  ///< ring of recent ticks' states
  rtde::RobotState state_;
  Joints q_{}, q_prev_{};
  Pose tcp_ = Pose::Identity();
  double stall_until_ = 0;  ///< controller time
  double jitter_ms_ = 0, drop_rate_ = 0;
  std::mt19937_64 rng_;
  std::vector<std::string> events_;
  std::vector<std::shared_ptr<net::Socket>> rtde_sockets_;

  // The program.
  urscript::Program program_;
  std::string program_name_ = "<unnamed>";
  std::string loaded_text_;
  std::size_t pc_ = 0;
  bool running_ = false, paused_ = false;
  struct Motion;
  std::shared_ptr<Motion> motion_;
  int recipes_ = 0;
};

/// Faults injected on schedule (lightpaint sim-robot --protective-stop-at ...), in seconds from
/// the start or, with `after_lit`, from the moment a program first says lit; negative: never.
struct SimFaults {
  double protective_stop_at_s = -1, close_rtde_at_s = -1, stall_rtde_at_s = -1;
  double stall_for_s = 0.5;  ///< how long the stalled stream stays silent
  bool after_lit = false;
};

/// Runs `sim` (started) until `duration` has passed (zero: until `stop`), each of `faults` once
/// when it is due; then stops it. Throws InputError for a stall of 0 or more than an hour.
void run_with_faults(SimRobot& sim, const SimFaults& faults, Seconds duration,
                     const std::atomic<bool>& stop);

}  // namespace lightpaint
