// Force elements of sec. III.C, each alone.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/config/loader.hpp"
#include "sim/core/units.hpp"
#include "sim/forces/seat_forces.hpp"
#include "sim/seat/seat_man_body.hpp"
#include "sim/simulate.hpp"
#include "test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace forces_tests {

using namespace icarus;
using units::deg;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }
const SeatSystem& seat() {
  static const SeatSystem s = config::load_system(src("configs/systems/seu3a.yaml"));
  return s;
}
AircraftSetup turning(double V, double mu) { return test::level_flight(V, mu, 5 * deg, 5000.0); }
}  // namespace

TEST(Catapult, ForceAlongMinusZsAndMomentIsRCrossF) {
  const SeatSystem& s = seat();
  const Wrench w = catapult_wrench(s, 1000.0, 800.0);
  EXPECT_LT((w.force - Vec3(0, 0, -1800.0)).norm(), 1e-12);
  const Vec3 m = s.r_SRCMA.cross(Vec3(0, 0, -1000.0)) + s.r_SLCMA.cross(Vec3(0, 0, -800.0));
  EXPECT_LT((w.moment - m).norm(), 1e-9);
  // the bundled tubes sit 0.6 ft behind the C.G.: r_x < 0 and F_z < 0 give
  // M_y = r_z F_x - r_x F_z < 0, a nose-down pitching moment
  EXPECT_LT(w.moment.y(), 0.0);
}

TEST(SustainerRocket, ThrustAlongEq6UnitVectors) {
  const SeatSystem& s = seat();
  EXPECT_NEAR(s.u_RR.norm(), 1.0, 1e-12);
  const Wrench w = sbr_wrench(s, 2000.0, 2000.0);
  EXPECT_NEAR(w.force.norm(), 4000.0, 1e-9);  // parallel motors
  // the thrust line is atan(0.3 / 1.2) = 14.04 deg forward of the rails, through the
  // seat/man C.G. (docs P-9): it pushes up the spine (-z_S)
  EXPECT_LT(w.force.z(), -3850.0);
  EXPECT_NEAR(std::atan2(w.force.x(), -w.force.z()), std::atan2(0.3, 1.2), 1e-9);
}

TEST(SliderBlocks, SpringForceOpposesDisplacementAndActsAtTheContactPoint) {
  const SeatSystem& s = seat();
  const Carrier c = Carrier::make_stand({5.0, 0.0});
  const CarrierKinematics k = c.kinematics(0, nullptr);
  double st[13];
  locked_seat_state(s, k, st);
  SeatPose pose = seat_pose(s, k, st);
  Vec3 per_block[6];
  Wrench w = slider_wrench(s, pose, k, st, 2e5, 3e5, 0.0, 0.0, 0x3Fu, per_block);
  EXPECT_LT(w.force.norm(), 1e-6);  // installed aligned: no force
  // displace the seat 0.001 ft along x_C (forward): every engaged block pushes it back
  const Vec3 dx_E = (s.D_CA * k.A_AE).transpose() * Vec3(0.001, 0, 0);
  st[10] += dx_E.x(); st[11] += dx_E.y(); st[12] += dx_E.z();
  pose = seat_pose(s, k, st);
  w = slider_wrench(s, pose, k, st, 2e5, 3e5, 0.0, 0.0, 0x3Fu, per_block);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(per_block[i].x(), -2e5 * 0.001, 1e-6) << i;
    EXPECT_NEAR(per_block[i].z(), 0.0, 1e-6) << i;
  }
  const Vec3 F_C = pose.D_SC.transpose() * w.force;
  EXPECT_NEAR(F_C.x(), -6 * 200.0, 1e-5);
  // only two blocks engaged -> a third of the force
  w = slider_wrench(s, pose, k, st, 2e5, 3e5, 0.0, 0.0, 0x24u, per_block);
  EXPECT_NEAR((pose.D_SC.transpose() * w.force).x(), -400.0, 1e-5);
}

TEST(SliderBlocks, FrictionOpposesUpwardSlidingWithMuTimesNormal) {
  const SeatSystem& s = seat();
  const Carrier c = Carrier::make_stand({5.0, 0.0});
  const CarrierKinematics k = c.kinematics(0, nullptr);
  double st[13];
  locked_seat_state(s, k, st);
  const Vec3 dz_E = (s.D_CA * k.A_AE).transpose() * Vec3(0, 0, 0.002);  // lateral push: normal load
  st[10] += dz_E.x(); st[11] += dz_E.y(); st[12] += dz_E.z();
  // seat sliding up the rails at 10 ft/s: V_S = D_SC * (0, 10, 0)
  const SeatPose pose = seat_pose(s, k, st);
  const Vec3 V = pose.D_SC * Vec3(0, 10.0, 0);
  st[0] = V.x(); st[1] = V.y(); st[2] = V.z();
  Vec3 per_block[6];
  slider_wrench(s, pose, k, st, 2e5, 2e5, 0.1, 0.0, 0x3Fu, per_block);
  for (int i = 0; i < 6; ++i) {
    const double N = std::hypot(per_block[i].x(), per_block[i].z());
    EXPECT_NEAR(N, 400.0, 1e-3);
    EXPECT_NEAR(per_block[i].y(), -0.1 * N * std::tanh(10.0 / s.friction_velocity_ft_s), 1e-9);
  }
  // sliding down: friction reverses
  st[0] = -V.x(); st[1] = -V.y(); st[2] = -V.z();
  slider_wrench(s, pose, k, st, 2e5, 2e5, 0.1, 0.0, 0x3Fu, per_block);
  EXPECT_GT(per_block[0].y(), 39.0);
}

TEST(SliderBlocks, NoSlidingOfASeatRidingATurningAircraft) {
  // A seat moving with the airframe does not slide, however fast the aircraft turns:
  // the friction model's rotational terms cancel (w_A x r for block and seat point).
  const SeatSystem& s = seat();
  const Carrier c = Carrier::make_aircraft(turning(600.0, 80 * deg));
  std::vector<double> y(7);
  c.initial_state(y.data());
  const CarrierKinematics k = c.kinematics(0, y.data());
  ASSERT_GT(k.omega_A.norm(), 0.2);  // a hard turn
  double st[13];
  locked_seat_state(s, k, st);
  // a small lateral offset gives the blocks a normal load, at the same velocity
  const Vec3 dz_E = (s.D_CA * k.A_AE).transpose() * Vec3(0, 0, 0.001);
  st[10] += dz_E.x(); st[11] += dz_E.y(); st[12] += dz_E.z();
  const SeatPose pose = seat_pose(s, k, st);
  Vec3 per_block[6];
  slider_wrench(s, pose, k, st, 2e5, 2e5, 0.1, 0.0, 0x3Fu, per_block);
  for (int i = 0; i < 6; ++i) {
    const double N = std::hypot(per_block[i].x(), per_block[i].z());
    EXPECT_GT(N, 100.0);
    // offset 0.001 ft at w ~ 0.3 rad/s slides at ~3e-4 ft/s: |fr| < 1% of mu N
    EXPECT_LT(std::abs(per_block[i].y()), 0.01 * 0.1 * N) << i;
  }
}

TEST(Aero, ZeroExposureGivesNoLoadAndFullExposureMatchesQSC) {
  const SeatSystem& s = seat();
  double st[13] = {600.0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1000, 0};
  const AirState air = atmosphere(AtmosphereModel::us1976, 1000);
  const Mat3 A = Mat3::Identity();
  AeroState as;
  Wrench w = seat_aero_wrench(s, A, st, Vec3::Zero(), air, 0.0, 1.0, 1.0, &as);
  EXPECT_EQ(w.force.norm(), 0.0);
  EXPECT_NEAR(as.qbar_psf, 0.5 * air.density_slug_ft3 * 600 * 600, 1e-9);
  w = seat_aero_wrench(s, A, st, Vec3::Zero(), air, 1.0, 1.0, 1.0, &as);
  // alpha = beta = 0, Mach ~0.54: C_X = -(1 + 0.35 M^2) interpolated in Mach
  double x[3] = {0.0, 0.0, as.mach}, c[6];
  s.seat_man_aero.coefficients.eval(x, c);
  EXPECT_NEAR(w.force.x(), as.qbar_psf * s.seat_man_aero.area_ft2 * c[0], 1e-9);
  EXPECT_LT(w.force.x(), 0.0);  // drag opposes the motion
  // headwind of 100 ft/s along x_E adds to the airspeed
  w = seat_aero_wrench(s, A, st, Vec3(-100.0, 0, 0), air, 1.0, 1.0, 1.0, &as);
  EXPECT_NEAR(as.airspeed_ft_s, 700.0, 1e-12);
  // a scale factor scales the force
  const Wrench w2 = seat_aero_wrench(s, A, st, Vec3(-100.0, 0, 0), air, 1.0, 1.2, 1.0, &as);
  EXPECT_NEAR(w2.force.x(), 1.2 * w.force.x(), 1e-9);
}

TEST(Aero, AnglesFollowTheReportDefinitions) {
  const SeatSystem& s = seat();
  const AirState air = atmosphere(AtmosphereModel::us1976, 0);
  AeroState as;
  // u = -100, w = -100: alpha = atan2(w, u) = 225 deg in [0, 360)
  double st[13] = {-100.0, 50.0, -100.0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};
  seat_aero_wrench(s, Mat3::Identity(), st, Vec3::Zero(), air, 1.0, 1.0, 1.0, &as);
  EXPECT_NEAR(as.alpha_rad / deg, 225.0, 1e-12);
  EXPECT_NEAR(as.beta_rad, std::asin(50.0 / 150.0), 1e-12);
}

TEST(Dart, EachLineCarriesHalfTheAverageForceTowardItsAttachPoint) {
  const SeatSystem& s = seat();
  const Carrier c = Carrier::make_stand({5.0, 0.0});
  const CarrierKinematics k = c.kinematics(0, nullptr);
  double st[13];
  locked_seat_state(s, k, st);
  const SeatPose pose = seat_pose(s, k, st);
  const Wrench w = dart_wrench(s, pose, 600.0);
  const Vec3 r = pose.D_SC * (s.r_CRDL_ft - pose.r_CS) - s.r_SRCP;
  const Vec3 l = pose.D_SC * (s.r_CLDL_ft - pose.r_CS) - s.r_SLCP;
  const Vec3 expected = 300.0 * (r.normalized() + l.normalized());
  EXPECT_LT((w.force - expected).norm(), 1e-9);
  EXPECT_LT((w.moment - (s.r_SRCP.cross(300.0 * r.normalized()) + s.r_SLCP.cross(300.0 * l.normalized()))).norm(), 1e-9);
  EXPECT_NEAR(dart_line_length_ft(s, pose), 0.5 * (r.norm() + l.norm()), 1e-12);
}
}  // namespace forces_tests
