#pragma once
// S-expressions as PDDL writes them: atoms and parenthesised lists, ';'
// comments to the end of the line. Atoms are case-folded to lower case (PDDL
// is case-insensitive); the source line of every node is kept for messages.
#include <string>
#include <string_view>
#include <vector>

namespace taws {

struct Sexpr {
  bool is_list = false;
  std::string atom;          // when !is_list
  std::vector<Sexpr> items;  // when is_list
  std::size_t line = 0;

  bool is_atom(std::string_view a) const { return !is_list && atom == a; }
  // The list's first atom ("" when empty or not an atom).
  const std::string& head() const;
};

// Parses every top-level expression; throws Error("NAME: line L: ...") on
// unbalanced parentheses or stray characters. Nesting deeper than 256 is refused.
std::vector<Sexpr> parse_sexprs(std::string_view text, const std::string& name);

std::string to_string(const Sexpr& e);

// Reader helpers for messages "NAME: line L: WHAT".
[[noreturn]] void sexpr_error(const std::string& name, const Sexpr& at, const std::string& what);
// The atom of `e`; a list is refused as not being `what`.
const std::string& sexpr_atom(const Sexpr& e, const std::string& name, const std::string& what);

}  // namespace taws
