#pragma once
// Helpers shared by the test files.
#include <cmath>
#include <string>

#include "sim/carriers/carrier.hpp"

namespace icarus::test {

inline std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }

// Level coordinated flight at true airspeed V (ft/s), bank mu, angle of attack alpha.
inline AircraftSetup level_flight(double V, double mu, double alpha, double altitude_ft = 10000.0) {
  AircraftSetup a;
  a.true_airspeed_ft_s = V;
  a.altitude_ft = altitude_ft;
  a.flight_path_rad = 0;
  a.heading_rad = 0;
  a.bank_rad = mu;
  a.n_x = Schedule::constant(0.0, "n_x");
  a.n_y = Schedule::constant(1.0 / std::cos(mu), "n_y");
  a.n_z = Schedule::constant(0.0, "n_z");
  a.roll_rate_rad_s = Schedule::constant(0.0, "p");
  a.alpha_rad = Schedule::constant(alpha, "alpha");
  return a;
}

}  // namespace icarus::test
