#pragma once
// Force elements acting on the seat/man (TR-3098 sec. III.C). Each returns the force
// and moment about the seat/man C.G. in SMCS; each can be evaluated and tested alone.
#include "sim/bodies/rigid_body.hpp"
#include "sim/carriers/carrier.hpp"
#include "sim/core/atmosphere.hpp"
#include "sim/model.hpp"

namespace icarus {

struct Wrench {
  Vec3 force = Vec3::Zero();   // lbf, SMCS
  Vec3 moment = Vec3::Zero();  // ft lbf, SMCS, about the seat/man C.G.
  Wrench& operator+=(const Wrench& o) {
    force += o.force;
    moment += o.moment;
    return *this;
  }
};

// Seat/man pose relative to the carrier, shared by the rail elements.
struct SeatPose {
  Mat3 A_SE;        // EFCS -> SMCS (from the quaternion)
  Mat3 D_CE;        // EFCS -> CCS = D_CA A_AE
  Mat3 D_SC;        // CCS -> SMCS, current = A_SE D_CE^T
  Vec3 r_CS;        // ft, CCS: catapult origin to seat/man C.G. (sec. III.C.4)
  Vec3 rail_end[2]; // ft, CCS: r_CRRE, r_CLRE
  Vec3 rail_dir;    // CCS unit vector along the rails toward the headbox (-z_S)
};
SeatPose seat_pose(const SeatSystem& sys, const CarrierKinematics& k, const double* seat_state);

// Rail travel: mean rise of the two rail ends along y_C since installation, ft.
double rail_travel_ft(const SeatSystem& sys, const SeatPose& pose);

// Catapult (sec. III.C.2): F_RC = -(0, 0, T_RC), M_C = r_SRCMA x F_RC + r_SLCMA x F_LC.
Wrench catapult_wrench(const SeatSystem& sys, double T_right_lbf, double T_left_lbf);

// Sustainer rocket (sec. III.C.3): F_R = T_RR u_RR + T_LR u_LR, moments about the C.G.
Wrench sbr_wrench(const SeatSystem& sys, double T_right_lbf, double T_left_lbf);

// Slider blocks (sec. III.C.4, eq. 16). engaged: bit i set while block i+1 holds its
// rail. block_force_C (optional, 6 entries) receives each block's force in CCS. c_SB:
// a dashpot along x_C and z_C beside each block's springs (docs P-2; 0 as printed).
Wrench slider_wrench(const SeatSystem& sys, const SeatPose& pose, const CarrierKinematics& k,
                     const double* seat_state, double k_x, double k_z, double mu_f, double c_SB,
                     unsigned engaged, Vec3* block_force_C = nullptr);

// Aerodynamics (sec. III.C.5) with the partial-exposure scaling while the seat is in
// the cockpit. exposure in [0, 1].
struct AeroState {
  double airspeed_ft_s = 0, alpha_rad = 0, beta_rad = 0, mach = 0, qbar_psf = 0;
  double exposure = 1.0;
};
// Any rigid body's static aerodynamics (sec. III.C.5, III.H, III.I). exposure scales
// area and length; the centre of pressure moves from r_first_exposure (f = 0) to the
// reference point (f = 1). Fully exposed bodies pass f = 1.
Wrench body_aero_wrench(const BodyAero& aero, const Vec3& r_first_exposure, const Mat3& A_BE,
                        const double* body_state, const Vec3& wind_efcs, const AirState& air,
                        double exposure, double force_scale, double moment_scale, AeroState* out = nullptr);
// Rate damping of a tumbling body (docs P-3, not in TR-3098, whose coefficients are
// static): M = -qbar S b (b / 2V) (C_lp p, C_mq q, C_nr r) with the body's reference
// area and length, body axes; zero when its coefficients are (the printed model).
Vec3 rate_damping_moment(const BodyAero& aero, const Mat3& A_BE, const double* body_state, const Vec3& wind_efcs,
                         double density_slug_ft3, double scale);
Wrench seat_aero_wrench(const SeatSystem& sys, const Mat3& A_SE, const double* seat_state,
                        const Vec3& wind_efcs, const AirState& air, double exposure,
                        double force_scale, double moment_scale, AeroState* out = nullptr);
// Exposure fraction (y_CRRE - y_CRREO)/(y_CSB3 - y_CRREO), clamped to [0, 1].
double exposure_fraction(const SeatSystem& sys, const SeatPose& pose);

// DART (sec. III.C.6): F_ADART/2 along each confluence-point-to-attach-point line.
Wrench dart_wrench(const SeatSystem& sys, const SeatPose& pose, double F_ADART_lbf);
// Mean length of the two DART lines, ft (the guard of dart_start and dart_end).
double dart_line_length_ft(const SeatSystem& sys, const SeatPose& pose);

}  // namespace icarus
