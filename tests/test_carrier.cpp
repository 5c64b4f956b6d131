// Aircraft wind-axis equations (1)-(5), the APCS transformation and the carriers.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/carriers/carrier.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/ode.hpp"
#include "sim/core/units.hpp"
#include "sim/seat/seat_man_body.hpp"
#include "sim/simulate.hpp"
#include "test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace carrier_tests {

using namespace icarus;
using units::deg;

namespace {
using test::src;
AircraftSetup level(double V, double mu, double alpha) { return test::level_flight(V, mu, alpha); }
}  // namespace

TEST(Aircraft, SteadyBankedTurnRate) {
  const double V = 500.0, mu = 30 * deg, g = units::g0_ft_s2;
  const Carrier c = Carrier::make_aircraft(level(V, mu, 0.0));
  std::vector<double> y(7), work;
  c.initial_state(y.data());
  auto f = [&](double t, const double* s, double* ds) { c.derivative(t, s, ds); };
  const double chidot = g * std::tan(mu) / V;  // coordinated level turn
  double ds[7];
  c.derivative(0, y.data(), ds);
  EXPECT_NEAR(ds[1], chidot, 1e-12);
  EXPECT_NEAR(ds[2], 0.0, 1e-12);  // gamma_dot
  EXPECT_NEAR(ds[0], 0.0, 1e-12);  // V_dot
  const double T = 10.0, h = 1e-3;
  for (int i = 0; i < 10000; ++i) rk4_step(f, i * h, y, h, work);
  EXPECT_NEAR(y[1], chidot * T, 1e-9);
  EXPECT_NEAR(y[5], 10000.0, 1e-6);  // altitude held
  // circle of radius R = V^2/(g tan mu) turning toward +z_E
  const double R = V * V / (g * std::tan(mu));
  EXPECT_NEAR(y[4], R * std::sin(chidot * T), 1e-5);
  EXPECT_NEAR(y[6], R * (1 - std::cos(chidot * T)), 1e-5);
  // the wind-axis rate of a level turn is chidot about the vertical
  const CarrierKinematics k = c.kinematics(T, y.data());
  const Vec3 w_E = k.A_AE.transpose() * k.omega_A;
  EXPECT_NEAR(w_E.y(), -chidot, 1e-12);  // chi is a NEGATIVE rotation about y_E
  EXPECT_NEAR(w_E.x(), 0.0, 1e-12);
  EXPECT_NEAR(w_E.z(), 0.0, 1e-12);
}

TEST(Aircraft, AngleOfAttackPitchesTheNoseUpAndLockedSeatMovesHorizontally) {
  // Open point of the notes: alpha = 10 deg, gamma = 0 puts the nose 10 deg above the
  // horizon and the locked seat moves horizontally.
  const Carrier c = Carrier::make_aircraft(level(400.0, 0.0, 10 * deg));
  std::vector<double> y(7);
  c.initial_state(y.data());
  const CarrierKinematics k = c.kinematics(0.0, y.data());
  const Vec3 nose_E = k.A_AE.row(0).transpose();
  EXPECT_NEAR(std::asin(nose_E.y()) / deg, 10.0, 1e-12);
  EXPECT_NEAR(nose_E.z(), 0.0, 1e-15);
  const Vec3 v_E = k.A_AE.transpose() * k.V_A;
  EXPECT_LT((v_E - Vec3(400.0, 0, 0)).norm(), 1e-12);

  const SeatSystem sys = config::load_system(src("configs/systems/seu3a.yaml"));
  double s[13];
  locked_seat_state(sys, k, s);
  const Mat3 A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  const Vec3 seat_v_E = A_SE.transpose() * Vec3(s[0], s[1], s[2]);
  EXPECT_LT((seat_v_E - Vec3(400.0, 0, 0)).norm(), 1e-10);
  // and the seat's spine (-z_S) leans back by the rail tilt plus the nose-up pitch
  const Vec3 up_spine_E = -A_SE.row(2).transpose();
  EXPECT_NEAR(std::atan2(-up_spine_E.x(), up_spine_E.y()) / deg, 17.0 + 10.0, 1e-9);
}

TEST(Aircraft, LockedSeatInTurnMovesWithTheAirframe) {
  const Carrier c = Carrier::make_aircraft(level(500.0, 60 * deg, 5 * deg));
  std::vector<double> y(7);
  c.initial_state(y.data());
  const SeatSystem sys = config::load_system(src("configs/systems/seu3a.yaml"));
  const CarrierKinematics k = c.kinematics(0.0, y.data());
  double s[13];
  locked_seat_state(sys, k, s);
  // seat velocity = carrier C.G. velocity + w x r, all in EFCS
  const Vec3 r_E = Vec3(s[10], s[11], s[12]) - k.r_A;
  const Vec3 w_E = k.A_AE.transpose() * k.omega_A;
  const Vec3 expected = k.A_AE.transpose() * k.V_A + w_E.cross(r_E);
  const Mat3 A_SE = dcm_from_quaternion(Quat4(s[6], s[7], s[8], s[9]));
  EXPECT_LT((A_SE.transpose() * Vec3(s[0], s[1], s[2]) - expected).norm(), 1e-10);
  EXPECT_LT((A_SE.transpose() * Vec3(s[3], s[4], s[5]) - w_E).norm(), 1e-12);
}

TEST(Sled, PositionIsTheExactIntegralOfTabulatedSpeed) {
  SledSetup st;
  st.speed_ft_s = Schedule{Table("v", {TableAxis{"t", {0.0, 1.0, 3.0}, Extrapolation::clamp}}, {"v"}, {100, 300, 200})};
  st.elevation_ft = 6.0;
  st.pitch_rad = 0.0;
  const Carrier c = Carrier::make_sled(st);
  // trapezoids: 0-1 s: 200 ft; 1-3 s: 500 ft; after 3 s: 200 ft/s
  EXPECT_NEAR(c.kinematics(1.0, nullptr).r_A.x(), 200.0, 1e-12);
  EXPECT_NEAR(c.kinematics(3.0, nullptr).r_A.x(), 700.0, 1e-12);
  EXPECT_NEAR(c.kinematics(4.0, nullptr).r_A.x(), 900.0, 1e-12);
  EXPECT_NEAR(c.kinematics(0.5, nullptr).r_A.x(), 100 * 0.5 + 0.5 * 200 * 0.25, 1e-12);
  EXPECT_NEAR(c.kinematics(2.0, nullptr).accel_A.x(), -50.0, 1e-12);
}

TEST(Aircraft, LockedSeatCarriesItsWeightInLevelFlight) {
  // Before unlock the aircraft holds the seat: F_APS in EFCS equals +W_S up (1 g
  // level flight, no rotation), whatever the seat attitude.
  const Model m = config::load_case(src("configs/cases/flight-250kt-10000ft.yaml"));
  const Trajectory t = simulate(m, m.nominal());
  const double psi = t.at(0, t.column("seat.psi")) * deg, th = t.at(0, t.column("seat.theta")) * deg,
               ph = t.at(0, t.column("seat.phi")) * deg;
  const Mat3 A_SE = modified_euler_dcm(psi, th, ph);
  const Vec3 F_B(t.at(0, t.column("force.aps.x")), t.at(0, t.column("force.aps.y")), t.at(0, t.column("force.aps.z")));
  const Vec3 F_E = A_SE.transpose() * F_B;
  EXPECT_NEAR(F_E.y(), m.system.weight_lbf, 1e-6);
  EXPECT_NEAR(F_E.x(), 0.0, 1e-6);
  EXPECT_NEAR(F_E.z(), 0.0, 1e-6);
  // its accelerometer reads the 1 g support along the spine: az = -cos(rail tilt + alpha)
  EXPECT_NEAR(t.at(0, t.column("seat.az")), -std::cos((17.0 + 4.0) * deg), 1e-9);
}
}  // namespace carrier_tests
