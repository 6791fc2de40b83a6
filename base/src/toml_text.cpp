#include "steadyhand/base/toml_text.hpp"

#include "steadyhand/base/errors.hpp"

namespace sh {

namespace {

// The code points that send toml++ 3.3.0's is_non_ascii_horizontal_whitespace into
// __builtin_unreachable (its table's children 0, 11 and 63 less the three it knows). Its error
// paths test characters anywhere, inside strings too, so these are refused wherever they are.
bool unreadable(char32_t c) noexcept {
  return (c >= 0xA1 && c <= 0x499) || (c >= 0x2C5E && c <= 0x3057 && c != 0x3000) || (c >= 0xFB26 && c <= 0xFEFE);
}

// The code point of the two- or three-byte UTF-8 sequence at t[i] (0 for anything else).
char32_t code_point(std::string_view t, std::size_t i) noexcept {
  const auto b = [&](std::size_t k) { return static_cast<char32_t>(static_cast<unsigned char>(t[k])); };
  if ((b(i) & 0xE0) == 0xC0 && i + 1 < t.size()) return (b(i) & 0x1F) << 6 | (b(i + 1) & 0x3F);
  if ((b(i) & 0xF0) == 0xE0 && i + 2 < t.size())
    return (b(i) & 0x0F) << 12 | (b(i + 1) & 0x3F) << 6 | (b(i + 2) & 0x3F);
  return 0;
}

}  // namespace

std::size_t toml_non_ascii_line(std::string_view t) noexcept {
  enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral };
  In in = In::Code;
  std::size_t line = 1;
  const auto at = [&](std::size_t i, std::string_view s) { return t.substr(i, s.size()) == s; };
  const auto unreadable_at = [&](std::size_t i) {
    return static_cast<unsigned char>(t[i]) >= 0xC0 && unreadable(code_point(t, i));
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\n') ++line;
    if (unreadable_at(i)) return line;
    switch (in) {
      case In::Code:
        if (static_cast<unsigned char>(c) >= 0x80) return line;
        if (c == '#') in = In::Comment;
        if (at(i, "\"\"\""))
          in = In::MultiBasic, i += 2;
        else if (at(i, "'''"))
          in = In::MultiLiteral, i += 2;
        else if (c == '"')
          in = In::Basic;
        else if (c == '\'')
          in = In::Literal;
        break;
      case In::Comment:
        if (c == '\n') in = In::Code;
        break;
      case In::Basic:
        // An escape takes the next byte with it; a line end ends the (then invalid) string.
        if (c == '\\' && i + 1 < t.size() && t[i + 1] != '\n') {
          // The escaped character is still read by toml++ (a `\` before whitespace is tested).
          if (unreadable_at(++i)) return line;
        } else if (c == '"' || c == '\n')
          in = In::Code;
        break;
      case In::Literal:
        if (c == '\'' || c == '\n') in = In::Code;
        break;
      case In::MultiBasic:
        if (c == '\\' && i + 1 < t.size()) {
          if (t[i + 1] == '\n') ++line;
          if (unreadable_at(++i)) return line;
        } else if (at(i, "\"\"\"")) {
          in = In::Code, i += 2;
        }
        break;
      case In::MultiLiteral:
        if (at(i, "'''")) in = In::Code, i += 2;
        break;
    }
  }
  return 0;
}

void check_toml_text(std::string_view text, const std::string& name) {
  if (const std::size_t line = toml_non_ascii_line(text))
    throw InputError::at_line(name, line, "a non-ASCII character outside a string or a comment");
}

std::string toml_error_text(std::string_view d) { return one_line(d); }

}  // namespace sh
