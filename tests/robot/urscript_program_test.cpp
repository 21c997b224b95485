// The URScript interpreter the simulated controller runs: what it computes, what it refuses at
// compile time (with line and column) and what stops a running program (with its line).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lightpaint/robot/urscript_program.hpp"

namespace lightpaint::urscript {
namespace {

/// A host that keeps the registers and messages a program writes.
struct Recorder : Host {
  std::vector<std::pair<int, int>> writes;
  std::vector<std::string> messages;
  std::vector<int> lines;
  void at_line(int line) override { lines.push_back(line); }
  Value call(std::string_view f, std::vector<Value>& a, int) override {
    if (f == "write_output_integer_register")
      writes.emplace_back(static_cast<int>(a[0].x), static_cast<int>(a[1].x));
    if (f == "textmsg") messages.push_back(a[0].s + a[1].s);
    if (f == "get_target_joint_positions") return Value::list({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
    return {};
  }
};

Recorder run_text(const std::string& text) {
  Program p;
  CompileError e;
  EXPECT_TRUE(parse_program(text, p, e)) << "line " << e.line << ": " << e.message;
  Recorder r;
  run(p, r);
  return r;
}

CompileError compile_error(const std::string& text) {
  Program p;
  CompileError e;
  EXPECT_FALSE(parse_program(text, p, e)) << text;
  return e;
}

int runtime_error_line(const std::string& text, std::string& message) {
  Program p;
  CompileError e;
  EXPECT_TRUE(parse_program(text, p, e)) << e.message;
  Recorder r;
  try {
    run(p, r);
  } catch (const RuntimeError& err) {
    message = err.what();
    return err.line;
  }
  return 0;
}

TEST(URScript, loops_functions_and_lists_compute_what_they_say) {
  const Recorder r = run_text(
      "def p():\n"
      "  def fib(n):\n"
      "    local a = 0\n"
      "    local b = 1\n"
      "    while n > 0:\n"
      "      local c = a + b\n"
      "      a = b\n"
      "      b = c\n"
      "      n = n - 1\n"
      "    end\n"
      "    return a\n"
      "  end\n"
      "  global x = fib(10)\n"
      "  write_output_integer_register(24, x)\n"
      "  local q = get_target_joint_positions()\n"
      "  q[2] = q[2] * 10 + 1\n"
      "  write_output_integer_register(25, floor(q[2] + 0.5))\n"
      "  local i = 0\n"
      "  local odd = 0\n"
      "  while True:\n"
      "    i = i + 1\n"
      "    if i > 9:\n"
      "      break\n"
      "    elif i % 2 == 0:\n"
      "      continue\n"
      "    else:\n"
      "      odd = odd + i\n"
      "    end\n"
      "  end\n"
      "  write_output_integer_register(address=26, value=odd)\n"
      "  write_output_integer_register(27, -2 * 3 + 20 / 4 - (1 - 3))\n"
      "  write_output_integer_register(28, norm([3, 4]) + length([1, 2, 3]))\n"
      "  if not (1 < 2 and 2 <= 2) or False:\n"
      "    write_output_integer_register(29, 1)\n"
      "  end\n"
      "  local v = [1, 2, 3] * 2 + [1, 1, 1]\n"
      "  write_output_integer_register(30, v[0] + v[1] + v[2])\n"
      "  textmsg(\"done \", str_cat(\"a\", 7))\n"
      "end\n");
  EXPECT_EQ(r.writes, (std::vector<std::pair<int, int>>{
                          {24, 55}, {25, 4}, {26, 25}, {27, 1}, {28, 8}, {30, 15}}));
  EXPECT_EQ(r.messages, (std::vector<std::string>{"done a7"}));
}

TEST(URScript, a_functions_locals_stay_in_it_and_globals_are_shared) {
  const Recorder r = run_text(
      "def p():\n"
      "  global g = 1\n"
      "  def f(k):\n"
      "    local g = 100\n"
      "    return g + k\n"
      "  end\n"
      "  def h():\n"
      "    global g = g + 5\n"
      "  end\n"
      "  write_output_integer_register(24, f(2))\n"
      "  h()\n"
      "  write_output_integer_register(25, g)\n"
      "end\n");
  EXPECT_EQ(r.writes, (std::vector<std::pair<int, int>>{{24, 102}, {25, 6}}));
}

TEST(URScript, compile_errors_name_the_line_and_column) {
  CompileError e = compile_error("def a():\n  sleep(0.1)\n  popup(\"hi\")\nend\n");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 3);
  EXPECT_NE(e.message.find("does not understand \"popup\""), std::string::npos) << e.message;
  e = compile_error("def a():\n  while True:\n    sync()\nend\n");
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(e.message.find("no \"end\""), std::string::npos) << e.message;
  e = compile_error("def a():\n  else:\n  end\nend\n");
  EXPECT_EQ(e.line, 2);
  e = compile_error("def a():\n  movej([0,0,0,0,0,0], speed=1)\nend\n");
  EXPECT_NE(e.message.find("unknown argument speed"), std::string::npos) << e.message;
  e = compile_error("def a():\n  movel(p[0.1,0.2], a=1, v=0.1)\nend\n");
  EXPECT_EQ(e.line, 2);
  e = compile_error("def a():\n  speedj([0,0,0,0,0,0])\nend\n");
  EXPECT_NE(e.message.find("the argument a is missing"), std::string::npos) << e.message;
  e = compile_error("def a():\n  x = (1 + 2\nend\n");
  EXPECT_EQ(e.line, 2);
  e = compile_error("def a():\n  def f(x):\n    return x\n  end\n  f(1, 2)\nend\n");
  EXPECT_EQ(e.line, 5);
  e = compile_error("def a():\n  x = 1 $ 2\nend\n");
  EXPECT_EQ(e.column, 9);
  e = compile_error("def a():\n  thread t(x):\n  end\nend\n");  // threads take no arguments
  EXPECT_EQ(e.line, 2);
  e = compile_error("def a():\n  def f():\n    def g():\n    end\n  end\nend\n");
  EXPECT_NE(e.message.find("top level"), std::string::npos) << e.message;
  e = compile_error("def a():\n  h = run nothing()\nend\n");
  EXPECT_NE(e.message.find("no thread named nothing"), std::string::npos) << e.message;
  e = compile_error("movej([0,0,0,0,0,0])\n");
  EXPECT_EQ(e.line, 1);
}

TEST(URScript, runtime_errors_stop_the_program_at_their_line) {
  std::string m;
  EXPECT_EQ(runtime_error_line("def a():\n  local l = [1, 2]\n  x = l[2]\nend\n", m), 3);
  EXPECT_NE(m.find("out of range"), std::string::npos) << m;
  EXPECT_EQ(runtime_error_line("def a():\n  sleep(0)\n  y = x + 1\nend\n", m), 3);
  EXPECT_NE(m.find("x is not set"), std::string::npos) << m;
  EXPECT_EQ(runtime_error_line("def a():\n  x = 1 / 0\nend\n", m), 2);
  EXPECT_EQ(runtime_error_line("def a():\n  x = sqrt(-1)\nend\n", m), 2);
  EXPECT_EQ(runtime_error_line("def a():\n  if [1]:\n    sync()\n  end\nend\n", m), 2);
  EXPECT_EQ(runtime_error_line("def a():\n  def f():\n    return f()\n  end\n  f()\nend\n", m), 3);
  EXPECT_NE(m.find("64 deep"), std::string::npos) << m;
}

TEST(URScript, motion_commands_are_counted_in_the_text_and_the_compiled_program) {
  const std::string text =
      "def a():\n  movej([0,0,0,0,0,0])\n  # servoj(not this) is a comment\n"
      "  while False:\n    servoj([0,0,0,0,0,0])\n    speedj([0,0,0,0,0,0], 1, 0.002)\n  end\n"
      "  my_movej = 1\nend\n";
  Program p;
  CompileError e;
  ASSERT_TRUE(parse_program(text, p, e)) << e.message;
  EXPECT_EQ(p.motion_commands, 3u);
  EXPECT_EQ(p.lines, 9u);
  EXPECT_EQ(count_motion_commands(text), 3u);  // not the one in the comment
}

}  // namespace
}  // namespace lightpaint::urscript
