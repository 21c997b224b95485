#pragma once
// The simulated controller's program side (sim_program.cpp), shared with sim_robot.cpp: a running
// program's threads of control and what they hold. Private to the robot layer.
#include <ucontext.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/robot/sim_robot.hpp"

namespace lightpaint {
namespace sim {

// A chain of movel/movep blended where r > 0 (the controller plans a blended move together with
// the next): the TCP's targets per period, and the period at which each register write between
// the moves comes due.
struct ChainMove {
  Pose target;
  double a = 1.2, v = 0.25, r = 0;
};
struct ChainWrite {
  std::size_t after = 0;  ///< moves before it
  int index = 0, value = 0;
};
}  // namespace sim

/// One thread of control of the program (the main one, or one started with `run`): a coroutine
/// with a stack of its own, run on the thread that holds the controller's lock (the clock's, or
/// a dashboard's that stops the program), so no scheduler stands between the clock and the
/// program: the simulated time does not stretch on a loaded machine.
struct SimRobot::Fiber {
  std::string thread_name;  ///< empty: the program's body
  ucontext_t context{};
  std::unique_ptr<char[]> stack;
  bool done = false, abort = false;
  std::optional<urscript::CompileError> error;  ///< a runtime error: line and message
  std::size_t statements = 0;                   ///< run since the last period
  std::vector<sim::ChainMove> chain;            ///< movel/movep blended into the next
  std::vector<sim::ChainWrite> chain_writes;
  SimRobot* sim = nullptr;
  SimRobot::Run* run = nullptr;
  void* asan_fake_stack = nullptr;
};

struct SimRobot::Run {
  urscript::Program program;
  std::unique_ptr<urscript::Session> session;
  std::vector<std::unique_ptr<Fiber>> fibers;  ///< [0] the program's body
  std::uint64_t start_tick = 0;                ///< after compiling
  /// The program's sockets (socket_open) by name, with what came and was not read yet.
  struct ProgramSocket {
    net::Socket socket;
    std::string pending;
    bool closed = false;
  };
  std::map<std::string, ProgramSocket> sockets;
  ucontext_t caller{};                 ///< where a fiber returns to when it gives up its period
  const void* caller_stack = nullptr;  ///< (for AddressSanitizer's fiber annotations)
  std::size_t caller_stack_size = 0;
};

}  // namespace lightpaint
