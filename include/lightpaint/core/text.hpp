#pragma once
// Text for people: the library's reports (`*_text`) are made with this.
#include <string>

namespace lightpaint {

/// printf into a string.
std::string format_text(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace lightpaint
