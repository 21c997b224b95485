#pragma once
// The syntax tree of a compiled URScript program and the functions a program may call: what
// urscript_parse.cpp builds and urscript_program.cpp runs (private to the robot layer).
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "lightpaint/robot/urscript_program.hpp"

namespace lightpaint::urscript {
namespace syntax {

/// A parameter: its name and, when it may be left out, its default (Kind::none: the host's).
struct Param {
  const char* name;
  bool required;
  Value fallback;
};

struct Signature {
  std::vector<Param> params;
  bool motion = false;  ///< counted as a motion command
  bool robot = true;    ///< the host's; else the interpreter's own (math, strings)
};

/// Every function a program may call by name (robot functions are the host's), with its
/// parameters in order.
const std::map<std::string, Signature, std::less<>>& functions();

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

}  // namespace syntax

namespace detail {
struct Compiled {
  syntax::Block body;
  std::unordered_map<std::string, const syntax::Stmt*> defs, threads;
};
struct Globals {
  std::unordered_map<std::string, Value> values;
};
}  // namespace detail

}  // namespace lightpaint::urscript
