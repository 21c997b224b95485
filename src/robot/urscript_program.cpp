#include "lightpaint/robot/urscript_program.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <unordered_map>
#include <utility>

#include "urscript_syntax.hpp"

// Running a compiled program: the interpreter, its sessions and threads.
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
using namespace syntax;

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

}  // namespace lightpaint::urscript
