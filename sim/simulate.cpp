#include "sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "sim/analysis/descent.hpp"
#include "sim/analysis/dri.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/components/seat_recorder.hpp"
#include "sim/components/canopy.hpp"
#include "sim/components/carrier.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/line.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/core/units.hpp"

namespace icarus {

namespace {

// "parameters away from nominal: k_SRC = 1e+07 (nominal 400)", or "all parameters nominal".
std::string describe_overrides(const Model& model, const ParameterSet& p) {
  const ParameterSet nominal = model.nominal();
  std::string s;
  p.for_each([&](const ParamId& id, double v) {
    const double n = nominal.has(id) ? nominal[id] : std::numeric_limits<double>::quiet_NaN();
    if (v != n) s += fmt::format("{}{} = {:g} (nominal {:g})", s.empty() ? "" : ", ", param_name(id), v, n);
  });
  return s.empty() ? "all parameters nominal" : "parameters away from nominal: " + s;
}

void check_parameters(const ParameterSet& p) {
  p.for_each([](const ParamId& id, double v) {
    if (const std::string err = check_value(id, v); !err.empty()) throw SimulationError("parameter " + err);
  });
}

}  // namespace


namespace {

// Resource guard: one more row may not take the output past SimOptions::max_output_bytes,
// counted as what the run holds at its end: each value in memory (8 bytes) and as CSV
// text (a %.10g cell and its comma: 6.6 bytes on average in a zero/zero trajectory, 8 counted), so that
// the resident memory stays near the limit (issue 33: a 2 GiB limit on the doubles alone
// let a run reach 3.1 GB with its CSV).
void check_output_limit(const Trajectory& traj, const SimOptions& opt, double t, double rate, double t_end) {
  constexpr std::size_t bytes_per_value = sizeof(double) + 8;
  const std::size_t ncol = traj.channels.size();
  if ((traj.data.size() + ncol) * bytes_per_value > opt.max_output_bytes)
    throw SimulationError(fmt::format(
        "the trajectory reached the output limit of {} MiB (its values in memory and as CSV) at t = {:.6g} s ({} rows of {} channels at {:g} Hz, end "
        "time {:g} s); lower output.rate_hz or end.time_s, or raise the limit (--max-output-mb)",
        opt.max_output_bytes >> 20, t, traj.data.size() / ncol, ncol, rate, t_end));
}

}  // namespace

namespace {

// Watches a run of an assembly: rows from the channels its components declare, the
// peaks of each rigid body's specific force and of each line's tension, the apex, the
// first main canopy's full inflation (main_canopies).
class AssemblyRecorder : public HybridObserver {
 public:
  // The canopies the system descends under at the end: every canopy but the stages
  // before them (docs/architecture.md "Summary"): one whose event another canopy's
  // deployment waits for (a drogue whose full inflation starts the main's timer, R-2),
  // or whose every line is cut on an event (a drogue let go as the main opens). None
  // left (each is a stage of another): all of them.
  static std::vector<const CanopyComponent*> main_canopies(Assembly& a) {
    const auto canopies = a.parts<const CanopyComponent>();
    const auto lines = a.parts<const LineComponent>();
    std::vector<const CanopyComponent*> mains;
    for (const CanopyComponent* cn : canopies) {
      bool stage = false;
      for (const CanopyComponent* other : canopies) stage = stage || (other != cn && other->waits_for(*cn));
      const Body* body = a.find_body(cn->name());
      int tied = 0, cut = 0;
      for (const LineComponent* l : lines)
        if (l->ties(body)) {
          ++tied;
          cut += l->spec().cut_on.empty() ? 0 : 1;
        }
      if (!stage && (tied == 0 || cut < tied)) mains.push_back(cn);
    }
    return mains.empty() ? canopies : mains;
  }

  AssemblyRecorder(Assembly& a, const SimOptions& opt, Trajectory& traj, double rate, double t_end)
      : a_(a), opt_(opt), traj_(traj), rate_(rate), t_end_(t_end) {
    for (const RigidBodyComponent* rb : a.parts<const RigidBodyComponent>()) {
      bodies_.push_back(rb);
      traj.summary.body_peaks.push_back({rb->name(), PeakSet{}});
    }
    for (const LineComponent* l : a.parts<const LineComponent>())
      if (!l->spec().owner_has_its_peak) {  // (a seat's lines: their peaks are its summary's)
        lines_.push_back(l);
        traj.summary.line_peaks.push_back({l->name(), PeakValue{}});
      }
    seats_ = a.parts<EjectionSeatComponent>();
    const std::vector<const CanopyComponent*> mains = main_canopies(a);
    if (!mains.empty()) {
      canopy_ = mains.front();
      first_canopy_ = canopy_->name();
      canopy_body_ = a.find_body(canopy_->name());
    }
    // the descent is read on the first main canopy and the rigid body it hangs from, with
    // every main canopy that body carries (a cluster: their lines' pull together carry it)
    if (canopy_)
      for (const auto* rb : bodies_)
        if (&rb->body() == canopy_->carrier()) carried_ = rb;
    for (const CanopyComponent* cn : a.parts<const CanopyComponent>()) {
      if (canopy_ && cn->carrier() == canopy_->carrier() && std::find(mains.begin(), mains.end(), cn) != mains.end())
        cluster_.push_back({cn, a.find_body(cn->name())});
      canopies_.push_back({cn, a.find_body(cn->name())});
      Summary::CanopyMilestones c;
      c.name = cn->name();
      traj.summary.canopies.push_back(c);
    }
    for (const auto* l : lines_)
      for (const auto& [cn, body] : cluster_)
        if (l->ties(body)) {
          canopy_lines_.push_back(l);
          break;
        }
    for (const auto& ch : a.channels()) traj.channels.push_back({ch.name, ch.unit});
  }
  void on_sample(double t, const double* y) override {
    observe(t, y);
    track_descent(t);
    for (auto* s : seats_) s->sample(t);
    if (opt_.record) push_row(t, false);
  }
  void on_before_events(double t, const double* y) override {
    observe(t, y);
    for (auto* s : seats_) s->before_events(t);
    if (opt_.rows_at_events && opt_.record) push_row(t, true);
  }
  void on_after_events(double t, const double* y, const std::vector<HybridEvent>& now) override {
    observe(t, y);
    for (auto* s : seats_) s->after_events(t, now);
    for (const auto& e : now)
      if (!first_canopy_.empty() && e.name == first_canopy_ + ".full_inflation" && !traj_.summary.full_inflation) {
        traj_.summary.full_inflation = true;
        traj_.summary.full_inflation_t_s = t;
        traj_.summary.full_inflation_altitude_ft = canopy_body_->r_E.y();
      }
    for (std::size_t i = 0; i < canopies_.size(); ++i) {
      Summary::CanopyMilestones& c = traj_.summary.canopies[i];
      for (const auto& e : now)
        if (!c.full_inflation && e.name == c.name + ".full_inflation") {
          c.full_inflation = true;
          c.full_inflation_t_s = t;
          c.full_inflation_altitude_ft = canopies_[i].second->r_E.y();
        }
    }
    if (opt_.rows_at_events && opt_.record) push_row(t, true);
  }
  void finish(double t, const double* y, bool on_grid, const std::string& end_reason) {
    if (opt_.record && !on_grid) {
      const std::size_t nr = traj_.rows();
      if (nr == 0 || std::abs(traj_.at(nr - 1, 0) - t) > 1e-12) on_sample(t, y);
    }
    a_.evaluate(t, y);
    Summary& sm = traj_.summary;
    if (!bodies_.empty()) sm.final_descent_rate_ft_s = -bodies_.front()->body().v_E.y();
    sm.t_end_s = t;
    sm.end_reason = end_reason;
    descent_.finish(t, sm);
    if (lone_seat()) {
      // a seat system run alone: the run's summary is its seat's, with the peaks of the
      // lines its seat's summary does not keep (the bridle's second leg, docs P-12)
      seats_.front()->finish(t, end_reason);
      auto lines = std::move(sm.line_peaks);
      sm = seats_.front()->summary();
      sm.line_peaks = std::move(lines);
      return;
    }
    for (auto* s : seats_) {
      s->finish(t, end_reason);
      sm.seats.push_back(s->summary());
      sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, s->summary().apex_altitude_ft);
    }
    if (!seats_.empty()) {
      // a system of seats (with or without bodies beside them: a survival kit on a
      // line): the run's descent rate is the first seat's man's, and its full inflation
      // the first seat's canopy's unless the system has a canopy of its own
      const Summary& first = sm.seats.front();
      sm.final_descent_rate_ft_s = first.final_descent_rate_ft_s;
      if (!canopy_ && !sm.full_inflation && first.full_inflation) {
        sm.full_inflation = true;
        sm.full_inflation_t_s = first.full_inflation_t_s;
        sm.full_inflation_altitude_ft = first.full_inflation_altitude_ft;
        sm.canopy_carrying = first.canopy_carrying;
        sm.canopy_carrying_t_s = first.canopy_carrying_t_s;
        sm.canopy_carrying_altitude_ft = first.canopy_carrying_altitude_ft;
        sm.steady_descent = first.steady_descent;
        sm.steady_descent_t_s = first.steady_descent_t_s;
        sm.steady_descent_altitude_ft = first.steady_descent_altitude_ft;
        sm.steady_descent_rate_ft_s = first.steady_descent_rate_ft_s;
      }
    }
  }

 private:
  bool lone_seat() const { return seats_.size() == 1 && seats_.front()->name().empty(); }
  void observe(double t, const double* y) {
    a_.evaluate(t, y);
    Summary& sm = traj_.summary;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const Body& b = bodies_[i]->body();
      if (!b.active) continue;
      sm.apex_altitude_ft = std::max(sm.apex_altitude_ft, b.r_E.y());
      sm.body_peaks[i].second.update(t, bodies_[i]->specific_force_g());
    }
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const double T = lines_[i]->tension_lbf();
      if (T > sm.line_peaks[i].second.value) sm.line_peaks[i].second = {T, t};
    }
    for (std::size_t i = 0; i < canopies_.size(); ++i) {
      const double S = canopies_[i].first->drag_area_ft2();
      if (S > sm.canopies[i].drag_area_ft2.value) sm.canopies[i].drag_area_ft2 = {S, t};
    }
  }
  // docs/formulation.md "The descent as an engineer reads it", on the payload
  void track_descent(double t) {
    if (!carried_) return;
    for (const auto& [cn, body] : cluster_)
      if (cn->stage() != CanopyComponent::Stage::inflated) return;  // a cluster: every canopy full
    const Body& b = carried_->body();
    DescentRow r;
    r.t_s = t;
    r.canopy_altitude_ft = cluster_.front().second->r_E.y();  // (the lowest canopy: each above the load)
    r.system_weight_lbf = carried_->weight_lbf();
    for (const auto& [cn, body] : cluster_) {
      r.canopy_altitude_ft = std::min(r.canopy_altitude_ft, body->r_E.y());
      r.system_weight_lbf += cn->weight_lbf();
      r.drag_area_ft2 += cn->drag_area_ft2();
    }
    r.body_altitude_ft = b.r_E.y();
    for (const auto* l : canopy_lines_) r.line_tension_lbf += l->tension_lbf();
    r.body_weight_lbf = carried_->weight_lbf();
    r.density_slug_ft3 = b.air.density_slug_ft3;
    r.descent_rate_ft_s = -b.v_E.y();
    descent_.update(r, traj_.summary);
  }
  void push_row(double t, bool event_row) {
    check_output_limit(traj_, opt_, t, rate_, t_end_);
    // a group of channels is written in one call (a vector computed once a row)
    const auto& chs = a_.channels();
    const std::size_t base = traj_.data.size();
    traj_.data.resize(base + chs.size());
    double* out = traj_.data.data() + base;
    for (std::size_t i = 0; i < chs.size();) {
      const ChannelSpec& ch = chs[i];
      if (ch.write) {
        ch.write(out + i);
        i += static_cast<std::size_t>(ch.group);
      } else {
        out[i++] = ch.value();
      }
    }
    if (opt_.rows_at_events) traj_.event_row.push_back(event_row ? 1 : 0);
  }

  Assembly& a_;
  const SimOptions& opt_;
  Trajectory& traj_;
  double rate_, t_end_;
  std::vector<const RigidBodyComponent*> bodies_;
  std::vector<const LineComponent*> lines_;
  std::vector<EjectionSeatComponent*> seats_;  // each keeps its own outputs and summary
  std::vector<std::pair<const CanopyComponent*, const Body*>> canopies_;  // every canopy, its body
  std::string first_canopy_;
  const Body* canopy_body_ = nullptr;
  const CanopyComponent* canopy_ = nullptr;
  const RigidBodyComponent* carried_ = nullptr;  // the body the first canopy's pack is on
  // the canopies that body carries (the first canopy first) and their lines
  std::vector<std::pair<const CanopyComponent*, const Body*>> cluster_;
  std::vector<const LineComponent*> canopy_lines_;
  DescentWatch descent_;
};

struct RunSetup {
  StepControl step;
  double t_end, rate;
  HybridOptions hybrid;
};
RunSetup run_setup(const Model& model, const SimOptions& opt) {
  RunSetup r;
  r.step = opt.step.value_or(model.settings.step);
  r.t_end = opt.end_time_s.value_or(model.settings.end_time_s);
  r.rate = opt.output_rate_hz > 0 ? opt.output_rate_hz : model.settings.output_rate_hz;
  for (std::size_t i = 0; i < opt.sample_times.size(); ++i)
    if (!(opt.sample_times[i] >= 0.0) || (i > 0 && opt.sample_times[i] < opt.sample_times[i - 1]))
      throw std::invalid_argument("SimOptions::sample_times must be non-negative and non-decreasing");
  HybridOptions& ho = r.hybrid;
  ho.step = r.step;
  ho.t_end_s = r.t_end;
  ho.sample_times = opt.sample_times;  // empty: the regular grid k / rate
  ho.sample_interval_s = 1.0 / r.rate;
  ho.observe_events = true;            // the peaks see both sides of every event
  ho.end_event = model.settings.end_event;
  ho.end_delay_s = model.settings.end_delay_s;
  ho.event_tolerance_s = 1e-13;
  return r;
}

// reserve at most 64k rows: the end time is an upper bound (an end event or ground
// impact usually comes first), so a long one must not allocate up front
void reserve_rows(Trajectory& traj, const SimOptions& opt, const RunSetup& r) {
  if (opt.record)
    traj.data.reserve(std::min<std::size_t>(opt.sample_times.empty()
                                                ? static_cast<std::size_t>(std::min(r.t_end * r.rate, 1e9) + 8)
                                                : opt.sample_times.size(),
                                            std::size_t{1} << 16) *
                      traj.channels.size());
}

// The general integrator on one run; a failure is reported where it happened, with
// what was set away from nominal (a blow-up is reported where it starts, not as its
// downstream symptom).
HybridResult run_hybrid(HybridSystem& sys, std::vector<double> y0, std::vector<TimedEventSpec> timed,
                        const RunSetup& setup, HybridObserver& observer, const Model& model, const ParameterSet& params) {
  try {
    return integrate_hybrid(sys, 0.0, std::move(y0), std::move(timed), setup.hybrid, &observer);
  } catch (const HybridError& e) {
    throw SimulationError(fmt::format("at t = {:.6g} s: {}; {}", e.t_s, e.what(), describe_overrides(model, params)));
  }
}

// The integrator's events, counts and final state into the trajectory.
void take_result(Trajectory& traj, HybridResult& res, long rhs_evaluations) {
  for (const auto& e : res.events) traj.events.push_back({e.name, e.t_s});
  traj.stats.steps_accepted = res.stats.steps_accepted;
  traj.stats.steps_rejected = res.stats.steps_rejected;
  traj.stats.events = res.stats.events;
  traj.stats.rhs_evaluations = rhs_evaluations;
  traj.state_at_end = std::move(res.y);
}

}  // namespace

std::unique_ptr<Assembly> make_assembly(const Model& model, const ParameterSet& params, const Environment& env) {
  if (model.assembly) return std::make_unique<Assembly>(*model.assembly, params, env);
  std::vector<std::unique_ptr<Component>> parts;
  parts.push_back(std::make_unique<CarrierComponent>(model.carrier));
  EjectionSeatComponent::add_with_its_units(std::make_unique<EjectionSeatComponent>(model, params), parts);
  return std::make_unique<Assembly>(std::move(parts), env);
}

std::vector<Channel> model_channels(const Model& model) {
  const ParameterSet p = model.nominal();
  const auto assembly = make_assembly(model, p, Environment{});
  std::vector<Channel> out;
  for (const auto& ch : assembly->channels()) out.push_back({ch.name, ch.unit});
  return out;
}

// The parameters the model's components read (each declares its own), for a seat
// system run alone as for a system of components.
std::vector<ParamId> bound_parameters(const Model& model) {
  return make_assembly(model, model.nominal(), Environment{})->parameters();
}

const std::string& system_name(const Model& model) {
  return model.assembly ? model.assembly->name : model.system.name;
}

std::vector<std::string> model_event_names(const Model& model) {
  return make_assembly(model, model.nominal(), Environment{})->event_names();
}

// A short composition: the model's components in an assembly (a seat system file run
// alone is one ejection seat with no name), the recorder as the integrator's observer,
// the general event integrator between them. A system of components is released at
// line stretch or packed, each canopy deploying by its own sequence (docs R-1); an
// ejection seat starts from handle pull in its carrier or at the case's stage.
Trajectory simulate(const Model& model, const ParameterSet& params, const SimOptions& opt) {
  check_parameters(params);
  const RunSetup setup = run_setup(model, opt);
  const Environment env{model.settings.atmosphere, model.settings.wind_efcs_ft_s, model.settings.terrain_elevation_ft,
                        &model.carrier, &model.settings};
  const std::unique_ptr<Assembly> built = make_assembly(model, params, env);
  Assembly* assembly = built.get();
  const DropStart& d = model.settings.drop;
  std::vector<double> y0 = assembly->release_state({d.true_airspeed_ft_s, d.altitude_ft, d.flight_path_rad,
                                                     d.heading_rad, model.settings.start == StartStage::release});
  Trajectory traj;
  AssemblyRecorder recorder(*assembly, opt, traj, setup.rate, setup.t_end);
  reserve_rows(traj, opt, setup);
  HybridResult res = run_hybrid(*assembly, std::move(y0), {}, setup, recorder, model, params);
  recorder.finish(res.t_s, res.y.data(), !opt.sample_times.empty(), res.end_reason);
  take_result(traj, res, assembly->evaluations());
  if (opt.at_end) opt.at_end(*assembly);
  return traj;
}

}  // namespace icarus
