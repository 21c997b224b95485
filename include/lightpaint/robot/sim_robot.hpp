#pragma once
// A simulated UR controller on loopback (docs/robot.md): RTDE (port 30004) byte-exactly as the
// reference describes, the secondary interface (30002) taking URScript programs, and the
// dashboard server (29999). Programs are compiled whole (a delay growing with their length, and
// a limit on their motion commands) and interpreted on the controller's clock (125 Hz CB3,
// 500 Hz e-Series) with the arm's real kinematics: servoj filtered by its lookahead and gain,
// speedj with its acceleration, a protective stop when a joint goes past its speed, acceleration
// or position limit. An e-Series can be in local control (programs on the script port ignored,
// the dashboard refusing). Faults on demand: jitter, dropped packages, closed or silent
// connections, a protective stop.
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
  /// A program with more motion commands (movej ... speedj calls in its text) is refused, as
  /// real controllers fail on long programs (docs/robot.md: about 1,000 on a UR10, 2,500 on a
  /// UR5 in users' reports). 0: no limit.
  std::size_t max_motion_commands = 2500;
  /// Compiling before the first move: this plus compile_s_per_line for each line (an assumption
  /// shaped after users' reports that long programs start late; docs/robot.md).
  double compile_s = 0.02, compile_s_per_line = 5e-5;
  /// The joints' acceleration over which the arm stops (UR publishes none; an assumption, about
  /// 4 times what lightpaint plans with).
  double max_joint_accel_rad_s2 = 15;
  /// e-Series only: the pendant in Local control (programs on the script port are ignored, the
  /// dashboard refuses commands and answers `is in remote control` with false).
  bool local_control = false;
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
  bool run_program(const std::string& text, urscript::CompileError* error = nullptr,
                   std::uint64_t script_session = 0);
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
  struct Run;  // a running program: its interpreter's threads, in lockstep with the clock
  class ProgramHost;

 public:
  struct Fiber;  ///< one of a program's threads of control (sim_robot.cpp)

 private:
  /// What the program asked of the arm in this period.
  struct ArmCommand {
    enum Kind { none, position, servo, speed } kind = none;
    Joints q{};  ///< position or servo target; speed: the joint speeds
    double lookahead_s = 0.1, gain = 300, accel = 0;
  };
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
  bool start_program_locked(const std::string& text, urscript::CompileError* error,
                            std::uint64_t session = 0);
  void note_locked(const std::string& line);  ///< an event, the lock held
  void fault_locked(const std::string& why);
  void event(const std::string& line);
  void update_state_locked();
  void abort_run_locked();
  void finish_run_locked();
  void advance_arm_locked();
  void program_thread(Run& run, Fiber& fiber);
  void resume_fiber_locked(Run& run, Fiber& fiber);
  static void fiber_entry(unsigned lo, unsigned hi);  ///< makecontext's entry: the fiber's address
  void enter_fiber(Run& run, Fiber& fiber);
  void leave_fiber(Run& run, Fiber& fiber);
  /// Starts one of the program's threads (its body when the name is empty); its handle.
  std::size_t start_fiber_locked(Run& run, const std::string& thread_name);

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
  std::atomic<std::uint64_t> script_sessions_{0};

  // The program.
  std::unique_ptr<Run> run_;
  std::string program_name_ = "<unnamed>";
  std::string loaded_text_;
  bool running_ = false, paused_ = false;
  std::uint64_t script_session_ = 0;  ///< the script connection that sent the running program
  /// Runtime errors to report to the script connection that sent the program (its id, the error).
  std::vector<std::pair<std::uint64_t, urscript::CompileError>> reports_;
  int recipes_ = 0;
  double payload_kg_ = 0;

  // The arm's motion: the command of this period and the servo and speed state it acts on.
  ArmCommand cmd_;
  ArmCommand::Kind mode_ = ArmCommand::none;
  Joints qd_{};                ///< joint speeds, rad/s
  Joints servo_smoothed_{};    ///< servoj's target after its lookahead filter
  ArmCommand servo_{};         ///< the last servoj
  double stop_accel_ = 4;      ///< how a speedj that is not renewed decelerates, rad/s²
  bool resumed_ = false;       ///< the first period after a paused program plays again
  std::string fault_pending_;  ///< a fault the program's thread found, for the clock's thread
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
