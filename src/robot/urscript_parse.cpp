#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <unordered_map>
#include <utility>

#include "lightpaint/robot/urscript_program.hpp"
#include "urscript_syntax.hpp"

// Compiling a program: lexing and parsing it a line at a time, checking every call.
namespace lightpaint::urscript {

namespace syntax {
namespace {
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

}  // namespace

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

}  // namespace syntax

namespace {
using namespace syntax;

constexpr const char* kMotion[] = {"movej",  "movel",  "movep",  "movec",
                                   "servoj", "speedj", "speedl", "servol"};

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
