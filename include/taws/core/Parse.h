#pragma once
// Numbers read from text (option values, file fields, command-line lists):
// the whole string must be the number, and reals must be finite. nullopt
// otherwise, so that each caller words its own message.
#include <cstdint>
#include <optional>
#include <string_view>

namespace taws {

// A finite real in strtod's syntax ("1.5", "-2e3", " 4"), the whole text.
std::optional<double> parse_finite(std::string_view text);
// A decimal integer (an optional sign), the whole text, within int64's range.
std::optional<std::int64_t> parse_integer(std::string_view text);

}  // namespace taws
