#pragma once
// What the seat/man body gives at an instant (a row's and a summary's values) and the
// loads it takes from outside the seat system: the seat/man's own types
// (sim/seat/seat_man_body.*), read by the ejection seat's dynamics and recorder
// (sim/components/seat_man_dynamics.*, seat_recorder.*).
#include "sim/carriers/carrier.hpp"
#include "sim/core/frames.hpp"
#include "sim/forces/seat_forces.hpp"

namespace icarus {

// Everything an output row or a summary needs at one instant.
struct Outputs {
  Vec3 r_S, v_E, V_S, w_S;
  // Angular acceleration (body axes, rad/s^2): filled by its recorder from the
  // derivative (zero for the seat while locked to the carrier).
  Vec3 w_dot_S;
  Vec3 accel_g;  // specific force at the seat/man C.G., body axes, g
  Mat3 A_SE;
  AeroState aero;
  double rail_travel = 0.0;
  Wrench catapult, sbr, slider, aero_w, dart, aps, total;
  CarrierKinematics kin;
  double carrier_speed = 0.0;
  // Every body channel NaN (written as an empty cell): the state of an absent body.
  static Outputs inactive();
};

// A load on one of the seat system's rigid bodies from outside it (a line or canopy of
// another component of an assembly tied to the seat/man or the man): the force in EFCS at
// the C.G. and the moment about the C.G. in the body's own axes (Body::add_force_at).
struct OutsideLoad {
  Vec3 force_E = Vec3::Zero();
  Vec3 moment_B = Vec3::Zero();
  Vec3 force_B = Vec3::Zero();  // force_E in body axes, each load turned on its own (Body::force_B)
};
// null: none (a seat system on its own). The seat/man takes one only when off its lock
// (locked, the carrier carries it).
struct OutsideLoads {
  const OutsideLoad* seat_man = nullptr;
};

}  // namespace icarus
