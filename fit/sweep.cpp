#include "fit/sweep.hpp"

#include "fit/population.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <mutex>
#include <random>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include "fit/problem.hpp"
#include "fit/validated.hpp"
#include "sim/config/loader.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/core/atmosphere.hpp"
#include "sim/core/units.hpp"
#include "sim/simulate.hpp"

namespace icarus::fit {

namespace fs = std::filesystem;
using config::MapReader;

namespace {
constexpr double sweep_nan = std::numeric_limits<double>::quiet_NaN();

// The axes a sweep may vary, with their units and their range.
struct AxisKind {
  const char* key;
  const char* unit;
  double lo, hi;
};
constexpr AxisKind axis_kinds[] = {
    {"speed_keas", "kt", 0.0, 2000.0},           {"altitude_ft", "ft", -1000.0, 100000.0},
    {"flight_path_deg", "deg", -90.0, 90.0},     {"sink_rate_ft_s", "ft/s", -2000.0, 2000.0},
    {"bank_deg", "deg", -180.0, 180.0},          {"roll_rate_deg_s", "deg/s", -720.0, 720.0},
    {"angle_of_attack_deg", "deg", -90.0, 90.0}, {"wind_x_ft_s", "ft/s", -500.0, 500.0},
    {"wind_z_ft_s", "ft/s", -500.0, 500.0},      {"crew_weight_lbf", "lb", 50.0, 500.0},
};
const AxisKind* find_axis(const std::string& key) {
  for (const auto& a : axis_kinds)
    if (key == a.key) return &a;
  return nullptr;
}
constexpr std::size_t max_points = 100000;

SweepSpec load_unguarded(const std::string& path) {
  config::ErrorList errors;
  SweepSpec s;
  s.path = path;
  const auto root = config::load_yaml_file(path, errors);
  if (!root) throw config::ConfigException(errors);
  const fs::path dir = fs::path(path).parent_path();
  MapReader r(*root, "", path, errors);
  config::expect_schema(r, "icarus-sweep/1");
  s.name = r.string_or("name", fs::path(path).stem().string());
  auto resolve = [&](const std::string& p) {
    return (fs::path(p).is_absolute() ? fs::path(p) : dir / p).lexically_normal().string();
  };
  const std::string c = r.string("case");
  if (!c.empty()) {
    s.case_path = resolve(c);
    std::error_code ec;
    if (!fs::is_regular_file(s.case_path, ec))
      r.error("case", fmt::format("no case file '{}' (resolved against the spec's folder)", s.case_path));
  }
  if (r.has("params")) {
    s.params_dir = resolve(r.string("params"));
    if (parameter_set_file(s.params_dir).empty())
      r.error("params", fmt::format("'{}' is neither a validated case's folder (validated.yaml) nor a fit folder (fit.json)",
                                    s.params_dir));
  }
  if (auto set = r.optional_map("set")) {
    for (const std::string& id : set->keys()) {
      const auto p = find_param(id);
      const double v = set->number(id);
      if (!p) set->error(id, fmt::format("unknown parameter '{}' (icarus params lists them)", id));
      else if (!param_info(p->role).contains(v))
        set->error(id, fmt::format("{:g} is outside the range of {}, {}", v, id, describe_range(param_info(p->role))));
      else s.set.push_back({*p, v});
    }
    set->finish();
  }
  if (r.has("end_time_s")) s.end_time_s = r.number("end_time_s", config::positive());
  if (r.has("end_after_full_inflation_s"))
    s.end_after_full_inflation_s = r.number("end_after_full_inflation_s", config::between(0, 1e6));
  if (auto m = r.optional_map("minimum_safe_altitude")) {
    SweepSpec::MinimumSafeAltitude msa;
    msa.clearance_ft = m->number_or("clearance_ft", 0.0, config::between(-1000, 100000));
    const auto b = m->numbers("altitude_ft", 2);
    if (b.size() != 2 || !(b[1] > b[0])) m->error("altitude_ft", "expected the bracket [lowest, highest], ft");
    else msa.lo_ft = b[0], msa.hi_ft = b[1];
    msa.tolerance_ft = m->number_or("tolerance_ft", 5.0, config::positive());
    m->finish();
    s.minimum_safe_altitude = msa;
  }
  if (auto m = r.optional_map("monte_carlo")) {
    SweepSpec::MonteCarlo mc;
    const double n = m->number("samples", config::between(1, 1e6));
    mc.samples = static_cast<int>(n);
    if (static_cast<double>(mc.samples) != n) m->error("samples", "expected a whole number of samples");
    const double seed = m->number_or("seed", 1.0, config::between(0, 9007199254740992.0));
    mc.seed = static_cast<std::uint64_t>(seed);
    if (static_cast<double>(mc.seed) != seed) m->error("seed", "expected a whole number in [0, 2^53]");
    mc.clearance_ft = m->number_or("clearance_ft", 0.0, config::between(-1000, 100000));
    if (m->has("until_ci")) {
      std::string why;
      mc.until_ci = parse_until_ci(m->string("until_ci"), &why);
      if (!mc.until_ci) m->error("until_ci", why);
    }
    const std::string cov = m->string_or("covariance", "true");
    if (cov != "true" && cov != "false") m->error("covariance", fmt::format("expected true or false, found '{}'", cov));
    mc.covariance = cov == "true";
    if (auto d = m->optional_map("dispersions")) {
      for (const std::string& id : d->keys()) {
        const auto q = find_param(id);
        // the wind: a component of the case's wind_ft_s (EFCS), as the wind axes
        const int wind = id == "wind_x_ft_s" ? 0 : id == "wind_z_ft_s" ? 2 : -1;
        const bool crew = id == "crew_weight_lbf";  // the case's crew.weight_lbf (the loader's apply_crew_weight)
        const AxisKind* wind_kind = wind < 0 && !crew ? nullptr : find_axis(id);
        MapReader dm = d->map(id);
        SweepSpec::Dispersion disp{q.value_or(ParamId(Param::count)), wind};
        disp.crew = crew;
        if (!q && wind < 0 && !crew)
          d->error(id, fmt::format("unknown parameter '{}' (icarus params lists them; or wind_x_ft_s, wind_z_ft_s, "
                                   "crew_weight_lbf)",
                                   id));
        if (dm.has("sd") == dm.has("uniform")) {
          dm.error("sd", "give sd (normal about the run's value) or uniform: [lo, hi], one of them");
        } else if (dm.has("sd")) {
          disp.sd = dm.number("sd", config::positive());
        } else {
          const auto u = dm.numbers("uniform", 2);
          disp.uniform = true;
          if (u.size() != 2 || !(u[1] > u[0])) dm.error("uniform", "expected [lo, hi] with hi > lo");
          else if (q && !(param_info(q->role).contains(u[0]) && param_info(q->role).contains(u[1])))
            dm.error("uniform", fmt::format("outside the range of {}, {}", id, describe_range(param_info(q->role))));
          else if (wind_kind && !(u[0] >= wind_kind->lo && u[1] <= wind_kind->hi))
            dm.error("uniform", fmt::format("outside [{:g}, {:g}] {}, what the case takes", wind_kind->lo, wind_kind->hi,
                                            wind_kind->unit));
          else disp.lo = u[0], disp.hi = u[1];
        }
        dm.finish();
        if (q || wind >= 0 || crew) mc.dispersions.push_back(disp);
      }
      d->finish();
    }
    if (m->has("population")) {
      // a campaign's population (icarus fit, `population: true`), read now: its errors are
      // the file's, at their lines
      mc.population_path = resolve(m->string("population"));
      const PopulationDraw pd = load_population(mc.population_path);
      for (std::size_t a = 0; a < pd.ids.size(); ++a) {
        const ParamId q = *find_param(pd.ids[a]);
        if (std::any_of(mc.dispersions.begin(), mc.dispersions.end(), [&](const auto& x) { return x.id == q; }))
          m->error("population", fmt::format("{} is in the population and in dispersions: give it in one of them",
                                             pd.ids[a]));
        mc.population_ids.push_back(q);
      }
      mc.population_mean = pd.mean;
      mc.population_lo = pd.lower;
      mc.population_hi = pd.upper;
      mc.population_cov = pd.covariance();
    }
    m->finish();
    s.monte_carlo = mc;
  }
  if (auto axes = r.optional_map("axes")) {
    for (const std::string& key : axes->keys()) {
      const AxisKind* kind = find_axis(key);
      if (!kind) {
        axes->error(key, "unknown axis (speed_keas, altitude_ft, flight_path_deg, sink_rate_ft_s, bank_deg, "
                         "roll_rate_deg_s, angle_of_attack_deg, wind_x_ft_s, wind_z_ft_s, crew_weight_lbf)");
        axes->node(key);
        continue;
      }
      SweepAxis a{key, kind->unit, {}};
      const YAML::Node n = axes->node(key);
      if (n.IsMap()) {  // {from, to, step}: a grid, both ends in it
        MapReader g(n, axes->key_path(key), path, errors);
        const double from = g.number("from"), to = g.number("to"), step = g.number("step", config::positive());
        if (to < from) g.error("to", "the grid must end at or after its start");
        else if (step > 0 && (to - from) / step > static_cast<double>(max_points))
          g.error("step", fmt::format("more than {} values", max_points));
        else if (step > 0)
          for (long k = 0; from + static_cast<double>(k) * step <= to + 1e-9 * step; ++k)
            a.values.push_back(from + static_cast<double>(k) * step);
        g.finish();
      } else {
        a.values = axes->numbers(key, 1);
      }
      for (double v : a.values)
        if (!(v >= kind->lo && v <= kind->hi)) {
          axes->error(key, fmt::format("{:g} {} is outside [{:g}, {:g}]", v, kind->unit, kind->lo, kind->hi));
          break;
        }
      for (std::size_t i = 1; i < a.values.size(); ++i)
        if (a.values[i] == a.values[i - 1] || std::find(a.values.begin(), a.values.begin() + static_cast<long>(i),
                                                        a.values[i]) != a.values.begin() + static_cast<long>(i)) {
          axes->error(key, fmt::format("{:g} is listed twice", a.values[i]));
          break;
        }
      s.axes.push_back(std::move(a));
    }
    axes->finish();
  } else {
    r.error("axes", "missing required key 'axes' (at least one axis to vary)");
  }
  bool flight_path = false, sink = false;
  for (const auto& a : s.axes) {
    flight_path |= a.key == "flight_path_deg";
    sink |= a.key == "sink_rate_ft_s";
    if (a.key == "altitude_ft" && s.minimum_safe_altitude)
      r.error("axes", "altitude_ft is what minimum_safe_altitude finds: it may not be an axis as well");
  }
  if (flight_path && sink) r.error("axes", "give flight_path_deg or sink_rate_ft_s, not both (one sets the other)");
  if (s.monte_carlo && s.minimum_safe_altitude)
    r.error("monte_carlo", "a Monte Carlo of a minimum-safe-altitude search is not built yet: give one of them");
  if (s.monte_carlo && s.monte_carlo->covariance && s.params_dir.empty())
    r.error("monte_carlo", "covariance: true draws a validated case's parameters: give params (or covariance: false)");
  if (s.point_count() > max_points)
    r.error("axes", fmt::format("{} points: more than {} (split the sweep)", s.point_count(), max_points));
  r.finish();
  if (!errors.empty()) throw config::ConfigException(errors);
  // the base case must load, and eject from an aircraft
  const Model base = config::load_case(s.case_path);
  config::ErrorList e;
  if (base.settings.start != StartStage::handle_pull || base.carrier.kind() != CarrierKind::aircraft)
    e.add(path, root->Mark(), "case",
          fmt::format("the base case {} does not eject from an aircraft (a sled, a stand or a later stage): a sweep "
                      "varies an aircraft's flight condition at handle pull",
                      s.case_path));
  const bool crew_axis = std::any_of(s.axes.begin(), s.axes.end(), [](const auto& a) { return a.key == "crew_weight_lbf"; });
  const bool crew_dispersed = s.monte_carlo && std::any_of(s.monte_carlo->dispersions.begin(), s.monte_carlo->dispersions.end(),
                                                           [](const auto& d) { return d.crew; });
  if ((crew_axis || crew_dispersed) && base.assembly)
    e.add(path, root->Mark(), crew_axis ? "axes.crew_weight_lbf" : "monte_carlo.dispersions.crew_weight_lbf",
          fmt::format("the base case's system {} is a system of components: a crew weight recomposes a seat system file "
                      "run alone", base.system_file));
  if (s.end_after_full_inflation_s) {
    const auto names = model_event_names(base);
    if (std::find(names.begin(), names.end(), "full_inflation") == names.end())
      e.add(path, (*root)["end_after_full_inflation_s"].Mark(), "end_after_full_inflation_s",
            "the base case's system logs no full_inflation event to count from");
  }
  if (s.monte_carlo && s.monte_carlo->covariance && !s.params_dir.empty())
    s.monte_carlo->bootstrap_refits = load_parameter_set(s.params_dir).bootstrap.size();
  const std::vector<ParamId> bound = bound_parameters(base);
  for (const auto& [q, v] : s.set)
    if (std::find(bound.begin(), bound.end(), q) == bound.end())
      e.add(path, root->Mark(), "set." + param_name(q),
            fmt::format("the base case's system does not bind {}: it would change nothing", param_name(q)));
  if (s.monte_carlo)
    for (const auto& d : s.monte_carlo->dispersions)
      if (d.wind_axis < 0 && !d.crew && std::find(bound.begin(), bound.end(), d.id) == bound.end())
        e.add(path, root->Mark(), "monte_carlo.dispersions." + param_name(d.id),
              fmt::format("the base case's system does not bind {}: it would change nothing", param_name(d.id)));
  if (s.monte_carlo)
    for (const ParamId& q : s.monte_carlo->population_ids) {
      if (std::find(bound.begin(), bound.end(), q) == bound.end())
        e.add(path, root->Mark(), "monte_carlo.population",
              fmt::format("{}: the base case's system does not bind {}: drawing it would change nothing",
                          s.monte_carlo->population_path, param_name(q)));
      if (std::any_of(s.set.begin(), s.set.end(), [&](const auto& x) { return x.first == q; }))
        e.add(path, root->Mark(), "monte_carlo.population",
              fmt::format("{} is held by set: and drawn from the population {}; give it in one of them",
                          param_name(q), s.monte_carlo->population_path));
    }
  if (!e.empty()) throw config::ConfigException(e);
  return s;
}

// A case's crew.weight_lbf (the loader's apply_crew_weight, docs P-16).
void set_crew_weight(YAML::Node& n, double weight_lbf) {
  YAML::Node c = n["crew"];
  if (!c.IsMap()) c = YAML::Node(YAML::NodeType::Map);
  c["weight_lbf"] = weight_lbf;
  n["crew"] = c;
}

// The base case's YAML with point's numbers put into its carrier.aircraft and its wind.
YAML::Node point_case(const YAML::Node& base, const SweepSpec& spec, const std::vector<double>& coords,
                      std::optional<double> altitude_ft) {
  YAML::Node n = YAML::Clone(base);
  YAML::Node a = n["carrier"]["aircraft"];
  auto set_only = [&](const char* key, double v, std::initializer_list<const char*> twins) {
    for (const char* t : twins) a.remove(t);
    a[key] = v;
  };
  std::optional<double> sink;
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const std::string& k = spec.axes[i].key;
    const double v = coords[i];
    if (k == "speed_keas") set_only("speed_keas", v, {"speed_ktas", "speed_eas_m_s", "speed_tas_m_s"});
    else if (k == "altitude_ft") set_only("altitude_ft", v, {"altitude_m"});
    else if (k == "flight_path_deg") set_only("flight_path_deg", v, {}), a.remove("load_factor");
    else if (k == "sink_rate_ft_s") sink = v;
    else if (k == "bank_deg") set_only("bank_deg", v, {});
    else if (k == "roll_rate_deg_s") set_only("roll_rate_deg_s", v, {});
    else if (k == "angle_of_attack_deg") set_only("angle_of_attack_deg", v, {});
    else if (k == "crew_weight_lbf") set_crew_weight(n, v);
    else if (k == "wind_x_ft_s" || k == "wind_z_ft_s") {
      YAML::Node w = n["wind_ft_s"];
      if (!w.IsMap()) w = YAML::Node(YAML::NodeType::Map);
      w[k == "wind_x_ft_s" ? "x" : "z"] = v;
      n.remove("wind_m_s");
      n["wind_ft_s"] = w;
    }
  }
  if (altitude_ft) set_only("altitude_ft", *altitude_ft, {"altitude_m"});
  if (sink) {
    // a sink rate is a flight path at the point's true airspeed: V_T = V_E sqrt(rho_0 / rho)
    if (!a["speed_keas"] || !a["altitude_ft"])
      throw std::invalid_argument("a sink rate needs the point's speed_keas and altitude_ft (the base case gives the "
                                  "speed another way)");
    const double V_E = units::kt_to_ft_s(a["speed_keas"].as<double>()), h = a["altitude_ft"].as<double>();
    const double V_T = V_E * std::sqrt(atmosphere(AtmosphereModel::us1976, 0.0).density_slug_ft3 /
                                       atmosphere(AtmosphereModel::us1976, h).density_slug_ft3);
    if (!(std::abs(*sink) < V_T))
      throw std::invalid_argument(fmt::format("a sink rate of {:g} ft/s is not below the true airspeed {:.1f} ft/s", *sink, V_T));
    set_only("flight_path_deg", -std::asin(*sink / V_T) / units::deg, {});
    a.remove("load_factor");  // flown straight and steady: the loader's n_x = sin(gamma), n_y = cos(gamma)
  }
  if (spec.end_time_s || spec.end_after_full_inflation_s) {
    YAML::Node e = n["end"];
    if (!e.IsMap()) e = YAML::Node(YAML::NodeType::Map);
    if (spec.end_time_s) e["time_s"] = *spec.end_time_s;
    if (spec.end_after_full_inflation_s) {  // in place of the base case's own end event
      e["event"] = "full_inflation";
      e["delay_s"] = *spec.end_after_full_inflation_s;
    }
    n["end"] = e;
  }
  return n;
}

// A point's case as a model, with the parameters its system binds: read once a point
// (a Monte Carlo's samples of the point share it; simulate() is pure).
struct PointModel {
  Model model;
  std::vector<ParamId> bound;
};
// The base case's tree and the system file its points read, parsed once for them all
// (issue 31: parsing the 89 kB seat file again at each point was 42 % of a
// minimum-safe-altitude search).
struct SweepBase {
  YAML::Node node;
  mutable config::SystemFileCache systems;
};
PointModel point_model(const SweepBase& base, const SweepSpec& spec, const std::vector<double>& coords,
                       std::optional<double> altitude_ft, std::optional<double> crew_weight_lbf = std::nullopt) {
  YAML::Node n = point_case(base.node, spec, coords, altitude_ft);
  if (crew_weight_lbf) set_crew_weight(n, *crew_weight_lbf);  // a Monte Carlo sample's occupant, read anew
  Model m = config::load_case_node(n, spec.case_path, &base.systems);
  std::vector<ParamId> bound = bound_parameters(m);
  return {std::move(m), std::move(bound)};
}

// Why a point could not be read or run, for its row.
std::string failure(const std::exception& e) {
  if (const auto* c = dynamic_cast<const config::ConfigException*>(&e)) {
    std::string r = "the point's case: " + c->errors().format();
    while (!r.empty() && r.back() == '\n') r.pop_back();
    return r;
  }
  return e.what();
}

// One run of a point's model with held's values of the parameters its system binds (the
// validated and --set values; none: the nominal), its numbers into row.
void run_model(const PointModel& pm, const ParameterSet* held, SweepRow& row, const Vec3* wind_efcs_ft_s = nullptr) {
  ++row.runs;
  row.ok = false;
  try {
    std::optional<Model> windy;  // a Monte Carlo sample's own wind: the model's setting (simulate reads it)
    if (wind_efcs_ft_s) {
      windy = pm.model;
      windy->settings.wind_efcs_ft_s = *wind_efcs_ft_s;
    }
    const Model& m = windy ? *windy : pm.model;
    ParameterSet p = m.nominal();
    if (held)
      for (const ParamId& q : pm.bound) p[q] = (*held)[q];
    SimOptions o;
    o.record = false;  // events and summary
    const Trajectory t = simulate(m, p, o);
    const Summary& s = t.summary;
    const double terrain = m.settings.terrain_elevation_ft;
    row.ok = true;
    row.reason.clear();
    row.mode = s.mode;
    auto ev = [&](const char* name) { return t.event_time(name).value_or(sweep_nan); };
    row.t_rail_exit_s = ev("rail_exit");
    row.t_separation_s = ev("seat_man_separation");
    row.t_full_inflation_s = s.full_inflation ? s.full_inflation_t_s : sweep_nan;
    row.full_inflation_height_ft = s.full_inflation ? s.full_inflation_altitude_ft - terrain : sweep_nan;
    row.dri = s.seat_man.seen ? s.dri : sweep_nan;
    row.seat_man_peak_g = s.seat_man.seen ? s.seat_man.magnitude.value : sweep_nan;
    row.man_alone_peak_g = s.man_alone.seen ? s.man_alone.magnitude.value : sweep_nan;
    row.riser_peak_lbf = std::max(s.riser_tension_lbf[0].value, s.riser_tension_lbf[1].value);
    row.bridle_peak_lbf = s.bridle_tension_lbf.value;
    // stopped after full inflation (end_after_full_inflation_s), the man is still
    // swinging under the canopy: no descent rate to report, rather than a misleading one
    row.final_descent_ft_s = s.end_reason == "end_event" ? sweep_nan : s.final_descent_rate_ft_s;
  } catch (const std::exception& e) {
    row.reason = failure(e);
  }
}

// One run of a point (at altitude_ft when the search sets it): its case read, then run.
void run_point(const SweepBase& base, const SweepSpec& spec, const ParameterSet* held, SweepRow& row,
               std::optional<double> altitude_ft) {
  try {
    run_model(point_model(base, spec, row.coords, altitude_ft), held, row);
  } catch (const std::exception& e) {  // the point's case refused
    ++row.runs;
    row.ok = false;
    row.reason = failure(e);
  }
}
}  // namespace

std::string SweepSpec::Dispersion::name() const {
  if (crew) return "crew_weight_lbf";
  if (wind_axis >= 0) return wind_axis == 0 ? "wind_x_ft_s" : "wind_z_ft_s";
  return param_name(id);
}

std::mt19937_64 sample_stream(std::uint64_t seed, std::uint64_t point, std::uint64_t sample) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(point), static_cast<std::uint32_t>(point >> 32),
                    static_cast<std::uint32_t>(sample), static_cast<std::uint32_t>(sample >> 32)};
  return std::mt19937_64(seq);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double standard_normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng), u2 = uniform01(rng);  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

NormalSampler::NormalSampler(std::vector<double> m, const std::vector<std::vector<double>>& cov, std::vector<double> l,
                             std::vector<double> h)
    : mean(std::move(m)), lo(std::move(l)), hi(std::move(h)) {
  const int n = static_cast<int>(mean.size());
  Eigen::MatrixXd C(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) C(r, c) = 0.5 * (cov[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] +
                                                 cov[static_cast<std::size_t>(c)][static_cast<std::size_t>(r)]);
  root.assign(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(n), 0.0));
  if (n == 0) return;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      root[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] =
          es.eigenvectors()(r, c) * std::sqrt(std::max(es.eigenvalues()(c), 0.0));
}

std::vector<double> NormalSampler::draw(std::mt19937_64& rng) const {
  const std::size_t n = mean.size();
  std::vector<double> z(n), x(n);
  for (int tries = 0; tries < 1000; ++tries) {
    for (auto& v : z) v = standard_normal(rng);
    bool inside = true;
    for (std::size_t r = 0; r < n; ++r) {
      x[r] = mean[r];
      for (std::size_t c = 0; c < n; ++c) x[r] += root[r][c] * z[c];
      inside = inside && x[r] >= lo[r] && x[r] <= hi[r];
    }
    if (inside) return x;
  }
  throw std::runtime_error("1,000 draws of the covariance fell outside the parameters' ranges");
}

namespace {
// Percentiles 5 / 50 / 95 of the finite values (linear between order statistics).
SweepRow::Percentiles percentiles(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return {sweep_nan, sweep_nan, sweep_nan};
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double h = f * static_cast<double>(v.size() - 1);
    const std::size_t k = static_cast<std::size_t>(std::floor(h));
    return k + 1 < v.size() ? v[k] + (h - static_cast<double>(k)) * (v[k + 1] - v[k]) : v[k];
  };
  return {q(0.05), q(0.5), q(0.95)};
}
// Wilson's score interval of the fraction that completes (a failed sample does not)
struct Wilson {
  double p, lo, hi;
};
Wilson wilson(int complete, int n) {
  constexpr double z = 1.959963984540054;
  const double kc = complete, nn = n, ph = kc / nn, z2 = z * z;
  const double centre = (ph + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(ph * (1 - ph) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {ph, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

struct UntilSample {
  bool complete;
  double height, dri, seat_g, man_g;
};
// The half-width of the 95 % interval until_ci watches: Wilson's for P(complete); for a
// percentile, the distribution-free interval between order statistics (the ranks
// n q -+ 1.96 sqrt(n q (1 - q)), rounded outward; infinite until both exist)
double until_half_width(const SweepSpec::UntilCi& u, const std::vector<UntilSample>& got) {
  if (u.what == SweepSpec::UntilCi::What::p_complete) {
    int c = 0;
    for (const auto& s : got) c += s.complete ? 1 : 0;
    const Wilson w = wilson(c, static_cast<int>(got.size()));
    return 0.5 * (w.hi - w.lo);
  }
  std::vector<double> v;
  for (const auto& s : got) {
    const double x = u.figure == 0 ? s.height : u.figure == 1 ? s.dri : u.figure == 2 ? s.seat_g : s.man_g;
    if (std::isfinite(x)) v.push_back(x);
  }
  const double n = static_cast<double>(v.size()), q = u.quantile;
  const double spread = 1.959963984540054 * std::sqrt(n * q * (1 - q));
  const double l = std::floor(n * q - spread), h = std::ceil(n * q + spread);
  if (n < 2 || l < 0 || h > n - 1) return HUGE_VAL;
  std::sort(v.begin(), v.end());
  return 0.5 * (v[static_cast<std::size_t>(h)] - v[static_cast<std::size_t>(l)]);
}
}  // namespace

std::optional<SweepSpec::UntilCi> parse_until_ci(const std::string& text, std::string* error) {
  // P(complete)=W or pNN(FIGURE)=W
  SweepSpec::UntilCi u;
  u.text = text;
  const auto eq = text.find('=');
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::nullopt;
  };
  const std::string what = eq == std::string::npos ? text : text.substr(0, eq);
  if (eq == std::string::npos) return fail("expected P(complete)=W or pNN(FIGURE)=W (a half-width W)");
  char* end = nullptr;
  const std::string w = text.substr(eq + 1);
  u.half_width = std::strtod(w.c_str(), &end);
  if (w.empty() || *end != '\0' || !std::isfinite(u.half_width) || !(u.half_width > 0))
    return fail(fmt::format("the half-width '{}' is not a positive number", w));
  if (what == "P(complete)") {
    u.what = SweepSpec::UntilCi::What::p_complete;
    if (u.half_width >= 0.5) return fail("a half-width of P(complete) lies in (0, 0.5)");
    return u;
  }
  static const char* figures[] = {"full_inflation_height", "dri", "seat_man_peak", "man_alone_peak"};
  const auto open = what.find('(');
  if (what.size() > 3 && what[0] == 'p' && open != std::string::npos && what.back() == ')') {
    const std::string qs = what.substr(1, open - 1), fig = what.substr(open + 1, what.size() - open - 2);
    const int qv = std::atoi(qs.c_str());
    if (qs.empty() || qs.find_first_not_of("0123456789") != std::string::npos || qv < 1 || qv > 99)
      return fail(fmt::format("'p{}': a percentile 1-99", qs));
    for (int f = 0; f < 4; ++f)
      if (fig == figures[f]) {
        u.what = SweepSpec::UntilCi::What::percentile;
        u.quantile = qv / 100.0;
        u.figure = f;
        return u;
      }
    return fail(fmt::format("'{}': a figure of full_inflation_height, dri, seat_man_peak, man_alone_peak", fig));
  }
  return fail(fmt::format("'{}': expected P(complete) or pNN(FIGURE)", what));
}

// One dispersion's draw from a sample's stream: uniform in [lo, hi], or normal about
// centre redrawn until `inside` holds (1,000 tries, then the sample fails naming it).
template <class Inside>
static double draw(const SweepSpec::Dispersion& d, std::mt19937_64& rng, double centre, const Inside& inside,
            const std::string& where) {
  if (d.uniform) return d.lo + (d.hi - d.lo) * uniform01(rng);
  double x = centre;
  int tries = 0;
  do {
    x = centre + d.sd * standard_normal(rng);
  } while (!inside(x) && ++tries < 1000);
  if (!inside(x)) throw std::runtime_error(fmt::format("1,000 draws of {} fell outside {}", d.name(), where));
  return x;
}

static void run_monte_carlo(const SweepBase& base, const SweepSpec& spec, const ParameterSet& held,
                            const ValidatedCase* validated, int threads, std::vector<SweepRow>& rows,
                            const std::vector<int>& mine, const std::function<void(int, int, const SweepRow&)>& progress) {
  const auto& mc = *spec.monte_carlo;
  // the validated case's shared model parameters, those the spec's set does not hold
  std::vector<ParamId> ids;
  std::vector<std::size_t> at;
  if (mc.covariance && validated)
    for (std::size_t k = 0; k < validated->parameters.size(); ++k) {
      const auto& ap = validated->parameters[k];
      const auto q = find_param(ap.label);
      if (!ap.test.empty() || !q) continue;
      if (std::any_of(spec.set.begin(), spec.set.end(), [&](const auto& s) { return s.first == *q; })) continue;
      // a population's parameter is drawn from the population instead (an untested canopy)
      if (std::find(mc.population_ids.begin(), mc.population_ids.end(), *q) != mc.population_ids.end()) continue;
      ids.push_back(*q);
      at.push_back(k);
    }
  std::vector<double> mean, lo, hi;
  std::vector<std::vector<double>> cov;
  for (std::size_t a = 0; a < ids.size(); ++a) {
    const ParamInfo& info = param_info(ids[a].role);
    mean.push_back(held[ids[a]]);
    lo.push_back(info.lo_open ? std::nextafter(info.lo, info.hi) : info.lo);
    hi.push_back(info.hi);
    cov.emplace_back();
    for (std::size_t b = 0; b < ids.size(); ++b) cov.back().push_back(validated->covariance[at[a]][at[b]]);
  }
  const NormalSampler sampler(mean, cov, lo, hi);
  // the validated case carries its fit's bootstrap refits: resample them (issue 32)
  const bool resample = !ids.empty() && !validated->bootstrap.empty();
  const NormalSampler population(mc.population_mean, mc.population_cov, mc.population_lo, mc.population_hi);
  const int n = static_cast<int>(rows.size()), N = mc.samples;
  struct Sample {
    bool ok = false, complete = false;
    double height = sweep_nan, dri = sweep_nan, seat_g = sweep_nan, man_g = sweep_nan;
  };
  const int m_points = static_cast<int>(mine.size());  // this shard's points (mine[k]: the point's index)
  std::vector<Sample> res(static_cast<std::size_t>(m_points) * static_cast<std::size_t>(N));
  // each point's case read once; its samples share it
  std::vector<std::optional<PointModel>> models(static_cast<std::size_t>(n));
  std::vector<std::string> unreadable(static_cast<std::size_t>(n));
  parallel_for(m_points, resolve_threads(threads), [&](int k) {
    const int j = mine[static_cast<std::size_t>(k)];
    try {
      models[static_cast<std::size_t>(j)] = point_model(base, spec, rows[static_cast<std::size_t>(j)].coords, std::nullopt);
    } catch (const std::exception& e) {
      unreadable[static_cast<std::size_t>(j)] = failure(e);
    }
  });
  std::mutex mu;
  int done = 0;
  const int total = m_points * N, every = std::max(1, total / 100);
  // Samples in rounds (until_ci): each point still sampling runs its next batch of
  // samples (by index, each from its own stream), then stops when its interval is narrow
  // enough; without until_ci one round of all N. Which samples a point runs depends only
  // on its own samples, so the results stay independent of threads and shards.
  const int batch = mc.until_ci ? std::min(N, mc.until_ci->batch) : N;
  std::vector<int> ran(static_cast<std::size_t>(m_points), 0);
  std::vector<std::string> stop(static_cast<std::size_t>(m_points));
  std::vector<int> active(static_cast<std::size_t>(m_points));
  for (int k = 0; k < m_points; ++k) active[static_cast<std::size_t>(k)] = k;
  auto one_sample = [&](int k, int i) {
    const int j = mine[static_cast<std::size_t>(k)];
    const int t = k * N + i;
    std::mt19937_64 rng = sample_stream(mc.seed, static_cast<std::uint64_t>(j), static_cast<std::uint64_t>(i));
    SweepRow row;
    row.coords = rows[static_cast<std::size_t>(j)].coords;
    Sample& s = res[static_cast<std::size_t>(t)];
    try {
      ParameterSet p = held;
      if (resample) {
        // a refit of the fit's bootstrap, each with the same chance (the sample's own
        // stream): the parameters' joint spread as the bootstrap found it, within the bounds
        const std::vector<double>& refit = validated->bootstrap[std::min(
            validated->bootstrap.size() - 1,
            static_cast<std::size_t>(uniform01(rng) * static_cast<double>(validated->bootstrap.size())))];
        for (std::size_t a = 0; a < ids.size(); ++a) p[ids[a]] = refit[at[a]];
      } else {
        const std::vector<double> x = sampler.draw(rng);
        for (std::size_t a = 0; a < ids.size(); ++a) p[ids[a]] = x[a];
      }
      if (!mc.population_ids.empty()) {
        const std::vector<double> xp = population.draw(rng);
        for (std::size_t a = 0; a < mc.population_ids.size(); ++a) p[mc.population_ids[a]] = xp[a];
      }
      // a point whose case did not read: its reason, before any dispersion is drawn about it
      if (!models[static_cast<std::size_t>(j)]) throw std::runtime_error(unreadable[static_cast<std::size_t>(j)]);
      std::optional<Vec3> wind;         // the sample's wind, when it is dispersed
      std::optional<double> crew_lbf;   // the sample's occupant, when his weight is dispersed
      const PointModel* pm = &*models[static_cast<std::size_t>(j)];
      for (const auto& d : mc.dispersions) {
        if (d.crew) {  // about the point's crewman (the case's, an axis', or the system file's)
          const AxisKind& k = *find_axis("crew_weight_lbf");
          crew_lbf = draw(d, rng, pm->model.system.man.weight_lbf, [&](double w) { return w >= k.lo && w <= k.hi; },
                          fmt::format("[{:g}, {:g}] lb", k.lo, k.hi));
        } else if (d.wind_axis >= 0) {  // about the point's wind (the case's, or a wind axis')
          if (!wind) wind = pm->model.settings.wind_efcs_ft_s;
          double& w = (*wind)[d.wind_axis];
          w = draw(d, rng, w, [](double x) { return std::abs(x) <= 500.0; }, "+-500 ft/s");
        } else {
          const ParamInfo& info = param_info(d.id.role);
          p[d.id] = draw(d, rng, p[d.id], [&](double x) { return info.contains(x); }, "its range");
        }
      }
      if (crew_lbf) {  // this sample's own case (its crewman recomposes the seat/man)
        const PointModel own = point_model(base, spec, row.coords, std::nullopt, crew_lbf);
        run_model(own, &p, row, wind ? &*wind : nullptr);
      } else {
        run_model(*models[static_cast<std::size_t>(j)], &p, row, wind ? &*wind : nullptr);
      }
      s.ok = row.ok;
      s.height = row.full_inflation_height_ft;
      s.complete = row.ok && std::isfinite(row.full_inflation_height_ft) && row.full_inflation_height_ft >= mc.clearance_ft;
      s.dri = row.dri;
      s.seat_g = row.seat_man_peak_g;
      s.man_g = row.man_alone_peak_g;
    } catch (const std::exception& e) {  // a draw that cannot be made: a failed sample
      row.ok = false;
      row.reason = e.what();
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (done % every == 0 || done == total) progress(done, total, row);
    }
  };
  while (!active.empty()) {
    std::vector<std::pair<int, int>> tasks;  // (point k, sample i) of this round
    for (int k : active)
      for (int i = ran[static_cast<std::size_t>(k)]; i < std::min(N, ran[static_cast<std::size_t>(k)] + batch); ++i)
        tasks.push_back({k, i});
    parallel_for(static_cast<int>(tasks.size()), resolve_threads(threads),
                 [&](int q) { one_sample(tasks[static_cast<std::size_t>(q)].first, tasks[static_cast<std::size_t>(q)].second); });
    std::vector<int> still;
    for (int k : active) {
      int& nk = ran[static_cast<std::size_t>(k)];
      nk = std::min(N, nk + batch);
      if (!mc.until_ci) continue;
      std::vector<UntilSample> got;
      for (int i = 0; i < nk; ++i) {
        const Sample& s = res[static_cast<std::size_t>(k) * static_cast<std::size_t>(N) + static_cast<std::size_t>(i)];
        got.push_back({s.complete, s.height, s.dri, s.seat_g, s.man_g});
      }
      const double half = until_half_width(*mc.until_ci, got);
      if (half <= mc.until_ci->half_width)
        stop[static_cast<std::size_t>(k)] = fmt::format("{}: +-{:.4g} <= {:g} at {} samples", mc.until_ci->text, half,
                                                        mc.until_ci->half_width, nk);
      else if (nk >= N)
        stop[static_cast<std::size_t>(k)] = fmt::format("{}: +-{:.4g} at the cap of {} samples (not reached)",
                                                        mc.until_ci->text, half, N);
      else
        still.push_back(k);
    }
    active = std::move(still);
  }
  for (int k = 0; k < m_points; ++k) {
    SweepRow& r = rows[static_cast<std::size_t>(mine[static_cast<std::size_t>(k)])];
    std::vector<double> h, dri, sg, mg;
    int complete = 0, failed = 0;
    const int Nk = ran[static_cast<std::size_t>(k)];
    r.mc_stop = stop[static_cast<std::size_t>(k)];
    for (int i = 0; i < Nk; ++i) {
      const Sample& s = res[static_cast<std::size_t>(k) * static_cast<std::size_t>(N) + static_cast<std::size_t>(i)];
      failed += s.ok ? 0 : 1;
      complete += s.complete ? 1 : 0;
      h.push_back(s.height);
      dri.push_back(s.dri);
      sg.push_back(s.seat_g);
      mg.push_back(s.man_g);
    }
    r.mc_samples = Nk;
    r.mc_failed = failed;
    const Wilson w = wilson(complete, Nk);
    r.p_complete = w.p;
    r.p_complete_lo = w.lo;
    r.p_complete_hi = w.hi;
    r.mc_full_height_ft = percentiles(h);
    r.mc_dri = percentiles(dri);
    r.mc_seat_man_g = percentiles(sg);
    r.mc_man_alone_g = percentiles(mg);
  }
}

namespace {
nlohmann::json exact(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }
double exact_of(const nlohmann::json& j) { return j.is_null() ? sweep_nan : j.get<double>(); }
}  // namespace

namespace {
// Every number of a row, by its name in a shard's JSON: written and read from the one list
struct RowNumber {
  const char* name;
  double SweepRow::*field;
};
constexpr RowNumber row_numbers[] = {
    {"t_rail_exit_s", &SweepRow::t_rail_exit_s},
    {"t_separation_s", &SweepRow::t_separation_s},
    {"t_full_inflation_s", &SweepRow::t_full_inflation_s},
    {"full_inflation_height_ft", &SweepRow::full_inflation_height_ft},
    {"dri", &SweepRow::dri},
    {"seat_man_peak_g", &SweepRow::seat_man_peak_g},
    {"man_alone_peak_g", &SweepRow::man_alone_peak_g},
    {"riser_peak_lbf", &SweepRow::riser_peak_lbf},
    {"bridle_peak_lbf", &SweepRow::bridle_peak_lbf},
    {"final_descent_ft_s", &SweepRow::final_descent_ft_s},
    {"minimum_safe_altitude_ft", &SweepRow::minimum_safe_altitude_ft},
    {"p_complete", &SweepRow::p_complete},
    {"p_complete_lo", &SweepRow::p_complete_lo},
    {"p_complete_hi", &SweepRow::p_complete_hi}};
struct RowPercentiles {
  const char* name;
  SweepRow::Percentiles SweepRow::*field;
};
constexpr RowPercentiles row_percentiles[] = {{"mc_full_height_ft", &SweepRow::mc_full_height_ft},
                                              {"mc_dri", &SweepRow::mc_dri},
                                              {"mc_seat_man_g", &SweepRow::mc_seat_man_g},
                                              {"mc_man_alone_g", &SweepRow::mc_man_alone_g}};
}  // namespace

nlohmann::json sweep_row_json(const SweepRow& r) {
  nlohmann::json coords = nlohmann::json::array();
  for (double c : r.coords) coords.push_back(exact(c));
  nlohmann::json j = {{"coords", coords}, {"ok", r.ok},         {"reason", r.reason},         {"mode", r.mode},
                      {"msa_note", r.msa_note}, {"runs", r.runs}, {"mc_samples", r.mc_samples}, {"mc_failed", r.mc_failed},
                      {"mc_stop", r.mc_stop}};
  for (const auto& [name, f] : row_numbers) j[name] = exact(r.*f);
  for (const auto& [name, f] : row_percentiles)
    j[name] = nlohmann::json::array({exact((r.*f).p5), exact((r.*f).p50), exact((r.*f).p95)});
  return j;
}

SweepRow sweep_row_from_json(const nlohmann::json& j) {
  SweepRow r;
  for (const auto& c : j.at("coords")) r.coords.push_back(exact_of(c));
  r.ok = j.at("ok").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.mode = j.at("mode").get<std::string>();
  r.msa_note = j.at("msa_note").get<std::string>();
  r.runs = j.at("runs").get<int>();
  r.mc_samples = j.at("mc_samples").get<int>();
  r.mc_failed = j.at("mc_failed").get<int>();
  r.mc_stop = j.at("mc_stop").get<std::string>();
  for (const auto& [name, f] : row_numbers) r.*f = exact_of(j.at(name));
  for (const auto& [name, f] : row_percentiles) {
    const auto& a = j.at(name);
    r.*f = SweepRow::Percentiles{exact_of(a.at(0)), exact_of(a.at(1)), exact_of(a.at(2))};
  }
  return r;
}

SweepRow::SweepRow()
    : t_rail_exit_s(sweep_nan), t_separation_s(sweep_nan), t_full_inflation_s(sweep_nan), full_inflation_height_ft(sweep_nan), dri(sweep_nan),
      seat_man_peak_g(sweep_nan), man_alone_peak_g(sweep_nan), riser_peak_lbf(sweep_nan), bridle_peak_lbf(sweep_nan), final_descent_ft_s(sweep_nan),
      minimum_safe_altitude_ft(sweep_nan), p_complete(sweep_nan), p_complete_lo(sweep_nan), p_complete_hi(sweep_nan),
      mc_full_height_ft{sweep_nan, sweep_nan, sweep_nan}, mc_dri{sweep_nan, sweep_nan, sweep_nan},
      mc_seat_man_g{sweep_nan, sweep_nan, sweep_nan}, mc_man_alone_g{sweep_nan, sweep_nan, sweep_nan} {}

std::size_t SweepSpec::point_count() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= std::max<std::size_t>(a.values.size(), 1);
  return axes.empty() ? 0 : n;
}

SweepSpec load_sweep_spec(const std::string& path) { return load_unguarded(path); }

std::vector<SweepRow> run_sweep(const SweepSpec& spec, int threads,
                                const std::function<void(int, int, const SweepRow&)>& progress, SweepShard shard) {
  const SweepBase base{YAML::LoadFile(spec.case_path), {}};
  // the parameter set: the validated case's values, then the spec's set
  std::optional<ParameterSet> held;
  std::optional<ValidatedCase> validated;
  if (!spec.params_dir.empty() || !spec.set.empty() || spec.monte_carlo) {
    const Model m = config::load_case(spec.case_path);
    ParameterSet p = m.nominal();
    if (!spec.params_dir.empty()) {
      validated = load_parameter_set(spec.params_dir);
      apply_validated(*validated, p);
    }
    for (const auto& [q, v] : spec.set) p[q] = v;
    held = p;
  }
  const int n = static_cast<int>(spec.point_count());
  std::vector<SweepRow> rows(static_cast<std::size_t>(n));
  // the point's coordinates: the last axis fastest
  for (int i = 0; i < n; ++i) {
    std::size_t rest = static_cast<std::size_t>(i);
    rows[static_cast<std::size_t>(i)].coords.assign(spec.axes.size(), 0.0);
    for (std::size_t k = spec.axes.size(); k-- > 0;) {
      const auto& v = spec.axes[k].values;
      rows[static_cast<std::size_t>(i)].coords[k] = v[rest % v.size()];
      rest /= v.size();
    }
  }
  std::vector<int> mine;  // this shard's points (all of them without one)
  for (int i = 0; i < n; ++i)
    if (shard.has(i)) mine.push_back(i);
  const int m_points = static_cast<int>(mine.size());
  std::mutex mu;
  int done = 0;
  parallel_for(m_points, resolve_threads(threads), [&](int k) {
    const int i = mine[static_cast<std::size_t>(k)];
    SweepRow& row = rows[static_cast<std::size_t>(i)];
    const ParameterSet* p = held ? &*held : nullptr;
    if (!spec.minimum_safe_altitude) {
      run_point(base, spec, p, row, std::nullopt);
    } else {
      // bisection on altitude: the lowest altitude in the bracket at which the canopy is
      // full clearance_ft above terrain (assumed to hold at every altitude above it)
      const auto& m = *spec.minimum_safe_altitude;
      auto clears = [&](double h) {
        run_point(base, spec, p, row, h);
        return row.ok && std::isfinite(row.full_inflation_height_ft) && row.full_inflation_height_ft >= m.clearance_ft;
      };
      double lo = m.lo_ft, hi = m.hi_ft;
      if (!clears(hi)) {
        row.msa_note = row.ok ? fmt::format("above the bracket: not clear at {:g} ft", hi)
                              : fmt::format("the run at {:g} ft failed", hi);
      } else if (clears(lo)) {
        row.minimum_safe_altitude_ft = lo;
        row.msa_note = fmt::format("clear at the bracket's lowest altitude, {:g} ft", lo);
      } else {
        while (hi - lo > m.tolerance_ft) {
          const double mid = 0.5 * (lo + hi);
          (clears(mid) ? hi : lo) = mid;
        }
        row.minimum_safe_altitude_ft = hi;
        row.msa_note = fmt::format("bisection to {:g} ft", m.tolerance_ft);
        clears(hi);  // the row reads the run at the altitude found
      }
    }
    if (progress && !spec.monte_carlo) {
      std::lock_guard<std::mutex> lock(mu);
      progress(++done, m_points, row);
    }
  });
  if (spec.monte_carlo)
    run_monte_carlo(base, spec, *held, validated ? &*validated : nullptr, threads, rows, mine, progress);
  return rows;
}

namespace {
std::string sweep_num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); }
std::string csv_text(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string q = "\"";
  for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

std::string sweep_csv(const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  std::string out;
  for (const auto& a : spec.axes) out += fmt::format("{}[{}],", a.key, a.unit);
  if (spec.minimum_safe_altitude) out += "minimum_safe_altitude[ft],search[-],";
  out += "status[-],mode[-],t_rail_exit[s],t_seat_man_separation[s],t_full_inflation[s],"
         "full_inflation_height_above_terrain[ft],dri[-],seat_man_peak[g],man_alone_peak[g],riser_peak[lbf],"
         "drogue_bridle_peak[lbf],final_descent_rate[ft/s],runs[-],reason[-]";
  const char* figures[4][2] = {{"full_inflation_height_above_terrain", "ft"}, {"dri", "-"}, {"seat_man_peak", "g"},
                               {"man_alone_peak", "g"}};
  if (spec.monte_carlo) {
    out += ",mc_samples[-],mc_failed[-],p_complete[-],p_complete_lo95[-],p_complete_hi95[-]";
    if (spec.monte_carlo->until_ci) out += ",mc_stop[-]";
    for (const auto& f : figures)
      for (const char* p : {"p5", "p50", "p95"}) out += fmt::format(",{}_{}[{}]", f[0], p, f[1]);
  }
  out += "\n";
  for (const auto& r : rows) {
    for (double c : r.coords) out += sweep_num(c) + ",";
    if (spec.minimum_safe_altitude) out += sweep_num(r.minimum_safe_altitude_ft) + "," + csv_text(r.msa_note) + ",";
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.ok ? "ok" : "failed", csv_text(r.mode),
                       sweep_num(r.t_rail_exit_s), sweep_num(r.t_separation_s), sweep_num(r.t_full_inflation_s),
                       sweep_num(r.full_inflation_height_ft), sweep_num(r.dri), sweep_num(r.seat_man_peak_g), sweep_num(r.man_alone_peak_g),
                       sweep_num(r.riser_peak_lbf), sweep_num(r.bridle_peak_lbf), sweep_num(r.final_descent_ft_s), r.runs,
                       csv_text(r.reason));
    if (spec.monte_carlo) {
      out += fmt::format(",{},{},{},{},{}", r.mc_samples, r.mc_failed, sweep_num(r.p_complete), sweep_num(r.p_complete_lo),
                         sweep_num(r.p_complete_hi));
      if (spec.monte_carlo->until_ci) out += "," + csv_text(r.mc_stop);
      for (const auto* p : {&r.mc_full_height_ft, &r.mc_dri, &r.mc_seat_man_g, &r.mc_man_alone_g})
        out += fmt::format(",{},{},{}", sweep_num(p->p5), sweep_num(p->p50), sweep_num(p->p95));
    }
    out += "\n";
  }
  return out;
}

nlohmann::json sweep_json(const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  auto jn = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : spec.axes) axes.push_back({{"key", a.key}, {"unit", a.unit}, {"values", a.values}});
  nlohmann::json set = nlohmann::json::object();
  for (const auto& [q, v] : spec.set) set[param_name(q)] = v;
  nlohmann::json points = nlohmann::json::array();
  int failed = 0;
  for (const auto& r : rows) {
    failed += r.ok ? 0 : 1;
    nlohmann::json at = nlohmann::json::object();
    for (std::size_t k = 0; k < spec.axes.size(); ++k) at[spec.axes[k].key] = r.coords[k];
    nlohmann::json p = {{"at", at},
                        {"status", r.ok ? "ok" : "failed"},
                        {"reason", r.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.reason)},
                        {"mode", r.mode.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.mode)},
                        {"t_rail_exit_s", jn(r.t_rail_exit_s)},
                        {"t_seat_man_separation_s", jn(r.t_separation_s)},
                        {"t_full_inflation_s", jn(r.t_full_inflation_s)},
                        {"full_inflation_height_above_terrain_ft", jn(r.full_inflation_height_ft)},
                        {"dri", jn(r.dri)},
                        {"seat_man_peak_g", jn(r.seat_man_peak_g)},
                        {"man_alone_peak_g", jn(r.man_alone_peak_g)},
                        {"riser_peak_lbf", jn(r.riser_peak_lbf)},
                        {"drogue_bridle_peak_lbf", jn(r.bridle_peak_lbf)},
                        {"final_descent_rate_ft_s", jn(r.final_descent_ft_s)},
                        {"runs", r.runs}};
    if (spec.minimum_safe_altitude) {
      p["minimum_safe_altitude_ft"] = jn(r.minimum_safe_altitude_ft);
      p["search"] = r.msa_note;
    }
    if (spec.monte_carlo) {
      auto pj = [&](const SweepRow::Percentiles& q) { return nlohmann::json{{"p5", jn(q.p5)}, {"p50", jn(q.p50)}, {"p95", jn(q.p95)}}; };
      p["monte_carlo"] = {{"samples", r.mc_samples},
                          {"failed", r.mc_failed},
                          {"p_complete", jn(r.p_complete)},
                          {"p_complete_ci95", {jn(r.p_complete_lo), jn(r.p_complete_hi)}},
                          {"full_inflation_height_above_terrain_ft", pj(r.mc_full_height_ft)},
                          {"dri", pj(r.mc_dri)},
                          {"seat_man_peak_g", pj(r.mc_seat_man_g)},
                          {"man_alone_peak_g", pj(r.mc_man_alone_g)}};
      if (spec.monte_carlo->until_ci) p["monte_carlo"]["stop"] = r.mc_stop;
    }
    points.push_back(p);
  }
  nlohmann::json j = {{"schema", "icarus-sweep-result/1"},
                      {"name", spec.name},
                      {"case", spec.case_path},
                      {"params", spec.params_dir.empty() ? nlohmann::json(nullptr) : nlohmann::json(spec.params_dir)},
                      {"set", set},
                      {"axes", axes},
                      {"points_failed", failed},
                      {"points", points}};
  if (spec.end_after_full_inflation_s) j["end_after_full_inflation_s"] = *spec.end_after_full_inflation_s;
  if (spec.monte_carlo) {
    const auto& mc = *spec.monte_carlo;
    nlohmann::json d = nlohmann::json::object();
    for (const auto& x : mc.dispersions)
      d[x.name()] = x.uniform ? nlohmann::json{{"uniform", {x.lo, x.hi}}} : nlohmann::json{{"sd", x.sd}};
    j["monte_carlo"] = {{"samples", mc.samples}, {"seed", mc.seed}, {"clearance_ft", mc.clearance_ft},
                        {"covariance", mc.covariance}, {"dispersions", d},
                        {"population", mc.population_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(mc.population_path)},
                        {"until_ci", mc.until_ci ? nlohmann::json({{"interval", mc.until_ci->text}, {"batch", mc.until_ci->batch}})
                                                 : nlohmann::json(nullptr)},
                        {"streams", "sample i of point j: std::seed_seq(seed, j, i) into mt19937_64; normals by Box-Muller"}};
    if (mc.bootstrap_refits > 0)
      j["monte_carlo"]["parameters_from"] = fmt::format("the validated case's {} bootstrap refits, resampled", mc.bootstrap_refits);
  }
  if (spec.minimum_safe_altitude) {
    const auto& m = *spec.minimum_safe_altitude;
    j["minimum_safe_altitude"] = {{"clearance_ft", m.clearance_ft},
                                  {"bracket_ft", {m.lo_ft, m.hi_ft}},
                                  {"tolerance_ft", m.tolerance_ft}};
  }
  return j;
}

}  // namespace icarus::fit
