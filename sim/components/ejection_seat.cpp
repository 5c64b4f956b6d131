#include "sim/components/ejection_seat.hpp"

#include <fmt/format.h>

#include "sim/components/drogue.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/recovery_chute.hpp"
#include "sim/components/seat_alone.hpp"
#include "sim/components/sequencer.hpp"
#include "sim/components/word.hpp"

namespace icarus {

namespace {
// A carrier for the channel and event lists alone (no case: Environment::carrier null).
const Carrier& no_carrier() {
  static const Carrier c = Carrier::make_stand({0.0, 0.0});
  return c;
}
}  // namespace

std::unique_ptr<Component> EjectionSeatSpec::make(const ParameterSet& p, const Environment& env) const {
  return std::make_unique<EjectionSeatComponent>(*this, p, env);
}

void EjectionSeatSpec::make_into(std::vector<std::unique_ptr<Component>>& out, const ParameterSet& p,
                                 const Environment& env) const {
  EjectionSeatComponent::add_with_its_units(std::make_unique<EjectionSeatComponent>(*this, p, env), out);
}

void EjectionSeatComponent::add_with_its_units(std::unique_ptr<EjectionSeatComponent> seat,
                                               std::vector<std::unique_ptr<Component>>& out) {
  auto sequencer = std::make_unique<SequencerComponent>(*seat);
  auto drogue = std::make_unique<DrogueComponent>(*seat);
  auto word = std::make_unique<WordComponent>(*seat);
  auto chute = std::make_unique<RecoveryChuteComponent>(*seat);
  auto man = std::make_unique<ManAloneComponent>(*seat);
  auto alone = std::make_unique<SeatAloneComponent>(*seat);
  out.push_back(std::move(seat));
  out.push_back(std::move(sequencer));
  out.push_back(std::move(drogue));
  out.push_back(std::move(word));
  out.push_back(std::move(chute));
  out.push_back(std::move(man));
  out.push_back(std::move(alone));
}

EjectionSeatComponent::EjectionSeatComponent(const EjectionSeatSpec& spec, const ParameterSet& p,
                                             const Environment& env)
    : Component(spec.name),
      owned_model_(std::make_unique<const Model>(Model{spec.system, nullptr, env.carrier ? *env.carrier : no_carrier(),
                                                       env.settings ? *env.settings : CaseSettings{}, {}, {}})),
      model_(*owned_model_),
      params_(p),
      prefix_(spec.name + "."),
      seq_(model_, params_),
      recorder_(seq_, summary_, prefix_),
      row_(trajectory_channels().size(), nan()) {
  summary_.component = spec.name;
  declare(env.carrier != nullptr);
  publish_bodies(prefix_);
}

EjectionSeatComponent::EjectionSeatComponent(const Model& model, const ParameterSet& p)
    : Component(""),
      model_(model),
      params_(p),
      seq_(model_, params_),
      recorder_(seq_, summary_, prefix_),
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
                          {"drogue_container", s.drogue.r_SDC}};
}

// Its body's pose for the force elements tied to it (only when tied: otherwise it costs
// nothing), from the sequence's state.
void EjectionSeatComponent::kinematics(double, const double* y) {
  Body& b = seat_body_;
  b.active = seq_.seat_man_body().moving();
  if (b.referenced && b.active) b.set_rigid_state(own(y) + seq_.layout().seat, model_.settings.atmosphere);
}

void EjectionSeatComponent::take_outside_loads() {
  const Body& b = seat_body_;
  if (!b.active || (b.force_E.isZero(0.0) && b.moment_B.isZero(0.0))) return;
  outside_ = {b.force_E, b.moment_B};
  seq_.dynamics().take_outside_loads({&outside_});
}

void EjectionSeatComponent::clear_outside_loads() { seq_.dynamics().take_outside_loads({}); }

// Its seat alone's specific force into its summary, at the instants its recorder takes
// its own peaks (the assembly evaluated the seat alone just before).
void EjectionSeatComponent::seat_alone_peaks(double t) {
  if (seat_alone_ && seat_alone_->free()) summary_.seat_alone.update(t, seat_alone_->specific_force_g());
}

void EjectionSeatComponent::declare(bool shared_carrier) {
  // The sequence's state in its own layout (StateLayout), one slice per body, so the
  // integrator moves only the bodies present; the carrier's only when not shared.
  shared_carrier_ = shared_carrier;
  const StateLayout& L = seq_.layout();
  layout_slices_.assign(2, -1);
  if (L.seat > 0 && !shared_carrier) layout_slices_[0] = declare_state("carrier", L.seat);
  // each unit's slice as it declares it (sim/seat/*: state_size, body_name)
  int k = 1;
  for (const SeatSlice& sl : seq_.dynamics().slices())
    layout_slices_[static_cast<std::size_t>(k++)] = declare_state(
        fmt::format("{} ({})", sl.body, sl.size == 13 ? "u v w p q r lambda0-3 x y z" : "x y z xdot ydot zdot"),
        sl.size);
  // witnesses in the sequence's guard order (its reactions are found by index)
  for (const Witness& w : seq_.witnesses()) declare_witness(w.name, w.direction, w.logged);
  // every other event it can log, under its name (the logged witnesses' are declared
  // with them; each is listed once)
  for (const std::string& e : seq_.event_names()) declare_event(e);
  // channels: the seat system's, under its name ("pilot.seat.ax"), read from the row
  // its recorder fills at each instant the run records
  const auto& ch = trajectory_channels();
  for (std::size_t i = 1; i < ch.size(); ++i)
    declare_channel(prefix_ + ch[i].name, ch[i].unit, [this, i] { return row()[i]; });
}

void EjectionSeatComponent::connect(Assembly& assembly) {
  for (const auto& c : assembly.components()) {
    if (auto* sa = dynamic_cast<const SeatAloneComponent*>(c.get()); sa && &sa->seat() == this) seat_alone_ = sa;
    if (auto* ma = dynamic_cast<const ManAloneComponent*>(c.get()); ma && &ma->seat() == this) man_ = ma;
    if (auto* rc = dynamic_cast<const RecoveryChuteComponent*>(c.get()); rc && &rc->seat() == this) chute_ = rc;
    if (auto* dc = dynamic_cast<const DrogueComponent*>(c.get()); dc && &dc->seat() == this) drogue_ = dc;
    if (auto* wc = dynamic_cast<const WordComponent*>(c.get()); wc && &wc->seat() == this) word_ = wc;
    if (auto* sc = dynamic_cast<const SequencerComponent*>(c.get()); sc && &sc->seat() == this) sequencer_ = sc;
  }
  if (shared_carrier_) {
    for (const auto& c : assembly.components())
      if (auto* cc = dynamic_cast<const CarrierComponent*>(c.get())) carrier_ = cc;
    if (!carrier_) throw std::logic_error("ejection seat '" + name() + "': the assembly has no carrier component");
    if (carrier_->state_size() != seq_.dynamics().carrier_size())
      throw std::logic_error("ejection seat '" + name() + "': its carrier is not the assembly's");
    seq_.dynamics().read_carrier_from(&carrier_->published());  // a fixed address: its component's
  }
  if (!man_) throw std::logic_error("ejection seat '" + name() + "': the assembly has no man alone beside it");
  if (!chute_) throw std::logic_error("ejection seat '" + name() + "': the assembly has no recovery chute beside it");
  if (!drogue_) throw std::logic_error("ejection seat '" + name() + "': the assembly has no drogue beside it");
  if (!word_) throw std::logic_error("ejection seat '" + name() + "': the assembly has no WORD beside it");
  if (!sequencer_) throw std::logic_error("ejection seat '" + name() + "': the assembly has no sequencer beside it");
  // the sequence reads its man where his component keeps his state (the slices are
  // placed), its drogue's and its WORD's stages
  seq_.dynamics().connect_man(&man_->unit(), man_->slices().front().offset - base_offset());
  seq_.dynamics().connect_drogue(&drogue_->unit());
  seq_.dynamics().connect_word(&word_->unit());
  recorder_.read_man_from(&man_->unit(), &man_->outputs());
  recorder_.read_chute_from(&chute_->unit(), &chute_->outputs());
  recorder_.read_drogue_from(&drogue_->unit(), &drogue_->outputs());
  recorder_.read_word_from(&word_->unit(), &word_->outputs());
  recorder_.read_sequencer_from(&sequencer_->unit());
}

void EjectionSeatComponent::release(const Release&, double* y) {
  // the sequence's initial state holds the carrier's too; a shared carrier's is its own
  const std::vector<double> y0 = seq_.initial_state(man_->state(y));
  const std::size_t skip = carrier_ ? static_cast<std::size_t>(seq_.dynamics().carrier_size()) : 0;
  std::copy(y0.begin() + static_cast<long>(skip), y0.end(), own(y) + skip);
}

// The sequence's reactions run on its own state and control; what they log or schedule
// is passed on under the component's name and timed ids.
template <class F>
void EjectionSeatComponent::react(double* y, EventControl& ctl, F&& f) {
  EventControl inner(ctl.t_s());
  f(own(y), inner);
  ctl.forward(inner, prefix_, timed_base());
}

void EjectionSeatComponent::on_start(double, double* y, EventControl& ctl) {
  react(y, ctl, [&](double*, EventControl& c) {
    for (const TimedEventSpec& e : seq_.initial_timed_events()) c.schedule(e.t_s, e.id, e.name);
  });
}

void EjectionSeatComponent::on_witness(int i, double* y, EventControl& ctl) {
  react(y, ctl, [&](double* s, EventControl& c) { seq_.on_witness(i, s, c); });
}

void EjectionSeatComponent::on_timed(int id, double* y, EventControl& ctl) {
  react(y, ctl, [&](double* s, EventControl& c) { seq_.on_timed(id, s, c); });
}

void EjectionSeatComponent::on_event(const std::string& name, double*, EventControl&) {
  if (name.size() > prefix_.size() && name.compare(0, prefix_.size(), prefix_) == 0)
    seq_.on_chute_event(name.substr(prefix_.size()));
}

void EjectionSeatComponent::derivatives(double t, const double* y, double* dy) {
  take_outside_loads();
  seq_.derivatives(t, own(y), own(dy));
  clear_outside_loads();
}

void EjectionSeatComponent::witness_values(double t, const double* y, double* g) const {
  seq_.witness_values(t, own(y), g);
}

bool EjectionSeatComponent::slice_active(int slice) const {
  const auto is = [&](int k) { return slice == layout_slices_[static_cast<std::size_t>(k)]; };
  if (is(0)) return true;
  if (is(1)) return seq_.seat_man_body().moving();
  return false;
}

bool EjectionSeatComponent::after_step(double t, double* y) {
  try {
    return seq_.after_step(t, own(y));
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

}  // namespace icarus
