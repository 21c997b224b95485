#include "lightpaint/core/parse.hpp"

#include <cmath>
#include <exception>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& where, const std::string& form) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(',', start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (parts.size() != count)
    throw InputError(where + " must be " + std::to_string(count) + " numbers " + form + "; got '" +
                     text + "'");
  std::vector<double> v(count);
  for (std::size_t k = 0; k < count; ++k) {
    std::size_t used = 0;
    try {
      v[k] = std::stod(parts[k], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != parts[k].size() || !std::isfinite(v[k]))
      throw InputError(where + ": '" + parts[k] + "' is not a number");
  }
  return v;
}

}  // namespace lightpaint
