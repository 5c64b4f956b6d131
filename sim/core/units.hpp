#pragma once
// English engineering units, as in TR-3098: ft, slug, lbf, s, deg R.
namespace icarus::units {

inline constexpr double g0_ft_s2 = 32.174;            // standard gravity (TR-3098, g)
inline constexpr double ft_per_s_per_kt = 1.687810;    // 1 knot in ft/s
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg = pi / 180.0;             // radians per degree
inline constexpr double ft_per_m = 1.0 / 0.3048;

inline constexpr double kt_to_ft_s(double kt) { return kt * ft_per_s_per_kt; }
inline constexpr double ft_s_to_kt(double v) { return v / ft_per_s_per_kt; }

}  // namespace icarus::units
