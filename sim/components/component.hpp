#pragma once
// The pieces an assembly is built from (issue 9; docs/architecture.md). A component
// declares, where its physics is and once, what it owns: its state slices, its output
// channels (name, unit, getter: the channel list, the CSV columns and the sensors'
// lookup are this one list), its witnesses and timed events with their reactions, and
// its own stage. Each evaluation the assembly runs three passes over its components
// in order: kinematics (bodies publish their pose and velocity), forces (force
// elements add into the bodies they act on, Drake's ForceElement pattern), derivatives
// (bodies integrate their totals).
//
// A component is built for one run from its immutable spec (ComponentSpec::make), so
// its stage and the outputs of its last evaluation belong to that run: simulate()
// stays pure and safe in parallel.
#include <algorithm>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/atmosphere.hpp"
#include "sim/core/frames.hpp"
#include "sim/core/hybrid.hpp"
#include "sim/params.hpp"

namespace icarus {

class Carrier;
struct CaseSettings;

// What every component sees of the world: the case's atmosphere, wind and terrain, and
// for a component installed in a carrier (an ejection seat) the carrier and the case
// (both null when only the channel and event lists are asked for).
struct Environment {
  AtmosphereModel atmosphere = AtmosphereModel::us1976;
  Vec3 wind_efcs_ft_s = Vec3::Zero();
  double terrain_elevation_ft = 0.0;
  const Carrier* carrier = nullptr;
  const CaseSettings* settings = nullptr;
};

// How a run starts when it does not start from handle pull: the release of a test
// article in straight flight (the case's `start:` block).
struct Release {
  double true_airspeed_ft_s = 0.0, altitude_ft = 0.0, flight_path_rad = 0.0, heading_rad = 0.0;
  // false: the canopies start at line stretch; true: they leave the carrier packed and
  // deploy by their own sequence (a pilot chute, a static line)
  bool packed = false;
};

// A body as force elements see it: its pose and velocity, published by its component
// in the kinematics pass, and the loads force elements add into it in the forces pass.
struct Body {
  std::string name;
  bool rigid = true;    // false: a point mass (no attitude; every point is its C.G.)
  bool active = false;  // present in the run now
  bool referenced = false;  // a line or canopy of the assembly is tied to it (Assembly::attachment)
  // false: its component publishes its pose alone, not the air at it (an ejection seat's
  // bodies: their units fly in the seat/man's principal air, docs G-3), so no canopy may
  // hang on it
  bool publishes_air = true;
  std::map<std::string, Vec3> points_ft;  // named attachment points from the C.G., body axes
  // the points a canopy's lines are tied to (body axes), told by the canopies at connect:
  // a body released at line stretch trails them (docs/formulation.md P-9)
  std::vector<Vec3> canopy_points_ft;

  // kinematics of this evaluation
  Vec3 r_E = Vec3::Zero(), v_E = Vec3::Zero();  // C.G., EFCS
  Mat3 A_BE = Mat3::Identity();                 // EFCS -> body axes
  Vec3 V_B = Vec3::Zero(), w_B = Vec3::Zero();  // body-axis velocity, rates (rad/s)
  AirState air{};                               // at this body (or its principal body: docs G-3)

  // loads of this evaluation
  Vec3 force_E = Vec3::Zero();   // lbf, EFCS
  Vec3 moment_B = Vec3::Zero();  // ft lbf about the C.G., body axes
  // a rigid body's force_E in body axes, summed as each load was turned (TR-3098 turns
  // each riser's pull into the man's axes, F_RCRR = -A_ME F_MRR, and sums there)
  Vec3 force_B = Vec3::Zero();
  // where the lines tied to this body lead (their other ends): a canopy's suspension
  // point is their mean (the r_RRC of sec. III.G runs from it to the canopy)
  Vec3 line_anchor_sum = Vec3::Zero();
  int line_anchors = 0;

  Vec3 point_position(const Vec3& rho_B) const { return rigid ? Vec3(r_E + A_BE.transpose() * rho_B) : r_E; }
  Vec3 point_velocity(const Vec3& rho_B) const {
    return rigid ? Vec3(A_BE.transpose() * (V_B + w_B.cross(rho_B))) : v_E;
  }
  // A force F (EFCS) applied at body point rho (body axes): moment rho x (A_BE F).
  void add_force_at(const Vec3& rho_B, const Vec3& F_E) {
    force_E += F_E;
    if (rigid) {
      const Vec3 F_B = A_BE * F_E;
      force_B += F_B;
      moment_B += rho_B.cross(F_B);
    }
  }
  // A moment about the C.G. in body axes, no force (a couple: a twist, a damper).
  void add_body_moment(const Vec3& M_B) { moment_B += M_B; }
  // A force and a moment about the C.G. given in body axes (a rigid body).
  void add_body_wrench(const Vec3& F_B, const Vec3& M_B) {
    force_E += A_BE.transpose() * F_B;
    force_B += F_B;
    moment_B += M_B;
  }
  // A rigid body's pose and velocity from its 13 states (u v w p q r lambda0-3 x y z,
  // sim/bodies/rigid_body.hpp) and the air at its C.G.
  void set_rigid_state(const double* s, AtmosphereModel atm) {
    set_rigid_pose(s);
    air = atmosphere(atm, r_E.y());
  }
  // The pose and velocity alone (a body that does not publish its air).
  void set_rigid_pose(const double* s) {
    A_BE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
    V_B = Vec3(s[0], s[1], s[2]);
    w_B = Vec3(s[3], s[4], s[5]);
    r_E = Vec3(s[10], s[11], s[12]);
    v_E = A_BE.transpose() * V_B;
  }
  // A point mass's position and velocity from its 6 states (x y z xdot ydot zdot, EFCS).
  void set_point_state(const double* s) {
    r_E = Vec3(s[0], s[1], s[2]);
    v_E = Vec3(s[3], s[4], s[5]);
  }
  void clear_loads() {
    force_E = moment_B = force_B = line_anchor_sum = Vec3::Zero();
    line_anchors = 0;
  }
};

// A point mass an ejection seat deploys (its drogue, its WORD, its canopy), as published
// for the lines tied to it: no attitude, and no air of its own (it flies in the seat's
// principal air, docs G-3).
inline Body seat_point_mass(std::string name) {
  Body b;
  b.name = std::move(name);
  b.rigid = false;
  b.publishes_air = false;
  return b;
}

// One output channel: declared once by the component that computes it.
struct ChannelSpec {
  std::string name, unit;
  std::function<double()> value;  // of the last evaluation; NaN when absent
  // A group's first channel (group > 1): `write` puts it and the group - 1 channels
  // declared after it into a row in one call, as their value()s would, so a vector is
  // computed once a row (a run records its rows in declaration order: AssemblyRecorder)
  int group = 1;
  std::function<void(double*)> write;
};

class Assembly;

// A component that pays a line out (docs P-15: a canopy stripping out of its bag
// lengthens its risers by the length stripped): which lines, and the length it adds to
// their free length now, from the state alone. A line asks every component at connect.
class LinePayout {
 public:
  virtual ~LinePayout() = default;
  virtual bool pays_out(const std::string& line_name) const = 0;
  virtual double payout_ft(const double* y) const = 0;
};

class Component {
 public:
  explicit Component(std::string name) : name_(std::move(name)) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  const std::string& name() const { return name_; }
  // Its role among an assembly's parts ("line", "canopy", "man_alone", ...; each class's
  // `role_name`): with its name, how the others find it (Assembly::part, in connect()),
  // by name and role and never by walking the list for a concrete type, as Drake's
  // systems are wired through their ports. A name and a role are one part.
  virtual const char* role() const = 0;
  // What pays out the line `line_name` (docs P-15: a bagged canopy lengthens its risers
  // as it strips), or nullptr: the line asks every part once, at connect.
  virtual const LinePayout* payout_of(const std::string& /*line_name*/) const { return nullptr; }

  // Declarations (made in the constructor and in connect()).
  struct Slice {
    std::string name;
    int size = 0;
    int offset = -1;  // in the assembly's state vector, set by the assembly
  };
  const std::vector<Slice>& slices() const { return slices_; }
  const std::vector<ChannelSpec>& channels() const { return channels_; }
  const std::vector<Witness>& witnesses() const { return witnesses_; }
  const std::vector<std::string>& event_names() const { return event_names_; }  // every event it can log
  // The fit parameters it reads (a system's parameters are its components': a fit or a
  // --set of any other is refused, as it would change nothing).
  const std::vector<ParamId>& parameters() const { return parameters_; }

  // The bodies it owns (registered in the assembly under their names; a record's sensors
  // name them: fit::model_names reads them here).
  virtual std::vector<Body*> bodies() { return {}; }
  // The lines it is, under the names a record's line_tension channel gives (a line
  // component: itself); what a record may name is read from bodies() and these.
  virtual std::vector<std::string> line_names() const { return {}; }
  // Finds the bodies it acts on (after every component has registered its bodies).
  virtual void connect(Assembly& /*assembly*/) {}

  // A run: the initial state of its slices at a release, then the start reactions.
  virtual void release(const Release& /*r*/, double* /*y*/) {}
  virtual void on_start(double /*t0*/, double* /*y*/, EventControl& /*ctl*/) {}
  // The three evaluation passes (y: the whole state; dy: the whole derivative).
  virtual void kinematics(double /*t*/, const double* /*y*/) {}
  virtual void forces(double /*t*/, const double* /*y*/) {}
  virtual void derivatives(double /*t*/, const double* /*y*/, double* /*dy*/) {}
  // The derivatives pass of an instant the run records (Assembly::evaluate): the same
  // evaluation, made where the values its channels read are kept. Default: derivatives().
  virtual void output_derivatives(double t, const double* y, double* dy) { derivatives(t, y, dy); }
  // Its witnesses (g: its own slice of the witness vector) and reactions.
  virtual void witness_values(double /*t*/, const double* /*y*/, double* /*g*/) const {}
  virtual bool witness_active(int /*i*/) const { return true; }
  virtual void on_witness(int /*i*/, double* /*y*/, EventControl& /*ctl*/) {}
  virtual void on_timed(int /*id*/, double* /*y*/, EventControl& /*ctl*/) {}
  // An event another component (or it) logged at this time, full name ("pilot.
  // seat_man_separation"): one body becoming two, a deployment started by another's event.
  virtual void on_event(const std::string& /*name*/, double* /*y*/, EventControl& /*ctl*/) {}
  virtual bool slice_active(int /*slice*/) const { return true; }
  virtual bool after_step(double /*t*/, double* /*y*/) { return false; }
  // Takes the stage of `other`, the component at its place in another assembly of the
  // same system (everything of it that a run's reactions change): an evaluation from
  // the middle of a run, from the state that run left (Assembly::take_stages_of). A
  // component whose reactions change nothing keeps the default.
  virtual void take_stage_of(const Component& /*other*/) {}

  // A value it reads from another component in the same pass that computes it (declared
  // in connect()): the other must come first in the assembly's order, or it would read
  // the previous evaluation's value silently. The assembly checks this after connect.
  struct ReadsFrom {
    const Component* other = nullptr;
    std::string what;  // the value, and the pass it is computed in
  };
  const std::vector<ReadsFrom>& reads_from() const { return reads_from_; }

  // Set by the assembly.
  void place(int witness_base, int timed_base) {
    witness_base_ = witness_base;
    timed_base_ = timed_base;
  }
  void set_offset(int slice, int offset) { slices_[static_cast<std::size_t>(slice)].offset = offset; }
  int timed_base() const { return timed_base_; }

 protected:
  int declare_state(std::string what, int size) {
    slices_.push_back({std::move(what), size, -1});
    return static_cast<int>(slices_.size()) - 1;
  }
  void declare_channel(std::string channel, std::string unit, std::function<double()> value) {
    channels_.push_back({std::move(channel), std::move(unit), std::move(value), 1, nullptr});
  }
  // Three channels base+a, base+b, base+c from one vector getter.
  void declare_channel3(const std::string& base, const char* a, const char* b, const char* c, const std::string& unit,
                        const std::function<Vec3()>& value) {
    const char* sfx[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) declare_channel(base + sfx[i], unit, [value, i] { return value()[i]; });
    declare_group(3, [value](double* out) {
      const Vec3 v = value();
      out[0] = v[0], out[1] = v[1], out[2] = v[2];
    });
  }
  // The last n channels declared are one group, written into a row by `write`.
  void declare_group(int n, std::function<void(double*)> write) {
    ChannelSpec& first = channels_[channels_.size() - static_cast<std::size_t>(n)];
    first.group = n;
    first.write = std::move(write);
  }
  // A witness (its event is logged as "<component>.<name>" unless silent). Two witnesses
  // may log one event (the seat/man's and the man's ground impact): it is listed once.
  int declare_witness(const std::string& what, Crossing direction, bool logged) {
    witnesses_.push_back({event_name(what), direction, logged});
    if (logged) declare_event(what);
    return static_cast<int>(witnesses_.size()) - 1;
  }
  // An event it logs itself (a timed event or a reaction's log), listed once.
  std::string declare_event(const std::string& what) {
    std::string n = event_name(what);
    if (std::find(event_names_.begin(), event_names_.end(), n) == event_names_.end()) event_names_.push_back(n);
    return n;
  }
  // "<component>.<what>"; a component with no name (a system file's one seat run
  // alone) logs under the sequence's own names
  std::string event_name(const std::string& what) const { return name_.empty() ? what : name_ + "." + what; }
  // `other` as this component's own kind (take_stage_of); a logic error otherwise
  template <class T>
  const T& same_kind(const Component& other) const {
    if (std::string(other.role()) != T::role_name || other.name() != name())
      throw std::logic_error("component '" + name() + "' cannot take the stage of '" + other.name() +
                             "', a component of another kind");
    return static_cast<const T&>(other);  // (its role is its class's: role_name)
  }
  void declare_parameter(const ParamId& p) {
    const ParamId id = owns_parameters_ && p.shared() ? ParamId(p.role, name()) : p;
    if (std::find(parameters_.begin(), parameters_.end(), id) == parameters_.end()) parameters_.push_back(id);
  }
  // issue 31: an ejection seat's `parameters: own` (and each of its units'): the registry
  // ids it declares are its own, NAME.k_RC, which its units read in the registry's slots
  // of the seat's copy of the parameters (EjectionSeatComponent::params)
  void declare_parameters_as_own(bool own) { owns_parameters_ = own; }
  void declare_parameters(std::initializer_list<ParamId> ps) {
    for (const ParamId& p : ps) declare_parameter(p);
  }
  void reads_in_the_same_pass(const Component& other, std::string what) {
    reads_from_.push_back({&other, std::move(what)});
  }
  void schedule(EventControl& ctl, double t_s, int local_id, const std::string& logged_as) const {
    ctl.schedule(t_s, timed_base_ + local_id, logged_as);
  }
  double* slice(double* y, int s) const { return y + slices_[static_cast<std::size_t>(s)].offset; }
  const double* slice(const double* y, int s) const { return y + slices_[static_cast<std::size_t>(s)].offset; }
  static double nan() { return std::numeric_limits<double>::quiet_NaN(); }

 private:
  std::string name_;
  std::vector<Slice> slices_;
  std::vector<ChannelSpec> channels_;
  std::vector<Witness> witnesses_;
  std::vector<std::string> event_names_;
  std::vector<ParamId> parameters_;
  bool owns_parameters_ = false;
  std::vector<ReadsFrom> reads_from_;
  int witness_base_ = 0, timed_base_ = 0;
};

// The immutable description of a component (read from its block of the system file);
// make() builds the component for one run.
class ComponentSpec {
 public:
  explicit ComponentSpec(std::string name) : name(std::move(name)) {}
  virtual ~ComponentSpec() = default;
  virtual std::unique_ptr<Component> make(const ParameterSet& p, const Environment& env) const = 0;
  // The components it builds for a run, in order (one by default; an ejection seat and
  // the seat alone that leaves it).
  virtual void make_into(std::vector<std::unique_ptr<Component>>& out, const ParameterSet& p,
                         const Environment& env) const {
    out.push_back(make(p, env));
  }
  std::string name;
};

}  // namespace icarus
