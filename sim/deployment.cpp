// Deployment bodies of TR-3098 sec. III.F: the WORD rocket and its lanyard. The drogue
// (sec. III.D-E) is a component of its own (sim/components/drogue.*), whose bridle pulls
// the WORD (bridle_on_word). The recovery chute's phases 1-5 are its own component's
// (sim/components/recovery_chute.*, physics in sim/seat/recovery_chute.cpp); the WORD
// lanyard's pull on it in phases 1-2 is computed here and handed to it
// (lanyard_on_chute).
#include <algorithm>
#include <cmath>
#include <optional>

#include "sim/core/units.hpp"
#include "sim/dynamics.hpp"
#include "sim/forces/elastic_line.hpp"
#include "sim/forces/parachute.hpp"
#include "sim/seat/points.hpp"

namespace icarus {

namespace {
constexpr double g_ft_s2 = units::g0_ft_s2;
using seat::body_point;
using seat::particle;
using seat::particle_rate;
using seat::Point;
}  // namespace

void SeatManDynamics::deployment(double t, const double* y, double* dy, Outputs* d, Vec3& seat_F_E, Vec3& seat_M,
                                 const AirState& air) {
  const bool seat = body_.moving();
  const double* s = y + layout_.seat;
  const Mat3 A_SE = seat ? dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9])) : Mat3::Identity();
  // a force F (EFCS) on the seat/man at body point rho (SMCS)
  auto on_seat = [&](const Vec3& F_E, const Vec3& rho) {
    seat_F_E += F_E;
    seat_M += rho.cross(A_SE * F_E);
  };

  // line forces on the WORD: the drogue's bridle once the WORD burns (its component's
  // forces pass, sec. III.E), then the lanyard
  Vec3 F_word = Vec3::Zero();
  if (bridle_on_word_ && word_.burning()) F_word += *bridle_on_word_;  // F_DCW = -F_WDC

  // --- WORD lanyard: to the head box while the container is shut (sec. III.F), to the
  // canopy during extraction and firing-lanyard extension (III.G phases 1-2) --------
  const auto& wd = sys_.word;
  if (word_.burning() && !word_.lanyard_cut()) {
    if (!sequencer_.container_open() && seat) {
      const LineState ls = word_.lanyard(body_point(s, A_SE, wd.r_SRCC), y);
      F_word += ls.force_on_B;                // F_SWRD
      on_seat(-ls.force_on_B, wd.r_SRCC);     // F_WRDS = -A_SE F_SWRD
      if (d) d->lanyard_tension_lbf = ls.tension_lbf;
    } else if (chute_on_lanyard()) {
      const LineState ls = word_.lanyard(particle(y + chute_at_), y);
      F_word += ls.force_on_B;              // F_RCW
      lanyard_on_chute_ = -ls.force_on_B;  // F_WRC = -F_RCW
      if (d) d->lanyard_tension_lbf = ls.tension_lbf;
    } else if (d) {
      d->lanyard_tension_lbf = 0.0;
    }
  }

  // --- WORD rocket (sec. III.F: sim/seat/word.cpp) ---------------------------------------
  if (word_.burning()) {
    word_.rocket_forces(t, y, dy, F_word, drogue_on_its_line(y), air, d);
  }
}

}  // namespace icarus
