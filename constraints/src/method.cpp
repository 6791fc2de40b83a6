#include "steadyhand/constraints/method.hpp"

#include <cctype>

namespace sh {

std::string_view method_name(Method m) noexcept {
  switch (m) {
    case Method::UC:
      return "UC";
    case Method::DFC3T:
      return "DFC3T";
    case Method::DFC3R:
      return "DFC3R";
    case Method::FC6:
      return "FC6";
    case Method::DFC6:
      return "DFC6";
    case Method::DFC6C:
      return "DFC6C";
  }
  return "?";
}

std::optional<Method> parse_method(std::string_view name) noexcept {
  for (Method m : kEveryMethod) {
    const std::string_view n = method_name(m);
    if (n.size() != name.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < n.size(); ++i) same = same && std::toupper(static_cast<unsigned char>(name[i])) == n[i];
    if (same) return m;
  }
  return std::nullopt;
}

bool method_translates(Method m) noexcept {
  return m == Method::DFC3T || m == Method::FC6 || m == Method::DFC6 || m == Method::DFC6C;
}
bool method_rotates(Method m) noexcept {
  return m == Method::DFC3R || m == Method::FC6 || m == Method::DFC6 || m == Method::DFC6C;
}
bool method_redirects(Method m) noexcept {
  return m == Method::DFC3T || m == Method::DFC3R || m == Method::DFC6 || m == Method::DFC6C;
}
bool method_couples(Method m) noexcept { return m == Method::DFC6C; }

std::string_view method_list() noexcept { return "UC, DFC3T, DFC3R, FC6, DFC6, DFC6C"; }

}  // namespace sh
