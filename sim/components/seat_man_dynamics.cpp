#include "sim/components/seat_man_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "sim/components/drogue.hpp"
#include "sim/components/man_alone.hpp"
#include "sim/components/word.hpp"
#include "sim/core/units.hpp"
#include "sim/seat/points.hpp"
#include "sim/trajectory.hpp"

namespace icarus {

const std::vector<std::string>& known_event_names() {
  static const std::vector<std::string> names = {
      "catapult_ignition",   "catapult_unlock",     "sbr_ignition",        "catapult_separation",
      "slider_block_1_exit", "slider_block_2_exit", "slider_block_3_exit", "slider_block_4_exit",
      "slider_block_5_exit", "slider_block_6_exit", "rail_exit",           "dart_start",
      "sbr_burnout",         "dart_end",            "ground_impact",       "spreader_gun_fire",
      "full_inflation",      "drogue_projection",   "word_release",        "word_ignition",
      "drogue_line_stretch", "recovery_container_open", "recovery_line_stretch", "recovery_canopy_extracted",
      "seat_man_separation", "seat_alone_ground_impact", "drogue_full_inflation", "firing_lanyard_stretch", "canopy_stretch",
      "drogue_not_deployed"};
  return names;
}

StateLayout::StateLayout(int nc) {
  int next = nc;
  auto take = [&](int n) {
    const int at = next;
    next += n;
    return at;
  };
  seat = take(SeatManBodyDynamics::state_size);
  size = next;
}

std::vector<SeatSlice> SeatManDynamics::slices() const {
  return {{SeatManBodyDynamics::body_name, layout_.seat, SeatManBodyDynamics::state_size}};
}

const SeatChannelTable& SeatManDynamics::channel_table() {
  static const SeatChannelTable table = [] {
    SeatChannelTable t;
    SeatManBodyDynamics::declare_channels(t);
    return t;
  }();
  return table;
}

bool SeatManDynamics::man_free() const { return man_ && man_->free(); }
bool SeatManDynamics::word_burning() const { return word_ && word_->burning(); }
bool SeatManDynamics::drogue_out() const { return drogue_ && drogue_->out(); }

SeatManDynamics::SeatManDynamics(const Model& m, const ParameterSet& p)
    : model_(m), nc_(m.carrier.state_size()), layout_(nc_), body_(m, p, layout_.seat), own_carrier_(m.carrier) {
  // the seat/man's witnesses (its sequencer's is its component's, declared after them)
  SeatWitnessTable table;
  body_.declare_witnesses(table);
  table.finish();
  witnesses_ = table.witnesses();
}

void SeatManDynamics::evaluate(double t, const double* y, double* dy, Outputs* d) {
  ++evaluations;
  // the carrier's instant; its derivative too when its state is this dynamics' own
  if (!shared_carrier_) own_carrier_.evaluate(t, y, dy);
  const CarrierInstant& carrier = shared_carrier_ ? *shared_carrier_ : own_carrier_;
  std::fill(dy + nc_, dy + layout_.size, 0.0);  // inactive bodies stand still
  if (d) {
    *d = Outputs::inactive();
    d->kin = carrier.kinematics();
    d->carrier_speed = d->kin.V_A.norm();
  }
  Vec3 seat_F_E = Vec3::Zero(), seat_M = Vec3::Zero();
  if (body_.locked()) {  // riding the carrier: kinematic, no air needed
    body_.forces(t, carrier, y, dy, d, seat_F_E, seat_M, AirState{});
    return;
  }
  const bool deploying = drogue_out() || word_burning();
  if (!body_.active() && (!man_free() || !deploying)) return;
  // One atmosphere evaluation for the seat/man (man after separation) and the bodies
  // deployed from it, as the report does (rho_S, T_S in sec. III.D-G; docs G-3): its
  // drogue, WORD and recovery chute read it (principal_air).
  const double y_principal = body_.active() ? y[layout_.seat + 11] : man_state(y)[11];
  air_ = atmosphere(model_.settings.atmosphere, y_principal);
  const AirState& air = air_;
  // lines and canopies of other components on the seat/man (EFCS at its C.G.; SMCS): its
  // drogue's bridle, its WORD's lanyard at the head box, its canopy's strip-out
  if (outside_.seat_man) {
    seat_F_E += outside_.seat_man->force_E;
    seat_M += outside_.seat_man->moment_B;
  }
  if (body_.active()) body_.forces(t, carrier, y, dy, d, seat_F_E, seat_M, air);
}

// Guard functions of the state events, each the witness of the unit that declared it
// (sim/seat/witnesses.hpp); inactive guards are left untouched.

void SeatManDynamics::guards(double t, const double* y, double* gv) const {
  if (body_.moving())  // catapult separation, slider blocks, DART, ground
  {
    const CarrierKinematics kin = body_.guards_need_carrier() ? carrier_kinematics(t, y) : CarrierKinematics{};
    body_.guards(t, y, &kin, gv);
  }
}

bool SeatManDynamics::guard_active(int i) const {
  return body_.guard_active(i);  // catapult separation, slider blocks, DART, ground
}

}  // namespace icarus
