#pragma once
// Atmosphere models: US Standard Atmosphere 1976 (default) and the TR-3098 curve fit
// (sec. III.C.5), selectable per case.
#include <string>

namespace icarus {

enum class AtmosphereModel {
  us1976,        // US Standard Atmosphere 1976, geometric altitude input, 0-84,852 m geopotential
  tr3098_fit,    // the report's fit (ICAO), extended isothermally above 36,089 ft
};

bool parse_atmosphere_model(const std::string& s, AtmosphereModel& out);
const char* to_string(AtmosphereModel m);

struct AirState {
  double temperature_R;
  double pressure_psf;
  double density_slug_ft3;
  double speed_of_sound_ft_s;
};

// Altitude is GEOMETRIC height above mean sea level in ft (the EFCS y coordinate).
// US1976 converts it to geopotential height internally (r0 = 6,356,766 m).
// Throws std::domain_error outside [-16,404 ft, 278,385 ft] (US1976 range, -5 km).
AirState atmosphere(AtmosphereModel model, double altitude_ft);

// Pressure altitude (ft, geometric in the US1976 sense) that gives pressure p_psf:
// what an aneroid senses. Inverse of atmosphere(us1976, .).pressure_psf.
double pressure_altitude_ft(double pressure_psf);

}  // namespace icarus
