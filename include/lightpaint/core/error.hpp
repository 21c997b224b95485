#pragma once
// The one exception family of lightpaint (architecture: "Errors").
#include <stdexcept>
#include <string>

namespace lightpaint {

/// Base of every exception lightpaint throws. Its message tells a user what was wrong and what
/// to do about it.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a bad flag, an unreadable or malformed file, an impossible request. The command-line
/// program exits with status 2 for these, and 1 for any other Error.
class InputError : public Error {
 public:
  using Error::Error;
};

}  // namespace lightpaint
