#pragma once
// Errors: misuse and bad input are exceptions carrying one line that names the
// file, the field and what was expected. Expected outcomes (unsolvable, timeout)
// are values, never exceptions.
#include <stdexcept>
#include <string>
#include <string_view>

namespace taws {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "FILE: FIELD: MESSAGE" (parts left empty are dropped).
std::string format_location(std::string_view file, std::string_view field, std::string_view message);

[[noreturn]] void fail(std::string_view file, std::string_view field, std::string_view message);

}  // namespace taws
