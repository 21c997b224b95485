#include "lightpaint/robot/urscript_program.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

namespace lightpaint::urscript {

namespace {

/// An argument: a number, a list of numbers (a joint vector), a pose p[...] or a string.
struct Value {
  enum Kind { number, list, pose, string } kind = number;
  double x = 0;
  std::vector<double> v;
  std::string s;
};

struct Call {
  std::string name;
  std::vector<Value> positional;
  std::map<std::string, Value> named;
};

class Parser {
 public:
  Parser(const std::string& line, int line_no) : l_(line), line_(line_no) {}

  bool call(Call& c, CompileError& e) {
    skip();
    c.name = ident();
    if (c.name.empty()) return fail(e, "expected a command");
    skip();
    if (!eat('(')) return fail(e, "expected \"(\" after " + c.name);
    skip();
    if (eat(')')) return end(e);
    for (;;) {
      skip();
      const std::size_t save = at_;
      std::string key = ident();
      skip();
      if (!key.empty() && key != "p" && peek() == '=') {
        ++at_;
        Value v;
        if (!value(v, e)) return false;
        c.named[key] = v;
      } else {
        at_ = save;
        Value v;
        if (!value(v, e)) return false;
        if (!c.named.empty()) return fail(e, "a positional argument after a named one");
        c.positional.push_back(v);
      }
      skip();
      if (eat(')')) return end(e);
      if (!eat(',')) return fail(e, "expected \",\" or \")\"");
    }
  }

 private:
  bool end(CompileError& e) {
    skip();
    if (at_ < l_.size() && l_[at_] != '#') return fail(e, "unexpected text after the command");
    return true;
  }
  bool value(Value& v, CompileError& e) {
    skip();
    if (peek() == '"') {
      ++at_;
      const std::size_t close = l_.find('"', at_);
      if (close == std::string::npos) return fail(e, "unterminated string");
      v.kind = Value::string;
      v.s = l_.substr(at_, close - at_);
      at_ = close + 1;
      return true;
    }
    bool is_pose = false;
    if (peek() == 'p' && at_ + 1 < l_.size() && l_[at_ + 1] == '[') {
      is_pose = true;
      ++at_;
    }
    if (eat('[')) {
      v.kind = is_pose ? Value::pose : Value::list;
      skip();
      if (eat(']')) return true;
      for (;;) {
        double x;
        if (!number(x, e)) return false;
        v.v.push_back(x);
        skip();
        if (eat(']')) return true;
        if (!eat(',')) return fail(e, "expected \",\" or \"]\" in a list");
      }
    }
    v.kind = Value::number;
    return number(v.x, e);
  }
  bool number(double& x, CompileError& e) {
    skip();
    const char* b = l_.data() + at_;
    const char* en = l_.data() + l_.size();
    const auto [p, ec] = std::from_chars(b, en, x);
    if (ec != std::errc{} || p == b) {
      // from_chars does not take a leading '+' or '.5'; URScript does.
      std::size_t used = 0;
      try {
        x = std::stod(std::string(b, en), &used);
      } catch (...) {
        return fail(e, "expected a number");
      }
      at_ += used;
    } else {
      at_ += static_cast<std::size_t>(p - b);
    }
    if (!std::isfinite(x)) return fail(e, "a number is not finite");
    return true;
  }
  std::string ident() {
    const std::size_t b = at_;
    while (at_ < l_.size() && (std::isalnum(static_cast<unsigned char>(l_[at_])) || l_[at_] == '_'))
      ++at_;
    return l_.substr(b, at_ - b);
  }
  void skip() {
    while (at_ < l_.size() && std::isspace(static_cast<unsigned char>(l_[at_]))) ++at_;
  }
  char peek() const { return at_ < l_.size() ? l_[at_] : '\0'; }
  bool eat(char c) {
    if (peek() != c) return false;
    ++at_;
    return true;
  }
  bool fail(CompileError& e, std::string what) {
    e = {line_, static_cast<int>(at_) + 1, std::move(what)};
    return false;
  }

  const std::string& l_;
  int line_;
  std::size_t at_ = 0;
};

bool arg(const Call& c, std::size_t pos, const char* name, double& out, CompileError& e, int line) {
  const Value* v = nullptr;
  if (pos < c.positional.size()) v = &c.positional[pos];
  if (auto it = c.named.find(name); it != c.named.end()) v = &it->second;
  if (!v) return true;  // default
  if (v->kind != Value::number) {
    e = {line, 1, c.name + ": " + name + " must be a number"};
    return false;
  }
  out = v->x;
  return true;
}

template <std::size_t N>
bool vec(const Call& c, Value::Kind kind, std::array<double, N>& out, CompileError& e, int line) {
  if (c.positional.empty() || c.positional[0].kind != kind || c.positional[0].v.size() != N) {
    e = {line, 1,
         c.name + ": the first argument must be " +
             (kind == Value::pose ? "a pose p[x,y,z,rx,ry,rz]" : "a list of 6 joint angles")};
    return false;
  }
  for (std::size_t i = 0; i < N; ++i) out[i] = c.positional[0].v[i];
  return true;
}

bool known_arguments(const Call& c, std::initializer_list<const char*> names, CompileError& e,
                     int line) {
  for (const auto& [k, v] : c.named) {
    bool ok = false;
    for (const char* n : names) ok = ok || k == n;
    if (!ok) {
      e = {line, 1, c.name + ": unknown argument " + k};
      return false;
    }
  }
  if (c.positional.size() > names.size() + 1) {
    e = {line, 1, c.name + ": too many arguments"};
    return false;
  }
  return true;
}

// One call of the program as its statement: the commands the simulator runs, their arguments
// checked. `first`: the call's column (for the message on an unknown command).
bool compile_call(const Call& c, int ln, std::size_t first, Statement& st, CompileError& e) {
  if (c.name == "set_tcp") {
    SetTcp x;
    if (!known_arguments(c, {}, e, ln) || !vec(c, Value::pose, x.pose, e, ln)) return false;
    st.command = x;
  } else if (c.name == "movej") {
    MoveJ x;
    if (!known_arguments(c, {"a", "v", "t", "r"}, e, ln) || !vec(c, Value::list, x.q, e, ln) ||
        !arg(c, 1, "a", x.a, e, ln) || !arg(c, 2, "v", x.v, e, ln) || !arg(c, 3, "t", x.t, e, ln))
      return false;
    st.command = x;
  } else if (c.name == "movel" || c.name == "movep") {
    MoveL x;
    x.process = c.name == "movep";
    if (!known_arguments(c, {"a", "v", "r"}, e, ln) || !vec(c, Value::pose, x.pose, e, ln) ||
        !arg(c, 1, "a", x.a, e, ln) || !arg(c, 2, "v", x.v, e, ln) || !arg(c, 3, "r", x.r, e, ln))
      return false;
    if (!(x.a > 0 && x.v > 0 && x.r >= 0)) {
      e = {ln, 1, c.name + ": a and v must be positive and r not negative"};
      return false;
    }
    st.command = x;
  } else if (c.name == "servoj") {
    ServoJ x;
    double unused = 0;
    if (!known_arguments(c, {"a", "v", "t", "lookahead_time", "gain"}, e, ln) ||
        !vec(c, Value::list, x.q, e, ln) || !arg(c, 1, "a", unused, e, ln) ||
        !arg(c, 2, "v", unused, e, ln) || !arg(c, 3, "t", x.t, e, ln) ||
        !arg(c, 4, "lookahead_time", x.lookahead, e, ln) || !arg(c, 5, "gain", x.gain, e, ln))
      return false;
    if (!(x.t > 0) || x.lookahead < 0.03 || x.lookahead > 0.2 || x.gain < 100 || x.gain > 2000) {
      e = {ln, 1, "servoj: t must be positive, lookahead_time in 0.03..0.2 and gain in 100..2000"};
      return false;
    }
    st.command = x;
  } else if (c.name == "sleep") {
    Sleep x;
    if (c.positional.size() != 1 || !arg(c, 0, "t", x.t, e, ln)) {
      if (e.message.empty()) e = {ln, 1, "sleep takes one number of seconds"};
      return false;
    }
    st.command = x;
  } else if (c.name == "write_output_integer_register") {
    double n = -1, v = 0;
    if (c.positional.size() != 2 || !arg(c, 0, "", n, e, ln) || !arg(c, 1, "", v, e, ln) || n < 0 ||
        n > 47 || n != std::floor(n) || v != std::floor(v)) {
      e = {ln, 1, "write_output_integer_register takes a register 0..47 and a whole number"};
      return false;
    }
    st.command = WriteRegister{static_cast<int>(n), static_cast<int>(v)};
  } else if (c.name == "stopj") {
    StopJ x;
    if (!arg(c, 0, "a", x.a, e, ln)) return false;
    st.command = x;
  } else if (c.name == "textmsg") {
    if (c.positional.size() != 1 || c.positional[0].kind != Value::string) {
      e = {ln, 1, "textmsg takes one string"};
      return false;
    }
    st.command = TextMsg{c.positional[0].s};
  } else {
    e = {ln, static_cast<int>(first) + 1,
         "the simulator does not understand \"" + c.name +
             "\" (it runs set_tcp, movej, movel, movep, servoj, sleep, stopj, textmsg and "
             "write_output_integer_register)"};
    return false;
  }
  return true;
}

}  // namespace

bool parse_program(const std::string& text, Program& out, CompileError& e) {
  out = {};
  std::vector<std::string> lines;
  for (std::size_t a = 0; a <= text.size();) {
    const std::size_t b = std::min(text.find('\n', a), text.size());
    std::string l = text.substr(a, b - a);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
    a = b + 1;
  }
  bool in_def = false, ended = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const std::string& l = lines[i];
    const std::size_t first = l.find_first_not_of(" \t");
    if (first == std::string::npos || l[first] == '#') continue;
    if (ended) {
      e = {ln, 1, "text after the program's end"};
      return false;
    }
    if (!in_def) {
      if (l.rfind("def ", 0) != 0 && l.rfind("sec ", 0) != 0) {
        e = {ln, 1, "a program must start with \"def name():\" in the first column"};
        return false;
      }
      const std::size_t paren = l.find("():");
      if (paren == std::string::npos || paren <= 4) {
        e = {ln, 5, "expected \"def name():\""};
        return false;
      }
      out.name = l.substr(4, paren - 4);
      in_def = true;
      continue;
    }
    if (l == "end") {
      ended = true;
      continue;
    }
    if (first == 0) {
      e = {ln, 1, "every line inside the program must be indented"};
      return false;
    }
    Call c;
    Parser p(l, ln);
    if (!p.call(c, e)) return false;
    Statement st;
    st.line = ln;
    if (!compile_call(c, ln, first, st, e)) return false;
    out.statements.push_back(std::move(st));
  }
  if (!in_def) {
    e = {1, 1, "no program: expected \"def name():\""};
    return false;
  }
  if (!ended) {
    e = {static_cast<int>(lines.size()), 1, "the program has no \"end\" in the first column"};
    return false;
  }
  return true;
}

}  // namespace lightpaint::urscript
