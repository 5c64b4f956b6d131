#include "sim/core/hybrid.hpp"
#include "sim/config/loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "sim/core/units.hpp"
#include "sim/components/canopy.hpp"
#include "sim/components/ejection_seat.hpp"
#include "sim/components/line.hpp"
#include "sim/components/rigid_body.hpp"
#include "sim/components/altitude_switch.hpp"
#include "sim/components/harness_damper.hpp"
#include "sim/components/twist.hpp"
#include "sim/components/seat_man_dynamics.hpp"
#include "sim/simulate.hpp"
#include <map>
#include <set>

namespace icarus::config {

namespace {

// The range of a fittable parameter (sim/params.cpp), the same for the system file,
// --set and a fit's start and bounds.
Range param_range(Param p) {
  const ParamInfo& info = param_info(p);
  return Range{info.lo, info.hi, info.lo_open, false};
}
Range param_range(const ParamId& p) { return param_range(p.role); }

using units::deg;

// A 1-D table {time_s: [...], <column>: [...]}: strictly increasing time.
Table read_time_table(MapReader& m, const std::string& column, const std::string& unit,
                      Extrapolation default_policy) {
  auto t = m.numbers("time_s", 1);
  auto v = m.numbers(column, 1);
  Extrapolation policy = default_policy;
  if (auto e = m.optional_node("extrapolation")) {
    if (!e->IsScalar() || !parse_extrapolation(e->Scalar(), policy) || policy == Extrapolation::periodic)
      m.error_at(*e, "extrapolation", "expected one of clamp, zero, error");
  }
  bool ok = !t.empty() && !v.empty();
  for (std::size_t i = 1; ok && i < t.size(); ++i)
    if (!(t[i] > t[i - 1])) {
      m.error("time_s", fmt::format("breakpoints must be strictly increasing: entry {} ({:g}) follows {:g}",
                                    i, t[i], t[i - 1]));
      ok = false;
    }
  if (ok && t.size() != v.size()) {
    m.error(column, fmt::format("table has the wrong shape: {} values for {} time breakpoints", v.size(), t.size()));
    ok = false;
  }
  if (!ok) return Table(m.path(), {TableAxis{"time[s]", {0.0}, policy}}, {column}, {0.0});
  return Table(m.path(), {TableAxis{"time[s]", t, policy}}, {column + "[" + unit + "]"}, v);
}

// A scalar control: a number, or {time_s: [...], value: [...]} held at the ends.
Schedule read_schedule(MapReader& parent, const std::string& key, double scale, Range r,
                       std::optional<double> fallback = std::nullopt) {
  auto n = parent.optional_node(key);
  if (!n) {
    if (fallback) return Schedule::constant(*fallback, key.c_str());
    parent.node(key);  // records "missing"
    return Schedule::constant(0.0, key.c_str());
  }
  if (n->IsMap()) {
    MapReader m(*n, parent.key_path(key), parent.file(), parent.errors());
    Table tab = read_time_table(m, "value", "-", Extrapolation::clamp);
    m.finish();
    std::vector<double> vals = tab.values();
    const double f = parent.unit_factor(key);  // a key given in SI (speed_m_s)
    for (double& v : vals) {
      if (!r.contains(v * f))
        parent.error(key, fmt::format("value {:g} is out of range: must be {}", v, r.in_file_unit(f).describe()));
      v *= f * scale;
    }
    return Schedule{Table(key, tab.axes(), {key}, vals)};
  }
  auto v = read_number(*n, parent.key_path(key), parent.file(), parent.errors());
  const double f = parent.unit_factor(key);
  if (v && !r.contains(*v * f))
    parent.error(key, fmt::format("value {:g} is out of range: must be {}", *v, r.in_file_unit(f).describe()));
  return Schedule::constant(v.value_or(0.0) * f * scale, key.c_str());
}

Mat3 read_angles(MapReader m) {
  const double psi = m.number("psi", between(-360, 360));
  const double theta = m.number("theta", between(-90, 90));
  const double phi = m.number("phi", between(-360, 360));
  m.finish();
  return modified_euler_dcm(psi * deg, theta * deg, phi * deg);
}

// Reads area, length and the six-coefficient table of a rigid body (the caller reads
// the reference points and scale factors, and calls finish()).
void read_aero_table(MapReader& m, BodyAero& out) {
  out.area_ft2 = m.number("reference_area_ft2", positive());
  out.length_ft = m.number("reference_length_ft", positive());
  std::vector<TableAxis> axes;
  std::vector<std::size_t> shape;
  bool ok = true;
  const char* axis_keys[3] = {"alpha_deg", "beta_deg", "mach"};
  const Range axis_range[3] = {between(0, 360), between(-90, 90), non_negative()};
  for (int d = 0; d < 3; ++d) {
    MapReader a = m.map(axis_keys[d]);
    TableAxis ax;
    ax.name = axis_keys[d];
    ax.breakpoints = a.numbers("breakpoints", 1);
    const std::string pol = a.string_or("extrapolation", d == 0 ? "periodic" : "clamp");
    if (!parse_extrapolation(pol, ax.extrapolation))
      a.error("extrapolation", "expected one of clamp, zero, error, periodic");
    a.finish();
    const auto& bp = ax.breakpoints;
    if (bp.empty()) { ok = false; continue; }
    for (std::size_t i = 1; i < bp.size(); ++i)
      if (!(bp[i] > bp[i - 1])) {
        a.error("breakpoints", fmt::format("breakpoints must be strictly increasing: entry {} ({:g}) follows {:g}",
                                           i, bp[i], bp[i - 1]));
        ok = false;
        break;
      }
    for (double b : bp)
      if (!axis_range[d].contains(b)) {
        a.error("breakpoints", fmt::format("breakpoint {:g} is out of range: must be {}", b, axis_range[d].describe()));
        ok = false;
        break;
      }
    if (ax.extrapolation == Extrapolation::periodic && (bp.size() < 2 || std::abs(bp.back() - bp.front() - 360.0) > 1e-9)) {
      a.error("breakpoints", "a periodic angle axis must span exactly 360 deg (first and last breakpoints one period apart)");
      ok = false;
    }
    shape.push_back(bp.size());
    axes.push_back(ax);
  }
  const char* coeffs[6] = {"C_X", "C_Y", "C_Z", "C_l", "C_m", "C_n"};
  std::vector<std::vector<double>> vals(6);
  for (int c = 0; c < 6; ++c) {
    YAML::Node n = m.node(coeffs[c]);
    if (!n.IsDefined() || !ok) { ok = false; continue; }
    auto v = read_nested(n, shape, m.key_path(coeffs[c]), m.file(), m.errors());
    if (!v) { ok = false; continue; }
    vals[c] = *v;
  }
  if (!ok) return;
  // periodic axis: values at 0 and 360 deg must agree
  if (axes[0].extrapolation == Extrapolation::periodic) {
    const std::size_t plane = shape[1] * shape[2];
    for (int c = 0; c < 6; ++c)
      for (std::size_t j = 0; j < plane; ++j)
        if (std::abs(vals[c][j] - vals[c][(shape[0] - 1) * plane + j]) > 1e-9) {
          m.error(coeffs[c], "periodic alpha axis: the values at the first and last alpha breakpoints differ");
          ok = false;
          break;
        }
    if (!ok) return;
  }
  std::vector<double> inter(vals[0].size() * 6);
  for (std::size_t i = 0; i < vals[0].size(); ++i)
    for (int c = 0; c < 6; ++c) inter[i * 6 + c] = vals[c][i];
  out.coefficients = Table(m.path(), axes, {"C_X", "C_Y", "C_Z", "C_l", "C_m", "C_n"}, inter);
}

// Optional rate damping of a tumbling body (docs P-3): {C_lp, C_mq, C_nr}, each >= 0,
// per rad on b / 2V; absent: none, as printed.
void read_rate_damping(MapReader& a, BodyAero& out) {
  if (auto d = a.optional_map("rate_damping")) {
    out.rate_damping = Vec3(d->number_or("C_lp", 0.0, between(0, 100)), d->number_or("C_mq", 0.0, between(0, 100)),
                            d->number_or("C_nr", 0.0, between(0, 100)));
    d->finish();
  }
}

void read_aero(MapReader m, SeatSystem& s) {
  read_aero_table(m, s.seat_man_aero);
  s.nominal[Param::CF_S_scale] = m.number_or("force_scale", 1.0, param_range(Param::CF_S_scale));
  s.nominal[Param::CM_S_scale] = m.number_or("moment_scale", 1.0, param_range(Param::CM_S_scale));
  read_rate_damping(m, s.seat_man_aero);  // docs P-3 (absent: none, as printed)
  s.nominal[Param::damp_S_scale] = m.number_or("rate_damping_scale", 1.0, param_range(Param::damp_S_scale));
  const Vec3 r_CSCG = m.vec3("reference_point_ccs_ft");
  const Vec3 r_CRC = m.vec3("headbox_point_ccs_ft");
  s.seat_man_aero.r_ref = s.D_SC0 * (r_CSCG - s.r_CS0_ft);
  s.r_SRC = s.D_SC0 * (r_CRC - s.r_CS0_ft);
  m.finish();
}

// Mass properties {weight_lbf, inertia_slug_ft2} of a rigid body; checks as for the seat/man.
MassProperties read_mass(MapReader& sm, double& weight_lbf) {
  weight_lbf = sm.number("weight_lbf", positive());
  MapReader in = sm.map("inertia_slug_ft2");
  InertiaProducts ip{in.number("Ixx", positive()), in.number("Iyy", positive()), in.number("Izz", positive()),
                     in.number("Ixy"), in.number("Ixz"), in.number("Iyz")};
  in.finish();
  const Mat3 I = inertia_tensor(ip);
  MassProperties mp;
  if (in.valid() && ip.Ixx > 0 && ip.Iyy > 0 && ip.Izz > 0) {
    Eigen::SelfAdjointEigenSolver<Mat3> es(I);
    const auto e = es.eigenvalues();
    if (e.minCoeff() <= 0.0)
      in.errors().add(in.file(), in.mark(), in.path(),
                      fmt::format("inertia tensor is not positive definite (smallest principal moment {:.6g} slug ft^2)",
                                  e.minCoeff()));
    else if (e[0] + e[1] < e[2] * (1 - 1e-9))
      in.errors().add(in.file(), in.mark(), in.path(),
                      "principal moments violate the triangle inequality (I1 + I2 >= I3): no real body has them");
    else if (weight_lbf > 0)
      mp = MassProperties::make(weight_lbf / units::g0_ft_s2, I);
  }
  return mp;
}

// A drag coefficient against Mach: {mach: [...], C_D: [...]}, held at the ends.
Table read_mach_table(MapReader m) {
  auto mach = m.numbers("mach", 1);
  auto cd = m.numbers("C_D", 1);
  m.finish();
  bool ok = !mach.empty() && !cd.empty();
  for (std::size_t i = 1; ok && i < mach.size(); ++i)
    if (!(mach[i] > mach[i - 1])) {
      m.error("mach", fmt::format("breakpoints must be strictly increasing: entry {} ({:g}) follows {:g}", i, mach[i], mach[i - 1]));
      ok = false;
    }
  if (ok && mach.size() != cd.size()) {
    m.error("C_D", fmt::format("table has the wrong shape: {} Mach breakpoints, {} C_D values", mach.size(), cd.size()));
    ok = false;
  }
  if (!ok) return Table(m.path(), {TableAxis{"mach", {0.0}, Extrapolation::clamp}}, {"C_D"}, {0.0});
  return Table(m.path(), {TableAxis{"mach", mach, Extrapolation::clamp}}, {"C_D"}, cd);
}

// Canopy force coefficients on the projected area vs angle of attack 0-90 deg.
Table read_canopy_table(MapReader m) {
  auto a = m.numbers("alpha_deg", 2);
  auto ct = m.numbers("C_TP", 2);
  auto cn = m.numbers("C_NP", 2);
  m.finish();
  bool ok = !a.empty() && !ct.empty() && !cn.empty();
  for (std::size_t i = 1; ok && i < a.size(); ++i)
    if (!(a[i] > a[i - 1])) {
      m.error("alpha_deg", fmt::format("breakpoints must be strictly increasing: entry {} ({:g}) follows {:g}", i, a[i], a[i - 1]));
      ok = false;
    }
  if (ok && (a.front() != 0.0 || a.back() > 180.0)) {
    m.error("alpha_deg", "canopy alpha breakpoints must start at 0 deg and end at or below 180 deg");
    ok = false;
  }
  if (ok && (ct.size() != a.size() || cn.size() != a.size())) {
    m.error(ct.size() != a.size() ? "C_TP" : "C_NP",
            fmt::format("table has the wrong shape: {} alpha breakpoints, {} C_TP and {} C_NP values", a.size(), ct.size(), cn.size()));
    ok = false;
  }
  // C_TP is the drag along the canopy's axis: it opposes the flow (a negative entry would
  // pull a canopy into the wind)
  for (std::size_t i = 0; ok && i < ct.size(); ++i)
    if (!(ct[i] >= 0.0)) {
      m.error("C_TP", fmt::format("entry {} ({:g}, at alpha {:g} deg) is negative: the axial force coefficient is a drag, >= 0",
                                  i, ct[i], a[i]));
      ok = false;
    }
  if (!ok) return Table();
  std::vector<double> v;
  for (std::size_t i = 0; i < a.size(); ++i) { v.push_back(ct[i]); v.push_back(cn[i]); }
  return Table(m.path(), {TableAxis{"alpha[deg]", a, Extrapolation::error}}, {"C_TP", "C_NP"}, v);
}

Vec3 direction_from_angles(MapReader& m, const std::string& key) {
  YAML::Node n = m.node(key);
  if (!n.IsDefined()) return Vec3(0, 1, 0);
  auto v = read_numbers(n, m.key_path(key), m.file(), m.errors());
  if (!v) return Vec3(0, 1, 0);
  if (v->size() != 3) {
    m.error(key, "expected 3 direction cosine angles [alpha, beta, gamma] in deg");
    return Vec3(0, 1, 0);
  }
  const Vec3 c(std::cos((*v)[0] * deg), std::cos((*v)[1] * deg), std::cos((*v)[2] * deg));
  for (double a : *v)
    if (a < 0 || a > 180) {
      m.error(key, fmt::format("direction cosine angle {:g} is out of range: must be in [0, 180] deg", a));
      return Vec3(0, 1, 0);
    }
  if (std::abs(c.squaredNorm() - 1.0) > 1e-3) {
    m.error(key, fmt::format("direction cosines do not form a unit vector: cos^2 sum = {:.6f}", c.squaredNorm()));
    return Vec3(0, 1, 0);
  }
  return c.normalized();
}

// A point given in CCS, in SMCS at install: r = D_SC (r_C - r_CS).
Vec3 to_smcs(const SeatSystem& s, const Vec3& r_C) { return s.D_SC0 * (r_C - s.r_CS0_ft); }

// The `seat_man:` block: the seat/man body (sim/seat/seat_man_body.*): its weight and inertia.
void read_seat_man_mass(MapReader& root, SeatSystem& s) {
  MapReader sm = root.map("seat_man");
  s.seat_man = read_mass(sm, s.weight_lbf);
  sm.finish();
}

// The `installation:` block: the seat/man body: where the seat sits in the aircraft (sec. III.A).
void read_installation(MapReader& root, SeatSystem& s) {
  MapReader in = root.map("installation");
  s.r_AC_ft = in.vec3("r_AC_ft");
  s.D_CA = read_angles(in.map("ccs_angles_deg"));
  s.r_CS0_ft = in.vec3("r_CS_ft");
  s.D_SC0 = read_angles(in.map("smcs_angles_deg"));
  in.finish();
  s.r_CA_ft = -s.D_CA * s.r_AC_ft;
}

// The `rails:` block: the seat/man body: the rail ends (sec. III.C.4).
void read_rails(MapReader& root, SeatSystem& s) {
  MapReader r = root.map("rails");
  const Vec3 rre = r.vec3("right_end_ccs_ft");
  const Vec3 lre = r.vec3("left_end_ccs_ft");
  s.r_SRRE = to_smcs(s, rre);
  s.r_SLRE = to_smcs(s, lre);
  s.y_CRREO = rre.y();
  s.y_CLREO = lre.y();
  r.finish();
}

// The `slider_blocks:` block: the seat/man body: the slider blocks and their springs (sec. III.C.4; docs P-2).
void read_slider_blocks(MapReader& root, SeatSystem& s) {
  MapReader sb = root.map("slider_blocks");
  s.nominal[Param::k_x] = sb.number("k_x_lbf_ft", param_range(Param::k_x));
  s.nominal[Param::k_z] = sb.number("k_z_lbf_ft", param_range(Param::k_z));
  s.nominal[Param::mu_f] = sb.number("mu_f", param_range(Param::mu_f));
  s.friction_velocity_ft_s = sb.number_or("friction_velocity_ft_s", 0.05, positive());
  s.nominal[Param::c_SB] = sb.number_or("damping_lbf_s_ft", 0.0, param_range(Param::c_SB));  // docs P-2
  YAML::Node blocks = sb.node("positions_ccs_ft");
  if (blocks.IsDefined()) {
    if (!blocks.IsSequence() || blocks.size() != 6) {
      sb.error_at(blocks, "positions_ccs_ft", "expected a list of 6 positions [x, y, z] (blocks 1-3 right rail, lowest first; 4-6 left)");
    } else {
      for (int i = 0; i < 6; ++i) {
        const std::string p = fmt::format("{}[{}]", sb.key_path("positions_ccs_ft"), i);
        auto v = read_numbers(blocks[i], p, sb.file(), sb.errors());
        if (v && v->size() == 3)
          s.slider_blocks[i] = {sb.unit_factor("positions_ccs_ft") * Vec3((*v)[0], (*v)[1], (*v)[2]), i < 3 ? 0 : 1};
        else if (v) sb.errors().add(sb.file(), blocks[i].Mark(), p, "expected 3 components [x, y, z]");
      }
      // Geometry checks: blocks ordered upward, above the rail ends, on the rails.
      for (int i = 0; i < 6; ++i) {
        const std::string p = fmt::format("{}[{}]", sb.key_path("positions_ccs_ft"), i);
        const auto& b = s.slider_blocks[i];
        const double y_end = b.rail == 0 ? s.y_CRREO : s.y_CLREO;
        if (i % 3 && !(b.r_CSB_ft.y() > s.slider_blocks[i - 1].r_CSB_ft.y()))
          sb.errors().add(sb.file(), blocks[i].Mark(), p, fmt::format("slider block {} must be above block {} (y_CSB increasing)", i + 1, i));
        if (!(b.r_CSB_ft.y() > y_end))
          sb.errors().add(sb.file(), blocks[i].Mark(), p, fmt::format("slider block {} must be above its rail's bottom end", i + 1));
        // the rail line through the rail end along -z_S at install
        const Vec3 re = b.rail == 0 ? s.r_SRRE : s.r_SLRE;
        const Vec3 end_C = s.r_CS0_ft + s.D_SC0.transpose() * re;
        const Vec3 dir = -s.D_SC0.row(2).transpose();
        if (std::abs(dir.y()) < 0.5) {
          sb.errors().add(sb.file(), blocks[i].Mark(), p, "the seat's z_S axis must run along the rails (y_C): check smcs_angles_deg");
          break;
        }
        const Vec3 c = end_C + (b.r_CSB_ft.y() - end_C.y()) / dir.y() * dir;
        const double off = std::hypot(c.x() - b.r_CSB_ft.x(), c.z() - b.r_CSB_ft.z());
        if (off > 0.01)
          sb.errors().add(sb.file(), blocks[i].Mark(), p,
                          fmt::format("slider block {} is {:.4f} ft off its rail line (limit 0.01 ft)", i + 1, off));
      }
    }
  }
  sb.finish();
}

// The `catapult:` block: the seat/man body: the catapult (sec. III.C.1).
void read_catapult(MapReader& root, SeatSystem& s) {
  MapReader c = root.map("catapult");
  s.catapult_stroke_ft = c.number("stroke_ft", positive());
  s.t_CI_s = c.number("ignition_time_s", non_negative());
  s.nominal[Param::t_CU] = c.number("unlock_time_s", param_range(Param::t_CU));
  s.nominal[Param::T_C_scale] = c.number_or("thrust_scale", 1.0, param_range(Param::T_C_scale));
  MapReader r = c.map("right");
  s.r_SRCMA = to_smcs(s, r.vec3("tube_point_ccs_ft"));
  s.catapult_right_lbf = read_time_table(r, "thrust_lbf", "lbf", Extrapolation::zero);
  r.finish();
  MapReader l = c.map("left");
  s.r_SLCMA = to_smcs(s, l.vec3("tube_point_ccs_ft"));
  s.catapult_left_lbf = read_time_table(l, "thrust_lbf", "lbf", Extrapolation::zero);
  l.finish();
  c.finish();
  if (s.nominal[Param::t_CU] < s.t_CI_s)
    c.error("unlock_time_s", "catapult unlock must not come before catapult ignition");
}

// The `sustainer_rocket:` block: the seat/man body: the sustainer rocket, SBR (sec. III.C.2; eq. (6)).
void read_sustainer_rocket(MapReader& root, SeatSystem& s) {
  MapReader c = root.map("sustainer_rocket");
  s.nominal[Param::t_RI] = c.number("ignition_time_s", param_range(Param::t_RI));
  s.nominal[Param::T_R_scale] = c.number_or("thrust_scale", 1.0, param_range(Param::T_R_scale));
  MapReader r = c.map("right");
  s.r_SRSBR = to_smcs(s, r.vec3("nozzle_ccs_ft"));
  s.u_RR = s.D_SC0 * direction_from_angles(r, "thrust_direction_angles_deg");  // eq. (6)
  s.sbr_right_lbf = read_time_table(r, "thrust_lbf", "lbf", Extrapolation::zero);
  r.finish();
  MapReader l = c.map("left");
  s.r_SLSBR = to_smcs(s, l.vec3("nozzle_ccs_ft"));
  s.u_LR = s.D_SC0 * direction_from_angles(l, "thrust_direction_angles_deg");
  s.sbr_left_lbf = read_time_table(l, "thrust_lbf", "lbf", Extrapolation::zero);
  l.finish();
  c.finish();
  if (!s.sbr_right_lbf.empty() && !s.sbr_left_lbf.empty())
    s.sbr_burn_time_s = std::max(s.sbr_right_lbf.first_axis_end(), s.sbr_left_lbf.first_axis_end());
}

// The `aerodynamics:` block: the seat/man body: its aerodynamics (sec. III.C.3).
void read_seat_man_aerodynamics(MapReader& root, SeatSystem& s) {
  MapReader a = root.map("aerodynamics");
  read_aero(a.map("seat_man"), s);
  a.finish();
}

// The `dart:` block: the seat/man body: the DART lines (sec. III.C.5).
void read_dart(MapReader& root, SeatSystem& s) {
  MapReader d = root.map("dart");
  s.nominal[Param::F_ADART] = d.number("average_force_lbf", param_range(Param::F_ADART));
  s.dart_l_DLO_ft = d.number("line_stretch_length_ft", positive());
  s.dart_l_DLI_ft = d.number("line_break_length_ft", positive());
  MapReader r = d.map("right");
  s.r_SRCP = to_smcs(s, r.vec3("confluence_ccs_ft"));
  s.r_CRDL_ft = r.vec3("aircraft_attach_ccs_ft");
  r.finish();
  MapReader l = d.map("left");
  s.r_SLCP = to_smcs(s, l.vec3("confluence_ccs_ft"));
  s.r_CLDL_ft = l.vec3("aircraft_attach_ccs_ft");
  l.finish();
  if (s.dart_l_DLI_ft <= s.dart_l_DLO_ft && s.dart_l_DLO_ft > 0)
    d.error("line_break_length_ft", "the DART lines must break (l_DLI) beyond the length at which they stretch (l_DLO)");
  d.finish();
}

// The `man_alone:` block: the man alone (sim/components/man_alone.*; sec. III.H).
void read_man_alone(MapReader& root, SeatSystem& s) {
  MapReader m = root.map("man_alone");
  s.man.mass = read_mass(m, s.man.weight_lbf);
  const Vec3 r_CM = m.vec3("cg_ccs_ft");
  s.man.r_SM = to_smcs(s, r_CM);                                  // r_SM = D_SC (r_CM - r_CS)
  auto to_macs = [&](const Vec3& r_C) -> Vec3 { return s.D_SC0 * (r_C - r_CM); };
  s.man.r_MRR = to_macs(m.vec3("riser_attach_right_ccs_ft"));  // r_MRR = r_SRR - r_SM
  s.man.r_MLR = to_macs(m.vec3("riser_attach_left_ccs_ft"));
  // docs P-9: a man_chute start turns him to trail his risers (default) or starts him upright
  const std::string attitude = m.string_or("line_stretch_attitude", "trailing");
  if (attitude == "upright") s.man.trail_risers_at_line_stretch = false;
  else if (attitude != "trailing")
    m.error("line_stretch_attitude", fmt::format("expected 'trailing' or 'upright', found '{}'", attitude));
  MapReader a = m.map("aerodynamics");
  read_aero_table(a, s.man.aero);
  s.nominal[Param::CF_M_scale] = a.number_or("force_scale", 1.0, param_range(Param::CF_M_scale));
  s.nominal[Param::CM_M_scale] = a.number_or("moment_scale", 1.0, param_range(Param::CM_M_scale));
  s.man.aero.r_ref = to_macs(a.vec3("reference_point_ccs_ft"));  // r_MMCG
  read_rate_damping(a, s.man.aero);
  s.nominal[Param::damp_M_scale] = a.number_or("rate_damping_scale", 1.0, param_range(Param::damp_M_scale));
  a.finish();
  m.finish();
}

// docs P-11: a canopy's `fill_law`, `distance` (the default: tau by the distance it moves
// through the air) or `clock` (t_f = k / V fixed at the fill's start, as printed).
parachute::FillLaw read_fill_law(MapReader& c) {
  const std::string law = c.string_or("fill_law", "distance");
  if (law == "clock") return parachute::FillLaw::clock;
  if (law != "distance") c.error("fill_law", fmt::format("expected 'distance' or 'clock', found '{}'", law));
  return parachute::FillLaw::distance;
}

// The `recovery_chute:` block: the recovery chute, phases 1-5 (sim/seat/recovery_chute.*; sec. III.G; docs P-1, P-6, P-7).
// A bag's strip-out and stowage forces act as F tanh(v / 0.1 ft/s) on the point mass they
// hold back: near v = 0 a damper of F / 0.1 lbf s/ft, whose time constant m 0.1 / F an
// explicit integrator must resolve. Below 5e-6 s a run of 100 s needs more steps than the
// integrator's guard allows (HybridOptions::max_steps): refused here, with the largest
// force this mass can take, instead of after a minute of steps (issue 33: 1e6 lbf on the
// drop test's 14.5 lb canopy ran 70 s into the guard).
void check_friction_force(MapReader& r, const std::string& key, double force_lbf, double mass_slug,
                          const std::string& what) {
  constexpr double velocity_scale_ft_s = 0.1, min_time_constant_s = 5e-6;
  if (!(force_lbf > 0.0) || !(mass_slug > 0.0)) return;
  const double tau_s = mass_slug * velocity_scale_ft_s / force_lbf;
  if (tau_s >= min_time_constant_s) return;
  const double run_s = min_time_constant_s * static_cast<double>(HybridOptions{}.max_steps);
  r.error(key, fmt::format("{:g} lbf on {} of {:.4g} lb is a damper with a time constant of {:.2g} s (the law "
                           "F tanh(v / {:g} ft/s)): a run of {:g} s would take more than the integrator's {} steps; "
                           "at most {:.4g} lbf here (a bag's forces are tens of lbf)",
                           force_lbf, what, mass_slug * units::g0_ft_s2, tau_s, velocity_scale_ft_s, run_s,
                           HybridOptions{}.max_steps, mass_slug * velocity_scale_ft_s / min_time_constant_s));
}

void read_recovery_chute(MapReader& root, SeatSystem& s) {
  MapReader c = root.map("recovery_chute");
  auto& rc = s.recovery_chute;
  rc.D0_ft = c.number("nominal_diameter_ft", positive());
  rc.weight_lbf = c.number("weight_lbf", positive());
  rc.mass_slug = rc.weight_lbf / units::g0_ft_s2;
  rc.k_SQ = c.number("collapsed_drag_factor", Range{1.0, 1e300, true, false});
  rc.l_SL_ft = c.number("suspension_line_to_canopy_cg_ft", positive());
  rc.l_riser_ft = c.number("riser_length_ft", positive());
  s.nominal[Param::k_SRC] = c.number("riser_stiffness_lbf_ft", param_range(Param::k_SRC));
  // docs P-1: the risers' hysteresis (0: the printed linear spring)
  s.nominal[Param::eta_RC] = c.number_or("riser_hysteresis", 0.0, param_range(Param::eta_RC));
  rc.riser_hysteresis_velocity_ft_s = c.number_or("riser_hysteresis_velocity_ft_s", 1.0, positive());
  s.nominal[Param::c_H] = c.number_or("harness_damping_ftlbf_s", 0.0, param_range(Param::c_H));  // docs P-6
  // docs P-10: the risers' twist (default), or his yaw about them free as printed
  const std::string twist = c.string_or("line_twist", "lines");
  if (twist == "free") rc.line_twist = false;
  else if (twist != "lines") c.error("line_twist", fmt::format("expected 'lines' or 'free', found '{}'", twist));
  rc.skirt_radius_ft = c.number_or("skirt_radius_ft", rc.D0_ft / 3.14159265358979323846, positive());
  s.nominal[Param::CDS_RC_scale] = c.number_or("drag_area_scale", 1.0, param_range(Param::CDS_RC_scale));
  s.nominal[Param::m_P_scale] = 1.0;  // a component payload's; a seat system has none
  s.nominal[Param::t_deploy] = 0.0;   // a component canopy's; the seat's sequencer deploys its own
  // docs P-13: its overinflation (CPAS Cx and t_k), bound when given; without it the
  // printed drag area (1 and 0, as an assembly's unbound parameters)
  s.nominal[Param::Cx] = 1.0;
  s.nominal[Param::t_Cx] = 0.0;
  if (c.has("overinflation_factor")) {
    rc.overinflates = true;
    s.nominal[Param::Cx] = c.number("overinflation_factor", param_range(Param::Cx));
    s.nominal[Param::t_Cx] = c.number("overinflation_ramp_s", param_range(Param::t_Cx));
  } else if (c.has("overinflation_ramp_s")) {
    c.error("overinflation_ramp_s", "a ramp-down time needs its overinflation_factor (give both, or neither)");
  }
  // a component canopy's reefed stages (docs P-14): the seat's chute has none (1.0, as an
  // assembly's unbound parameters)
  for (Param p : {Param::reef1_ratio, Param::reef2_ratio, Param::t_disreef1, Param::t_disreef2, Param::k_reef1,
                  Param::k_reef2})
    s.nominal[p] = 1.0;
  s.nominal[Param::m_RC_scale] = c.number_or("mass_scale", 1.0, param_range(Param::m_RC_scale));
  s.nominal[Param::k_RC] = c.number("fill_distance_ft", param_range(Param::k_RC));
  rc.fill_law = read_fill_law(c);
  s.nominal[Param::n_RC] = c.number("fill_exponent", param_range(Param::n_RC));
  rc.coefficients = read_canopy_table(c.map("coefficients"));
  rc.r_SRC_ft = to_smcs(s, c.vec3("container_point_ccs_ft"));
  rc.l_RECOV_ft = c.number("canopy_length_ft", positive());
  rc.l_SG_ft = c.number("spreader_gun_length_ft", non_negative());
  rc.l_FL_ft = c.number("firing_lanyard_length_ft", non_negative());
  rc.F_OSO_lbf = c.number("strip_out_force_lbf", non_negative());
  check_friction_force(c, "strip_out_force_lbf", rc.F_OSO_lbf, rc.mass_slug, "the recovery chute");
  if (c.has("deployment_bag")) {  // docs P-7
    MapReader b = c.map("deployment_bag");
    rc.bag = true;
    rc.bag_drag_area_ft2 = b.number("drag_area_ft2", non_negative());
    rc.F_LS_lbf = b.number("line_stowage_force_lbf", non_negative());
    check_friction_force(b, "line_stowage_force_lbf", rc.F_LS_lbf, rc.mass_slug, "the recovery chute");
    if (b.has("canopy_hold_force_lbf")) {  // docs P-15: the progressive strip
      if (b.has("strip_time_s"))
        b.error("strip_time_s", "give strip_time_s (a timed strip) or canopy_hold_force_lbf (the progressive "
                                "strip, docs P-15), not both");
      rc.progressive_strip = true;
      rc.F_CH_lbf = b.number("canopy_hold_force_lbf", non_negative());
    } else {
      rc.t_BS_s = b.number("strip_time_s", non_negative());
    }
    b.finish();
  }
  // r_SR: midpoint of the riser attach points on the seat/man (r_SRR = r_SM + r_MRR)
  rc.r_SR_ft = s.man.r_SM + 0.5 * (s.man.r_MRR + s.man.r_MLR);
  if (rc.l_RECOV_ft + rc.l_SG_ft + rc.l_FL_ft >= rc.l_SL_ft + rc.l_riser_ft && rc.l_RECOV_ft > 0)
    c.error("canopy_length_ft", "canopy + spreader gun + firing lanyard must be shorter than lines + risers "
                                "(phase 3 ends at riser stretch)");
  c.finish();
}

// The `seat_alone:` block: the seat alone (sim/components/seat_alone.*; sec. III.I).
void read_seat_alone(MapReader& root, SeatSystem& s) {
  MapReader m = root.map("seat_alone");
  s.seat_alone.mass = read_mass(m, s.seat_alone.weight_lbf);
  const Vec3 r_CSA = m.vec3("cg_ccs_ft");
  s.seat_alone.r_SSA = to_smcs(s, r_CSA);
  MapReader a = m.map("aerodynamics");
  read_aero_table(a, s.seat_alone.aero);
  s.nominal[Param::CF_SA_scale] = a.number_or("force_scale", 1.0, param_range(Param::CF_SA_scale));
  s.nominal[Param::CM_SA_scale] = a.number_or("moment_scale", 1.0, param_range(Param::CM_SA_scale));
  s.seat_alone.aero.r_ref = s.D_SC0 * (a.vec3("reference_point_ccs_ft") - r_CSA);
  read_rate_damping(a, s.seat_alone.aero);
  s.nominal[Param::damp_SA_scale] = a.number_or("rate_damping_scale", 1.0, param_range(Param::damp_SA_scale));
  a.finish();
  if (s.weight_lbf > 0 && std::abs(s.seat_alone.weight_lbf + s.man.weight_lbf - s.weight_lbf) > 1.0)
    m.error("weight_lbf", fmt::format("seat alone ({:g}) + man alone ({:g}) must weigh what the seat/man weighs ({:g}) to 1 lbf",
                                      s.seat_alone.weight_lbf, s.man.weight_lbf, s.weight_lbf));
  const Vec3 cg = (s.seat_alone.weight_lbf * s.seat_alone.r_SSA + s.man.weight_lbf * s.man.r_SM) / std::max(s.weight_lbf, 1e-9);
  if (s.weight_lbf > 0 && cg.norm() > 0.02)
    m.error("cg_ccs_ft", fmt::format("the seat-alone and man-alone C.G.s put the seat/man C.G. {:.3f} ft from r_CS (limit 0.02 ft)", cg.norm()));
  m.finish();
}

// A part the seat does not have: its parameters have no effect, so they take an unbound
// parameter's value (as read_components gives one).
void unbound_nominals(SeatSystem& s, std::initializer_list<Param> params) {
  for (Param p : params) {
    const ParamInfo& info = param_info(p);
    s.nominal[p] = info.contains(1.0) ? 1.0 : info.lo;
  }
}

// The seat's parts (issue 31; docs/configuration.md "A seat's parts"): `parts:`, the
// components the seat is built from, each once, in the order its passes run them
// (seat_part_kinds); the drogue and the WORD optional, one of them at least (the
// recovery canopy's extractor), and a part's block given exactly when it is listed.
// Absent: the SEU-3/A's, with the WORD when the file has its block (docs P-8).
void read_parts(MapReader& root, SeatSystem& s) {
  const std::vector<SeatPartKind>& kinds = seat_part_kinds();
  std::string known;
  for (const auto& k : kinds) known += (known.empty() ? "" : ", ") + std::string(k.name);
  s.parts.clear();
  const auto n = root.optional_node("parts");
  if (!n) {
    for (const auto& k : kinds)
      if (std::string(k.name) != "word" || root.has("word")) s.parts.push_back(k.name);
  } else if (!n->IsSequence() || n->size() == 0) {
    root.error_at(*n, "parts", fmt::format("expected a list of the seat's parts, in this order: {}", known));
    return;
  } else {
    std::size_t last = 0;  // the index in kinds of the last part listed
    for (const YAML::Node& e : *n) {
      const std::string name = e.IsScalar() ? e.Scalar() : std::string();
      const SeatPartKind* kind = find_seat_part_kind(name);
      if (!kind) {
        root.error_at(e, "parts", fmt::format("unknown part '{}' (a seat's parts: {})", name, known));
        continue;
      }
      const std::size_t i = static_cast<std::size_t>(kind - kinds.data());
      if (std::find(s.parts.begin(), s.parts.end(), name) != s.parts.end()) {
        root.error_at(e, "parts", fmt::format("the part '{}' is listed twice", name));
        continue;
      }
      if (!s.parts.empty() && i < last)  // (listed all the same: its block is the seat's)
        root.error_at(e, "parts", fmt::format("the part '{}' is listed after '{}': a seat's parts run in this order: {}",
                                              name, kinds[last].name, known));
      last = std::max(last, i);
      s.parts.push_back(name);
    }
    std::string required;
    for (const auto& k : kinds)
      if (!k.optional) required += (required.empty() ? "" : ", ") + std::string(k.name);
    for (const auto& k : kinds)
      if (!k.optional && std::find(s.parts.begin(), s.parts.end(), k.name) == s.parts.end())
        root.error_at(*n, "parts", fmt::format("the seat lists no {} ({}): every seat has its {}", k.name, k.what,
                                               required));
  }
  auto listed = [&](const char* k) { return std::find(s.parts.begin(), s.parts.end(), k) != s.parts.end(); };
  for (const char* k : {"drogue", "word"})
    if (n && listed(k) && !root.has(k)) {  // (one message, not one per key of the absent block)
      root.error_at(*n, "parts", fmt::format("the part '{0}' is listed, and the file has no {0}: block (its numbers: "
                                             "docs/configuration.md)", k));
      s.parts.erase(std::find(s.parts.begin(), s.parts.end(), k));
    }
  s.has_drogue = listed("drogue");
  s.has_word = listed("word");
  if (n && !s.has_drogue && !s.has_word)
    root.error_at(*n, "parts", "nothing extracts the recovery canopy: a seat lists its drogue (docs P-8), its word "
                               "(sec. III.F) or both");
  for (const char* k : {"drogue", "word"})
    if (n && !listed(k) && root.optional_node(k))  // (the block is refused here, not as an unknown key)
      root.error(k, fmt::format("a {0}: block, but the seat's parts do not list {0} (add it to parts, or remove the "
                                "block)", k));
}

// The `drogue:` block: the drogue container and chute (sim/components/drogue.*; sec. III.D-E).
// Absent from the seat's parts: a seat whose WORD extracts its canopy (issue 31).
void read_drogue(MapReader& root, SeatSystem& s) {
  if (!s.has_drogue) {
    unbound_nominals(s, {Param::t_DP, Param::k_SDC, Param::eta_SDC, Param::k_DC, Param::CDS_DC_scale, Param::m_DC_scale});
    return;
  }
  MapReader d = root.map("drogue");
  auto& dr = s.drogue;
  dr.r_SDC = to_smcs(s, d.vec3("container_point_ccs_ft"));
  s.nominal[Param::t_DP] = d.number("projection_time_s", param_range(Param::t_DP));
  dr.V_DP = d.vec3("projection_velocity_smcs_ft_s");
  {
    MapReader c = d.map("container");
    dr.container_mass_slug = c.number("weight_lbf", positive()) / units::g0_ft_s2;
    dr.container_area_ft2 = c.number("reference_area_ft2", positive());
    dr.container_cd = read_mach_table(c.map("drag_coefficient"));
    c.finish();
  }
  dr.l_DCL_ft = d.number("lanyard_length_ft", positive());
  dr.l_SLDC_ft = d.number("suspension_line_to_canopy_cg_ft", non_negative());
  s.nominal[Param::k_SDC] = d.number("bridle_stiffness_lbf_ft", param_range(Param::k_SDC));
  // docs P-12: a bridle of two legs, textile (both optional: the printed bridle is one
  // undamped leg)
  s.nominal[Param::eta_SDC] = d.number_or("bridle_hysteresis", 0.0, param_range(Param::eta_SDC));
  dr.bridle_hysteresis_velocity_ft_s = d.number_or("bridle_hysteresis_velocity_ft_s", 1.0, positive());
  if (d.has("lower_bridle_attach_ccs_ft")) dr.r_lower_bridle_attach = to_smcs(s, d.vec3("lower_bridle_attach_ccs_ft"));
  dr.D0_ft = d.number("nominal_diameter_ft", positive());
  dr.mass_slug = d.number("weight_lbf", positive()) / units::g0_ft_s2;
  s.nominal[Param::k_DC] = d.number("fill_distance_ft", param_range(Param::k_DC));
  dr.fill_law = read_fill_law(d);
  s.nominal[Param::CDS_DC_scale] = d.number_or("drag_area_scale", 1.0, param_range(Param::CDS_DC_scale));
  s.nominal[Param::m_DC_scale] = d.number_or("mass_scale", 1.0, param_range(Param::m_DC_scale));
  dr.k_SQ = d.number("collapsed_drag_factor", Range{1.0, 1e300, true, false});
  dr.coefficients = read_canopy_table(d.map("coefficients"));
  // docs P-8: a seat without a WORD ties the bridle here (with one, the WORD's block
  // gives the point: one place for it)
  if (!s.has_word) dr.r_bridle_attach = to_smcs(s, d.vec3("bridle_attach_ccs_ft"));
  else if (d.has("bridle_attach_ccs_ft"))
    d.error("bridle_attach_ccs_ft", "a seat with a WORD ties the drogue's bridle at word.drogue_line_attach_ccs_ft "
                                    "(give it there, or remove the word: block)");
  d.finish();
}

// The `word:` block: the WORD rocket and its lanyard (sim/components/word.*; sec. III.F; docs P-5).
// Absent: a seat without a WORD, whose drogue extracts the recovery canopy (docs P-8).
void read_word(MapReader& root, SeatSystem& s) {
  if (!s.has_word) {
    unbound_nominals(s, {Param::dt_WRDI, Param::k_SWRD, Param::eta_WRD});
    return;
  }
  MapReader w = root.map("word");
  auto& wd = s.word;
  wd.r_SWRDA = to_smcs(s, w.vec3("attach_point_ccs_ft"));
  wd.r_SWRDR = to_smcs(s, w.vec3("drogue_line_attach_ccs_ft"));
  s.drogue.r_bridle_attach = wd.r_SWRDR;
  wd.r_SRCC = to_smcs(s, w.vec3("lanyard_container_point_ccs_ft"));
  wd.mass_slug = w.number("weight_lbf", positive()) / units::g0_ft_s2;
  wd.area_ft2 = w.number("reference_area_ft2", positive());
  wd.cd = read_mach_table(w.map("drag_coefficient"));
  wd.d_cg_ft = w.number("cg_offset_ft", non_negative());
  s.nominal[Param::dt_WRDI] = w.number("ignition_delay_s", param_range(Param::dt_WRDI));
  wd.l_WRDL_ft = w.number("lanyard_length_ft", positive());
  s.nominal[Param::k_SWRD] = w.number("lanyard_stiffness_lbf_ft", param_range(Param::k_SWRD));
  // docs E-3, P-1: nylon webbing (absent: the printed spring)
  s.nominal[Param::eta_WRD] = w.number_or("lanyard_hysteresis", 0.0, param_range(Param::eta_WRD));
  wd.lanyard_hysteresis_velocity_ft_s = w.number_or("lanyard_hysteresis_velocity_ft_s", 1.0, positive());
  wd.thrust_lbf = read_time_table(w, "thrust_lbf", "lbf", Extrapolation::zero);
  if (w.has("inertia_thrust_axis_ccs")) {  // docs P-5: a direction in CCS, as installed
    const Vec3 a = w.vec3("inertia_thrust_axis_ccs");
    if (!(a.norm() > 1e-9)) w.error("inertia_thrust_axis_ccs", "expected a non-zero direction [x, y, z]");
    else wd.inertia_axis_smcs = Vec3(s.D_SC0 * a.normalized());
  }
  w.finish();
}

// The `sequencer:` block: the sequencer: delays and decision table (sim/components/sequencer.*; sec. II).
void read_sequencer(MapReader& root, SeatSystem& s) {
  MapReader q = root.map("sequencer");
  MapReader dl = q.map("delays_s");
  s.nominal[Param::delay_short] = dl.number("short", param_range(Param::delay_short));
  s.nominal[Param::delay_intermediate] = dl.number("intermediate", param_range(Param::delay_intermediate));
  s.nominal[Param::delay_long] = dl.number("long", param_range(Param::delay_long));
  dl.finish();
  YAML::Node rows = q.node("rows");
  if (rows.IsDefined()) {
    if (!rows.IsSequence() || rows.size() == 0) {
      q.error_at(rows, "rows", "expected a list of decision-table rows");
    } else {
      for (std::size_t i = 0; i < rows.size(); ++i) {
        MapReader r(rows[i], fmt::format("{}[{}]", q.key_path("rows"), i), q.file(), q.errors());
        SequencerRow row;
        row.name = r.string("name");
        auto band = [&](const char* key, double& lo, double& hi) {
          auto v = r.numbers(key, 2);
          if (v.size() != 2) {
            if (!v.empty()) r.error(key, "expected [low, high]");
            return;
          }
          if (!(v[1] > v[0])) r.error(key, "expected [low, high] with high > low");
          lo = v[0];
          hi = v[1];
        };
        band("speed_keas", row.keas_lo, row.keas_hi);
        band("pressure_altitude_ft", row.alt_lo_ft, row.alt_hi_ft);
        const std::string dn = r.string("delay");
        if (dn == "short") row.delay = 0;
        else if (dn == "intermediate") row.delay = 1;
        else if (dn == "long") row.delay = 2;
        else r.error("delay", fmt::format("expected short, intermediate or long, found '{}'", dn));
        row.Y_RCO_ft = r.number("recovery_container_opens_below_ft");
        r.finish();
        s.sequencer.rows.push_back(row);
      }
    }
  }
  q.finish();
}

// A seat system file: each unit of the seat system reads its own blocks, in the
// file's order (the seat/man body several; the installation before any point given in
// CCS).
void read_system(MapReader root, SeatSystem& s) {
  expect_schema(root, system_schema);
  s.name = root.string("name");
  root.string_or("notes", "");
  read_parts(root, s);
  read_seat_man_mass(root, s);
  read_installation(root, s);
  read_rails(root, s);
  read_slider_blocks(root, s);
  read_catapult(root, s);
  read_sustainer_rocket(root, s);
  read_seat_man_aerodynamics(root, s);
  read_dart(root, s);
  read_man_alone(root, s);
  read_recovery_chute(root, s);
  read_seat_alone(root, s);
  read_drogue(root, s);
  read_word(root, s);
  read_sequencer(root, s);
  root.finish();
}

// ---- A system of components (sim/components/; docs/configuration.md "Systems of
// components"): `components:` lists them, each a one-key map {kind: block}, and each
// kind reads its own block here.

// A fit parameter a component binds: its nominal value is the one the block gives.
struct Binder {
  AssemblySpec& spec;
  std::map<ParamId, std::string> bound_by;
  void bind(MapReader& m, const std::string& key, const ParamId& p, double value, const std::string& who) {
    auto it = bound_by.find(p);
    if (it != bound_by.end() && spec.nominal[p] != value) {
      m.error(key, fmt::format("parameter {} is already bound by '{}' with nominal {:g}: one parameter has one "
                               "nominal value (use the same value, or leave this one unbound)",
                               param_name(p), it->second, spec.nominal[p]));
      return;
    }
    spec.nominal[p] = value;
    if (it == bound_by.end()) bound_by[p] = who;
  }
  std::optional<ParamId> param_key(MapReader& m, const std::string& key) {
    const std::string name = m.string_or(key, "");
    if (name.empty()) {
      if (m.has(key)) m.error(key, "expected a parameter's name (icarus params lists them), found an empty value");
      return std::nullopt;
    }
    auto p = find_param(name);
    if (!p) m.error(key, fmt::format("unknown parameter '{}' (icarus params lists them)", name));
    else if (!p->shared()) owned_refs.push_back({p->owner, name, m.file(), m.node(key).Mark(), m.key_path(key)});
    return p;
  }
  // An OWNER.ID names a component of the system (docs/configuration.md "Parameters"):
  // checked when every component's name is known (a line may name a canopy listed after
  // it); a misspelt owner would otherwise bind a parameter nothing else shares.
  struct OwnedRef {
    std::string owner, name, file;
    YAML::Mark mark;
    std::string where;
  };
  std::vector<OwnedRef> owned_refs;
  void check_owners(const std::set<std::string>& names, ErrorList& errors) const {
    for (const auto& r : owned_refs)
      if (!names.count(r.owner))
        errors.add(r.file, r.mark, r.where,
                   fmt::format("parameter '{}': the system has no component named '{}' (an OWNER.ID names one of "
                               "its components)", r.name, r.owner));
  }
};

std::string read_component_name(MapReader& m, const std::set<std::string>& taken) {
  const std::string name = m.string("name");
  if (m.has("name")) {
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      m.error("name", fmt::format("'{}' is not a component name: lower-case letters, digits and _", name));
    else if (taken.count(name))
      m.error("name", fmt::format("two components are named '{}'", name));
  }
  return name;
}

std::shared_ptr<RigidBodySpec> read_rigid_body(MapReader m, Binder& binder, const std::set<std::string>& taken) {
  auto b = std::make_shared<RigidBodySpec>(read_component_name(m, taken));
  b->mass = read_mass(m, b->weight_lbf);
  // a payload's mass as a test's unknown: mass and inertia scaled together
  b->mass_scale = binder.param_key(m, "mass_scale_param");
  if (b->mass_scale)
    binder.bind(m, "mass_scale", *b->mass_scale, m.number_or("mass_scale", 1.0, param_range(*b->mass_scale)), b->name);
  if (auto pts = m.optional_map("attach_points_ft")) {
    for (const std::string& pn : pts->keys()) b->points_ft[pn] = pts->vec3(pn);
    pts->finish();
  }
  // docs P-9: at a line-stretch start the body trails its canopy's lines (default) or
  // starts upright as the releases before it did
  const std::string attitude = m.string_or("line_stretch_attitude", "trailing");
  if (attitude == "upright") b->trail_lines_at_line_stretch = false;
  else if (attitude != "trailing")
    m.error("line_stretch_attitude", fmt::format("expected 'trailing' or 'upright', found '{}'", attitude));
  MapReader a = m.map("aerodynamics");
  if (a.has("drag_area_ft2")) {
    b->drag_area_ft2 = a.number("drag_area_ft2", positive());
  } else if (a.valid()) {
    read_aero_table(a, b->aero);
    b->aero.r_ref = a.has("reference_point_ft") ? a.vec3("reference_point_ft") : Vec3::Zero();
    b->force_scale = binder.param_key(a, "force_scale_param");
    b->moment_scale = binder.param_key(a, "moment_scale_param");
    if (b->force_scale)
      binder.bind(a, "force_scale", *b->force_scale, a.number_or("force_scale", 1.0, param_range(*b->force_scale)), b->name);
    if (b->moment_scale)
      binder.bind(a, "moment_scale", *b->moment_scale, a.number_or("moment_scale", 1.0, param_range(*b->moment_scale)),
                  b->name);
    read_rate_damping(a, b->aero);  // docs P-3
    b->damping_scale = binder.param_key(a, "rate_damping_scale_param");
    if (b->damping_scale)
      binder.bind(a, "rate_damping_scale", *b->damping_scale,
                  a.number_or("rate_damping_scale", 1.0, param_range(*b->damping_scale)), b->name);
  }
  a.finish();
  m.finish();
  return b;
}

// An event name or a list of them (full names: "main.line_stretch").
std::vector<std::string> read_events(MapReader& m, const std::string& key) {
  std::vector<std::string> out;
  const auto n = m.optional_node(key);
  if (!n) return out;
  auto one = [&](const YAML::Node& e) {
    if (!e.IsScalar() || e.Scalar().empty()) m.error_at(e, key, "expected an event name (component.event)");
    else if (std::find(out.begin(), out.end(), e.Scalar()) != out.end())
      m.error_at(e, key, fmt::format("the event '{}' is listed twice", e.Scalar()));
    else out.push_back(e.Scalar());
  };
  if (n->IsSequence()) {
    for (const auto& e : *n) one(e);
    if (n->size() == 0) m.error_at(*n, key, "expected at least one event name");
  } else {
    one(*n);
  }
  return out;
}

std::shared_ptr<CanopySpec> read_canopy(MapReader c, Binder& binder, const std::set<std::string>& taken) {
  auto cs = std::make_shared<CanopySpec>(read_component_name(c, taken));
  cs->D0_ft = c.number("nominal_diameter_ft", positive());
  cs->weight_lbf = c.number("weight_lbf", positive());
  cs->mass_slug = cs->weight_lbf / units::g0_ft_s2;
  cs->k_SQ = c.number_or("collapsed_drag_factor", 16.0, Range{1.0, 1e300, true, false});
  // issue 31: its fit parameters are the system's (k_RC, n_RC, ...: shared with every
  // canopy that binds them, one nominal each) or its own (NAME.k_RC, ...: a cluster's
  // second canopy with a fill distance of its own)
  const std::string params = c.string_or("parameters", "shared");
  if (params == "own") {
    const auto own = [&](Param role) { return ParamId(role, cs->name); };
    cs->fill_distance = own(Param::k_RC), cs->fill_exponent = own(Param::n_RC);
    cs->drag_area_scale = own(Param::CDS_RC_scale), cs->mass_scale = own(Param::m_RC_scale);
    cs->deploy_delay = own(Param::t_deploy);
    cs->overinflation = own(Param::Cx), cs->overinflation_ramp = own(Param::t_Cx);
    cs->own_parameters = true;
  } else if (params != "shared") {
    c.error("parameters", fmt::format("expected 'shared' (the system's k_RC, n_RC, ...) or 'own' ({0}.k_RC, "
                                      "{0}.n_RC, ...), found '{1}'", cs->name, params));
  }
  binder.bind(c, "fill_distance_ft", cs->fill_distance, c.number("fill_distance_ft", param_range(Param::k_RC)), cs->name);
  binder.bind(c, "fill_exponent", cs->fill_exponent, c.number("fill_exponent", param_range(Param::n_RC)), cs->name);
  // its drag-area scale, a test's unknown (parameter CDS_RC_scale, nominal 1)
  binder.bind(c, "drag_area_scale", cs->drag_area_scale,
              c.number_or("drag_area_scale", 1.0, param_range(Param::CDS_RC_scale)), cs->name);
  binder.bind(c, "mass_scale", cs->mass_scale, c.number_or("mass_scale", 1.0, param_range(Param::m_RC_scale)), cs->name);
  // docs P-13: overinflation (CPAS Cx and t_k), bound when given
  if (c.has("overinflation_factor")) {
    cs->overinflates = true;
    binder.bind(c, "overinflation_factor", cs->overinflation,
                c.number("overinflation_factor", param_range(Param::Cx)), cs->name);
    binder.bind(c, "overinflation_ramp_s", cs->overinflation_ramp,
                c.number("overinflation_ramp_s", param_range(Param::t_Cx)), cs->name);
  } else if (c.has("overinflation_ramp_s")) {
    c.error("overinflation_ramp_s", "a ramp-down time needs its overinflation_factor (give both, or neither)");
  }
  cs->coefficients = read_canopy_table(c.map("coefficients"));
  // docs P-14: reefed stages, each bound to its own parameters (reef1_*, reef2_*)
  if (const auto reef = c.optional_node("reefing")) {
    if (!reef->IsSequence() || reef->size() == 0 || reef->size() > 2) {
      c.error_at(*reef, "reefing",
                 "expected a list of one or two reefed stages, each {drag_area_ratio, disreef_s, fill_distance_ft}");
    } else {
      const std::string owner = cs->own_parameters ? cs->name : "";
      const ParamId ratio[2] = {{Param::reef1_ratio, owner}, {Param::reef2_ratio, owner}};
      const ParamId disreef[2] = {{Param::t_disreef1, owner}, {Param::t_disreef2, owner}};
      const ParamId distance[2] = {{Param::k_reef1, owner}, {Param::k_reef2, owner}};
      const double n_default = cs->fill_exponent.role == Param::n_RC && c.has("fill_exponent")
                                   ? c.number("fill_exponent", param_range(Param::n_RC))
                                   : 2.0;
      double previous_ratio = 0.0;
      for (std::size_t i = 0; i < reef->size(); ++i) {
        MapReader e((*reef)[i], c.key_path("reefing") + "[" + std::to_string(i) + "]", c.file(), c.errors());
        ReefStage st{ratio[i], disreef[i], distance[i], 2.0};
        const double r = e.number("drag_area_ratio", param_range(st.ratio));
        if (e.has("drag_area_ratio") && std::isfinite(r) && r <= previous_ratio)
          e.error("drag_area_ratio", fmt::format("{:g} is not above the stage before it ({:g}): each stage opens further",
                                                 r, previous_ratio));
        if (e.has("drag_area_ratio") && r >= 1.0)
          e.error("drag_area_ratio", "a reefed stage's drag area is below the full canopy's (ratio < 1)");
        previous_ratio = r;
        binder.bind(e, "drag_area_ratio", st.ratio, r, cs->name);
        binder.bind(e, "disreef_s", st.disreef, e.number("disreef_s", param_range(st.disreef)), cs->name);
        binder.bind(e, "fill_distance_ft", st.fill_distance, e.number("fill_distance_ft", param_range(st.fill_distance)),
                    cs->name);
        st.exponent = e.number_or("fill_exponent", n_default, param_range(Param::n_RC));
        e.finish();
        cs->reefing.push_back(st);
      }
    }
  }
  // docs P-10: the twist of its lines (default), or a yaw-free point mass as before
  const std::string twist = c.string_or("line_twist", "lines");
  if (twist == "free") cs->line_twist = false;
  else if (twist != "lines") c.error("line_twist", fmt::format("expected 'lines' or 'free', found '{}'", twist));
  cs->skirt_radius_ft = c.number_or("skirt_radius_ft", cs->D0_ft / 3.14159265358979323846, positive());
  // docs P-6: the harness damper of the body its lines carry (as the seat's man's c_H)
  if (c.has("harness_damping_ftlbf_s")) {
    cs->harness_damper = true;
    cs->harness_damping = cs->own_parameters ? ParamId(Param::c_H, cs->name) : ParamId(Param::c_H);
    binder.bind(c, "harness_damping_ftlbf_s", cs->harness_damping,
                c.number("harness_damping_ftlbf_s", param_range(Param::c_H)), cs->name);
  }
  cs->fill_law = read_fill_law(c);
  // docs R-1: how it leaves its pack when a case starts at release
  if (auto d = c.optional_map("deployment")) {
    CanopyDeployment dep;
    const std::string method = d->string("method");
    if (method == "pilot_chute") {
      dep.method = CanopyDeployment::Method::pilot_chute;
      binder.bind(*d, "delay_s", cs->deploy_delay, d->number("delay_s", param_range(Param::t_deploy)), cs->name);
      dep.launch_speed_ft_s = d->number_or("launch_speed_ft_s", 0.0, between(0, 500));
      dep.pilot_drag_area_ft2 = d->number("pilot_drag_area_ft2", positive());
      // docs R-2: opened by another component's event (a main after its drogue), the
      // delay counted from it
      dep.on = read_events(*d, "on");
    } else if (method == "static_line") {
      dep.method = CanopyDeployment::Method::static_line;
      dep.static_line_length_ft = d->number("static_line_length_ft", positive());
      if (d->has("on"))
        d->error("on", "a static line deploys the canopy from the aircraft at release; 'on' (an event that opens "
                       "the pack) is a pilot chute's");
    } else if (d->has("method")) {
      d->error("method", fmt::format("expected 'pilot_chute' or 'static_line', found '{}'", method));
    }
    dep.strip_force_lbf = d->number_or("strip_force_lbf", 0.0, non_negative());
    check_friction_force(*d, "strip_force_lbf", dep.strip_force_lbf, cs->weight_lbf / units::g0_ft_s2,
                         "the canopy '" + cs->name + "'");
    d->finish();
    cs->deployment = dep;
  }
  c.finish();
  return cs;
}

std::shared_ptr<LineSpec> read_line(MapReader l, Binder& binder, const std::set<std::string>& taken) {
  auto ls = std::make_shared<LineSpec>(read_component_name(l, taken));
  ls->from = l.string("from");
  ls->to = l.string("to");
  // an end is BODY, BODY.POINT (or SEAT.BODY.POINT): no empty name or part (issue 33: an
  // empty `from: ""` passed check and made a line that pulled nothing)
  for (const char* key : {"from", "to"}) {
    const std::string& end = key[0] == 'f' ? ls->from : ls->to;
    bool empty_part = end.empty() || end.front() == '.' || end.back() == '.' || end.find("..") != std::string::npos;
    if (l.has(key) && empty_part)
      l.error(key, fmt::format("'{}': a line's end is BODY or BODY.POINT (a body's name, then a point of it), with no "
                               "empty name",
                               end));
  }
  // a line between two points of one body pulls the body on itself: no force, a model error
  auto body_of = [](const std::string& end) { return end.substr(0, end.find('.')); };
  if (!ls->from.empty() && !ls->to.empty() && body_of(ls->from) == body_of(ls->to))
    l.error("to", fmt::format("'{}' is on '{}', the body its other end '{}' is on: a line runs between two bodies",
                              ls->to, body_of(ls->to), ls->from));
  // ends changed by events (sim/components/line.hpp): in the run from one of enters_on,
  // later ends each from one of its `on` events, cut at one of cut_on
  ls->enters_on = read_events(l, "enters_on");
  if (const auto later = l.optional_node("later_ends")) {
    if (!later->IsSequence() || later->size() == 0) {
      l.error_at(*later, "later_ends", "expected a list of {on, from, to}");
    } else {
      for (std::size_t i = 0; i < later->size(); ++i) {
        MapReader e((*later)[i], l.key_path("later_ends") + "." + std::to_string(i), l.file(), l.errors());
        LineSpec::Ends ends;
        ends.on = read_events(e, "on");
        if (ends.on.empty()) e.error("on", "missing required key 'on' (the event that moves the line's ends)");
        ends.from = e.string_or("from", "");
        ends.to = e.string_or("to", "");
        if (ends.from.empty() != ends.to.empty())
          e.error(ends.from.empty() ? "from" : "to", "give both ends, or neither (the line's other end loose)");
        e.finish();
        ls->later_ends.push_back(ends);
      }
    }
  }
  ls->cut_on = read_events(l, "cut_on");
  ls->free_length_ft = l.number("length_ft", positive());
  ls->stiffness_param = binder.param_key(l, "stiffness_param");
  const Range r = ls->stiffness_param ? param_range(*ls->stiffness_param) : positive();
  ls->stiffness_lbf_ft = l.number("stiffness_lbf_ft", r);
  if (ls->stiffness_param) binder.bind(l, "stiffness_lbf_ft", *ls->stiffness_param, ls->stiffness_lbf_ft, ls->name);
  // docs P-1: hysteresis eta (0: the printed linear spring), optionally a fit parameter
  ls->hysteresis_param = binder.param_key(l, "hysteresis_param");
  // a textile line's default (docs P-1, P-9): nylon loads and unloads along two curves
  ls->hysteresis = l.number_or("hysteresis", default_line_hysteresis,
                               ls->hysteresis_param ? param_range(*ls->hysteresis_param) : between(0, 0.95));
  if (ls->hysteresis_param) binder.bind(l, "hysteresis", *ls->hysteresis_param, ls->hysteresis, ls->name);
  ls->hysteresis_velocity_ft_s = l.number_or("hysteresis_velocity_ft_s", 1.0, positive());
  l.finish();
  return ls;
}

std::string resolve(const std::string& base_file, const std::string& rel);
bool has_key(const YAML::Node& n, const char* key);

// An ejection seat: a seat system file (the whole escape sequence) installed at its
// own place in the case's carrier.
std::shared_ptr<EjectionSeatSpec> read_ejection_seat(MapReader m, Binder& binder, const std::set<std::string>& taken) {
  auto es = std::make_shared<EjectionSeatSpec>(read_component_name(m, taken));
  const std::string rel = m.string("system");
  std::optional<Vec3> r_AC;
  if (m.has("r_AC_ft")) r_AC = m.vec3("r_AC_ft");
  // a sequenced ejection: this seat's handle pull after the run's start
  const double delay_s = m.number_or("handle_pull_delay_s", 0.0, between(0, 1e4));
  // issue 31: its parameters the system's (shared with every seat that binds them, one
  // nominal each) or its own (NAME.k_RC, NAME.T_C_scale, ...: two seats that differ)
  const std::string params = m.string_or("parameters", "shared");
  if (params == "own") es->own_parameters = true;
  else if (params != "shared")
    m.error("parameters", fmt::format("expected 'shared' (the system's k_RC, T_C_scale, ...) or 'own' ({0}.k_RC, "
                                      "{0}.T_C_scale, ...), found '{1}'", es->name, params));
  m.finish();
  if (rel.empty()) return es;
  const std::string path = resolve(m.file(), rel);
  const std::size_t errors_before = m.errors().size();
  auto node = load_yaml_file(path, m.errors());
  if (!node) {
    if (m.errors().size() == errors_before) m.error("system", fmt::format("cannot load seat system file '{}'", path));
    return es;
  }
  if (has_key(*node, "components")) {
    m.error("system", fmt::format("'{}' is a system of components; an ejection seat names a seat system file", path));
    return es;
  }
  read_system(MapReader(*node, "", path, m.errors()), es->system);
  es->system.t_handle_pull_s = delay_s;
  if (r_AC) {  // this seat's cockpit: APCS, aircraft C.G. to catapult base (sec. III.A)
    es->system.r_AC_ft = *r_AC;
    es->system.r_CA_ft = -es->system.D_CA * *r_AC;
  }
  // it binds the parameters its components read (a seat without a WORD: not the WORD's,
  // docs P-8), at its seat system's nominal values
  std::vector<std::unique_ptr<Component>> parts;
  es->make_into(parts, es->system.nominal, Environment{});
  for (const auto& c : parts)
    for (const ParamId& p : c->parameters()) binder.bind(m, "system", p, es->system.nominal[p.role], es->name);
  return es;
}

// docs R-2: a switch that fires when its body descends through its setting
std::shared_ptr<AltitudeSwitchSpec> read_altitude_switch(MapReader m, const std::set<std::string>& taken) {
  auto a = std::make_shared<AltitudeSwitchSpec>(read_component_name(m, taken));
  a->body = m.string("body");
  const bool height = m.has("height_above_terrain_ft"), altitude = m.has("altitude_ft");
  if (height == altitude) {
    if (height) {  // (both read, so that only the conflict is reported)
      (void)m.number("height_above_terrain_ft", between(0, 300000));
      (void)m.number("altitude_ft", between(-16000, 300000));
    }
    m.error(height ? "altitude_ft" : "height_above_terrain_ft",
            height ? "give height_above_terrain_ft or altitude_ft, not both"
                   : "missing required key 'height_above_terrain_ft' (or 'altitude_ft', above sea level)");
  } else if (height) {
    a->setting_ft = m.number("height_above_terrain_ft", between(0, 300000));
  } else {
    a->above_terrain = false;
    a->setting_ft = m.number("altitude_ft", between(-16000, 300000));
  }
  m.finish();
  return a;
}

void read_components(MapReader root, AssemblySpec& spec) {
  expect_schema(root, system_schema);
  spec.name = root.string("name");
  root.string_or("notes", "");
  // a parameter no component binds has no effect: 1.0, or its range's lower end when
  // 1.0 is outside it (eta_RC)
  for (const auto& info : all_params()) spec.nominal[info.id] = info.contains(1.0) ? 1.0 : info.lo;
  Binder binder{spec, {}, {}};
  const YAML::Node list = root.node("components");
  std::set<std::string> taken;
  // bodies first, then canopies, then lines: each pass reads what the one before made
  std::vector<std::shared_ptr<const ComponentSpec>> seats, bodies, canopies, lines, switches;
  std::map<std::string, std::pair<YAML::Node, std::string>> block_of;  // name -> its block, its key path
  if (list.IsDefined() && (!list.IsSequence() || list.size() == 0)) {
    root.error_at(list, "components", "expected a list of components, each {ejection_seat|rigid_body|canopy|line: {...}}");
  } else if (list.IsDefined()) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string where = fmt::format("components[{}]", i);
      if (!item.IsMap() || item.size() != 1) {
        root.errors().add(root.file(), item.Mark(), where,
                          "expected one key: ejection_seat, rigid_body, canopy, line or altitude_switch");
        continue;
      }
      const std::string kind = item.begin()->first.as<std::string>();
      MapReader block(item.begin()->second, where + "." + kind, root.file(), root.errors());
      std::shared_ptr<const ComponentSpec> c;
      if (kind == "ejection_seat") seats.push_back(c = read_ejection_seat(block, binder, taken));
      else if (kind == "rigid_body") bodies.push_back(c = read_rigid_body(block, binder, taken));
      else if (kind == "canopy") canopies.push_back(c = read_canopy(block, binder, taken));
      else if (kind == "line") lines.push_back(c = read_line(block, binder, taken));
      else if (kind == "altitude_switch") switches.push_back(c = read_altitude_switch(block, taken));
      else {
        root.errors().add(root.file(), item.begin()->first.Mark(), where,
                          fmt::format("unknown component kind '{}' (known: ejection_seat, rigid_body, canopy, line, "
                                      "altitude_switch)",
                                      kind));
        continue;
      }
      taken.insert(c->name);
      block_of.emplace(c->name, std::make_pair(item.begin()->second, where + "." + kind));
    }
  }
  root.finish();
  binder.check_owners(taken, root.errors());
  spec.seats = !seats.empty();
  // a canopy hangs from its lines: one that no line names cannot be released or deployed
  for (const auto& c : canopies) {
    bool named = false;
    for (const auto& l : lines) {
      const auto* ls = static_cast<const LineSpec*>(l.get());
      named |= ls->to == c->name || ls->from == c->name;
    }
    if (!named) {
      const auto it = block_of.find(c->name);
      if (it != block_of.end())
        root.errors().add(root.file(), it->second.first.Mark(), it->second.second,
                          fmt::format("canopy '{}': no line runs to it (a line's from: or to: names it)", c->name));
    }
  }
  // docs P-10: each canopy on two or more lines from one rigid body twists them, a force
  // element after the lines (it reads their tensions in the same pass)
  std::vector<std::shared_ptr<const ComponentSpec>> twists;
  std::set<std::string> rigid;
  for (const auto& b : bodies) rigid.insert(b->name);
  // whether all of a canopy's lines run to one rigid body, two or more (that body carries
  // it); and how many lines are tied to it, whatever their other ends, and to how many
  // rigid bodies
  struct Carriage {
    bool one_body = false;
    int lines = 0, rigid_bodies = 0;
  };
  const auto carriage = [&](const CanopySpec& cs) {
    std::map<std::string, int> per_body;
    Carriage k;
    for (const auto& l : lines) {
      const auto* ls = static_cast<const LineSpec*>(l.get());
      const std::string other = ls->to == cs.name ? ls->from : ls->from == cs.name ? ls->to : std::string();
      if (other.empty()) continue;
      ++k.lines;
      const std::string body = other.substr(0, other.find('.'));
      if (rigid.count(body)) ++per_body[body];
    }
    k.rigid_bodies = static_cast<int>(per_body.size());
    k.one_body = per_body.size() == 1 && per_body.begin()->second >= 2 && per_body.begin()->second == k.lines;
    return k;
  };
  for (const auto& c : canopies) {
    const auto* cs = static_cast<const CanopySpec*>(c.get());
    if (!cs->line_twist || !carriage(*cs).one_body || taken.count(cs->name + "_twist")) continue;
    auto t = std::make_shared<TwistSpec>(cs->name + "_twist");
    t->canopy = cs->name;
    t->skirt_radius_ft = cs->skirt_radius_ft;
    twists.push_back(t);
  }
  // docs P-6: a harness damper on the body of each canopy that asks for one, after the
  // lines and their twist (it reads their tensions in the same pass); its lines must all
  // run to one rigid body, two or more, as the twist's
  std::vector<std::shared_ptr<const ComponentSpec>> harnesses;
  for (const auto& c : canopies) {
    const auto* cs = static_cast<const CanopySpec*>(c.get());
    if (!cs->harness_damper) continue;
    const Carriage k = carriage(*cs);
    const bool one_body = k.one_body;
    const std::string name = cs->name + "_harness";
    if (one_body && !taken.count(name)) {
      auto h = std::make_shared<HarnessDamperSpec>(name);
      h->canopy = cs->name;
      h->damping = cs->harness_damping;
      harnesses.push_back(h);
    } else if (const auto it = block_of.find(cs->name); it != block_of.end()) {
      const YAML::Node key = it->second.first["harness_damping_ftlbf_s"];
      root.errors().add(root.file(), key.Mark(), it->second.second + ".harness_damping_ftlbf_s",
                        one_body ? fmt::format("canopy '{}': a component is already named '{}'", cs->name, name)
                                 : fmt::format("canopy '{}': a harness damper needs two or more lines, all from one "
                                               "rigid body to this canopy ({} of its lines, {} rigid bodies)",
                                               cs->name, k.lines, k.rigid_bodies));
    }
  }
  for (auto* group : {&seats, &bodies, &canopies, &lines, &twists, &harnesses, &switches})
    spec.components.insert(spec.components.end(), group->begin(), group->end());
  if (!root.errors().empty()) return;
  // connect once now, so a line to a body or point that does not exist is an error of
  // the file, not of a run
  try {
    const Assembly probe(spec, spec.nominal, Environment{});
  } catch (const ConnectionError& e) {
    // at the key that names the missing body or point (the line's `from:` or `to:`)
    // (a key path: "later_ends.1.from", "cut_on")
    const auto it = block_of.find(e.component);
    // (yaml-cpp nodes are references: reset() moves one, `=` would write into the file's tree)
    YAML::Node at;
    if (it != block_of.end()) at.reset(it->second.first);
    for (std::size_t b = 0, d = 0; at.IsDefined() && b <= e.key.size(); b = d + 1) {
      d = std::min(e.key.find('.', b), e.key.size());
      const std::string part = e.key.substr(b, d - b);
      const YAML::Node here = at;
      if (here.IsMap() && here[part]) at.reset(here[part]);
      else if (here.IsSequence() && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(part) < here.size())
        at.reset(here[std::stoul(part)]);
      else at.reset(YAML::Node(YAML::NodeType::Undefined));
    }
    if (at.IsDefined())
      root.error_at(at, it->second.second + "." + e.key, e.what());
    else
      root.error_at(list, "components", e.what());
  } catch (const std::invalid_argument& e) {
    root.error_at(list, "components", e.what());
  }
}

std::string resolve(const std::string& base_file, const std::string& rel) {
  namespace fs = std::filesystem;
  const fs::path p(rel);
  if (p.is_absolute()) return p.string();
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

// Exactly one of speed_keas / speed_ktas; returns the true airspeed (ft/s). KEAS
// converts with the US 1976 density at the altitude: V_T = V_E sqrt(rho_0 / rho).
double read_true_airspeed_ft_s(MapReader& m, double altitude_ft) {
  const bool keas = m.has("speed_keas"), ktas = m.has("speed_ktas");
  if (keas == ktas) {
    m.errors().add(m.file(), m.mark(), m.path(),
                   "expected exactly one of 'speed_keas', 'speed_ktas' (in SI: 'speed_eas_m_s', 'speed_tas_m_s')");
    m.optional_node("speed_keas");
    m.optional_node("speed_ktas");
    return 0.0;
  }
  if (ktas) return m.number("speed_ktas", Range{0, 2000, true, false}) * units::ft_per_s_per_kt;
  const double ve = m.number("speed_keas", Range{0, 2000, true, false});
  const double rho0 = atmosphere(AtmosphereModel::us1976, 0.0).density_slug_ft3;
  double rho = rho0;
  try {
    rho = atmosphere(AtmosphereModel::us1976, altitude_ft).density_slug_ft3;
  } catch (const std::domain_error&) {
    // the altitude range error is reported by the altitude key itself
  }
  return ve * std::sqrt(rho0 / rho) * units::ft_per_s_per_kt;
}

Carrier read_carrier(MapReader c, ErrorList& errors, const std::string& file) {
  const bool has_stand = c.has("stand"), has_sled = c.has("sled"), has_aircraft = c.has("aircraft");
  const int count = int(has_stand) + int(has_sled) + int(has_aircraft);
  if (count != 1) {
    errors.add(file, c.mark(), c.path(), "expected exactly one of 'stand', 'sled', 'aircraft'");
    c.finish();
    return Carrier::make_stand({0.0, 0.0});
  }
  Carrier out;
  if (has_stand) {
    MapReader m = c.map("stand");
    StandSetup st{m.number("elevation_ft", between(-1500, 100000)), m.number_or("pitch_deg", 0.0, between(-90, 90)) * deg};
    m.finish();
    out = Carrier::make_stand(st);
  } else if (has_sled) {
    MapReader m = c.map("sled");
    SledSetup st;
    st.speed_ft_s = read_schedule(m, "speed_kt", units::ft_per_s_per_kt, between(0, 2000));
    st.elevation_ft = m.number("elevation_ft", between(-1500, 100000));
    st.pitch_rad = m.number_or("pitch_deg", 0.0, between(-90, 90)) * deg;
    m.finish();
    out = Carrier::make_sled(std::move(st));
  } else {
    MapReader m = c.map("aircraft");
    AircraftSetup a;
    a.altitude_ft = m.number("altitude_ft", between(-1000, 100000));
    a.true_airspeed_ft_s = read_true_airspeed_ft_s(m, a.altitude_ft);
    a.flight_path_rad = m.number_or("flight_path_deg", 0.0, between(-90, 90)) * deg;
    a.heading_rad = m.number_or("heading_deg", 0.0, between(-360, 360)) * deg;
    a.bank_rad = m.number_or("bank_deg", 0.0, between(-180, 180)) * deg;
    a.alpha_rad = read_schedule(m, "angle_of_attack_deg", deg, between(-90, 90), 0.0);
    a.roll_rate_rad_s = read_schedule(m, "roll_rate_deg_s", deg, between(-720, 720), 0.0);
    if (auto lf = m.optional_map("load_factor")) {
      a.n_x = read_schedule(*lf, "n_x", 1.0, between(-20, 20), 0.0);
      a.n_y = read_schedule(*lf, "n_y", 1.0, between(-20, 20), 1.0);
      a.n_z = read_schedule(*lf, "n_z", 1.0, between(-20, 20), 0.0);
      lf->finish();
    } else {
      // steady 1 g flight along the flight path: n_x = sin(gamma), n_y = cos(gamma)
      a.n_x = Schedule::constant(std::sin(a.flight_path_rad), "n_x");
      a.n_y = Schedule::constant(std::cos(a.flight_path_rad), "n_y");
      a.n_z = Schedule::constant(0.0, "n_z");
    }
    m.finish();
    out = Carrier::make_aircraft(std::move(a));
  }
  c.finish();
  return out;
}

bool has_key(const YAML::Node& n, const char* key) {
  if (!n.IsMap()) return false;
  for (const auto& kv : n)
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return true;
  return false;
}

// A case's `crew: {weight_lbf: W}` (issue 32: the occupant's weight as a sweep axis and
// a Monte Carlo dispersion): the seat system file's crewman weighs W with his gear, his
// C.G. where the file puts it (man_alone.cg_ccs_ft) and his inertia about it scaled with
// his weight (the same shape); the seat alone is the file's. The seat/man's weight is
// W_SA + W, its C.G. and inertia move by what the composition of the seat alone and the
// man gives between the file's man and this one (so W = the file's weight changes no
// number), and the loader then derives every point of the seat from them as from the
// file. Edits the system file's YAML before it is read; the keys must be the imperial
// ones (an SI twin is refused at the case's key).
void apply_crew_weight(YAML::Node sys, double W, MapReader& crew, const std::string& system_file) {
  auto at = [&](const YAML::Node& parent, const char* key) {
    YAML::Node n = parent.IsMap() ? parent[key] : YAML::Node(YAML::NodeType::Undefined);
    if (!n.IsDefined() || n.IsNull())
      crew.error("weight_lbf", fmt::format("the system file {} gives no {} in the imperial key (an SI twin, or none): "
                                           "a crew weight recomposes the seat/man from it",
                                           system_file, key));
    return n;
  };
  YAML::Node seat_man = sys["seat_man"], man = sys["man_alone"], alone = sys["seat_alone"], inst = sys["installation"];
  YAML::Node sm_w = at(seat_man, "weight_lbf"), sm_i = at(seat_man, "inertia_slug_ft2"), r_cs = at(inst, "r_CS_ft"),
             angles = at(inst, "smcs_angles_deg"), m_w = at(man, "weight_lbf"), m_i = at(man, "inertia_slug_ft2"),
             m_cg = at(man, "cg_ccs_ft"), a_w = at(alone, "weight_lbf"), a_cg = at(alone, "cg_ccs_ft");
  if (!crew.errors().empty()) return;
  try {
    auto vec = [](const YAML::Node& n) { return Vec3(n[0].as<double>(), n[1].as<double>(), n[2].as<double>()); };
    auto tensor = [](const YAML::Node& n) {
      return inertia_tensor({n["Ixx"].as<double>(), n["Iyy"].as<double>(), n["Izz"].as<double>(), n["Ixy"].as<double>(),
                             n["Ixz"].as<double>(), n["Iyz"].as<double>()});
    };
    const Mat3 D_SC = modified_euler_dcm(angles["psi"].as<double>() * deg, angles["theta"].as<double>() * deg,
                                         angles["phi"].as<double>() * deg);
    const double W_S = sm_w.as<double>(), W_M = m_w.as<double>(), W_SA = a_w.as<double>();
    const Vec3 r_CS = vec(r_cs), r_CM = vec(m_cg), r_CSA = vec(a_cg);
    const Mat3 J_S = tensor(sm_i), J_M = tensor(m_i);
    if (!(W_M > 0.0)) return;  // the reader refuses it, at its own key
    // the C.G. of the seat alone and a man of weight w (CCS), and the parts' inertia
    // about a point (SMCS; the parallel-axis theorem, J + m (|d|^2 E - d d^T))
    auto cg_of = [&](double w) { return Vec3((W_SA * r_CSA + w * r_CM) / (W_SA + w)); };
    auto parts_about = [&](double w, const Vec3& o) {
      auto shifted = [&](double weight, const Vec3& r) {
        const Vec3 d = D_SC * (r - o);
        return Mat3((weight / units::g0_ft_s2) * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
      };
      return Mat3(shifted(W_SA, r_CSA) + (w / W_M) * J_M + shifted(w, r_CM));
    };
    // the file's seat/man moved by what its parts give (its own C.G. and inertia kept
    // where the file's parts do not compose to them exactly)
    const Vec3 cg = r_CS + (cg_of(W) - cg_of(W_M));
    const Mat3 J = J_S + (parts_about(W, cg) - parts_about(W_M, r_CS));
    const Mat3 JM = (W / W_M) * J_M;
    auto write = [](YAML::Node n, const Mat3& T) {
      n["Ixx"] = T(0, 0), n["Iyy"] = T(1, 1), n["Izz"] = T(2, 2);
      n["Ixy"] = -T(0, 1), n["Ixz"] = -T(0, 2), n["Iyz"] = -T(1, 2);
    };
    sm_w = W_S + (W - W_M);
    m_w = W;
    for (int k = 0; k < 3; ++k) r_cs[k] = cg[k];
    write(sm_i, J);
    write(m_i, JM);
  } catch (const YAML::Exception&) {
    // a value of the wrong type: the system file's reader names it at its own key
  }
}

void read_case(MapReader root, Model& model, const std::string& file, ErrorList& errors,
               SystemFileCache* systems = nullptr) {
  std::optional<YAML::Node> end_event_node;
  expect_schema(root, case_schema);
  model.settings.name = root.string("name");
  root.string_or("notes", "");
  const std::string sys_rel = root.string("system");
  if (root.has("system") && sys_rel.empty()) root.error("system", "is empty: name the system file (icarus-system/1)");
  if (root.has("start") == root.has("carrier")) {
    errors.add(file, root.mark(), "carrier",
               "expected exactly one of 'carrier' (a run from handle pull) or 'start' (a later stage)");
    root.optional_node("start");
    root.optional_node("carrier");
  } else if (root.has("carrier")) {
    model.carrier = read_carrier(root.map("carrier"), errors, file);
  } else {
    MapReader st = root.map("start");
    const std::string stage = st.string("stage");
    if (stage == "man_chute") model.settings.start = StartStage::man_chute;
    else if (stage == "seat_drogue") model.settings.start = StartStage::seat_drogue;
    else if (stage == "line_stretch") model.settings.start = StartStage::line_stretch;
    else if (stage == "release") model.settings.start = StartStage::release;
    else st.error("stage", fmt::format("expected 'man_chute', 'seat_drogue', 'line_stretch' or 'release', found '{}'", stage));
    DropStart& d = model.settings.drop;
    d.altitude_ft = st.number("altitude_ft", between(-1000, 100000));
    d.true_airspeed_ft_s = read_true_airspeed_ft_s(st, d.altitude_ft);
    d.flight_path_rad = st.number_or("flight_path_deg", 0.0, between(-90, 90)) * deg;
    d.heading_rad = st.number_or("heading_deg", 0.0, between(-360, 360)) * deg;
    st.finish();
    model.carrier = Carrier::make_stand({0.0, 0.0});  // no carrier: nothing is installed
  }
  std::optional<double> crew_weight_lbf;  // apply_crew_weight, once the system file is read
  std::optional<MapReader> crew = root.optional_map("crew");
  if (crew) crew_weight_lbf = crew->number("weight_lbf", between(50, 500));
  if (auto w = root.optional_map("wind_ft_s")) {
    model.settings.wind_efcs_ft_s = Vec3(w->number_or("x", 0.0, between(-500, 500)), 0.0, w->number_or("z", 0.0, between(-500, 500)));
    w->finish();
  }
  model.settings.terrain_elevation_ft = root.number_or("terrain_elevation_ft", 0.0, between(-1500, 100000));
  // a drop or a release starts in the air: at or below the terrain it would start in the ground
  if (model.settings.start != StartStage::handle_pull && errors.empty() &&
      model.settings.drop.altitude_ft <= model.settings.terrain_elevation_ft)
    root.error("terrain_elevation_ft",
               fmt::format("{:g} ft is at or above the start's altitude_ft ({:g} ft): a drop starts above the terrain",
                           model.settings.terrain_elevation_ft, model.settings.drop.altitude_ft));
  if (root.has("carrier") && errors.empty()) {
    // a carrier's elevation or altitude is of its C.G. above sea level, not above the
    // terrain: a stand at 5 ft over terrain at 5,000 ft would fire the seat underground
    std::vector<double> s0(static_cast<std::size_t>(model.carrier.state_size()));
    model.carrier.initial_state(s0.data());
    const double y0 = model.carrier.kinematics(0.0, s0.data()).r_A.y();
    if (y0 <= model.settings.terrain_elevation_ft)
      root.error("terrain_elevation_ft",
                 fmt::format("{} ft is at or above the carrier's C.G. ({} ft): the carrier's elevation_ft / altitude_ft "
                             "is above sea level, not above the terrain",
                             model.settings.terrain_elevation_ft, y0));
  }
  {
    MapReader e = root.map("end");
    model.settings.end_time_s = e.number("time_s", Range{0, 1e5, true, false});
    if (auto ev = e.optional_node("event")) {
      end_event_node = *ev;  // checked against the model's events once its system is read
      model.settings.end_event = ev->IsScalar() ? ev->Scalar() : "?";
    }
    model.settings.end_delay_s = e.number_or("delay_s", 0.0, non_negative());
    if (e.has("delay_s") && !e.has("event")) e.error("delay_s", "delay_s needs an 'event' to count from");
    e.finish();
  }
  if (auto o = root.optional_map("output")) {
    model.settings.output_rate_hz = o->number_or("rate_hz", 1000.0, between(1, 100000));
    o->finish();
  }
  if (auto i = root.optional_map("integrator")) {
    model.settings.step.rtol = i->number_or("rtol", model.settings.step.rtol, Range{0, 1e-2, true, false});
    model.settings.step.atol = i->number_or("atol", model.settings.step.atol, Range{0, 1, true, false});
    model.settings.step.h_max = i->number_or("max_step_s", model.settings.step.h_max, Range{0, 1, true, false});
    // issue 33: the cost known before the work. A run needs at least end time / max_step_s
    // steps; over the integrator's guard (HybridOptions::max_steps) it would stop
    // only after minutes of work
    const double max_steps = static_cast<double>(HybridOptions{}.max_steps);
    if (model.settings.step.h_max > 0.0 && model.settings.end_time_s / model.settings.step.h_max > max_steps)
      i->error("max_step_s", fmt::format("{:g} s over the run's {:g} s is {:.3g} steps at least, more than the {:.0e} a "
                                         "run may take: raise max_step_s to at least {:.3g} s or shorten end.time_s",
                                         model.settings.step.h_max, model.settings.end_time_s,
                                         model.settings.end_time_s / model.settings.step.h_max, max_steps,
                                         model.settings.end_time_s / max_steps));
    i->finish();
  }
  {
    const std::string atm = root.string_or("atmosphere", "us1976");
    if (!parse_atmosphere_model(atm, model.settings.atmosphere))
      root.error("atmosphere", fmt::format("expected 'us1976' or 'tr3098_fit', found '{}'", atm));
  }
  root.finish();
  if (!sys_rel.empty()) {
    model.system_file = resolve(file, sys_rel);
    // a sweep's points read their system once (SystemFileCache; not with a crew weight,
    // which recomposes the seat/man in the file's tree)
    bool have_system = systems && !crew_weight_lbf && systems->find(model.system_file, model.system, model.assembly);
    if (!have_system) {
    auto sys_node = load_yaml_file(model.system_file, errors);
    if (sys_node && crew_weight_lbf) {
      if (has_key(*sys_node, "components"))
        crew->error("weight_lbf", fmt::format("'{}' is a system of components: a crew weight applies to a seat system "
                                              "file run alone (a system's seats name their own seat files)",
                                              model.system_file));
      else
        apply_crew_weight(*sys_node, *crew_weight_lbf, *crew, model.system_file);
    }
    if (crew) crew->finish();
    if (sys_node) {
      if (has_key(*sys_node, "components")) {
        auto spec = std::make_shared<AssemblySpec>();
        read_components(MapReader(*sys_node, "", model.system_file, errors), *spec);
        model.assembly = spec;
      } else {
        read_system(MapReader(*sys_node, "", model.system_file, errors), model.system);
      }
      have_system = true;
      if (systems && !crew_weight_lbf && errors.empty()) systems->store(model.system_file, model.system, model.assembly);
    }
    }
    if (have_system) {
      if (!errors.empty()) return;
      const bool components = model.assembly != nullptr;
      const bool seats = components && model.assembly->seats;
      const bool release_stage =
          model.settings.start == StartStage::line_stretch || model.settings.start == StartStage::release;
      if (components && !seats && !release_stage)
        errors.add(file, root.mark(), root.has("start") ? "start.stage" : "carrier",
                   fmt::format("the system '{}' is a system of components: a case starts it with 'start: {{stage: "
                               "line_stretch, ...}}' or 'start: {{stage: release, ...}}'", model.system_file));
      else if ((!components || seats) && release_stage)
        errors.add(file, root.mark(), "start.stage",
                   fmt::format("stage '{}' starts a system of components; '{}' is a seat system (use "
                               "man_chute or seat_drogue)", model.settings.start == StartStage::release ? "release" : "line_stretch", model.system_file));
      else if (seats && model.settings.start == StartStage::handle_pull &&
               std::any_of(model.assembly->components.begin(), model.assembly->components.end(), [](const auto& c) {
                 // (docs R-2: a canopy packed on a seat's body until an event, and its
                 // lines, ride with the seat from handle pull)
                 if (dynamic_cast<const EjectionSeatSpec*>(c.get()) || dynamic_cast<const LineSpec*>(c.get()) ||
                     dynamic_cast<const AltitudeSwitchSpec*>(c.get()))
                   return false;
                 const auto* cs = dynamic_cast<const CanopySpec*>(c.get());
                 return !(cs && cs->deployment && !cs->deployment->on.empty());
               }))
        errors.add(file, root.mark(), root.has("start") ? "start.stage" : "carrier",
                   fmt::format("the system '{}' has bodies beside its ejection seats: they are released at a "
                               "start's flight condition, so a case starts it with 'start: {{stage: man_chute, ...}}' "
                               "or 'seat_drogue' (from handle pull, a system holds ejection seats, and canopies "
                               "packed on them that open on an event, deployment.on, with their lines)",
                               model.system_file));
      else if (components && model.settings.start == StartStage::release)
        for (const auto& c : model.assembly->components)
          if (auto* cs = dynamic_cast<const CanopySpec*>(c.get()); cs && !cs->deployment)
            errors.add(file, root.mark(), "start.stage",
                       fmt::format("stage 'release' starts the canopies packed, and canopy '{}' of '{}' has no "
                                   "deployment: block (docs/configuration.md); add one, or start at line_stretch",
                                   cs->name, model.system_file));
      // docs R-2: a line_stretch start is the line stretch of a canopy that is not waiting
      // for another's event
      if (components && model.settings.start == StartStage::line_stretch) {
        bool any_canopy = false, one_at_stretch = false;
        for (const auto& c : model.assembly->components)
          if (auto* cs = dynamic_cast<const CanopySpec*>(c.get())) {
            any_canopy = true;
            one_at_stretch = one_at_stretch || !cs->deployment || cs->deployment->on.empty();
          }
        if (any_canopy && !one_at_stretch)
          errors.add(file, root.mark(), "start.stage",
                     fmt::format("stage 'line_stretch' starts a canopy at its line stretch, and every canopy of "
                                 "'{}' waits packed for an event (deployment.on); start at release, or take "
                                 "'on' off the canopy that is at line stretch when the run starts",
                                 model.system_file));
      }
      // issue 31: a drogue test starts a seat on its drogue
      if (model.settings.start == StartStage::seat_drogue) {
        bool drogueless = !components && !model.system.has_drogue;
        if (components)
          for (const auto& c : model.assembly->components)
            if (auto* es = dynamic_cast<const EjectionSeatSpec*>(c.get()); es && !es->system.has_drogue) drogueless = true;
        if (drogueless)
          errors.add(file, root.mark(), "start.stage",
                     fmt::format("stage 'seat_drogue' starts a seat on its drogue, and a seat of '{}' lists no "
                                 "drogue among its parts", model.system_file));
      }
      if (end_event_node) {
        const YAML::Node& ev = *end_event_node;
        const auto names = model_event_names(model);
        if (!ev.IsScalar() || std::find(names.begin(), names.end(), ev.Scalar()) == names.end()) {
          std::string list;
          for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
          errors.add(file, ev.Mark(), "end.event",
                     fmt::format("unknown event '{}' (known: {})", ev.IsScalar() ? ev.Scalar() : "?", list));
        }
      }
    } else {
      errors.add(file, root.mark(), "system", fmt::format("cannot load system file '{}'", model.system_file));
    }
  }
}

}  // namespace

SeatSystem load_system(const std::string& path) {
  return with_yaml_errors(path, [&] {
    ErrorList errors;
    SeatSystem s;
    auto node = load_yaml_file(path, errors);
    if (node) read_system(MapReader(*node, "", path, errors), s);
    if (!errors.empty()) throw ConfigException(std::move(errors));
    return s;
  });
}

Model load_case(const std::string& path) {
  return with_yaml_errors(path, [&] {
    ErrorList errors;
    Model m;
    m.case_file = path;
    auto node = load_yaml_file(path, errors);
    if (node) read_case(MapReader(*node, "", path, errors), m, path, errors);
    if (!errors.empty()) throw ConfigException(std::move(errors));
    return m;
  });
}

bool SystemFileCache::find(const std::string& path, SeatSystem& system,
                           std::shared_ptr<const AssemblySpec>& assembly) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = systems_.find(path);
  if (it == systems_.end()) return false;
  system = it->second.first;
  assembly = it->second.second;
  return true;
}

void SystemFileCache::store(const std::string& path, const SeatSystem& system,
                            const std::shared_ptr<const AssemblySpec>& assembly) {
  std::lock_guard<std::mutex> lock(mutex_);
  systems_.emplace(path, std::make_pair(system, assembly));
}

Model load_case_node(const YAML::Node& node, const std::string& path, SystemFileCache* systems) {
  return with_yaml_errors(path, [&] {
    ErrorList errors;
    Model m;
    m.case_file = path;
    read_case(MapReader(node, "", path, errors), m, path, errors, systems);
    if (!errors.empty()) throw ConfigException(std::move(errors));
    return m;
  });
}

namespace {
ErrorList check_file_unguarded(const std::string& path, std::string* what) {
  ErrorList errors;
  auto node = load_yaml_file(path, errors);
  if (!node) return errors;
  const std::string schema = scalar_at(*node, "schema");
  if (schema == system_schema) {
    if (what) *what = "system";
    if (has_key(*node, "components")) {
      AssemblySpec spec;
      read_components(MapReader(*node, "", path, errors), spec);
    } else {
      SeatSystem s;
      read_system(MapReader(*node, "", path, errors), s);
    }
  } else if (schema == case_schema) {
    if (what) *what = "case";
    Model m;
    read_case(MapReader(*node, "", path, errors), m, path, errors);
  } else {
    errors.add(path, node->Mark(), "schema",
               fmt::format("expected 'schema: {}' or 'schema: {}'", system_schema, case_schema));
  }
  return errors;
}

}  // namespace

ErrorList check_file(const std::string& path, std::string* what) {
  try {
    return check_file_unguarded(path, what);
  } catch (const YAML::Exception& e) {
    ErrorList errors;
    errors.add(path, e.mark, "(file)", e.msg);
    return errors;
  }
}

}  // namespace icarus::config
