#pragma once
// English engineering units, as in TR-3098: ft, slug, lbf, s, deg R.
#include <optional>
#include <string>
#include <string_view>

namespace icarus::units {

inline constexpr double g0_ft_s2 = 32.174;            // standard gravity (TR-3098, g)
inline constexpr double ft_per_s_per_kt = 1.687810;    // 1 knot in ft/s
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg = pi / 180.0;             // radians per degree
inline constexpr double ft_per_m = 1.0 / 0.3048;

inline constexpr double kt_to_ft_s(double kt) { return kt * ft_per_s_per_kt; }
inline constexpr double ft_s_to_kt(double v) { return v / ft_per_s_per_kt; }

// A result shown in SI (issue 35: `units: si` of a fit spec): the unit and the factor
// from the model's unit, value_si = value * factor (docs/configuration.md "Units": the
// same factors the loader reads SI keys with). nullopt: the unit is the same in both
// (s, deg, -, g, a channel's own unit).
struct DisplayUnit {
  std::string unit;
  double factor = 1.0;
};
inline std::optional<DisplayUnit> si_unit_of(std::string_view imperial) {
  constexpr double m = 0.3048, N = 4.4482216152605, kg = N / m;  // 1 slug = 1 lbf s^2/ft
  if (imperial == "ft") return DisplayUnit{"m", m};
  if (imperial == "ft/s") return DisplayUnit{"m/s", m};
  if (imperial == "ft^2") return DisplayUnit{"m^2", m * m};
  if (imperial == "lbf") return DisplayUnit{"N", N};
  if (imperial == "lbf/ft") return DisplayUnit{"N/m", N / m};
  if (imperial == "lbf s/ft") return DisplayUnit{"N s/m", N / m};
  if (imperial == "ft lbf s/rad") return DisplayUnit{"N m s/rad", N * m};
  if (imperial == "slug") return DisplayUnit{"kg", kg};
  if (imperial == "slug ft^2") return DisplayUnit{"kg m^2", kg * m * m};
  if (imperial == "kt") return DisplayUnit{"m/s", 1852.0 / 3600.0};
  return std::nullopt;
}

}  // namespace icarus::units
