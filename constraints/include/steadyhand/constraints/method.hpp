#pragma once
/// The five constraint methods of the paper's section III-B.
#include <array>
#include <optional>
#include <string_view>

namespace sh {

enum class Method : unsigned char { UC = 0, DFC3T = 1, DFC3R = 2, FC6 = 3, DFC6 = 4 };

inline constexpr std::array<Method, 5> kAllMethods = {Method::UC, Method::DFC3T, Method::DFC3R, Method::FC6,
                                                      Method::DFC6};

/// "UC", "DFC3T", "DFC3R", "FC6" or "DFC6".
std::string_view method_name(Method m) noexcept;

/// Parses a method name, case-insensitively; nullopt when it is none of the five.
std::optional<Method> parse_method(std::string_view name) noexcept;

/// Whether the method renders the translational (force) part.
bool method_translates(Method m) noexcept;
/// Whether the method renders the rotational (torque) part.
bool method_rotates(Method m) noexcept;
/// Whether the method redirects (θ > 0); FC6 is the frictional constraint with θ = 0.
bool method_redirects(Method m) noexcept;

/// "UC, DFC3T, DFC3R, FC6, DFC6": for help texts and error messages.
std::string_view method_list() noexcept;

}  // namespace sh
