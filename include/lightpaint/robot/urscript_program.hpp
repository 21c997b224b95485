#pragma once
// The subset of URScript the simulated controller runs: what lightpaint's programs use (and a
// little more, for users' dry runs). Anything else is refused with its line and column, the way
// the controller reports a compile error.
#include <string>
#include <variant>
#include <vector>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/robot/kinematics.hpp"

namespace lightpaint::urscript {

struct SetTcp {
  URPose pose{};
};
struct MoveJ {
  Joints q{};
  double a = 1.4, v = 1.05, t = 0;
};
struct MoveL {
  URPose pose{};
  double a = 1.2, v = 0.25, r = 0;
  bool process = false;
};  ///< movel / movep
struct ServoJ {
  Joints q{};
  double t = 0.002, lookahead = 0.1, gain = 300;
};
struct Sleep {
  double t = 0;
};
struct WriteRegister {
  int index = 0;
  int value = 0;
};
struct StopJ {
  double a = 2;
};
struct TextMsg {
  std::string text;
};

using Command = std::variant<SetTcp, MoveJ, MoveL, ServoJ, Sleep, WriteRegister, StopJ, TextMsg>;

struct Statement {
  Command command;
  int line = 0;  ///< in the program text, from 1
};

struct Program {
  std::string name;
  std::vector<Statement> statements;
};

/// A compile error: where and what.
struct CompileError {
  int line = 0, column = 0;
  std::string message;
};

/// Parses a `def name(): ... end` program. False with the error filled in when it is not one the
/// simulator can run.
bool parse_program(const std::string& text, Program& out, CompileError& error);

}  // namespace lightpaint::urscript
