#pragma once
/// The five constraint methods of the paper's section III-B, and DFC6C (beyond the paper: DFC6 with
/// redirection between translation and rotation, docs/coupled-dfc.md).
#include <array>
#include <optional>
#include <string_view>

namespace sh {

enum class Method : unsigned char { UC = 0, DFC3T = 1, DFC3R = 2, FC6 = 3, DFC6 = 4, DFC6C = 5 };

inline constexpr std::array<Method, 5> kAllMethods = {Method::UC, Method::DFC3T, Method::DFC3R, Method::FC6,
                                                      Method::DFC6};
/// The paper's five, then DFC6C: every method there is. DFC6C is opt-in: defaults use kAllMethods.
inline constexpr std::array<Method, 6> kEveryMethod = {Method::UC,  Method::DFC3T, Method::DFC3R,
                                                       Method::FC6, Method::DFC6,  Method::DFC6C};

/// "UC", "DFC3T", "DFC3R", "FC6", "DFC6" or "DFC6C".
std::string_view method_name(Method m) noexcept;

/// Parses a method name, case-insensitively; nullopt when it is none of the six.
std::optional<Method> parse_method(std::string_view name) noexcept;

/// Whether the method renders the translational (force) part.
bool method_translates(Method m) noexcept;
/// Whether the method renders the rotational (torque) part.
bool method_rotates(Method m) noexcept;
/// Whether the method redirects (θ > 0); FC6 is the frictional constraint with θ = 0.
bool method_redirects(Method m) noexcept;
/// Whether the method couples translation and rotation (DFC6C).
bool method_couples(Method m) noexcept;

/// "UC, DFC3T, DFC3R, FC6, DFC6, DFC6C": for help texts and error messages.
std::string_view method_list() noexcept;

}  // namespace sh
