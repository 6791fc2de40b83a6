#include "steadyhand/base/errors.hpp"

namespace sh {

std::string one_line(std::string_view d) {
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

namespace {

// `s` without its template argument lists ("SpscSlots<T, 0>::checked" -> "SpscSlots::checked").
// "operator<" and the like keep their sign.
std::string without_template_arguments(std::string_view s) {
  std::string out;
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool op = out.size() >= 8 && out.compare(out.size() - 8, 8, "operator") == 0;
    if (depth == 0 && op && (c == '<' || c == '>')) {
      out += c;
    } else if (c == '<') {
      ++depth;
    } else if (c == '>' && depth > 0) {
      --depth;
    } else if (depth == 0) {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string function_name_of(std::string_view full) {
  std::string s(full);
  // GCC appends the template parameters ("[with T = int]"); Clang spells an unnamed namespace
  // with parentheses, which would be taken for the parameter list.
  if (const std::size_t w = s.find(" [with "); w != std::string::npos) s.erase(w);
  for (const std::string_view anon : {"(anonymous namespace)::", "{anonymous}::"})
    for (std::size_t a; (a = s.find(anon)) != std::string::npos;) s.erase(a, anon.size());
  // The name ends at the parameter list: the first '(' outside template arguments, after an
  // "operator()" whole.
  std::size_t open = std::string::npos;
  int angle = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<') ++angle;
    if (s[i] == '>' && angle > 0) --angle;
    if (s[i] == '(' && angle == 0) {
      if (i >= 8 && s.compare(i - 8, 8, "operator") == 0 && s.compare(i, 2, "()") == 0) {
        ++i;
        continue;
      }
      open = i;
      break;
    }
  }
  std::string name = s.substr(0, open);
  // The return type ends at the last space outside template arguments.
  angle = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '<') ++angle;
    if (name[i] == '>' && angle > 0) --angle;
    if (name[i] == ' ' && angle == 0 && name.compare(i > 8 ? i - 8 : 0, 8, "operator") != 0) start = i + 1;
  }
  // Clang writes "const T *sh::f": the pointer or reference of the return type is not the name's.
  while (start < name.size() && (name[start] == '*' || name[start] == '&')) ++start;
  name = without_template_arguments(std::string_view(name).substr(start));
  // Namespaces are lower case in this project, classes are not: keep from the first class on,
  // or the function alone.
  std::size_t keep = 0;
  for (std::size_t from = 0, sep; (sep = name.find("::", from)) != std::string::npos; from = sep + 2) {
    const char c = name[from];
    if (!(c >= 'a' && c <= 'z')) break;
    keep = sep + 2;
  }
  name.erase(0, keep);
  return name.empty() ? std::string(full) : name;
}

namespace detail {

void demand_failed(const std::string& message, const CheckSite& where) {
  throw ProgramError(function_name_of(where.function), message, where.file, where.line);
}

}  // namespace detail

}  // namespace sh
