#include "sim/components/ejection_seat.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "sim/components/drogue.hpp"
#include "sim/components/harness.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/seat_alone.hpp"
#include "sim/components/sequencer.hpp"
#include "sim/components/word.hpp"
#include "sim/bodies/rigid_body.hpp"

namespace icarus {

namespace {
// A carrier for the channel and event lists alone (no case: Environment::carrier null).
const Carrier& no_carrier() {
  static const Carrier c = Carrier::make_stand({0.0, 0.0});
  return c;
}

// What a reaction logs besides its witness's name and the timed events.
constexpr const char* rail_exit_name = "rail_exit";  // the last slider block's exit
// What its recovery chute (a component of its own) logs that the seat/man reacts to.
constexpr const char* separation_name = "seat_man_separation";

Mat3 release_upright(const DropStart& d, double* b, Vec3& v_E) {
  return icarus::release_upright(d.true_airspeed_ft_s, d.altitude_ft, d.flight_path_rad, d.heading_rad, b, v_E);
}

// The name of state y[i] of the dynamics for messages: its body and the component.
std::string state_name(const SeatManDynamics& dyn, int i) {
  static const char* rigid[13] = {"u (body x velocity)", "v (body y velocity)", "w (body z velocity)", "p (roll rate)",
                                  "q (pitch rate)", "r (yaw rate)", "lambda0", "lambda1", "lambda2", "lambda3",
                                  "x (EFCS)", "y (EFCS, altitude)", "z (EFCS)"};
  static const char* point[6] = {"x", "y (altitude)", "z", "x velocity", "y velocity", "z velocity"};
  for (const SeatSlice& sl : dyn.slices())
    if (i >= sl.offset && i < sl.offset + sl.size)
      return fmt::format("{} {}", sl.body, sl.size == 13 ? rigid[i - sl.offset] : point[i - sl.offset]);
  return fmt::format("carrier state {}", i);
}
}  // namespace

// issue 31: a seat with `parameters: own` reads its values (pilot.k_RC) in the registry's
// slots, where its units look (they know the report's symbols, not owners), and keeps
// them under its own ids too (its lines read their stiffness by the id they declare).
// An own id the set lacks (the loader's probe, before binding) is the registry's value.
static ParameterSet own_parameter_view(const ParameterSet& p, const std::string& owner, bool own) {
  if (!own) return p;
  ParameterSet v = p;
  for (const auto& info : all_params()) {
    const ParamId id(info.id, owner);
    if (p.has(id)) v[info.id] = p[id];
    else v[id] = p[info.id];
  }
  return v;
}

std::unique_ptr<Component> EjectionSeatSpec::make(const ParameterSet& p, const Environment& env) const {
  return std::make_unique<EjectionSeatComponent>(*this, p, env);
}

void EjectionSeatSpec::make_into(std::vector<std::unique_ptr<Component>>& out, const ParameterSet& p,
                                 const Environment& env) const {
  EjectionSeatComponent::add_with_its_units(std::make_unique<EjectionSeatComponent>(*this, p, env), out);
}

namespace {
using Parts = std::vector<std::unique_ptr<Component>>;
void add_line(const EjectionSeatComponent& seat, const LineSpec& spec, Parts& out) {
  out.push_back(std::make_unique<LineComponent>(spec, seat.params()));
}
}  // namespace

// Each kind builds its component, then the lines it owns right after it (what the lines
// add into a body sums in this order: the bridle's before the lanyard's; the right riser,
// the left, then the harness, as the man's body sums them).
const std::vector<SeatPartKind>& seat_part_kinds() {
  static const std::vector<SeatPartKind> kinds = {
      {"sequencer", false, "the sequencer (sec. II: its decision table, the WORD's release, the container's opening)",
       [](EjectionSeatComponent& s, Parts& out) { out.push_back(std::make_unique<SequencerComponent>(s)); }},
      {"drogue", true, "the drogue and its bridle (sec. III.D-E; docs P-12)",
       [](EjectionSeatComponent& s, Parts& out) {
         out.push_back(std::make_unique<DrogueComponent>(s));
         add_line(s, DrogueComponent::bridle_spec(s), out);
         if (const std::optional<LineSpec> lower = DrogueComponent::lower_bridle_spec(s)) add_line(s, *lower, out);
       }},
      {"word", true, "the WORD and its lanyard (sec. III.F)",
       [](EjectionSeatComponent& s, Parts& out) {
         out.push_back(std::make_unique<WordComponent>(s));
         add_line(s, WordComponent::lanyard_spec(s), out);
       }},
      {"recovery_chute", false, "the recovery chute and its two risers (sec. III.G)",
       [](EjectionSeatComponent& s, Parts& out) {
         out.push_back(std::make_unique<RecoveryChuteComponent>(s));
         add_line(s, RecoveryChuteComponent::riser_spec(s, 0), out);
         add_line(s, RecoveryChuteComponent::riser_spec(s, 1), out);
       }},
      {"harness", false, "the man's harness on the risers: its damper and the risers' twist (docs P-6)",
       [](EjectionSeatComponent& s, Parts& out) { out.push_back(std::make_unique<HarnessComponent>(s)); }},
      {"man_alone", false, "the man alone after separation (sec. III.H)",
       [](EjectionSeatComponent& s, Parts& out) { out.push_back(std::make_unique<ManAloneComponent>(s)); }},
      {"seat_alone", false, "the seat alone after separation (sec. III.I)",
       [](EjectionSeatComponent& s, Parts& out) { out.push_back(std::make_unique<SeatAloneComponent>(s)); }},
  };
  return kinds;
}

const SeatPartKind* find_seat_part_kind(const std::string& name) {
  for (const SeatPartKind& k : seat_part_kinds())
    if (name == k.name) return &k;
  return nullptr;
}

void EjectionSeatComponent::add_with_its_units(std::unique_ptr<EjectionSeatComponent> seat, Parts& out) {
  EjectionSeatComponent& s = *seat;
  out.push_back(std::move(seat));
  for (const std::string& part : s.model().system.parts) {
    const SeatPartKind* k = find_seat_part_kind(part);
    if (!k) throw std::logic_error("ejection seat '" + s.name() + "': no part kind '" + part + "' (seat_part_kinds)");
    k->build(s, out);
  }
}

EjectionSeatComponent::EjectionSeatComponent(const EjectionSeatSpec& spec, const ParameterSet& p,
                                             const Environment& env)
    : Component(spec.name),
      owns_parameters_(spec.own_parameters),
      owned_model_(std::make_unique<const Model>(Model{spec.system, nullptr, env.carrier ? *env.carrier : no_carrier(),
                                                       env.settings ? *env.settings : CaseSettings{}, {}, {}})),
      model_(*owned_model_),
      params_(own_parameter_view(p, spec.name, spec.own_parameters)),
      prefix_(spec.name + "."),
      ode_(model_, params_),
      recorder_(ode_, summary_, prefix_),
      row_(trajectory_channels().size(), nan()) {
  summary_.component = spec.name;
  declare_parameters_as_own(owns_parameters_);
  declare(env.carrier != nullptr);
  publish_bodies(prefix_);
}

EjectionSeatComponent::EjectionSeatComponent(const Model& model, const ParameterSet& p)
    : Component(""),
      model_(model),
      params_(p),
      ode_(model_, params_),
      recorder_(ode_, summary_, prefix_),
      row_(trajectory_channels().size(), nan()) {
  declare(true);
  publish_bodies(prefix_);
}

// Its rigid bodies under the names their channels carry, with the points a line of
// another component may be tied to (from each C.G., in its own axes).
void EjectionSeatComponent::publish_bodies(const std::string& prefix) {
  const SeatSystem& s = model_.system;
  seat_body_.name = prefix + "seat";
  seat_body_.points_ft = {{"riser_right", s.man.r_SM + s.man.r_MRR},
                          {"riser_left", s.man.r_SM + s.man.r_MLR},
                          {"recovery_container", s.recovery_chute.r_SRC_ft},
                          {"drogue_container", s.drogue.r_SDC},
                          {"drogue_bridle", s.drogue.r_bridle_attach}};  // r_SWRDR
  if (s.has_word) seat_body_.points_ft["head_box"] = s.word.r_SRCC;  // the WORD lanyard's
  if (s.drogue.r_lower_bridle_attach)  // docs P-12
    seat_body_.points_ft[DrogueComponent::lower_bridle_name] = *s.drogue.r_lower_bridle_attach;
  seat_body_.publishes_air = false;  // its units fly in its principal air (docs G-3)
}

// Its body's pose for the force elements tied to it (only when tied: otherwise it costs
// nothing), from its state.
void EjectionSeatComponent::kinematics(double, const double* y) {
  Body& b = seat_body_;
  b.active = ode_.seat_man_body().moving();
  if (b.referenced && b.active) b.set_rigid_pose(seat_man_state(y));
}

void EjectionSeatComponent::take_outside_loads() {
  const Body& b = seat_body_;
  if (!b.active || (b.force_E.isZero(0.0) && b.moment_B.isZero(0.0))) return;
  outside_ = {b.force_E, b.moment_B};
  ode_.take_outside_loads({&outside_});
}

void EjectionSeatComponent::clear_outside_loads() { ode_.take_outside_loads({}); }

// Its seat alone's specific force into its summary, at the instants its recorder takes
// its own peaks (the assembly evaluated the seat alone just before).
void EjectionSeatComponent::seat_alone_peaks(double t) {
  if (seat_alone_ && seat_alone_->free()) summary_.seat_alone.update(t, seat_alone_->specific_force_g());
}

void EjectionSeatComponent::declare(bool shared_carrier) {
  // Its dynamics' state in its own layout (StateLayout), one slice per body, so the
  // integrator moves only the bodies present; the carrier's only when not shared.
  shared_carrier_ = shared_carrier;
  // the seat/man's parameters (sec. III.B-C, appendix B): its catapult's and rocket's
  // thrust scales and times, its slider blocks (k_x, k_z, mu_f; their damping c_SB, docs
  // P-2), its DART, its aerodynamics' scales (its rate damping's, docs P-3)
  declare_parameters({Param::k_x, Param::k_z, Param::mu_f, Param::c_SB, Param::F_ADART, Param::T_C_scale,
                      Param::T_R_scale, Param::t_CU, Param::t_RI, Param::CF_S_scale, Param::CM_S_scale,
                      Param::damp_S_scale});
  const StateLayout& L = ode_.layout();
  layout_slices_.assign(2, -1);
  if (L.seat > 0 && !shared_carrier) layout_slices_[0] = declare_state("carrier", L.seat);
  // each unit's slice as it declares it (sim/seat/*: state_size, body_name)
  int k = 1;
  for (const SeatSlice& sl : ode_.slices())
    layout_slices_[static_cast<std::size_t>(k++)] = declare_state(
        fmt::format("{} ({})", sl.body, sl.size == 13 ? "u v w p q r lambda0-3 x y z" : "x y z xdot ydot zdot"),
        sl.size);
  // witnesses in its unit's guard order (its reactions are found by index): the
  // seat/man's phase boundaries (their names, logged or not, are its events too)
  for (const Witness& w : ode_.witnesses()) declare_witness(w.name, w.direction, w.logged);
  for (const Witness& w : ode_.witnesses()) declare_event(w.name);
  // its timed events and what its reactions log besides, under its name
  const char* timed_names[timed_count] = {"catapult_ignition", "catapult_unlock", "sbr_ignition", "sbr_burnout"};
  for (int e = 0; e < timed_count; ++e) timed_event_[e] = declare_event(timed_names[e]);
  rail_exit_event_ = declare_event(rail_exit_name);
  separation_event_ = event_name(separation_name);  // its recovery chute's
  // channels: the seat system's, under its name ("pilot.seat.ax"), read from the row
  // its recorder fills at each instant the run records
  const auto& ch = trajectory_channels();
  for (std::size_t i = 1; i < ch.size(); ++i)
    declare_channel(prefix_ + ch[i].name, ch[i].unit, [this, i] { return row()[i]; });
  declare_group(static_cast<int>(ch.size()) - 1, [this](double* out) {
    const std::vector<double>& r = row();
    std::copy(r.begin() + 1, r.end(), out);
  });
}

void EjectionSeatComponent::connect(Assembly& assembly) {
  // its subsystems, parts of their own under its name (make_seat_parts built them)
  const std::string who = "ejection seat '" + name() + "'";
  seat_alone_ = assembly.part<const SeatAloneComponent>(name());
  man_ = &assembly.required_part<const ManAloneComponent>(name(), who);
  chute_ = &assembly.required_part<const RecoveryChuteComponent>(name(), who);
  drogue_ = assembly.part<const DrogueComponent>(name());  // (none: its WORD extracts the canopy, issue 31)
  if (!drogue_ && model_.system.has_drogue) throw std::logic_error(who + ": the assembly has no drogue");
  word_ = assembly.part<const WordComponent>(name());
  if (!word_ && model_.system.has_word) throw std::logic_error(who + ": the assembly has no word");
  sequencer_ = &assembly.required_part<const SequencerComponent>(name(), who);
  if (shared_carrier_) {
    const auto carriers = assembly.parts<const CarrierComponent>();
    if (carriers.size() != 1) throw std::logic_error(who + ": the assembly has no carrier component (or several)");
    carrier_ = carriers.front();
    if (carrier_->state_size() != ode_.carrier_size()) throw std::logic_error(who + ": its carrier is not the assembly's");
    ode_.read_carrier_from(&carrier_->published());  // a fixed address: its component's
  }
  // its dynamics reads its man where his component keeps his state (the slices are
  // placed), its drogue's and its WORD's stages
  ode_.connect_man(man_, man_->slices().front().offset - base_offset());
  ode_.connect_drogue(drogue_);
  ode_.connect_word(word_);
  recorder_.read_man_from(man_, &man_->outputs());
  // (its lines by name: the drogue and the WORD find theirs after it connects)
  auto line = [&](const char* line_name) {
    return &assembly.required_part<const LineComponent>(prefix_ + line_name, who);
  };
  recorder_.read_chute_from(chute_, &chute_->outputs(), line(RecoveryChuteComponent::riser_names[0]),
                            line(RecoveryChuteComponent::riser_names[1]));
  if (drogue_) recorder_.read_drogue_from(drogue_, &drogue_->outputs(), line(DrogueComponent::bridle_name));
  if (word_) recorder_.read_word_from(word_, &word_->outputs(), line(WordComponent::lanyard_name));
  recorder_.read_sequencer_from(sequencer_);
}

// The initial state of its dynamics (carrier, then the seat/man) for the case's start
// stage. `man`: the 13 states of its man alone (his component's slice), which a start at
// man_chute places.
std::vector<double> EjectionSeatComponent::initial_state(double* man) {
  const SeatSystem& sys = model_.system;
  std::vector<double> y(static_cast<std::size_t>(ode_.size()), 0.0);
  model_.carrier.initial_state(y.data());
  const DropStart& d = model_.settings.drop;
  const int seat = ode_.layout().seat;
  switch (model_.settings.start) {
    case StartStage::handle_pull:
      locked_seat_state(sys, model_.carrier.kinematics(0.0, y.data()), y.data() + seat);
      if (params_[Param::t_CU] < sys.t_CI_s)
        throw SimulationError(fmt::format("t_CU = {} s is before catapult ignition t_CI = {} s", params_[Param::t_CU],
                                          sys.t_CI_s));
      break;
    case StartStage::man_chute: {
      // a drop or sled test of the recovery subsystem: the man at the start velocity,
      // turned to trail his risers (docs P-9: the midpoint of their attach points faces
      // back along the flight path, where his recovery chute's component trails the
      // canopy) unless the seat file starts him upright
      ode_.seat_man_body().start_absent();
      Vec3 v_E;
      release_upright(d, man, v_E);
      if (sys.man.trail_risers_at_line_stretch && v_E.norm() > 1e-9)
        turn_point_toward(man, 0.5 * (sys.man.r_MRR + sys.man.r_MLR), -v_E.normalized());
      break;
    }
    case StartStage::line_stretch:
    case StartStage::release:
      throw std::logic_error("a seat system does not start at line_stretch or release (the loader refuses it)");
    case StartStage::seat_drogue: {
      // a drogue test: the seat/man in free flight, out of the cockpit (its drogue's
      // component trails the drogue behind it at line stretch)
      ode_.seat_man_body().start_free();
      Vec3 v_E;
      release_upright(d, y.data() + seat, v_E);
      break;
    }
  }
  return y;
}

void EjectionSeatComponent::release(const Release&, double* y) {
  // its dynamics' initial state holds the carrier's too; a shared carrier's is its own
  const std::vector<double> y0 = initial_state(man_->state(y));
  const std::size_t skip = carrier_ ? static_cast<std::size_t>(ode_.carrier_size()) : 0;
  std::copy(y0.begin() + static_cast<long>(skip), y0.end(), own(y) + skip);
}

// From handle pull, its timed events (appendix B times and the fitted delays).
void EjectionSeatComponent::on_start(double, double*, EventControl& ctl) {
  if (model_.settings.start != StartStage::handle_pull) return;
  const SeatSystem& sys = model_.system;
  const double t0 = sys.t_handle_pull_s;  // 0 alone; a sequenced ejection's delay
  const double at[timed_count] = {t0 + sys.t_CI_s, t0 + params_[Param::t_CU], t0 + params_[Param::t_RI],
                                  t0 + (params_[Param::t_RI] + sys.sbr_burn_time_s)};
  for (int k = 0; k < timed_count; ++k) schedule(ctl, at[k], k, timed_event_[k]);
}

void EjectionSeatComponent::on_witness(int i, double*, EventControl& ctl) {
  SeatManBodyDynamics& body = ode_.seat_man_body();
  const SeatManBodyDynamics::Witnesses& wb = body.witnesses();
  if (i == wb.catapult_separation) {
    body.catapult_separation();
  } else if (const int b = body.block_of(i); b >= 0) {
    if (body.block_exit(b)) ctl.log(rail_exit_event_);
  } else if (i == wb.dart_start) {
    body.dart_start();
  } else if (i == wb.dart_end) {
    body.dart_end();
  } else if (i == wb.ground) {
    ctl.stop("ground_impact");
  }
}

void EjectionSeatComponent::on_timed(int id, double* y, EventControl& ctl) {
  SeatManBodyDynamics& body = ode_.seat_man_body();
  switch (id) {
    case catapult_ignition: break;  // thrust builds against the lock
    case catapult_unlock: body.unlock(ode_.carrier_kinematics(ctl.t_s(), own(y)), own(y) + ode_.layout().seat); break;
    // (its sequencer's component senses the seat now and takes its decision-table row:
    // sim/components/sequencer.*)
    case sbr_ignition: body.sbr_ignition(); break;
    case sbr_burnout: body.sbr_burnout(); break;
    default: break;
  }
}

// Seat/man separation at riser stretch (sec. III.H-I): the man alone and the seat alone
// (components of their own) take the seat/man's state on this event, before the
// integrator restarts; the seat/man leaves the run. (The lanyard's cut at spreader-gun
// fire and at a bag's line stretch is the WORD's component's reaction.)
void EjectionSeatComponent::on_event(const std::string& name, double*, EventControl&) {
  if (name == separation_event_) ode_.seat_man_body().separate();
}

void EjectionSeatComponent::derivatives(double t, const double* y, double* dy) {
  take_outside_loads();
  ode_(t, own(y), own(dy));
  clear_outside_loads();
}

void EjectionSeatComponent::witness_values(double t, const double* y, double* g) const {
  ode_.guards(t, own(y), g);
}

bool EjectionSeatComponent::slice_active(int slice) const {
  const auto is = [&](int k) { return slice == layout_slices_[static_cast<std::size_t>(k)]; };
  if (is(0)) return true;
  if (is(1)) return ode_.seat_man_body().moving();
  return false;
}

// Quaternion normalisation (sec. III.B; rare, since A_SE is built from lambda/|lambda|)
// and the divergence check (finite states, no body faster than any escape-system body
// can be), its own slice only (a shared carrier's state is its component's to check).
bool EjectionSeatComponent::after_step(double, double* y) {
  try {
    double* s = own(y);
    const bool renormalised = normalise_quaternion(s + ode_.layout().seat);
    for (int i = ode_.carrier_shared() ? ode_.carrier_size() : 0; i < ode_.size(); ++i)
      if (!std::isfinite(s[i]))
        throw SimulationError(fmt::format("the state {} became {} (first non-finite quantity)", state_name(ode_, i), s[i]));
    if (ode_.seat_man_body().active()) {
      const double* v = s + ode_.layout().seat;  // u v w in body axes (a rotation keeps the norm)
      const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (speed > max_body_speed_ft_s)
        throw SimulationError(fmt::format("the seat/man reached {:.4g} ft/s (more than {:g} ft/s): the run diverged",
                                          speed, max_body_speed_ft_s));
    }
    return renormalised;
  } catch (const SimulationError& e) {
    if (name().empty()) throw;
    throw SimulationError(fmt::format("{}: {}", name(), e.what()));
  }
}

// The row of the instant its recorder last evaluated, made when a channel is first read
// (a run that records no rows never makes it: a fit's runs).
const std::vector<double>& EjectionSeatComponent::row() const {
  if (row_stale_at_) {
    recorder_.fill_row(*row_stale_at_, row_);
    row_stale_at_.reset();
  }
  return row_;
}

void EjectionSeatComponent::output_derivatives(double t, const double* y, double*) {
  take_outside_loads();
  recorder_.evaluate(t, own(y));
  clear_outside_loads();
  row_stale_at_ = t;
}

void EjectionSeatComponent::sample(double t) {
  recorder_.sample(t);
  seat_alone_peaks(t);
}
void EjectionSeatComponent::before_events(double t) {
  recorder_.before_events(t);
  seat_alone_peaks(t);
}
void EjectionSeatComponent::after_events(double t, const std::vector<HybridEvent>& now) {
  recorder_.after_events(t, now);
  seat_alone_peaks(t);
}
void EjectionSeatComponent::finish(double t, const std::string& end_reason) { recorder_.finish(t, end_reason); }

std::vector<std::string> EjectionSeatComponent::line_names() const {
  std::vector<std::string> v;
  for (const auto& l : SeatManDynamics::channel_table().lines()) v.push_back(prefix_ + l);
  return v;
}

}  // namespace icarus
