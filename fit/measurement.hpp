#pragma once
// What a test channel measures and how the model predicts it: the sensor models of
// issue "Fitting engine". A channel is one scalar: an accelerometer axis at a point of
// a body (specific force, rotational terms included), a rate-gyro axis, a position or
// velocity component of a body point in earth axes or relative to the carrier, an
// attitude angle, a line tension.
#include <optional>
#include <string>
#include <vector>

#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/simulate.hpp"

namespace icarus::fit {

enum class Quantity {
  specific_force,
  angular_rate,
  angular_acceleration,
  position,
  velocity,
  attitude,
  line_tension,
  pressure_altitude,  // a barometric altimeter: the US1976 altitude of the static pressure it senses
  vertical_speed      // a rate-of-climb sensor: the rate of that pressure altitude
};
const char* to_string(Quantity q);
std::optional<Quantity> parse_quantity(const std::string& s);
std::string quantity_names();  // for messages: "specific_force, angular_rate, ..."

// A unit a record may use for a quantity: value_in_model_units = value * to_model.
// Model units: g, deg/s, deg/s^2, ft, ft/s, deg, lbf (pressure altitude ft, vertical speed ft/s).
struct UnitInfo {
  const char* name;
  double to_model;
};
std::optional<UnitInfo> find_unit(Quantity q, const std::string& unit);
std::string unit_names(Quantity q);  // for messages

// Where the channel sits: which body or line, which axis, which point.
struct SensorSpec {
  static constexpr int magnitude = 3;  // axis: the vector's length (orientation-free)
  Quantity quantity = Quantity::specific_force;
  std::string body;           // seat (the seat/man), man, seat_alone, chute, drogue, word; or a line
  int axis = 0;               // x y z (0 1 2), or magnitude (3); psi theta phi for attitude
  Vec3 location_ft = Vec3::Zero();  // sensor point from the body C.G., body axes
  bool relative_to_carrier = false; // position: from the carrier reference point, in carrier axes (APCS)
  // A sensor box mounted rotated in the body: its axes from the body's by the modified
  // Euler angles (psi, theta, phi), deg, as a body's from earth axes (sec. III.B);
  // specific force, angular rate and angular acceleration are read in its axes.
  Vec3 mounting_deg = Vec3::Zero();
  bool mounted() const { return mounting_deg.squaredNorm() > 0.0; }
  // The box it is in (its mounting a fit may free: parameters mount.BOX.psi ...).
  std::string box = {};
  // pressure_altitude, vertical_speed: the static port's position error, as a fraction
  // of the dynamic pressure: it senses p + static_pressure_error * qbar.
  double static_pressure_error = 0.0;
};

// The bodies, lines and events a record may name: what the components of the model's
// assembly declare (model_names), or before its case is read the fixed SEU-3/A names
// (seat_system_names: the bundled seat's, the same sets).
struct ModelNames {
  std::vector<std::string> rigid_bodies, particles, lines, events;
  bool any = false;  // the model is unknown (its case did not load): every name passes
  bool is_rigid_body(const std::string& b) const;
  bool is_particle(const std::string& b) const;
  bool is_line(const std::string& n) const;
  bool has_event(const std::string& e) const;
  std::string body_names() const;  // for messages
  std::string line_names() const;
};
ModelNames seat_system_names();
ModelNames model_names(const Model& model);

// Column indices of the trajectory channels a sensor reads, resolved once.
class SensorModel {
 public:
  SensorModel() = default;
  // Throws std::invalid_argument when the trajectory lacks a needed channel. atmosphere:
  // the case's, from which a barometric sensor's static pressure comes.
  SensorModel(const SensorSpec& spec, const std::vector<Channel>& channels,
              AtmosphereModel atmosphere = AtmosphereModel::us1976);
  // The model value at trajectory row r in model units; NaN when the body is absent.
  // mount: the box's rotation from body axes, instead of the spec's mounting_deg;
  // static_error: a barometer's static-pressure error, instead of the spec's (a fit's);
  // location_ft: the sensor's point from the body's C.G. (body axes), instead of the
  // spec's (a fit's `lever.BOX.*`; throws std::invalid_argument off the C.G. of a body
  // without rates, a point mass).
  double value(const Trajectory& t, std::size_t r, const Mat3* mount = nullptr, const double* static_error = nullptr,
               const Vec3* location_ft = nullptr) const;
  const SensorSpec& spec() const { return spec_; }

 private:
  SensorSpec spec_;
  int pos_ = -1, vel_ = -1, euler_ = -1, rate_ = -1, accel_ = -1, rate_dot_ = -1, carrier_ = -1, carrier_euler_ = -1,
      direct_ = -1, airspeed_ = -1;
  Mat3 mount_ = Mat3::Identity();
  AtmosphereModel atmosphere_ = AtmosphereModel::us1976;
};

}  // namespace icarus::fit
