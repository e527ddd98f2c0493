#pragma once
// Enums that select behaviour, named once: a table of (value, text) pairs
// gives to_string, parsing and the "a, b or c" list that messages quote.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace taws {

template <class E>
struct EnumName {
  E value;
  const char* text;
};

template <class E>
const char* enum_text(std::span<const EnumName<E>> names, E value) {
  for (const auto& n : names)
    if (n.value == value) return n.text;
  return "?";
}

template <class E>
std::optional<E> enum_parse(std::span<const EnumName<E>> names, std::string_view text) {
  for (const auto& n : names)
    if (text == n.text) return n.value;
  return std::nullopt;
}

// "a, b, c" (the separator between every pair).
template <class E>
std::string enum_list(std::span<const EnumName<E>> names, std::string_view separator = ", ") {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += separator;
    out += n.text;
  }
  return out;
}

}  // namespace taws
