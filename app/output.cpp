#include "app/output.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>
#include <vector>

#include "sim/simulate.hpp"

namespace icarus::io {

const char* version() { return ICARUS_VERSION; }

namespace {
// Rows [begin, end) of trajectory.csv. A row at a time into a buffer sized for its worst
// case (a %.10g number is at most 17 characters: sign, 10 digits, point, e-XXX).
// std::to_chars with a precision is printf's %.10g in the C locale: the bytes fmt's
// {:.10g} gave, at less than half the cost.
void csv_rows(const Trajectory& t, std::size_t begin, std::size_t end, std::string& s) {
  const std::size_t nc = t.channels.size();
  constexpr std::size_t kMaxCell = 24;
  std::vector<char> row_buf(nc * kMaxCell + 1);
  char* const row_end = row_buf.data() + row_buf.size();
  s.clear();  // (its capacity kept: a block's buffer is reused for the next)
  s.reserve((end - begin) * (nc * 12 + 1));
  for (std::size_t r = begin; r < end; ++r) {
    const double* row = t.data.data() + r * nc;
    char* out = row_buf.data();
    for (std::size_t c = 0; c < nc; ++c) {
      if (c) *out++ = ',';
      const double v = row[c];
      if (std::isnan(v)) continue;  // an absent body: empty cell (a missing sample)
      // %.10g: round-trips the time grid and keeps ~1e-10 relative precision; -0 as 0.
      out = std::to_chars(out, row_end, v == 0.0 ? 0.0 : v, std::chars_format::general, 10).ptr;
    }
    *out++ = '\n';
    s.append(row_buf.data(), out);
  }
}
}  // namespace

void write_trajectory_csv(const Trajectory& t, const std::function<void(std::string_view)>& sink) {
  const std::size_t nc = t.channels.size();
  std::string header;
  for (std::size_t c = 0; c < nc; ++c) {
    if (c) header += ',';
    header += t.channels[c].header();
  }
  header += '\n';
  sink(header);
  // Blocks of rows formatted on the machine's cores, a round of one block per core at a
  // time, and handed on in order (the same bytes for any number of threads; issue 31:
  // `icarus sim` spent two thirds of its instructions formatting this file). Each core's
  // buffer is reused round after round, so the text is held a round at a time (a few
  // MB), not whole: the 38 MB of the longest bundled case cost as many page faults
  // again. Short runs stay on the calling thread.
  constexpr std::size_t kRowsPerBlock = 4096;
  const std::size_t rows = t.rows();
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t blocks = (rows + kRowsPerBlock - 1) / kRowsPerBlock;
  const std::size_t lanes = std::min(hw, blocks);
  std::vector<std::string> buf(std::max<std::size_t>(lanes, 1));
  auto block_range = [&](std::size_t k) { return std::pair{k * kRowsPerBlock, std::min(rows, (k + 1) * kRowsPerBlock)}; };
  for (std::size_t first = 0; first < blocks; first += lanes) {
    const std::size_t n = std::min(lanes, blocks - first);
    std::vector<std::thread> workers;
    workers.reserve(n - 1);
    for (std::size_t j = 1; j < n; ++j)
      workers.emplace_back([&, j] {
        const auto [b, e] = block_range(first + j);
        csv_rows(t, b, e, buf[j]);
      });
    {
      const auto [b, e] = block_range(first);
      csv_rows(t, b, e, buf[0]);
    }
    for (auto& w : workers) w.join();
    for (std::size_t j = 0; j < n; ++j) sink(buf[j]);
  }
}

std::string trajectory_csv(const Trajectory& t) {
  std::string s;
  write_trajectory_csv(t, [&](std::string_view piece) { s += piece; });
  return s;
}

std::string events_csv(const Trajectory& t) {
  std::string s = "event,t[s]\n";
  for (const auto& e : t.events) s += fmt::format("{},{:.9f}\n", e.name, e.t_s);
  return s;
}

namespace {
nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json snap(const StateSnapshot& s) {
  if (!s.valid) return nullptr;
  return {{"t_s", s.t_s},
          {"position_efcs_ft", vec(s.position_ft)},
          {"velocity_efcs_ft_s", vec(s.velocity_efcs_ft_s)},
          {"velocity_relative_to_carrier_efcs_ft_s", vec(s.velocity_rel_carrier_ft_s)},
          {"speed_relative_to_carrier_ft_s", s.velocity_rel_carrier_ft_s.norm()},
          {"body_velocity_uvw_ft_s", vec(s.body_velocity_ft_s)},
          {"body_rates_pqr_deg_s", vec(s.rates_deg_s)},
          {"euler_psi_theta_phi_deg", vec(s.euler_deg)},
          {"airspeed_ft_s", s.airspeed_ft_s},
          {"alpha_deg", s.alpha_deg},
          {"beta_deg", s.beta_deg},
          {"mach", s.mach}};
}
}  // namespace

nlohmann::json summary_json(const Model& m, const ParameterSet& p, const Trajectory& t) {
  nlohmann::json j;
  j["program"] = {{"name", "icarus"}, {"version", version()}, {"git_revision", git_revision()}};
  j["case"] = {{"name", m.settings.name}, {"file", m.case_file}, {"system_file", m.system_file},
               {"system", m.assembly ? m.assembly->name : m.system.name},
               {"carrier", m.settings.start == StartStage::handle_pull ? to_string(m.carrier.kind()) : "none"},
               {"start", m.settings.start == StartStage::handle_pull ? "handle_pull"
                         : m.settings.start == StartStage::man_chute ? "man_chute"
                         : m.settings.start == StartStage::seat_drogue ? "seat_drogue"
                         : m.settings.start == StartStage::release     ? "release"
                                                                       : "line_stretch"},
               {"atmosphere", to_string(m.settings.atmosphere)}};
  // the parameters this system binds (issue 31: a drop test's summary listed the seat's
  // F_ADART, t_CU, k_DC at 1, which it does not have; `icarus params` lists the same set)
  nlohmann::json params = nlohmann::json::object();
  for (const ParamId& q : bound_parameters(m)) params[param_name(q)] = p[q];
  j["parameters"] = params;
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : t.events) ev.push_back({{"event", e.name}, {"t_s", e.t_s}});
  j["events"] = ev;
  auto peaks = [](const PeakSet& p) -> nlohmann::json {
    if (!p.seen) return nullptr;
    const char* ax[3] = {"ax", "ay", "az"};
    nlohmann::json j;
    for (int i = 0; i < 3; ++i)
      j[ax[i]] = {{"max_g", p.max[i].value}, {"t_max_s", p.max[i].t_s},
                  {"min_g", p.min[i].value}, {"t_min_s", p.min[i].t_s}};
    j["magnitude"] = {{"max_g", p.magnitude.value}, {"t_s", p.magnitude.t_s}};
    return j;
  };
  const double terrain = m.settings.terrain_elevation_ft;
  // What a seat's escape sequence sums up (the whole run of a seat system, or one
  // ejection seat of a system of components).
  auto seat_fields = [&](const Summary& s, nlohmann::json& j) {
    j["peak_acceleration_cg_body_axes"] = {{"seat_man", peaks(s.seat_man)}, {"man_alone", peaks(s.man_alone)},
                                           {"seat_alone", peaks(s.seat_alone)}};
    j["peak_line_tension_lbf"] = {
        {"riser_right", {{"max_lbf", s.riser_tension_lbf[0].value}, {"t_s", s.riser_tension_lbf[0].t_s}}},
        {"riser_left", {{"max_lbf", s.riser_tension_lbf[1].value}, {"t_s", s.riser_tension_lbf[1].t_s}}},
        {"drogue_bridle", s.has_drogue ? nlohmann::json{{"max_lbf", s.bridle_tension_lbf.value},
                                                        {"t_s", s.bridle_tension_lbf.t_s}}
                                       : nlohmann::json(nullptr)},  // no drogue (issue 31)
        {"word_lanyard", s.has_word ? nlohmann::json{{"max_lbf", s.lanyard_tension_lbf.value},
                                                     {"t_s", s.lanyard_tension_lbf.t_s}}
                                    : nlohmann::json(nullptr)}};  // no WORD (docs P-8)
    // the lines its units build beyond these (the bridle's second leg, docs P-12), by name
    for (const auto& [name, v] : s.line_peaks) j["peak_line_tension_lbf"][name] = {{"max_lbf", v.value}, {"t_s", v.t_s}};
    if (s.seat_man.seen) j["dri"] = {{"seat_man", s.dri}, {"t_peak_s", s.dri_t_s}};
    else j["dri"] = nullptr;
    if (s.full_inflation)
      j["full_inflation"] = {{"t_s", s.full_inflation_t_s}, {"altitude_ft", s.full_inflation_altitude_ft},
                             {"height_above_terrain_ft", s.full_inflation_altitude_ft - terrain}};
    else
      j["full_inflation"] = nullptr;
    j["final_descent_rate_ft_s"] = s.final_descent_rate_ft_s;
    if (s.canopy_carrying)
      j["canopy_carrying"] = {{"t_s", s.canopy_carrying_t_s}, {"altitude_ft", s.canopy_carrying_altitude_ft},
                              {"height_above_terrain_ft", s.canopy_carrying_altitude_ft - terrain}};
    else
      j["canopy_carrying"] = nullptr;
    if (s.steady_descent)
      j["steady_descent"] = {{"t_s", s.steady_descent_t_s}, {"altitude_ft", s.steady_descent_altitude_ft},
                             {"height_above_terrain_ft", s.steady_descent_altitude_ft - terrain},
                             {"descent_rate_ft_s", s.steady_descent_rate_ft_s}};
    else
      j["steady_descent"] = nullptr;
    j["mode"] = s.mode.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.mode);
    j["mode_sensed"] = s.mode.empty() ? nlohmann::json(nullptr)
                                      : nlohmann::json{{"keas", s.mode_keas}, {"pressure_altitude_ft", s.mode_pressure_altitude_ft}};
    j["word_mode"] = s.word_mode.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.word_mode);
    j["apex_altitude_ft"] = s.apex_altitude_ft > -1e299 ? nlohmann::json(s.apex_altitude_ft) : nlohmann::json(nullptr);
    j["seat_man_separation"] = snap(s.separation_state);
    j["terrain_clearance_at_full_inflation_ft"] =
        s.full_inflation ? nlohmann::json(s.full_inflation_altitude_ft - terrain) : nlohmann::json(nullptr);
    j["rail_exit"] = snap(s.rail_exit);
    j["final_state"] = snap(s.final_state);
  };
  const auto& s = t.summary;
  seat_fields(s, j);
  j["end"] = {{"reason", s.end_reason}, {"t_s", s.t_end_s}};
  if (m.assembly) {
    // a system of components: its own bodies and lines under their names, and each
    // ejection seat's own summary under its name
    nlohmann::json pk = nlohmann::json::object(), ln = nlohmann::json::object();
    for (const auto& [name, p] : s.body_peaks) pk[name] = peaks(p);
    for (const auto& [name, v] : s.line_peaks) ln[name] = {{"max_lbf", v.value}, {"t_s", v.t_s}};
    j["peak_acceleration_cg_body_axes"] = pk;
    j["peak_line_tension_lbf"] = ln;
    if (!s.canopies.empty()) {
      // each canopy's own (a cluster's lead and lag canopies; full_inflation above is the first's)
      nlohmann::json cn = nlohmann::json::object();
      for (const Summary::CanopyMilestones& c : s.canopies) {
        nlohmann::json& o = cn[c.name];
        o["full_inflation"] = c.full_inflation ? nlohmann::json{{"t_s", c.full_inflation_t_s},
                                                                {"altitude_ft", c.full_inflation_altitude_ft},
                                                                {"height_above_terrain_ft", c.full_inflation_altitude_ft - terrain}}
                                               : nlohmann::json(nullptr);
        o["peak_drag_area_ft2"] = {{"value", c.drag_area_ft2.value}, {"t_s", c.drag_area_ft2.t_s}};
      }
      j["canopies"] = cn;
    }
    for (const char* k : {"dri", "mode", "mode_sensed", "word_mode", "seat_man_separation", "rail_exit", "final_state"})
      j.erase(k);
    if (!s.seats.empty()) {
      nlohmann::json seats = nlohmann::json::object();
      for (const Summary& seat : s.seats) seat_fields(seat, seats[seat.component]);
      j["seats"] = seats;
    }
  }
  j["run"] = {{"steps_accepted", t.stats.steps_accepted}, {"steps_rejected", t.stats.steps_rejected},
              {"rhs_evaluations", t.stats.rhs_evaluations}, {"output_rows", t.rows()}};
  return j;
}

std::string event_table(const Trajectory& t) {
  std::size_t w = 24;  // wide enough for the names of a system of components ("copilot.recovery_line_stretch")
  for (const auto& e : t.events) w = std::max(w, e.name.size());
  std::string s = fmt::format("{:<{}} {:>12}\n", "event", w, "t [s]");
  for (const auto& e : t.events) s += fmt::format("{:<{}} {:>12.6f}\n", e.name, w, e.t_s);
  return s;
}

}  // namespace icarus::io
