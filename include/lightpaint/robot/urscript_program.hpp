#pragma once
// A URScript interpreter: the language the simulated controller runs (docs/robot.md, "The
// simulated controller"). Programs are compiled whole before they run, as the controller does:
// `def name(): ... end` with statements, `local`/`global` variables, lists and poses, `while`,
// `if`/`elif`/`else`, functions of the program's own (`def f(a, b): ... return x end`), threads
// (`thread t(): ... end`, `h = run t()`, `join h`, `kill h`, sharing the program's globals),
// arithmetic and comparisons, the math functions and the robot functions lightpaint's programs
// use. A name the controller would not know, a malformed line or a wrong argument is a compile
// error naming its line and column; an error while running (an index out of range, a variable
// never set, a robot function refusing its arguments) stops the program with its line.
//
// The robot functions (motion, registers, sockets, the arm's state) are the host's: the
// simulator implements them, and those that take controller time (a move, `sleep`, `sync`)
// return when that time has passed. Numbers are doubles (URScript's int/float distinction is not
// modelled: lightpaint's programs use floats throughout).
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace lightpaint::urscript {

struct Value {
  enum class Kind { none, number, boolean, string, list, pose };
  Kind kind = Kind::none;
  double x = 0;              ///< number, boolean (0 or 1)
  std::string s;             ///< string
  std::vector<Value> items;  ///< list; a pose's six numbers
  static Value number(double v);
  static Value boolean(bool b);
  static Value string(std::string text);
  static Value list(const std::vector<double>& v);
  static Value pose(const std::vector<double>& v);
  /// The numbers of a list or pose (throws std::invalid_argument when an item is not a number).
  std::vector<double> numbers() const;
  bool is_number() const { return kind == Kind::number; }
};

/// A compile error: where and what.
struct CompileError {
  int line = 0, column = 0;
  std::string message;
};

/// An error while the program runs; the program stops.
class RuntimeError : public std::runtime_error {
 public:
  RuntimeError(int at_line, const std::string& what) : std::runtime_error(what), line(at_line) {}
  int line;
};

namespace detail {
struct Compiled;
}

struct Program {
  std::string name;
  std::size_t lines = 0;            ///< of the program's text
  std::size_t statements = 0;       ///< directly in the program's body
  std::size_t motion_commands = 0;  ///< calls of a motion function in the text (movej ... speedj)
  std::shared_ptr<const detail::Compiled> code;
};

/// Parses and checks a `def name(): ... end` program (or `sec`). False with the error filled in
/// when the controller would refuse it.
bool parse_program(const std::string& text, Program& out, CompileError& error);

/// The robot functions, as the host implements them.
class Host {
 public:
  virtual ~Host() = default;
  /// One call of a robot function (robot_functions()), its arguments in the function's
  /// parameter order with the defaults filled in (Kind::none where the default is the host's).
  /// Throws RuntimeError (or anything derived from std::exception) to stop the program.
  virtual Value call(std::string_view name, std::vector<Value>& args, int line) = 0;
  /// The statement about to run (RTDE's script_control_line).
  virtual void at_line(int line) = 0;
  /// `run name()`: starts the program's thread `name` beside the caller (the host runs it with
  /// Session::run_thread) and returns its handle. Default: threads are refused.
  virtual double start_thread(std::string_view name, int line);
  /// `join h`: returns when the thread has ended. `kill h`: ends it.
  virtual void join_thread(double handle, int line);
  virtual void kill_thread(double handle, int line);
};

namespace detail {
struct Globals;
}

/// A running program's shared state: its globals, which its threads share.
class Session {
 public:
  explicit Session(const Program& program);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  /// The program's body, to its end (or `halt`). Throws RuntimeError, or what the host throws.
  void run_main(Host& host);
  /// The body of the program's thread `name` (on the host's own thread of control).
  void run_thread(std::string_view name, Host& host);

 private:
  std::shared_ptr<const detail::Compiled> code_;
  std::unique_ptr<detail::Globals> globals_;
};

/// Runs a compiled program to its end: Session(program).run_main(host).
void run(const Program& program, Host& host);

/// Counts the motion commands (movej, movel, movep, movec, servoj, speedj, speedl, servol) in a
/// script's text without compiling it: what `robot run` warns about before sending.
std::size_t count_motion_commands(std::string_view text);

}  // namespace lightpaint::urscript
