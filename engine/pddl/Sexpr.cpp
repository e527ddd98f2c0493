#include "taws/pddl/Sexpr.h"

#include <cctype>

#include "taws/core/Error.h"

namespace taws {

namespace {
constexpr std::size_t kMaxDepth = 256;
const std::string kEmpty;

struct Parser {
  std::string_view text;
  const std::string& name;
  std::size_t pos = 0;
  std::size_t line = 1;

  [[noreturn]] void error(const std::string& what) const {
    fail(name, "", "line " + std::to_string(line) + ": " + what);
  }
  void skip() {
    while (pos < text.size()) {
      const char c = text[pos];
      if (c == ';') {
        while (pos < text.size() && text[pos] != '\n') ++pos;
      } else if (c == '\n') {
        ++line;
        ++pos;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos;
      } else {
        break;
      }
    }
  }
  Sexpr parse(std::size_t depth) {
    skip();
    if (pos >= text.size()) error("unexpected end of input");
    Sexpr e;
    e.line = line;
    const char c = text[pos];
    if (c == '(') {
      if (depth >= kMaxDepth) error("expressions nested too deeply");
      ++pos;
      e.is_list = true;
      while (true) {
        skip();
        if (pos >= text.size()) error("missing ')' for the list opened on line " + std::to_string(e.line));
        if (text[pos] == ')') {
          ++pos;
          break;
        }
        e.items.push_back(parse(depth + 1));
      }
      return e;
    }
    if (c == ')') error("unexpected ')'");
    const std::size_t start = pos;
    while (pos < text.size()) {
      const char d = text[pos];
      if (d == '(' || d == ')' || d == ';' || std::isspace(static_cast<unsigned char>(d))) break;
      if (static_cast<unsigned char>(d) < 0x20 || static_cast<unsigned char>(d) >= 0x7f) {
        error("unexpected character (code " + std::to_string(static_cast<unsigned char>(d)) + ")");
      }
      ++pos;
    }
    e.atom.reserve(pos - start);
    for (std::size_t i = start; i < pos; ++i)
      e.atom.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(text[i]))));
    return e;
  }
};
}  // namespace

const std::string& Sexpr::head() const {
  if (!is_list || items.empty() || items[0].is_list) return kEmpty;
  return items[0].atom;
}

std::vector<Sexpr> parse_sexprs(std::string_view text, const std::string& name) {
  Parser p{text, name};
  std::vector<Sexpr> out;
  while (true) {
    p.skip();
    if (p.pos >= text.size()) break;
    out.push_back(p.parse(0));
  }
  return out;
}

std::string to_string(const Sexpr& e) {
  if (!e.is_list) return e.atom;
  std::string s = "(";
  for (std::size_t i = 0; i < e.items.size(); ++i) {
    if (i) s += ' ';
    s += to_string(e.items[i]);
  }
  return s + ")";
}

void sexpr_error(const std::string& name, const Sexpr& at, const std::string& what) {
  fail(name, "", "line " + std::to_string(at.line) + ": " + what);
}

const std::string& sexpr_atom(const Sexpr& e, const std::string& name, const std::string& what) {
  if (e.is_list) sexpr_error(name, e, "expected " + what + ", got a list");
  return e.atom;
}

}  // namespace taws
