#include "sim/core/atmosphere.hpp"

#include <cmath>
#include <stdexcept>

namespace icarus {

bool parse_atmosphere_model(const std::string& s, AtmosphereModel& out) {
  if (s == "us1976") out = AtmosphereModel::us1976;
  else if (s == "tr3098_fit") out = AtmosphereModel::tr3098_fit;
  else return false;
  return true;
}

const char* to_string(AtmosphereModel m) {
  return m == AtmosphereModel::us1976 ? "us1976" : "tr3098_fit";
}

namespace {
// US Standard Atmosphere 1976 constants (SI).
constexpr double r0_m = 6356766.0;       // effective earth radius for geopotential
constexpr double g0 = 9.80665;           // m/s^2
constexpr double R_air = 287.05287;      // J/(kg K) = R*/M0 = 8314.32/28.9644
constexpr double gamma_air = 1.4;
struct Layer {
  double h_base_m;   // geopotential
  double lapse_K_m;
  double T_base_K;
};
constexpr Layer layers[] = {
    {0.0, -0.0065, 288.15},     {11000.0, 0.0, 216.65},   {20000.0, 0.0010, 216.65},
    {32000.0, 0.0028, 228.65},  {47000.0, 0.0, 270.65},   {51000.0, -0.0028, 270.65},
    {71000.0, -0.0020, 214.65}, {84852.0, 0.0, 186.946},
};
constexpr int n_layers = 7;  // the last entry only closes the range

double layer_pressure(const Layer& L, double p_base, double h) {
  const double dh = h - L.h_base_m;
  if (L.lapse_K_m == 0.0) return p_base * std::exp(-g0 * dh / (R_air * L.T_base_K));
  const double T = L.T_base_K + L.lapse_K_m * dh;
  return p_base * std::pow(L.T_base_K / T, g0 / (R_air * L.lapse_K_m));
}

struct BasePressures {
  double p[n_layers];
  BasePressures() {
    p[0] = 101325.0;
    for (int i = 1; i < n_layers; ++i)
      p[i] = layer_pressure(layers[i - 1], p[i - 1], layers[i].h_base_m);
  }
};
const BasePressures& bases() {
  static const BasePressures b;  // computed once, immutable afterwards
  return b;
}

// SI -> English
constexpr double K_to_R = 1.8;
constexpr double Pa_to_psf = 0.0208854342;
constexpr double kgm3_to_slugft3 = 0.00194032033;
constexpr double m_to_ft = 1.0 / 0.3048;

AirState us1976(double z_ft) {
  const double z = z_ft * 0.3048;
  const double h = r0_m * z / (r0_m + z);
  if (h < -5000.0 || h > layers[n_layers].h_base_m)
    throw std::domain_error("altitude " + std::to_string(z_ft) +
                            " ft is outside the US Standard Atmosphere 1976 range");
  int i = 0;
  while (i + 1 < n_layers && h >= layers[i + 1].h_base_m) ++i;
  const Layer& L = layers[i];
  const double T = L.T_base_K + L.lapse_K_m * (h - L.h_base_m);
  const double p = layer_pressure(L, bases().p[i], h);
  const double rho = p / (R_air * T);
  return {T * K_to_R, p * Pa_to_psf, rho * kgm3_to_slugft3,
          std::sqrt(gamma_air * R_air * T) * m_to_ft};
}

// TR-3098 sec. III.C.5: T = 518.67 - .00356616 y; P = 1013.25 (518.67/T)^-5.255877 mb;
// rho = .00121668402 P/T; a = 1116.44 sqrt(T/518.67). Valid for y < 36,089 ft; above
// it we continue isothermally at the fit's tropopause temperature (documented
// extension, docs/formulation.md A-2).
AirState tr3098(double y_ft) {
  constexpr double y_trop = 36089.0;
  constexpr double mb_to_psf = 2.08854342;
  constexpr double R_ft = 1716.49;  // ft lbf / (slug R)
  auto fit = [](double y) {
    const double T = 518.67 - 0.00356616 * y;
    const double P_mb = 1013.25 * std::pow(518.67 / T, -5.255877);
    return AirState{T, P_mb * mb_to_psf, 0.00121668402 * P_mb / T,
                    1116.44 * std::sqrt(T / 518.67)};
  };
  if (y_ft < -16404.0 || y_ft > 278385.0)
    throw std::domain_error("altitude " + std::to_string(y_ft) + " ft is outside the atmosphere range");
  if (y_ft <= y_trop) return fit(y_ft);
  AirState a = fit(y_trop);
  const double f = std::exp(-32.174 * (y_ft - y_trop) / (R_ft * a.temperature_R));
  a.pressure_psf *= f;
  a.density_slug_ft3 *= f;
  return a;
}
}  // namespace

AirState atmosphere(AtmosphereModel model, double altitude_ft) {
  return model == AtmosphereModel::us1976 ? us1976(altitude_ft) : tr3098(altitude_ft);
}

double pressure_altitude_ft(double p_psf) {
  // Monotone decreasing pressure: bisection is robust and needs no derivative.
  double lo = -16000.0, hi = 270000.0;
  for (int k = 0; k < 200 && hi - lo > 1e-7; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (us1976(mid).pressure_psf > p_psf) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace icarus
