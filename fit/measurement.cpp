#include "fit/measurement.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/components/assembly.hpp"
#include "sim/components/drogue.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/seat_alone.hpp"
#include "sim/components/word.hpp"
#include "sim/core/units.hpp"
#include "sim/simulate.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include <algorithm>

namespace icarus::fit {

namespace {
struct QuantityRow {
  Quantity q;
  const char* name;
  std::vector<UnitInfo> units;  // the first is the model unit
};
const std::vector<QuantityRow>& quantities() {
  using units::deg;
  static const std::vector<QuantityRow> rows = {
      {Quantity::specific_force, "specific_force",
       {{"g", 1.0}, {"ft/s^2", 1.0 / units::g0_ft_s2}, {"m/s^2", 1.0 / (units::g0_ft_s2 * 0.3048)}}},
      {Quantity::angular_rate, "angular_rate", {{"deg/s", 1.0}, {"rad/s", 1.0 / deg}}},
      {Quantity::angular_acceleration, "angular_acceleration", {{"deg/s^2", 1.0}, {"rad/s^2", 1.0 / deg}}},
      {Quantity::position, "position", {{"ft", 1.0}, {"m", 1.0 / 0.3048}, {"in", 1.0 / 12.0}}},
      {Quantity::velocity, "velocity", {{"ft/s", 1.0}, {"m/s", 1.0 / 0.3048}, {"kt", 1852.0 / 3600.0 / 0.3048}}},
      {Quantity::attitude, "attitude", {{"deg", 1.0}, {"rad", 1.0 / deg}}},
      {Quantity::line_tension, "line_tension", {{"lbf", 1.0}, {"N", 1.0 / 4.4482216152605}, {"kN", 1000.0 / 4.4482216152605}}},
      {Quantity::pressure_altitude, "pressure_altitude", {{"ft", 1.0}, {"m", 1.0 / 0.3048}}},
      {Quantity::vertical_speed, "vertical_speed", {{"ft/s", 1.0}, {"m/s", 1.0 / 0.3048}, {"ft/min", 1.0 / 60.0}}},
  };
  return rows;
}
const QuantityRow& row_of(Quantity q) {
  for (const auto& r : quantities())
    if (r.q == q) return r;
  throw std::logic_error("unknown quantity");
}
// The seat system's bodies and lines as its units declare them with their channels
// (sim/seat/channels.hpp): rigid bodies, point masses, tension-only lines.
struct SeatNames {
  std::vector<std::string> rigid, particles, lines;
};
const SeatNames& seat_names() {
  static const SeatNames n = [] {
    SeatNames s;
    const SeatChannelTable& t = SeatManDynamics::channel_table();
    for (const auto& [name, is_rigid] : t.bodies()) (is_rigid ? s.rigid : s.particles).push_back(name);
    s.rigid.push_back("man");  // the man alone: a component beside the seat (sim/components/man_alone.*)
    s.rigid.push_back(SeatAloneComponent::body_name);  // the seat alone, after separation (seat_alone.*)
    // the recovery chute and its risers, the drogue and its bridle, the WORD and its
    // lanyard: components beside the seat (sim/components/recovery_chute.*, drogue.*,
    // word.*), listed as they were when the seat's table declared them
    s.particles.insert(s.particles.begin(), {RecoveryChuteComponent::body_name, DrogueComponent::body_name});
    s.particles.push_back(WordComponent::body_name);
    s.lines = t.lines();
    s.lines.insert(s.lines.begin(), {RecoveryChuteComponent::riser_names[0], RecoveryChuteComponent::riser_names[1],
                                     DrogueComponent::bridle_name, DrogueComponent::lower_bridle_name});
    s.lines.push_back(WordComponent::lanyard_name);
    return s;
  }();
  return n;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
}  // namespace

const char* to_string(Quantity q) { return row_of(q).name; }
std::optional<Quantity> parse_quantity(const std::string& s) {
  for (const auto& r : quantities())
    if (s == r.name) return r.q;
  return std::nullopt;
}
std::string quantity_names() {
  std::vector<std::string> v;
  for (const auto& r : quantities()) v.push_back(r.name);
  return join(v);
}
std::optional<UnitInfo> find_unit(Quantity q, const std::string& unit) {
  for (const auto& u : row_of(q).units)
    if (unit == u.name) return u;
  return std::nullopt;
}
std::string unit_names(Quantity q) {
  std::vector<std::string> v;
  for (const auto& u : row_of(q).units) v.push_back(u.name);
  return join(v);
}
namespace {
bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }
}  // namespace
bool ModelNames::is_rigid_body(const std::string& b) const { return any || contains(rigid_bodies, b); }
bool ModelNames::is_particle(const std::string& b) const { return !any && contains(particles, b); }
bool ModelNames::is_line(const std::string& n) const { return any || contains(lines, n); }
bool ModelNames::has_event(const std::string& e) const { return any || contains(events, e); }
std::string ModelNames::body_names() const {
  return particles.empty() ? join(rigid_bodies) : join(rigid_bodies) + ", " + join(particles);
}
std::string ModelNames::line_names() const { return lines.empty() ? "none" : join(lines); }

ModelNames seat_system_names() {
  const SeatNames& n = seat_names();
  return {n.rigid, n.particles, n.lines, known_event_names()};
}

// The bodies and lines of the components the model's assembly has, each where its
// component declares it (a seat system run alone is one unnamed ejection seat: "seat",
// "chute"; one of a system of components carries its name: "pilot.seat"). A seat
// without a WORD has no "word" body and no "word_lanyard" line (docs P-8).
ModelNames model_names(const Model& model) {
  ModelNames n;
  const std::unique_ptr<Assembly> a = make_assembly(model, model.nominal(), Environment{});
  for (const auto& c : a->components()) {
    for (const Body* b : c->bodies()) (b->rigid ? n.rigid_bodies : n.particles).push_back(b->name);
    for (const std::string& l : c->line_names()) n.lines.push_back(l);
  }
  n.events = a->event_names();
  return n;
}

SensorModel::SensorModel(const SensorSpec& spec, const std::vector<Channel>& channels, AtmosphereModel atmosphere)
    : spec_(spec), atmosphere_(atmosphere) {
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i].name == name) return static_cast<int>(i);
    throw std::invalid_argument("the trajectory has no channel " + name);
  };
  const std::string& b = spec.body;
  const bool point = spec.location_ft.squaredNorm() > 0.0;
  // the columns a point off the C.G. needs, when the body has them, for a fit that moves
  // the point (lever.BOX.*): required only when the spec puts it off the C.G.
  auto opt = [&](const std::string& name) {
    if (point) return col(name);
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i].name == name) return static_cast<int>(i);
    return -1;
  };
  if (spec.mounted()) {
    const Vec3 m = spec.mounting_deg * units::deg;
    mount_ = modified_euler_dcm(m.x(), m.y(), m.z());  // body axes -> the box's axes
  }
  switch (spec.quantity) {
    case Quantity::specific_force:
      accel_ = col(b + ".ax");
      rate_ = opt(b + ".p");
      rate_dot_ = opt(b + ".pdot");
      break;
    case Quantity::angular_rate: rate_ = col(b + ".p"); break;
    case Quantity::angular_acceleration: rate_dot_ = col(b + ".pdot"); break;
    case Quantity::position:
      pos_ = col(b + ".x");
      euler_ = opt(b + ".psi");
      if (spec.relative_to_carrier) {
        carrier_ = col("carrier.x");
        carrier_euler_ = col("carrier.psi");
      }
      break;
    case Quantity::velocity:
      vel_ = col(b + ".xdot");
      euler_ = opt(b + ".psi");
      rate_ = opt(b + ".p");
      if (spec.relative_to_carrier) throw std::invalid_argument("velocity relative to the carrier is not modelled");
      break;
    case Quantity::attitude: euler_ = col(b + ".psi"); break;
    case Quantity::pressure_altitude:
    case Quantity::vertical_speed:
      pos_ = col(b + ".x");
      vel_ = col(b + ".xdot");
      euler_ = opt(b + ".psi");
      rate_ = opt(b + ".p");
      // the port's static error scales with qbar: its body's airspeed (a fit may free the
      // error, so look it up whenever the body has one)
      if (spec.static_pressure_error != 0.0) airspeed_ = col(b + ".airspeed");
      else
        for (std::size_t i = 0; i < channels.size(); ++i)
          if (channels[i].name == b + ".airspeed") airspeed_ = static_cast<int>(i);
      break;
    case Quantity::line_tension: {
      // a line of an ejection seat ("pilot.riser_right") is its channel "pilot.line.riser_right.tension"
      const auto dot = b.find('.');
      direct_ = dot == std::string::npos ? col("line." + b + ".tension")
                                         : col(b.substr(0, dot + 1) + "line." + b.substr(dot + 1) + ".tension");
      break;
    }
  }
}

double SensorModel::value(const Trajectory& t, std::size_t r, const Mat3* mount, const double* static_error,
                          const Vec3* location_ft) const {
  using units::deg;
  const int a = spec_.axis;
  const Vec3& rho = location_ft ? *location_ft : spec_.location_ft;
  // off the C.G.: the lever-arm terms below (at the C.G. they are skipped, not added as 0)
  const bool off = rho.squaredNorm() > 0.0;
  if (off && location_ft) {
    const bool has = spec_.quantity == Quantity::specific_force ? rate_ >= 0 && rate_dot_ >= 0
                     : spec_.quantity == Quantity::position     ? euler_ >= 0
                     : spec_.quantity == Quantity::velocity || spec_.quantity == Quantity::pressure_altitude ||
                             spec_.quantity == Quantity::vertical_speed
                         ? euler_ >= 0 && rate_ >= 0
                         : true;
    if (!has)
      throw std::invalid_argument("a sensor of body '" + spec_.body +
                                  "' placed off its C.G.: the body has no attitude or rates (a point mass)");
  }
  auto v3 = [&](int c) { return Vec3(t.at(r, c), t.at(r, c + 1), t.at(r, c + 2)); };
  // body-to-earth rotation from the output angles (psi, theta, phi), sec. III.B
  auto A_BE = [&]() {
    const Vec3 e = v3(euler_) * deg;
    return modified_euler_dcm(e.x(), e.y(), e.z());
  };
  // a body-axis vector as the sensor reads it: in its box's axes, one axis or |v|
  auto read = [&](Vec3 v) {
    if (mount) v = *mount * v;
    else if (spec_.mounted()) v = mount_ * v;
    return a == SensorSpec::magnitude ? v.norm() : v[a];
  };
  switch (spec_.quantity) {
    case Quantity::specific_force: {
      // f_P = f_CG + (wdot x rho + w x (w x rho)) / g: an accelerometer off the C.G.
      Vec3 f = v3(accel_);
      if (off && rate_ >= 0 && rate_dot_ >= 0) {
        const Vec3 w = v3(rate_) * deg, wd = v3(rate_dot_) * deg;
        f += (wd.cross(rho) + w.cross(w.cross(rho))) / units::g0_ft_s2;
      }
      return read(f);
    }
    case Quantity::angular_rate: return read(v3(rate_));
    case Quantity::angular_acceleration: return read(v3(rate_dot_));
    case Quantity::position: {
      Vec3 p = v3(pos_);
      if (off && euler_ >= 0) p += A_BE().transpose() * rho;
      if (carrier_ >= 0) {  // seen from the carrier: its axes (APCS), from its reference point
        const Vec3 e = v3(carrier_euler_) * deg;
        p = modified_euler_dcm(e.x(), e.y(), e.z()) * (p - v3(carrier_));
      }
      return p[a];
    }
    case Quantity::velocity: {
      Vec3 v = v3(vel_);
      if (off && euler_ >= 0 && rate_ >= 0) v += A_BE().transpose() * (v3(rate_) * deg).cross(rho);
      return v[a];
    }
    case Quantity::attitude: return t.at(r, euler_ + a);
    case Quantity::line_tension: return t.at(r, direct_);
    case Quantity::pressure_altitude:
    case Quantity::vertical_speed: {
      // the port's height and climb rate (EFCS y is up)
      double h = t.at(r, pos_ + 1), hdot = t.at(r, vel_ + 1);
      if (std::isnan(h)) return h;
      if (off && euler_ >= 0 && rate_ >= 0) {
        const Mat3 A_EB = A_BE().transpose();
        h += (A_EB * rho).y();
        hdot += (A_EB * (v3(rate_) * deg).cross(rho)).y();
      }
      if (!(h > -16000.0 && h < 270000.0)) return std::numeric_limits<double>::quiet_NaN();
      const AirState air = atmosphere(atmosphere_, h);
      double p = air.pressure_psf;
      const double k_ps = static_error ? *static_error : spec_.static_pressure_error;
      if (airspeed_ >= 0 && k_ps != 0.0) {
        const double V = t.at(r, airspeed_);
        p += k_ps * 0.5 * air.density_slug_ft3 * V * V;
      }
      const double hp = pressure_altitude_ft(p);
      if (spec_.quantity == Quantity::pressure_altitude) return hp;
      // d hp/dt = (dp/dt) / (dp/dh)_std = hdot rho(h) / rho_std(hp): hydrostatic dp = -rho g dh
      // on both sides (the rate of the static error term is neglected: qbar changes slowly
      // against the climb term once the canopy is open)
      return hdot * air.density_slug_ft3 / atmosphere(AtmosphereModel::us1976, hp).density_slug_ft3;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace icarus::fit
