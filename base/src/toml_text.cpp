#include "steadyhand/base/toml_text.hpp"

#include "steadyhand/base/errors.hpp"

namespace sh {

std::size_t toml_non_ascii_line(std::string_view t) noexcept {
  enum class In { Code, Comment, Basic, Literal, MultiBasic, MultiLiteral };
  In in = In::Code;
  std::size_t line = 1;
  const auto at = [&](std::size_t i, std::string_view s) { return t.substr(i, s.size()) == s; };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\n') ++line;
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
        if (c == '\\' && i + 1 < t.size() && t[i + 1] != '\n')
          ++i;
        else if (c == '"' || c == '\n')
          in = In::Code;
        break;
      case In::Literal:
        if (c == '\'' || c == '\n') in = In::Code;
        break;
      case In::MultiBasic:
        if (c == '\\' && i + 1 < t.size()) {
          if (t[i + 1] == '\n') ++line;
          ++i;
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

std::string toml_error_text(std::string_view d) {
  std::string out;
  out.reserve(d.size());
  for (const char c : d) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace sh
