#pragma once
// Numbers from text, for the command line and the CSV files lightpaint reads.
#include <cstddef>
#include <string>
#include <vector>

namespace lightpaint {

/// Exactly `count` comma-separated finite numbers; throws InputError naming `where` (a flag, or a
/// file and line), the count and `form` (what they are, e.g. "k1,k2,p1,p2,k3") otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& where, const std::string& form);

}  // namespace lightpaint
