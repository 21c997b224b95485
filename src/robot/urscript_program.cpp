#include "lightpaint/robot/urscript_program.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>

namespace lightpaint::urscript {

Value Value::number(double v) {
  Value r;
  r.kind = Kind::number;
  r.x = v;
  return r;
}
Value Value::boolean(bool b) {
  Value r;
  r.kind = Kind::boolean;
  r.x = b ? 1 : 0;
  return r;
}
Value Value::string(std::string text) {
  Value r;
  r.kind = Kind::string;
  r.s = std::move(text);
  return r;
}
Value Value::list(const std::vector<double>& v) {
  Value r;
  r.kind = Kind::list;
  for (double x : v) r.items.push_back(number(x));
  return r;
}
Value Value::pose(const std::vector<double>& v) {
  Value r = list(v);
  r.kind = Kind::pose;
  return r;
}
std::vector<double> Value::numbers() const {
  std::vector<double> out;
  for (const Value& v : items) {
    if (v.kind != Kind::number) throw std::invalid_argument("an item is not a number");
    out.push_back(v.x);
  }
  return out;
}

namespace {

// --- the functions a program may call ----------------------------------------------------------

/// A parameter: its name and, when it may be left out, its default (Kind::none: the host's).
struct Param {
  const char* name;
  bool required;
  Value fallback;
};
Param req(const char* n) {
  return {n, true, {}};
}
Param opt(const char* n, double x) {
  return {n, false, Value::number(x)};
}
Param opt_s(const char* n, const char* s) {
  return {n, false, Value::string(s)};
}
Param host_default(const char* n) {
  return {n, false, {}};
}

struct Signature {
  std::vector<Param> params;
  bool motion = false;  ///< counted as a motion command
  bool robot = true;    ///< the host's; else the interpreter's own (math, strings)
};

const std::map<std::string, Signature, std::less<>>& functions() {
  static const std::map<std::string, Signature, std::less<>> f = [] {
    std::map<std::string, Signature, std::less<>> m;
    auto math = [&](const char* name, std::vector<Param> p) {
      m[name] = {std::move(p), false, false};
    };
    m["set_tcp"] = {{req("pose"), opt_s("tcp_name", "")}};
    m["set_payload"] = {{req("m"), host_default("cog"), host_default("inertia")}};
    m["movej"] = {{req("q"), opt("a", 1.4), opt("v", 1.05), opt("t", 0), opt("r", 0)}, true};
    m["movel"] = {{req("pose"), opt("a", 1.2), opt("v", 0.25), opt("t", 0), opt("r", 0)}, true};
    m["movep"] = {{req("pose"), opt("a", 1.2), opt("v", 0.25), opt("r", 0)}, true};
    m["servoj"] = {{req("q"), opt("a", 0), opt("v", 0), host_default("t"),
                    opt("lookahead_time", 0.1), opt("gain", 300)},
                   true};
    m["speedj"] = {{req("qd"), req("a"), host_default("t")}, true};
    m["stopj"] = {{req("a")}};
    m["sleep"] = {{req("t")}};
    m["sync"] = {{}};
    m["textmsg"] = {{req("s1"), opt_s("s2", "")}};
    m["write_output_integer_register"] = {{req("address"), req("value")}};
    m["get_actual_joint_positions"] = {{}};
    m["get_target_joint_positions"] = {{}};
    m["get_actual_joint_speeds"] = {{}};
    m["get_actual_tcp_pose"] = {{}};
    m["get_steptime"] = {{}};
    m["socket_open"] = {{req("address"), req("port"), opt_s("socket_name", "socket_0")}};
    m["socket_close"] = {{opt_s("socket_name", "socket_0")}};
    m["socket_read_ascii_float"] = {
        {req("number"), opt_s("socket_name", "socket_0"), opt("timeout", 2)}};
    m["socket_send_line"] = {{req("str"), opt_s("socket_name", "socket_0")}};
    m["socket_send_string"] = {{req("str"), opt_s("socket_name", "socket_0")}};
    for (const char* name :
         {"sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "fabs", "floor", "ceil", "d2r",
          "r2d", "norm", "to_str", "length", "get_list_length", "to_num"})
      math(name, {req("x")});
    math("pow", {req("base"), req("exponent")});
    math("atan2", {req("y"), req("x")});
    math("str_cat", {req("a"), req("b")});
    return m;
  }();
  return f;
}

constexpr const char* kMotion[] = {"movej",  "movel",  "movep",  "movec",
                                   "servoj", "speedj", "speedl", "servol"};

// --- the syntax tree --------------------------------------------------------------------------

enum class Op {
  num,
  str,
  boolean,
  var,
  list,
  pose,
  index,
  call,
  run_thread,
  neg,
  not_,
  add,
  sub,
  mul,
  div,
  mod,
  eq,
  ne,
  lt,
  le,
  gt,
  ge,
  and_,
  or_
};

struct Expr {
  Op op = Op::num;
  double num = 0;
  std::string text;  ///< a variable's, string's or function's name
  std::vector<Expr> kids;
  std::vector<std::string> arg_names;  ///< a call's: "" for a positional argument
  int line = 0, column = 0;
};

struct Stmt;
using Block = std::vector<Stmt>;

struct Stmt {
  enum Kind {
    expr,
    assign,
    index_assign,
    while_,
    if_,
    def,
    thread,
    join,
    kill,
    return_,
    break_,
    continue_,
    halt
  };
  Kind kind = expr;
  int line = 0;
  int scope = 0;  ///< assign: 0 plain, 1 local, 2 global
  std::string name;
  Expr index, value;                ///< index_assign: name[index] = value; assign: name = value
  std::vector<Expr> conds;          ///< while: one; if: one per branch (elif)
  std::vector<Block> blocks;        ///< one per cond, and the else block last where there is one
  std::vector<std::string> params;  ///< def
};

}  // namespace

namespace detail {
struct Compiled {
  Block body;
  std::unordered_map<std::string, const Stmt*> defs, threads;
};
struct Globals {
  std::unordered_map<std::string, Value> values;
};
}  // namespace detail

namespace {

// --- lexing and parsing, one line at a time ---------------------------------------------------

struct Token {
  enum Kind { end, num, ident, str, sym } kind = end;
  std::string text;
  double x = 0;
  int column = 0;
};

struct SyntaxError {
  int column;
  std::string message;
};

std::vector<Token> lex(const std::string& l) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < l.size()) {
    const char c = l[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#') break;
    Token t;
    t.column = static_cast<int>(i) + 1;
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '.' && i + 1 < l.size() && std::isdigit(static_cast<unsigned char>(l[i + 1])))) {
      std::size_t used = 0;
      try {
        t.x = std::stod(l.substr(i), &used);
      } catch (...) {
        throw SyntaxError{t.column, "expected a number"};
      }
      if (!std::isfinite(t.x)) throw SyntaxError{t.column, "a number is not finite"};
      t.kind = Token::num;
      i += used;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t b = i;
      while (i < l.size() && (std::isalnum(static_cast<unsigned char>(l[i])) || l[i] == '_')) ++i;
      t.kind = Token::ident;
      t.text = l.substr(b, i - b);
    } else if (c == '"' || c == '\'') {
      const std::size_t close = l.find(c, i + 1);
      if (close == std::string::npos) throw SyntaxError{t.column, "unterminated string"};
      t.kind = Token::str;
      t.text = l.substr(i + 1, close - i - 1);
      i = close + 1;
    } else {
      static const char* two[] = {"==", "!=", "<=", ">="};
      t.kind = Token::sym;
      t.text = std::string(1, c);
      for (const char* s : two)
        if (l.compare(i, 2, s) == 0) t.text = s;
      if (std::string("()[],:=+-*/%<>").find(c) == std::string::npos)
        throw SyntaxError{t.column, std::string("unexpected character '") + c + "'"};
      i += t.text.size();
    }
    out.push_back(std::move(t));
  }
  Token e;
  e.column = static_cast<int>(l.size()) + 1;
  out.push_back(e);
  return out;
}

class LineParser {
 public:
  LineParser(std::vector<Token> tokens, int line) : t_(std::move(tokens)), line_(line) {}

  const Token& peek(std::size_t ahead = 0) const {
    return t_[std::min(at_ + ahead, t_.size() - 1)];
  }
  bool is_sym(const char* s, std::size_t ahead = 0) const {
    return peek(ahead).kind == Token::sym && peek(ahead).text == s;
  }
  bool is_word(const char* s) const { return peek().kind == Token::ident && peek().text == s; }
  bool done() const { return peek().kind == Token::end; }
  Token take() { return t_[std::min(at_++, t_.size() - 1)]; }
  void expect(const char* s) {
    if (!is_sym(s)) fail(std::string("expected \"") + s + "\"");
    ++at_;
  }
  std::string ident(const char* what) {
    if (peek().kind != Token::ident) fail(std::string("expected ") + what);
    return take().text;
  }
  [[noreturn]] void fail(const std::string& what) const { throw SyntaxError{peek().column, what}; }
  void expect_end() {
    if (!done()) fail("unexpected text after the statement");
  }

  Expr expression() { return binary(0); }

 private:
  // Precedence, lowest first: or, and, comparisons, + -, * / %.
  static int precedence(const Token& t, Op& op) {
    if (t.kind == Token::ident) {
      if (t.text == "or") return op = Op::or_, 1;
      if (t.text == "and") return op = Op::and_, 2;
      return 0;
    }
    if (t.kind != Token::sym) return 0;
    static const std::pair<const char*, Op> cmp[] = {{"==", Op::eq}, {"!=", Op::ne},
                                                     {"<", Op::lt},  {"<=", Op::le},
                                                     {">", Op::gt},  {">=", Op::ge}};
    for (const auto& [s, o] : cmp)
      if (t.text == s) return op = o, 3;
    if (t.text == "+") return op = Op::add, 4;
    if (t.text == "-") return op = Op::sub, 4;
    if (t.text == "*") return op = Op::mul, 5;
    if (t.text == "/") return op = Op::div, 5;
    if (t.text == "%") return op = Op::mod, 5;
    return 0;
  }
  Expr binary(int min_prec) {
    Expr left = unary();
    for (;;) {
      Op op{};
      const int p = precedence(peek(), op);
      if (p == 0 || p <= min_prec) return left;
      const Token t = take();
      Expr e = node(op, t.column);
      e.kids.push_back(std::move(left));
      e.kids.push_back(binary(p));
      left = std::move(e);
    }
  }
  Expr node(Op op, int column) const {
    Expr e;
    e.op = op;
    e.line = line_;
    e.column = column;
    return e;
  }
  Expr unary() {
    if (is_sym("-")) {
      Expr e = node(Op::neg, take().column);
      e.kids.push_back(unary());
      return e;
    }
    if (is_sym("+")) {
      take();
      return unary();
    }
    if (is_word("not")) {
      Expr e = node(Op::not_, take().column);
      e.kids.push_back(unary());
      return e;
    }
    return postfix(primary());
  }
  Expr postfix(Expr e) {
    while (is_sym("[")) {
      Expr ix = node(Op::index, take().column);
      ix.kids.push_back(std::move(e));
      ix.kids.push_back(expression());
      expect("]");
      e = std::move(ix);
    }
    return e;
  }
  std::vector<Expr> items(const char* close) {
    std::vector<Expr> out;
    if (is_sym(close)) {
      take();
      return out;
    }
    for (;;) {
      out.push_back(expression());
      if (is_sym(close)) {
        take();
        return out;
      }
      if (!is_sym(",")) fail(std::string("expected \",\" or \"") + close + "\"");
      take();
    }
  }
  Expr primary() {
    const Token& t = peek();
    if (t.kind == Token::num) {
      Expr e = node(Op::num, t.column);
      e.num = take().x;
      return e;
    }
    if (t.kind == Token::str) {
      Expr e = node(Op::str, t.column);
      e.text = take().text;
      return e;
    }
    if (is_sym("(")) {
      take();
      Expr e = expression();
      expect(")");
      return e;
    }
    if (is_sym("[")) {
      Expr e = node(Op::list, take().column);
      e.kids = items("]");
      return e;
    }
    if (t.kind != Token::ident) fail("expected a value");
    const Token name = take();
    if (name.text == "True" || name.text == "False") {
      Expr e = node(Op::boolean, name.column);
      e.num = name.text == "True";
      return e;
    }
    if (name.text == "run" && peek().kind == Token::ident && is_sym("(", 1)) {
      Expr e = node(Op::run_thread, name.column);
      e.text = take().text;
      take();
      expect(")");
      return e;
    }
    if (name.text == "p" && is_sym("[")) {
      take();
      Expr e = node(Op::pose, name.column);
      e.kids = items("]");
      if (e.kids.size() != 6) throw SyntaxError{name.column, "a pose is p[x, y, z, rx, ry, rz]"};
      return e;
    }
    if (is_sym("(")) {
      take();
      Expr e = node(Op::call, name.column);
      e.text = name.text;
      if (is_sym(")")) {
        take();
        return e;
      }
      for (;;) {
        std::string key;
        if (peek().kind == Token::ident && is_sym("=", 1)) {
          key = take().text;
          take();
        } else if (!e.arg_names.empty() && !e.arg_names.back().empty()) {
          fail("a positional argument after a named one");
        }
        e.kids.push_back(expression());
        e.arg_names.push_back(key);
        if (is_sym(")")) {
          take();
          return e;
        }
        if (!is_sym(",")) fail("expected \",\" or \")\"");
        take();
      }
    }
    Expr e = node(Op::var, name.column);
    e.text = name.text;
    return e;
  }

  std::vector<Token> t_;
  int line_;
  std::size_t at_ = 0;
};

bool is_keyword(const std::string& s) {
  static const char* k[] = {"def",   "end",    "while", "if",       "elif", "else", "return",
                            "local", "global", "break", "continue", "halt", "and",  "or",
                            "not",   "True",   "False", "thread",   "run",  "join", "sec"};
  for (const char* w : k)
    if (s == w) return true;
  return false;
}

struct OpenBlock {
  Stmt* stmt;  ///< the while/if/def it belongs to (nullptr: the program)
  Block* into;
  int line;
};

// Parses the program's lines into its body; throws CompileError.
void parse_body(const std::vector<std::string>& lines, std::size_t first, std::size_t last,
                Block& body) {
  std::vector<OpenBlock> stack{{nullptr, &body, 0}};
  for (std::size_t i = first; i < last; ++i) {
    const int ln = static_cast<int>(i) + 1;
    const std::string& l = lines[i];
    const std::size_t indent = l.find_first_not_of(" \t");
    if (indent == std::string::npos || l[indent] == '#') continue;
    if (indent == 0) throw CompileError{ln, 1, "every line inside the program must be indented"};
    std::vector<Token> tokens;
    try {
      tokens = lex(l);
    } catch (const SyntaxError& e) {
      throw CompileError{ln, e.column, e.message};
    }
    LineParser p(std::move(tokens), ln);
    try {
      Stmt st;
      st.line = ln;
      const Token head = p.peek();
      const std::string word = head.kind == Token::ident ? head.text : "";
      Block& into = *stack.back().into;
      if (word == "end") {
        p.take();
        p.expect_end();
        if (stack.size() == 1) throw SyntaxError{head.column, "an \"end\" with no block to close"};
        stack.pop_back();
        continue;
      }
      if (word == "elif" || word == "else") {
        p.take();
        Stmt* owner = stack.back().stmt;
        if (!owner || owner->kind != Stmt::if_ || owner->blocks.size() != owner->conds.size())
          throw SyntaxError{head.column, "\"" + word + "\" without an \"if\""};
        if (word == "elif") owner->conds.push_back(p.expression());
        p.expect(":");
        p.expect_end();
        owner->blocks.emplace_back();
        stack.back().into = &owner->blocks.back();
        continue;
      }
      if (word == "while" || word == "if") {
        p.take();
        st.kind = word == "while" ? Stmt::while_ : Stmt::if_;
        st.conds.push_back(p.expression());
        p.expect(":");
        p.expect_end();
        st.blocks.emplace_back();
      } else if (word == "def") {
        p.take();
        if (stack.size() > 1)
          throw SyntaxError{head.column, "functions are defined at the program's top level"};
        st.kind = Stmt::def;
        st.name = p.ident("a function name");
        if (is_keyword(st.name)) throw SyntaxError{head.column, "\"" + st.name + "\" is a keyword"};
        p.expect("(");
        if (!p.is_sym(")")) {
          for (;;) {
            st.params.push_back(p.ident("a parameter name"));
            if (p.is_sym(")")) break;
            p.expect(",");
          }
        }
        p.expect(")");
        p.expect(":");
        p.expect_end();
        st.blocks.emplace_back();
      } else if (word == "thread") {
        p.take();
        if (stack.size() > 1)
          throw SyntaxError{head.column, "threads are defined at the program's top level"};
        st.kind = Stmt::thread;
        st.name = p.ident("a thread name");
        p.expect("(");
        p.expect(")");
        p.expect(":");
        p.expect_end();
        st.blocks.emplace_back();
      } else if (word == "join" || word == "kill") {
        p.take();
        st.kind = word == "join" ? Stmt::join : Stmt::kill;
        st.value = p.expression();
        p.expect_end();
      } else if (word == "sec") {
        throw SyntaxError{head.column, "a secondary program cannot be nested"};
      } else if (word == "return") {
        p.take();
        st.kind = Stmt::return_;
        if (!p.done())
          st.value = p.expression();
        else
          st.value.op = Op::boolean, st.value.text = "<none>";
        p.expect_end();
      } else if (word == "break" || word == "continue" || word == "halt") {
        p.take();
        st.kind = word == "break"      ? Stmt::break_
                  : word == "continue" ? Stmt::continue_
                                       : Stmt::halt;
        p.expect_end();
      } else if (word == "local" || word == "global" ||
                 (head.kind == Token::ident && !is_keyword(word) &&
                  (p.is_sym("=", 1) || p.is_sym("[", 1)))) {
        st.scope = word == "local" ? 1 : word == "global" ? 2 : 0;
        if (st.scope) p.take();
        st.name = p.ident("a variable name");
        if (is_keyword(st.name)) throw SyntaxError{head.column, "\"" + st.name + "\" is a keyword"};
        if (p.is_sym("[") && st.scope == 0) {
          // name[index] = value, or an expression statement that starts with an index.
          LineParser probe = p;
          probe.take();
          probe.expression();
          probe.expect("]");
          if (!probe.is_sym("=")) throw SyntaxError{head.column, "expected an assignment"};
          p.take();
          st.kind = Stmt::index_assign;
          st.index = p.expression();
          p.expect("]");
        } else {
          st.kind = Stmt::assign;
        }
        p.expect("=");
        st.value = p.expression();
        p.expect_end();
      } else {
        st.kind = Stmt::expr;
        st.value = p.expression();
        if (st.value.op != Op::call)
          throw SyntaxError{head.column, "a statement must be a call or an assignment"};
        p.expect_end();
      }
      into.push_back(std::move(st));
      Stmt& placed = into.back();
      if (placed.kind == Stmt::while_ || placed.kind == Stmt::if_ || placed.kind == Stmt::def ||
          placed.kind == Stmt::thread)
        stack.push_back({&placed, &placed.blocks.back(), ln});
    } catch (const SyntaxError& e) {
      throw CompileError{ln, e.column, e.message};
    }
  }
  if (stack.size() > 1) throw CompileError{stack.back().line, 1, "this block has no \"end\""};
}

// Every call names a function the controller knows (its own or the program's), with arguments
// it takes; every function is defined once.
void check_calls(const Expr& e, const detail::Compiled& c, std::size_t& motion) {
  for (const Expr& k : e.kids) check_calls(k, c, motion);
  if (e.op == Op::run_thread && !c.threads.count(e.text))
    throw CompileError{e.line, e.column, "no thread named " + e.text + " in the program"};
  if (e.op != Op::call) return;
  if (auto it = c.defs.find(e.text); it != c.defs.end()) {
    if (e.kids.size() != it->second->params.size())
      throw CompileError{e.line, e.column,
                         e.text + " takes " + std::to_string(it->second->params.size()) +
                             " arguments, not " + std::to_string(e.kids.size())};
    for (const std::string& n : e.arg_names)
      if (!n.empty())
        throw CompileError{e.line, e.column,
                           e.text + ": named arguments are for built-in functions"};
    return;
  }
  const auto& fs = functions();
  const auto f = fs.find(e.text);
  if (f == fs.end()) {
    std::string known;
    for (const auto& [name, sig] : fs)
      if (sig.robot) known += (known.empty() ? "" : ", ") + name;
    throw CompileError{e.line, e.column,
                       "the simulator does not understand \"" + e.text +
                           "\" (it runs the program's own functions, the math functions and " +
                           known + ")"};
  }
  const auto& params = f->second.params;
  std::size_t positional = 0;
  std::vector<bool> given(params.size(), false);
  for (const std::string& n : e.arg_names) {
    if (n.empty()) {
      if (positional >= params.size())
        throw CompileError{e.line, e.column, e.text + ": too many arguments"};
      given[positional++] = true;
      continue;
    }
    std::size_t k = 0;
    while (k < params.size() && n != params[k].name) ++k;
    if (k == params.size())
      throw CompileError{e.line, e.column, e.text + ": unknown argument " + n};
    if (given[k]) throw CompileError{e.line, e.column, e.text + ": " + n + " given twice"};
    given[k] = true;
  }
  for (std::size_t k = 0; k < params.size(); ++k)
    if (params[k].required && !given[k])
      throw CompileError{e.line, e.column,
                         e.text + ": the argument " + params[k].name + " is missing"};
  if (f->second.motion) ++motion;
}

void check_block(const Block& b, const detail::Compiled& c, std::size_t& motion) {
  for (const Stmt& s : b) {
    check_calls(s.value, c, motion);
    check_calls(s.index, c, motion);
    for (const Expr& e : s.conds) check_calls(e, c, motion);
    for (const Block& inner : s.blocks) check_block(inner, c, motion);
  }
}

// --- running ----------------------------------------------------------------------------------

struct Return {
  Value value;
};
struct Halt {};

class Interpreter {
 public:
  Interpreter(const detail::Compiled& code, Host& host, detail::Globals& globals)
      : c_(code), host_(host), globals_(globals.values) {}

  void run_body() {
    try {
      Value ignored;
      exec(c_.body, ignored);
    } catch (const Halt&) {
    }
  }
  /// A thread's body runs like a function's (its own locals), to its end.
  void run_thread(const Stmt& thread) {
    frames_.emplace_back();
    try {
      Value ignored;
      exec(thread.blocks[0], ignored);
    } catch (const Halt&) {
    } catch (const Return&) {
    }
    frames_.pop_back();
  }

 private:
  enum class Flow { normal, brk, cont };

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw RuntimeError(line, what);
  }

  Value* find(const std::string& name) {
    if (!frames_.empty()) {
      if (auto it = frames_.back().find(name); it != frames_.back().end()) return &it->second;
    }
    if (auto it = globals_.find(name); it != globals_.end()) return &it->second;
    return nullptr;
  }

  void assign(const Stmt& s, Value v) {
    if (s.scope == 2 || frames_.empty()) {
      globals_[s.name] = std::move(v);
    } else if (s.scope == 1) {
      frames_.back()[s.name] = std::move(v);
    } else if (auto it = frames_.back().find(s.name); it != frames_.back().end()) {
      it->second = std::move(v);
    } else if (auto g = globals_.find(s.name); g != globals_.end()) {
      g->second = std::move(v);
    } else {
      frames_.back()[s.name] = std::move(v);
    }
  }

  static bool truth(const Value& v, int line) {
    if (v.kind == Value::Kind::boolean || v.kind == Value::Kind::number) return v.x != 0;
    throw RuntimeError(line, "a condition must be True or False");
  }

  std::size_t index_of(const Value& ix, std::size_t size, int line) const {
    if (ix.kind != Value::Kind::number || ix.x != std::floor(ix.x))
      fail(line, "an index must be a whole number");
    if (ix.x < 0 || ix.x >= static_cast<double>(size))
      fail(line, "index " + std::to_string(static_cast<long long>(ix.x)) +
                     " is out of range (the list has " + std::to_string(size) + " items)");
    return static_cast<std::size_t>(ix.x);
  }

  Flow exec(const Block& b, Value& ret_unused) {
    for (const Stmt& s : b) {
      host_.at_line(s.line);
      switch (s.kind) {
        case Stmt::expr:
          eval(s.value);
          break;
        case Stmt::assign:
          assign(s, eval(s.value));
          break;
        case Stmt::index_assign: {
          Value* target = find(s.name);
          if (!target) fail(s.line, "the variable " + s.name + " is not set");
          if (target->kind != Value::Kind::list && target->kind != Value::Kind::pose)
            fail(s.line, s.name + " is not a list");
          const Value ix = eval(s.index);
          Value v = eval(s.value);
          target = find(s.name);  // (evaluating may have assigned it)
          target->items[index_of(ix, target->items.size(), s.line)] = std::move(v);
          break;
        }
        case Stmt::while_:
          while (truth(eval(s.conds[0]), s.line)) {
            const Flow f = exec(s.blocks[0], ret_unused);
            if (f == Flow::brk) break;
          }
          break;
        case Stmt::if_: {
          std::size_t k = 0;
          while (k < s.conds.size() && !truth(eval(s.conds[k]), s.line)) ++k;
          if (k < s.blocks.size()) {
            const Flow f = exec(s.blocks[k], ret_unused);
            if (f != Flow::normal) return f;
          }
          break;
        }
        case Stmt::def:
        case Stmt::thread:
          break;  // defined at compile time
        case Stmt::join:
        case Stmt::kill: {
          const Value h = eval(s.value);
          if (h.kind != Value::Kind::number) fail(s.line, "join and kill take a thread's handle");
          if (s.kind == Stmt::join)
            host_.join_thread(h.x, s.line);
          else
            host_.kill_thread(h.x, s.line);
          break;
        }
        case Stmt::return_:
          if (frames_.empty()) throw Halt{};
          throw Return{s.value.text == "<none>" ? Value{} : eval(s.value)};
        case Stmt::break_:
          return Flow::brk;
        case Stmt::continue_:
          return Flow::cont;
        case Stmt::halt:
          throw Halt{};
      }
    }
    return Flow::normal;
  }

  Value arithmetic(Op op, const Value& a, const Value& b, int line) const {
    using K = Value::Kind;
    auto elementwise = [&](const Value& x, const Value& y) {
      Value r;
      r.kind = x.kind == K::number ? y.kind : x.kind;
      const std::size_t n = x.kind == K::number ? y.items.size() : x.items.size();
      if (x.kind != K::number && y.kind != K::number && x.items.size() != y.items.size())
        fail(line, "lists of different lengths (" + std::to_string(x.items.size()) + " and " +
                       std::to_string(y.items.size()) + ")");
      for (std::size_t i = 0; i < n; ++i)
        r.items.push_back(arithmetic(op, x.kind == K::number ? x : x.items[i],
                                     y.kind == K::number ? y : y.items[i], line));
      return r;
    };
    const bool la = a.kind == K::list || a.kind == K::pose,
               lb = b.kind == K::list || b.kind == K::pose;
    if (la || lb) {
      if ((la && lb) || ((la ? b : a).kind == K::number && op != Op::mod)) return elementwise(a, b);
      fail(line, "this arithmetic does not apply to a list");
    }
    if (a.kind != K::number || b.kind != K::number) fail(line, "arithmetic needs numbers");
    switch (op) {
      case Op::add:
        return Value::number(a.x + b.x);
      case Op::sub:
        return Value::number(a.x - b.x);
      case Op::mul:
        return Value::number(a.x * b.x);
      case Op::div:
        if (b.x == 0) fail(line, "division by zero");
        return Value::number(a.x / b.x);
      default:
        if (b.x == 0) fail(line, "modulo by zero");
        return Value::number(std::fmod(a.x, b.x));
    }
  }

  Value eval(const Expr& e) {
    using K = Value::Kind;
    switch (e.op) {
      case Op::num:
        return Value::number(e.num);
      case Op::str:
        return Value::string(e.text);
      case Op::boolean:
        return Value::boolean(e.num != 0);
      case Op::var: {
        const Value* v = find(e.text);
        if (!v) fail(e.line, "the variable " + e.text + " is not set");
        return *v;
      }
      case Op::list:
      case Op::pose: {
        Value r;
        r.kind = e.op == Op::list ? K::list : K::pose;
        for (const Expr& k : e.kids) r.items.push_back(eval(k));
        if (e.op == Op::pose)
          for (const Value& x : r.items)
            if (x.kind != K::number) fail(e.line, "a pose's items must be numbers");
        return r;
      }
      case Op::index: {
        Value base = eval(e.kids[0]);
        if (base.kind != K::list && base.kind != K::pose)
          fail(e.line, "only a list or a pose has items");
        const Value ix = eval(e.kids[1]);
        return std::move(base.items[index_of(ix, base.items.size(), e.line)]);
      }
      case Op::neg: {
        const Value v = eval(e.kids[0]);
        return arithmetic(Op::mul, Value::number(-1), v, e.line);
      }
      case Op::not_:
        return Value::boolean(!truth(eval(e.kids[0]), e.line));
      case Op::and_:
        return Value::boolean(truth(eval(e.kids[0]), e.line) && truth(eval(e.kids[1]), e.line));
      case Op::or_:
        return Value::boolean(truth(eval(e.kids[0]), e.line) || truth(eval(e.kids[1]), e.line));
      case Op::eq:
      case Op::ne:
      case Op::lt:
      case Op::le:
      case Op::gt:
      case Op::ge: {
        const Value a = eval(e.kids[0]), b = eval(e.kids[1]);
        if (a.kind == K::string && b.kind == K::string && (e.op == Op::eq || e.op == Op::ne))
          return Value::boolean((a.s == b.s) == (e.op == Op::eq));
        if ((a.kind != K::number && a.kind != K::boolean) ||
            (b.kind != K::number && b.kind != K::boolean))
          fail(e.line, "only numbers (and strings, for == and !=) compare");
        bool r = false;
        switch (e.op) {
          case Op::eq:
            r = a.x == b.x;
            break;
          case Op::ne:
            r = a.x != b.x;
            break;
          case Op::lt:
            r = a.x < b.x;
            break;
          case Op::le:
            r = a.x <= b.x;
            break;
          case Op::gt:
            r = a.x > b.x;
            break;
          default:
            r = a.x >= b.x;
            break;
        }
        return Value::boolean(r);
      }
      case Op::add:
      case Op::sub:
      case Op::mul:
      case Op::div:
      case Op::mod: {
        const Value a = eval(e.kids[0]), b = eval(e.kids[1]);
        return arithmetic(e.op, a, b, e.line);
      }
      case Op::call:
        return call(e);
      case Op::run_thread:
        return Value::number(host_.start_thread(e.text, e.line));
    }
    return {};
  }

  Value call(const Expr& e) {
    if (auto it = c_.defs.find(e.text); it != c_.defs.end()) {
      const Stmt& def = *it->second;
      std::unordered_map<std::string, Value> frame;
      for (std::size_t k = 0; k < def.params.size(); ++k) frame[def.params[k]] = eval(e.kids[k]);
      if (frames_.size() >= 64) fail(e.line, "functions call each other more than 64 deep");
      frames_.push_back(std::move(frame));
      Value result;
      try {
        Value unused;
        exec(def.blocks[0], unused);
      } catch (Return& r) {
        result = std::move(r.value);
      } catch (...) {
        frames_.pop_back();
        throw;
      }
      frames_.pop_back();
      return result;
    }
    const Signature& sig = functions().find(e.text)->second;
    std::vector<Value> args(sig.params.size());
    std::vector<bool> given(sig.params.size(), false);
    std::size_t positional = 0;
    for (std::size_t k = 0; k < e.kids.size(); ++k) {
      std::size_t slot = positional;
      if (e.arg_names[k].empty()) {
        ++positional;
      } else {
        slot = 0;
        while (sig.params[slot].name != e.arg_names[k]) ++slot;
      }
      args[slot] = eval(e.kids[k]);
      given[slot] = true;
    }
    for (std::size_t k = 0; k < args.size(); ++k)
      if (!given[k]) args[k] = sig.params[k].fallback;
    if (sig.robot) return host_.call(e.text, args, e.line);
    return math(e.text, args, e.line);
  }

  Value math(const std::string& f, const std::vector<Value>& a, int line) const {
    using K = Value::Kind;
    if (f == "to_str") {
      if (a[0].kind == K::string) return a[0];
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", a[0].x);
      return Value::string(buf);
    }
    if (f == "str_cat") {
      auto text = [&](const Value& v) {
        return v.kind == K::string ? v.s : math("to_str", {v}, line).s;
      };
      return Value::string(text(a[0]) + text(a[1]));
    }
    if (f == "length" || f == "get_list_length") {
      if (a[0].kind == K::string) return Value::number(static_cast<double>(a[0].s.size()));
      if (a[0].kind != K::list && a[0].kind != K::pose) fail(line, f + " takes a list");
      return Value::number(static_cast<double>(a[0].items.size()));
    }
    if (f == "to_num") {
      if (a[0].kind != K::string) fail(line, "to_num takes a string");
      try {
        return Value::number(std::stod(a[0].s));
      } catch (...) {
        fail(line, "to_num: \"" + a[0].s + "\" is not a number");
      }
    }
    if (f == "norm") {
      if (a[0].kind == K::number) return Value::number(std::abs(a[0].x));
      double s = 0;
      for (const Value& v : a[0].items) {
        if (v.kind != K::number) fail(line, "norm takes numbers");
        s += v.x * v.x;
      }
      return Value::number(std::sqrt(s));
    }
    for (const Value& v : a)
      if (v.kind != K::number) fail(line, f + " takes numbers");
    const double x = a[0].x;
    if (f == "sqrt") {
      if (x < 0) fail(line, "sqrt of a negative number");
      return Value::number(std::sqrt(x));
    }
    if (f == "sin") return Value::number(std::sin(x));
    if (f == "cos") return Value::number(std::cos(x));
    if (f == "tan") return Value::number(std::tan(x));
    if (f == "asin" || f == "acos") {
      if (x < -1 || x > 1) fail(line, f + " of a number outside [-1, 1]");
      return Value::number(f == "asin" ? std::asin(x) : std::acos(x));
    }
    if (f == "atan") return Value::number(std::atan(x));
    if (f == "atan2") return Value::number(std::atan2(x, a[1].x));
    if (f == "fabs") return Value::number(std::abs(x));
    if (f == "floor") return Value::number(std::floor(x));
    if (f == "ceil") return Value::number(std::ceil(x));
    if (f == "d2r") return Value::number(x * M_PI / 180);
    if (f == "r2d") return Value::number(x * 180 / M_PI);
    // pow
    const double r = std::pow(x, a[1].x);
    if (!std::isfinite(r)) fail(line, "pow: the result is not a number");
    return Value::number(r);
  }

  const detail::Compiled& c_;
  Host& host_;
  std::unordered_map<std::string, Value>& globals_;
  std::vector<std::unordered_map<std::string, Value>> frames_;
};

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
  out.lines = lines.size() - (lines.back().empty() ? 1 : 0);
  // The program: "def name():" in the first column, the last "end" in the first column.
  std::size_t head = 0;
  while (head < lines.size()) {
    const std::size_t f = lines[head].find_first_not_of(" \t");
    if (f != std::string::npos && lines[head][f] != '#') break;
    ++head;
  }
  if (head == lines.size()) {
    e = {1, 1, "no program: expected \"def name():\""};
    return false;
  }
  const std::string& h = lines[head];
  if (h.rfind("def ", 0) != 0 && h.rfind("sec ", 0) != 0) {
    e = {static_cast<int>(head) + 1, 1,
         "a program must start with \"def name():\" in the first column"};
    return false;
  }
  const std::size_t paren = h.find("():");
  if (paren == std::string::npos || paren <= 4) {
    e = {static_cast<int>(head) + 1, 5, "expected \"def name():\""};
    return false;
  }
  out.name = h.substr(4, paren - 4);
  std::size_t tail = lines.size();
  for (std::size_t i = lines.size(); i-- > head + 1;) {
    const std::size_t f = lines[i].find_first_not_of(" \t");
    if (f == std::string::npos || lines[i][f] == '#') continue;
    if (lines[i] == "end" || lines[i].rfind("end ", 0) == 0 || lines[i].rfind("end#", 0) == 0)
      tail = i;
    break;
  }
  if (tail == lines.size()) {
    // Where is the first column's "end", if any, before the last line?
    for (std::size_t i = head + 1; i < lines.size(); ++i)
      if (lines[i] == "end") {
        e = {static_cast<int>(i) + 2, 1, "text after the program's end"};
        return false;
      }
    e = {static_cast<int>(lines.size()), 1, "the program has no \"end\" in the first column"};
    return false;
  }
  auto code = std::make_shared<detail::Compiled>();
  try {
    parse_body(lines, head + 1, tail, code->body);
    for (const Stmt& s : code->body) {
      if (s.kind == Stmt::thread) {
        if (code->threads.count(s.name))
          throw CompileError{s.line, 1, "the thread " + s.name + " is defined twice"};
        code->threads[s.name] = &s;
      }
      if (s.kind != Stmt::def) continue;
      if (functions().count(s.name) || code->defs.count(s.name))
        throw CompileError{s.line, 1,
                           "the function " + s.name + " is defined twice (or is built in)"};
      code->defs[s.name] = &s;
    }
    check_block(code->body, *code, out.motion_commands);
  } catch (const CompileError& err) {
    e = err;
    out = {};
    return false;
  }
  out.statements = code->body.size();
  out.code = std::move(code);
  return true;
}

double Host::start_thread(std::string_view, int line) {
  throw RuntimeError(line, "this host runs no threads");
}
void Host::join_thread(double, int line) {
  throw RuntimeError(line, "this host runs no threads");
}
void Host::kill_thread(double, int line) {
  throw RuntimeError(line, "this host runs no threads");
}

Session::Session(const Program& program)
    : code_(program.code), globals_(std::make_unique<detail::Globals>()) {
  if (!code_) throw RuntimeError(0, "no program");
}
Session::~Session() = default;

void Session::run_main(Host& host) {
  Interpreter(*code_, host, *globals_).run_body();
}

void Session::run_thread(std::string_view name, Host& host) {
  const auto it = code_->threads.find(std::string(name));
  if (it == code_->threads.end()) throw RuntimeError(0, "no thread named " + std::string(name));
  Interpreter(*code_, host, *globals_).run_thread(*it->second);
}

void run(const Program& program, Host& host) {
  Session(program).run_main(host);
}

std::size_t count_motion_commands(std::string_view text) {
  std::size_t n = 0;
  for (std::size_t a = 0; a < text.size();) {
    const std::size_t b = std::min(text.find('\n', a), text.size());
    std::string_view line = text.substr(a, b - a);
    a = b + 1;
    // The code before a comment (a '#' outside a string).
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '"') quoted = !quoted;
      if (line[i] == '#' && !quoted) {
        line = line.substr(0, i);
        break;
      }
    }
    for (const char* name : kMotion) {
      const std::string_view w(name);
      for (std::size_t at = line.find(w); at != std::string_view::npos; at = line.find(w, at + 1)) {
        const bool start = at == 0 || !(std::isalnum(static_cast<unsigned char>(line[at - 1])) ||
                                        line[at - 1] == '_');
        std::size_t after = at + w.size();
        while (after < line.size() && line[after] == ' ') ++after;
        if (start && after < line.size() && line[after] == '(') ++n;
      }
    }
  }
  return n;
}

}  // namespace lightpaint::urscript
