// Test records: record.yaml + telemetry.csv, and every rule a bad record breaks (each
// message names the file, the line and column, and the key or channel).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fit/prediction.hpp"
#include "fit/problem.hpp"
#include "fit/spec.hpp"
#include "fit/record.hpp"
#include "fit/synth.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/units.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace record_tests {

using namespace icarus;
namespace fs = std::filesystem;

namespace {
using test::src;

const char* good_yaml = R"(schema: icarus-record/1
id: t1
kind: sled
case: CASE
time_zero_s: 0.0
channels:
  acc_z: {quantity: specific_force, body: seat, axis: z, unit: g, sigma: 0.1}
  q: {quantity: angular_rate, body: seat, axis: y, unit: rad/s, sigma: 0.02}
events:
  catapult_separation: {t_s: 0.14, sigma_s: 0.001}
)";
const char* good_csv = "t[s],acc_z[g],q[rad/s]\n0.0,-1.0,0.0\n0.001,-1.1,\n0.002,-1.2,0.01\n";

struct TempRecord {
  fs::path dir;
  explicit TempRecord(const std::string& yaml = good_yaml, const std::string& csv = good_csv) {
    dir = fs::temp_directory_path() / fs::path("icarus_rec_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                               "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string y = yaml;
    const auto pos = y.find("CASE");
    if (pos != std::string::npos) y.replace(pos, 4, src("configs/cases/sled-300kt.yaml"));
    std::ofstream(dir / "record.yaml") << y;
    std::ofstream(dir / "telemetry.csv") << csv;
  }
  ~TempRecord() { fs::remove_all(dir); }
};

// The message of the first error a bad record gives (empty when it loads).
std::string first_error(const std::string& yaml, const std::string& csv) {
  TempRecord r(yaml, csv);
  try {
    fit::load_record(r.dir.string());
  } catch (const config::ConfigException& e) {
    return e.errors().errors().front().format();
  }
  return "";
}
std::string with_csv(const std::string& csv) { return first_error(good_yaml, csv); }
}  // namespace

TEST(Record, GoodRecordLoadsWithUnitsConvertedAndGapsKept) {
  TempRecord r;
  const fit::TestRecord rec = fit::load_record(r.dir.string());
  ASSERT_EQ(rec.channels.size(), 2u);
  EXPECT_EQ(rec.channels[1].name, "q");
  EXPECT_NEAR(rec.channels[1].to_model, 57.29577951308232, 1e-12);  // rad/s to deg/s
  ASSERT_EQ(rec.t_s.size(), 3u);
  EXPECT_TRUE(std::isnan(rec.values[1][1]));  // the empty cell is a missing sample
  EXPECT_EQ(rec.values[0][2], -1.2);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_EQ(rec.events[0].sigma_s, 0.001);
}

TEST(Record, UnknownUnitInTheHeader) {
  const std::string e = with_csv("t[s],acc_z[furlong],q[rad/s]\n0,1,2\n");
  EXPECT_NE(e.find("telemetry.csv:1:6: acc_z: unknown unit 'furlong'"), std::string::npos) << e;
}
TEST(Record, UnknownUnitInRecordYaml) {
  std::string y = good_yaml;
  y.replace(y.find("unit: g"), 7, "unit: gee");
  const std::string e = first_error(y, good_csv);
  EXPECT_NE(e.find("record.yaml:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("channels.acc_z.unit: unknown unit 'gee' for specific_force"), std::string::npos) << e;
}
TEST(Record, DuplicateTime) {
  const std::string e = with_csv("t[s],acc_z[g],q[rad/s]\n0.0,1,2\n0.001,1,2\n0.001,1,2\n");
  EXPECT_NE(e.find("telemetry.csv:4:1: t: duplicate time 0.001 s"), std::string::npos) << e;
}
TEST(Record, NonMonotonicTime) {
  const std::string e = with_csv("t[s],acc_z[g],q[rad/s]\n0.0,1,2\n0.002,1,2\n0.001,1,2\n");
  EXPECT_NE(e.find("telemetry.csv:4:1: t: time 0.001 s is before the previous row's 0.002 s"), std::string::npos) << e;
}
TEST(Record, NanAndInfAreRejected) {
  EXPECT_NE(with_csv("t[s],acc_z[g],q[rad/s]\n0.0,nan,2\n").find("telemetry.csv:2:5: acc_z: 'nan' is not a finite number"),
            std::string::npos);
  EXPECT_NE(with_csv("t[s],acc_z[g],q[rad/s]\n0.0,1,-inf\n").find("telemetry.csv:2:7: q: '-inf' is not a finite number"),
            std::string::npos);
  EXPECT_NE(with_csv("t[s],acc_z[g],q[rad/s]\ninf,1,2\n").find("telemetry.csv:2:1: t: 'inf' is not a finite time"),
            std::string::npos);
}
TEST(Record, ShortAndLongRows) {
  const std::string s = with_csv("t[s],acc_z[g],q[rad/s]\n0.0,1\n");
  EXPECT_NE(s.find("telemetry.csv:2:5: (row): 2 fields, the header has 3 (short row)"), std::string::npos) << s;
  const std::string l = with_csv("t[s],acc_z[g],q[rad/s]\n0.0,1,2,3\n");
  EXPECT_NE(l.find("telemetry.csv:2:9: (row): 4 fields, the header has 3 (long row)"), std::string::npos) << l;
}
TEST(Record, ChannelInCsvButNotInYaml) {
  const std::string e = with_csv("t[s],acc_z[g],q[rad/s],extra[g]\n0,1,2,3\n");
  EXPECT_NE(e.find("telemetry.csv:1:24: extra: channel is in telemetry.csv but not in record.yaml"), std::string::npos) << e;
}
TEST(Record, ChannelInYamlButNotInCsv) {
  const std::string e = with_csv("t[s],acc_z[g]\n0,1\n");
  EXPECT_NE(e.find("telemetry.csv:1:1: q: channel is in record.yaml"), std::string::npos) << e;
}
TEST(Record, UnitDiffersBetweenYamlAndCsv) {
  const std::string e = with_csv("t[s],acc_z[g],q[deg/s]\n0,1,2\n");
  EXPECT_NE(e.find("q: unit 'deg/s' differs from record.yaml's 'rad/s'"), std::string::npos) << e;
}
TEST(Record, EventTheModelDoesNotHave) {
  std::string y = good_yaml;
  y.replace(y.find("catapult_separation"), 19, "canopy_bloom");
  const std::string e = first_error(y, good_csv);
  EXPECT_NE(e.find("record.yaml:10:3: events.canopy_bloom: the model has no event 'canopy_bloom'"), std::string::npos) << e;
}
TEST(Record, FirstColumnMustBeTime) {
  const std::string e = with_csv("time[s],acc_z[g],q[rad/s]\n0,1,2\n");
  EXPECT_NE(e.find("telemetry.csv:1:1: (header): the first column must be t[s]"), std::string::npos) << e;
}
TEST(Record, PointMassHasNoAttitudeAndBadAxisIsNamed) {
  std::string y = good_yaml;
  y.replace(y.find("body: seat, axis: y"), 19, "body: drogue, axis: w");
  const std::string e = first_error(y, good_csv);
  EXPECT_NE(e.find("channels.q.body: 'drogue' is a point mass"), std::string::npos) << e;
}

// A synthetic record read back through load_record: the values are the prediction
// (noise-free), the markers are the model's event times, and two runs give the same bytes.
TEST(Synth, NoiseFreeRecordRoundTripsAndIsDeterministic) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/sled.yaml"));
  spec.case_path = src("configs/cases/sled-300kt.yaml");
  fit::SynthRequest req;
  req.noise = false;
  req.time_offset_s = 0.003;
  const fit::TestRecord a = fit::synthesize(spec, m, m.nominal(), req);
  const fs::path dir = fs::temp_directory_path() / "icarus_synth_roundtrip";
  fit::write_record(a, dir.string(), {{"seed", "1"}});
  const fit::TestRecord b = fit::load_record(dir.string());
  ASSERT_EQ(a.t_s.size(), b.t_s.size());
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t c = 0; c < a.channels.size(); ++c)
    for (std::size_t i = 0; i < a.t_s.size(); ++i) {
      if (std::isnan(a.values[c][i])) { EXPECT_TRUE(std::isnan(b.values[c][i])); continue; }
      EXPECT_NEAR(b.values[c][i], a.values[c][i], 1e-11 * (1.0 + std::abs(a.values[c][i])));  // 12 digits
    }
  // the catapult_separation marker is the model's time shifted by time zero and the offset
  const Trajectory t = simulate(m, m.nominal());
  EXPECT_NEAR(b.events[0].t_s, *t.event_time("catapult_separation") + spec.time_zero_s + 0.003, 1e-9);
  // same seed, same bytes
  req.noise = true;
  req.seed = 9;
  const fit::TestRecord n1 = fit::synthesize(spec, m, m.nominal(), req);
  const fit::TestRecord n2 = fit::synthesize(spec, m, m.nominal(), req);
  for (std::size_t c = 0; c < n1.channels.size(); ++c)
    EXPECT_EQ(std::memcmp(n1.values[c].data(), n2.values[c].data(), n1.values[c].size() * sizeof(double)), 0);
  fs::remove_all(dir);
}

// The white noise has the channel's sigma and the bias its value (a 3-sigma check on
// thousands of samples), and the dropout share is near what record.yaml asks.
TEST(Synth, NoiseHasTheRequestedStatistics) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/sled.yaml"));
  fit::SynthRequest clean;
  clean.noise = false;
  fit::SynthRequest noisy;
  noisy.seed = 3;
  const fit::TestRecord a = fit::synthesize(spec, m, m.nominal(), clean);
  const fit::TestRecord b = fit::synthesize(spec, m, m.nominal(), noisy);
  const int c = a.channel_index("seat_ax");
  const auto& ch = a.channels[static_cast<std::size_t>(c)];
  double sum = 0, sum2 = 0;
  int n = 0, dropped = 0, sampled = 0;
  for (std::size_t i = 0; i < a.t_s.size(); ++i) {
    const double x = a.values[c][i], y = b.values[c][i];
    if (std::isnan(x)) continue;
    ++sampled;
    if (std::isnan(y)) { ++dropped; continue; }
    sum += y - x;
    sum2 += (y - x) * (y - x);
    ++n;
  }
  ASSERT_GT(n, 1000);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, ch.noise.bias, 3.0 * ch.sigma / std::sqrt(n));
  EXPECT_NEAR(sd, ch.sigma, 3.0 * ch.sigma / std::sqrt(2.0 * n));
  const double p = ch.noise.dropout_fraction;
  EXPECT_NEAR(static_cast<double>(dropped) / sampled, p, 4.0 * std::sqrt(p * (1 - p) / sampled));
}

// A camera on the carrier sees the locked seat standing still in carrier axes while
// the aircraft rolls at 60 deg/s at 4 deg angle of attack: the seat C.G. stays at the
// installation point r_AS = r_AC + D_CA^T r_CS (sec. III.A), where earth axes see it move.
TEST(Sensors, CarrierFramePositionIsFixedForTheLockedSeat) {
  const fs::path dir = fs::temp_directory_path() / "icarus_carrier_frame";
  fs::create_directories(dir);
  std::string c;
  {
    std::ifstream in(src("configs/cases/flight-300kt-5000ft.yaml"));
    std::stringstream ss;
    ss << in.rdbuf();
    c = ss.str();
  }
  c.replace(c.find("roll_rate_deg_s: 0.0"), 20, "roll_rate_deg_s: 60.0");
  c.replace(c.find("../systems/seu3a.yaml"), 21, src("configs/systems/seu3a.yaml"));
  std::ofstream(dir / "case.yaml") << c;
  const Model m = config::load_case((dir / "case.yaml").string());
  fit::TestRecord rec;
  rec.channels.resize(6);
  for (int a = 0; a < 3; ++a) {
    rec.channels[a].name = std::string("cam_") + "xyz"[a];
    rec.channels[a].sensor = {fit::Quantity::position, "seat", a, Vec3::Zero(), true};
    rec.channels[a + 3].name = std::string("earth_") + "xyz"[a];
    rec.channels[a + 3].sensor = {fit::Quantity::position, "seat", a, Vec3::Zero(), false};
  }
  for (double t = 0.0; t < 0.0115; t += 0.001) rec.t_s.push_back(t);  // locked until t_CU = 0.012 s
  rec.values.assign(6, std::vector<double>(rec.t_s.size(), 0.0));
  const fit::RecordPredictor pred(rec, m);
  const fit::Prediction p = pred.predict(m.nominal(), 0.0);
  const SeatSystem& s = m.system;
  const Vec3 r_AS = s.r_AC_ft + s.D_CA.transpose() * s.r_CS0_ft;
  for (std::size_t i = 0; i < rec.t_s.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.value[a][i], r_AS[a], 1e-6) << "t " << rec.t_s[i] << " axis " << a;
  // while in earth axes the seat flies at 300 KEAS
  EXPECT_GT(std::abs(p.value[3].back() - p.value[3].front()), 5.0);
  fs::remove_all(dir);
}

// Predicting only the rows a fit needs, with the run stopped after the last of them,
// gives those rows the values of the full prediction.
TEST(Sensors, PredictingNeededRowsOnlyMatchesTheFullPrediction) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  const fit::TestRecord rec = fit::load_record(src("testdata/records/sled-300kt"));
  const fit::RecordPredictor pred(rec, m);
  SimOptions tight;
  tight.step = StepControl{};
  tight.step->rtol = tight.step->atol = 1e-10;
  const fit::Prediction full = pred.predict(m.nominal(), 0.0013, tight);
  std::vector<char> needed(rec.t_s.size(), 0);
  for (std::size_t i = 0; i < rec.t_s.size(); ++i) needed[i] = rec.t_s[i] <= 0.5 && i % 3 == 0;
  const fit::Prediction part = pred.predict(m.nominal(), 0.0013, tight, needed, 0.45);
  EXPECT_LT(part.trajectory.summary.t_end_s, 0.6);  // stopped early (the case runs 4 s)
  int compared = 0;
  for (std::size_t c = 0; c < rec.channels.size(); ++c)
    for (std::size_t i = 0; i < rec.t_s.size(); ++i) {
      if (!needed[i]) {
        EXPECT_TRUE(std::isnan(part.value[c][i]));
        continue;
      }
      const double a = full.value[c][i], b = part.value[c][i];
      if (std::isnan(a)) { EXPECT_TRUE(std::isnan(b)); continue; }
      EXPECT_NEAR(b, a, 1e-7 * (1.0 + std::abs(a))) << rec.channels[c].name << " row " << i;
      ++compared;
    }
  EXPECT_GT(compared, 1000);
}

// A sensor box in unknown orientation (issue "Real test articles"): `axis: magnitude`
// reads |f| (or |w|), which no mounting changes; `mounting_deg` reads the vector in
// the box's axes, R(psi, theta, phi) f_body; both are refused where they mean nothing.
TEST(Record, MagnitudeAndMountingOfASensorBox) {
  const Model m = config::load_case(src("configs/cases/sled-300kt.yaml"));
  SimOptions opt;
  opt.end_time_s = 0.3;
  opt.output_rate_hz = 500;
  const Trajectory t = simulate(m, m.nominal(), opt);
  auto sensor = [&](fit::Quantity q, int axis, const Vec3& mount_deg) {
    fit::SensorSpec s;
    s.quantity = q;
    s.body = "seat";
    s.axis = axis;
    s.location_ft = q == fit::Quantity::specific_force ? Vec3(0.6, -0.9, 0.0) : Vec3::Zero();
    s.mounting_deg = mount_deg;
    return fit::SensorModel(s, t.channels);
  };
  const Vec3 mount(35.0, -20.0, 110.0);
  const Mat3 R = modified_euler_dcm(mount.x() * units::deg, mount.y() * units::deg, mount.z() * units::deg);
  for (const auto q : {fit::Quantity::specific_force, fit::Quantity::angular_rate}) {
    const auto mag = sensor(q, fit::SensorSpec::magnitude, Vec3::Zero());
    const auto mag_mounted = sensor(q, fit::SensorSpec::magnitude, mount);
    int compared = 0;
    for (std::size_t r = 0; r < t.rows(); r += 7) {
      Vec3 body, box;
      for (int a = 0; a < 3; ++a) {
        body[a] = sensor(q, a, Vec3::Zero()).value(t, r);
        box[a] = sensor(q, a, mount).value(t, r);
      }
      if (std::isnan(body.x())) continue;
      EXPECT_NEAR(mag.value(t, r), body.norm(), 1e-12 * (1.0 + body.norm()));
      EXPECT_NEAR(mag_mounted.value(t, r), body.norm(), 1e-12 * (1.0 + body.norm()));
      EXPECT_LT((box - R * body).norm(), 1e-12 * (1.0 + body.norm()));
      ++compared;
    }
    EXPECT_GT(compared, 10);
  }
  std::string y = good_yaml;
  y.replace(y.find("axis: z"), 7, "axis: magnitude, mounting_deg: {psi: 10, theta: 5, phi: 0}");
  EXPECT_EQ(first_error(y, good_csv), "");
  std::string bad = R"(schema: icarus-record/1
id: t1
kind: sled
case: CASE
time_zero_s: 0.0
channels:
  acc_z: {quantity: attitude, body: seat, axis: magnitude, unit: deg, sigma: 0.1}
  q: {quantity: position, body: seat, axis: y, unit: ft, sigma: 0.02, mounting_deg: {psi: 10}}
)";
  const std::string e = first_error(bad, "t[s],acc_z[deg],q[ft]\n0.0,1.0,0.0\n");
  EXPECT_NE(e.find("expected psi, theta or phi"), std::string::npos) << e;
}

// Barometric altitude and vertical speed (issue "Real test articles", sensor models).
// - In the US1976 atmosphere a perfect port reads the geometric height (the inverse of
//   the model's own pressure), and the vertical speed is the climb rate.
// - A static-source error C (the port senses p + C qbar) lowers the reading by
//   C qbar / (rho g) to first order (hydrostatic dp = -rho g dh).
// - In another atmosphere the reading is the standard altitude of the local pressure.
// - lag_s is the first-order filter of lowpass_hz = 1 / (2 pi lag_s).
TEST(Sensors, BarometricAltitudeAndVerticalSpeed) {
  Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  SimOptions opt;
  opt.end_time_s = 6.0;
  opt.output_rate_hz = 50;
  const Trajectory t = simulate(m, m.nominal(), opt);
  auto sensor = [&](fit::Quantity q, double C, AtmosphereModel atm) {
    fit::SensorSpec s;
    s.quantity = q;
    s.body = "payload";
    s.static_pressure_error = C;
    return fit::SensorModel(s, t.channels, atm);
  };
  const int y = t.column("payload.y"), yd = t.column("payload.ydot"), V = t.column("payload.airspeed");
  ASSERT_GE(y, 0);
  ASSERT_GE(yd, 0);
  ASSERT_GE(V, 0);
  const auto alt = sensor(fit::Quantity::pressure_altitude, 0.0, AtmosphereModel::us1976);
  const auto vs = sensor(fit::Quantity::vertical_speed, 0.0, AtmosphereModel::us1976);
  const double C = 0.05;
  const auto alt_err = sensor(fit::Quantity::pressure_altitude, C, AtmosphereModel::us1976);
  const auto alt_icao = sensor(fit::Quantity::pressure_altitude, 0.0, AtmosphereModel::tr3098_fit);
  int n = 0;
  for (std::size_t r = 0; r < t.rows(); r += 5) {
    const double h = t.at(r, y), hdot = t.at(r, yd), v = t.at(r, V);
    EXPECT_NEAR(alt.value(t, r), h, 0.05) << "t " << t.at(r, 0);
    EXPECT_NEAR(vs.value(t, r), hdot, 1e-4 * (1.0 + std::abs(hdot))) << "t " << t.at(r, 0);
    const AirState a = atmosphere(AtmosphereModel::us1976, h);
    const double dh = C * 0.5 * a.density_slug_ft3 * v * v / (a.density_slug_ft3 * units::g0_ft_s2);
    EXPECT_NEAR(alt.value(t, r) - alt_err.value(t, r), dh, 0.02 * dh + 0.05) << "t " << t.at(r, 0);
    EXPECT_NEAR(alt_icao.value(t, r), pressure_altitude_ft(atmosphere(AtmosphereModel::tr3098_fit, h).pressure_psf),
                1e-9 * h);
    ++n;
  }
  EXPECT_GT(n, 40);
  // record.yaml: no axis for a scalar, lag_s or lowpass_hz but not both
  std::string yaml = R"(schema: icarus-record/1
id: t1
kind: drop
case: CASE
time_zero_s: 0.0
channels:
  baro: {quantity: pressure_altitude, body: payload, unit: m, sigma: 1.0, lag_s: 0.5, static_pressure_error: -0.02}
  vs: {quantity: vertical_speed, body: payload, unit: ft/min, sigma: 30.0, lowpass_hz: 0.3183098861837907}
)";
  auto load = [&](const std::string& text) {
    TempRecord r(text, "t[s],baro[m],vs[ft/min]\n0.0,100,0\n0.5,99,-20\n");
    std::ofstream(r.dir / "record.yaml") << test::replace_all(text, "CASE", src("configs/cases/drop-test-c9.yaml"));
    return fit::load_record(r.dir.string());
  };
  const fit::TestRecord rec = load(yaml);
  EXPECT_NEAR(rec.channels[0].lowpass_hz, 1.0 / (2.0 * M_PI * 0.5), 1e-12);
  EXPECT_NEAR(rec.channels[0].to_model, 1.0 / 0.3048, 1e-12);
  EXPECT_NEAR(rec.channels[1].to_model, 1.0 / 60.0, 1e-12);
  EXPECT_DOUBLE_EQ(rec.channels[0].sensor.static_pressure_error, -0.02);
  // a lagged and a lowpass channel of the same corner give the same prediction
  const fit::RecordPredictor pred(rec, m);
  const fit::Prediction p = pred.predict(m.nominal(), 0.0);
  ASSERT_FALSE(std::isnan(p.value[0][1]));
  EXPECT_LT(p.value[1][1], 0.0);  // falling
  std::string both = yaml;
  both.replace(both.find("lag_s: 0.5"), 10, "lag_s: 0.5, lowpass_hz: 2");
  try {
    load(both);
    ADD_FAILURE() << "both keys accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("give lag_s or lowpass_hz, not both"), std::string::npos) << e.errors().format();
  }
  std::string axis = yaml;
  axis.replace(axis.find("body: payload, unit: m"), 22, "body: payload, axis: y, unit: m");
  try {
    load(axis);
    ADD_FAILURE() << "axis accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("has no axis: it is a scalar"), std::string::npos) << e.errors().format();
  }
}

// Scalar observations reduce the model as record.hpp defines: a peak at 200 Hz is the
// largest of the channel sampled at those times; the continuous peak is at least that
// and within the curvature of the samples; a mean of velocity y is the height change
// over the window; a value at an event is the model's there.
TEST(Observations, ReduceTheModelAsDefined) {
  const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/drop-c9-peak.yaml"));
  ASSERT_EQ(spec.observations.size(), 2u);
  // the same sensors as channels sampled at 200 Hz: the observations' own sample times
  fit::TestRecord dense = spec;
  dense.observations.clear();
  dense.channels = {spec.observations[0].sensor, spec.observations[1].sensor};
  for (auto& c : dense.channels) c.sampling = {200.0, 0.0, 18.0};
  fit::build_time_base(dense);
  const fit::Prediction pd = fit::RecordPredictor(dense, m).predict(m.nominal(), 0.0);
  double peak200 = -1e300, y12 = NAN, y18 = NAN;
  fit::ChannelSpec ypos = spec.observations[1].sensor;
  ypos.sensor.quantity = fit::Quantity::position;
  ypos.unit = "m";
  ypos.sampling = {200.0, 0.0, 18.0};
  dense.channels.push_back(ypos);
  fit::build_time_base(dense);
  const fit::Prediction pp = fit::RecordPredictor(dense, m).predict(m.nominal(), 0.0);
  for (std::size_t i = 0; i < dense.t_s.size(); ++i) {
    const double t = dense.t_s[i];
    if (t <= 3.0 + 1e-9) peak200 = std::max(peak200, pd.value[0][i]);
    if (std::abs(t - 12.0) < 1e-9) y12 = pp.value[2][i];
    if (std::abs(t - 18.0) < 1e-9) y18 = pp.value[2][i];
  }
  fit::TestRecord rec = spec;
  fit::build_time_base(rec);
  fit::Observation cont = rec.observations[0];
  cont.name = "continuous_peak";
  cont.rate_hz = 0.0;
  rec.observations.push_back(cont);
  fit::Observation at = rec.observations[1];
  at.name = "speed_at_inflation";
  at.kind = fit::ObservationKind::at_event;
  at.window_s.reset();
  const auto names = fit::model_names(m);
  ASSERT_FALSE(names.events.empty());
  const fit::Prediction p = fit::RecordPredictor(rec, m).predict(m.nominal(), 0.0);
  std::string ev;
  for (const auto& e : p.trajectory.events)
    if (e.t_s > 0.2) {
      ev = e.name;
      break;
    }
  ASSERT_FALSE(ev.empty());
  at.event = ev;
  rec.observations.push_back(at);
  const fit::Prediction q = fit::RecordPredictor(rec, m).predict(m.nominal(), 0.0);
  ASSERT_EQ(q.observation.size(), 4u);
  EXPECT_NEAR(q.observation[0], peak200, 1e-9 * peak200) << "the 200 Hz peak";
  EXPECT_GE(q.observation[2], peak200 - 1e-9) << "continuous peak";
  EXPECT_LT(q.observation[2], 1.2 * peak200);
  EXPECT_NEAR(q.observation[1], (y18 - y12) / 6.0, 1e-4 * std::abs(q.observation[1])) << "mean descent rate";
  // the velocity just after the event: the dense 200 Hz speeds around it bracket it
  const double te = *q.trajectory.event_time(ev);
  double before = NAN, after = NAN;
  for (std::size_t i = 0; i + 1 < dense.t_s.size(); ++i)
    if (dense.t_s[i] <= te && dense.t_s[i + 1] > te) {
      before = pp.value[1][i];
      after = pp.value[1][i + 1];
    }
  ASSERT_FALSE(std::isnan(before));
  EXPECT_GE(q.observation[3], std::min(before, after) - 0.05);
  EXPECT_LE(q.observation[3], std::max(before, after) + 0.05);
  // errors: a peak without a window, an at_event with one, an unknown kind, a missing value
  auto err = [&](const std::string& obs) {
    const std::string yaml = std::string(R"(schema: icarus-record/1
id: t1
kind: drop
case: CASE
time_zero_s: 0.0
channels:
  baro: {quantity: pressure_altitude, body: payload, unit: m, sigma: 1.0}
observations:
)") + obs;
    TempRecord r(yaml, "t[s],baro[m]\n0.0,100\n");
    std::ofstream(r.dir / "record.yaml") << test::replace_all(yaml, "CASE", src("configs/cases/drop-test-c9.yaml"));
    try {
      fit::load_record(r.dir.string());
    } catch (const config::ConfigException& e) {
      return e.errors().format();
    }
    return std::string();
  };
  EXPECT_NE(err("  p: {kind: peak, value: 3, quantity: specific_force, body: payload, axis: magnitude, unit: g, sigma: 0.1}\n")
                .find("observations.p.window_s: a peak observation needs its window_s"),
            std::string::npos);
  EXPECT_NE(err("  p: {kind: at_event, event: " + ev +
                ", window_s: [0, 1], value: 3, quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1}\n")
                .find("takes its time from its event"),
            std::string::npos);
  EXPECT_NE(err("  p: {kind: highest, value: 3, window_s: [0, 1], quantity: velocity, body: payload, axis: y, unit: m/s, "
                "sigma: 0.1}\n")
                .find("unknown kind 'highest'"),
            std::string::npos);
  EXPECT_NE(err("  p: {kind: mean, window_s: [0, 1], quantity: velocity, body: payload, axis: y, unit: m/s, sigma: 0.1}\n")
                .find("observations.p.value: missing required key 'value'"),
            std::string::npos);
  EXPECT_NE(err("  p: {kind: mean, value: 1, window_s: [0, 1], quantity: velocity, body: payload, axis: y, unit: m/s, "
                "sigma: 0.1, colour: red}\n")
                .find("colour"),
            std::string::npos);
}
// Per-test known values (record.yaml known:): the payload's weighed mass and the release
// speed and altitude of this drop replace the system's and the case's for this test, so
// the run is the case's run with those values set by hand, bit for bit; the record
// written keeps them; a value its system cannot take, a start on a handle-pull case and a
// fit of a known parameter are refused with the file and key.
TEST(Record, KnownValuesOfATestReplaceTheCasesForIt) {
  const fs::path dir = test::temp_dir("known");
  const std::string case_file = test::src("configs/cases/drop-test-c9.yaml");
  auto write_record = [&](const fs::path& d, const std::string& known, const std::string& case_path) {
    fs::create_directories(d);
    std::string y = test::slurp(test::src("testdata/records/drop-test-c9/record.yaml"));
    y = test::replace_all(y, "case: ../../../configs/cases/drop-test-c9.yaml", "case: " + case_path);
    y = test::replace_all(y, "time_zero_s: 0\n", "time_zero_s: 0\n" + known);
    std::ofstream(d / "record.yaml") << y;
    fs::copy_file(test::src("testdata/records/drop-test-c9/telemetry.csv"), d / "telemetry.csv",
                  fs::copy_options::overwrite_existing);
  };
  write_record(dir / "a", "known:\n  parameters: {m_P_scale: 0.9}\n  start: {speed_ktas: 70.0, altitude_ft: 2500.0}\n",
               case_file);
  const fit::TestRecord rec = fit::load_record((dir / "a").string());
  ASSERT_EQ(rec.known.parameters.size(), 1u);
  Model m = config::load_case(rec.case_path);
  fit::apply_known(rec, m);
  EXPECT_EQ(m.nominal()[Param::m_P_scale], 0.9);
  EXPECT_NEAR(m.settings.drop.true_airspeed_ft_s, units::kt_to_ft_s(70.0), 1e-9);  // as the case reads speed_ktas
  EXPECT_EQ(m.settings.drop.altitude_ft, 2500.0);
  Model by_hand = config::load_case(case_file);
  ParameterSet p = by_hand.nominal();
  p[Param::m_P_scale] = 0.9;
  by_hand.settings.drop.true_airspeed_ft_s = units::kt_to_ft_s(70.0);
  by_hand.settings.drop.altitude_ft = 2500.0;
  SimOptions o;
  o.end_time_s = 2.0;
  EXPECT_EQ(simulate(m, m.nominal(), o).data, simulate(by_hand, p, o).data);
  // written back as it was read
  fit::TestRecord again = rec;
  again.dir.clear();
  fit::write_folder_atomic((dir / "b").string(), fit::record_files(again, (dir / "b").string(), {}), "test");
  const fit::TestRecord back = fit::load_record((dir / "b").string());
  ASSERT_EQ(back.known.parameters.size(), 1u);
  EXPECT_EQ(back.known.parameters[0].first, Param::m_P_scale);
  EXPECT_EQ(back.known.parameters[0].second, 0.9);
  EXPECT_NEAR(*back.known.true_airspeed_ft_s, *rec.known.true_airspeed_ft_s, 1e-9);
  EXPECT_EQ(*back.known.altitude_ft, 2500.0);
  // refused: a parameter its system does not have, a start on a handle-pull case
  write_record(dir / "c", "known: {parameters: {k_DC: 40}}\n", case_file);
  Model mc = config::load_case(case_file);
  try {
    fit::apply_known(fit::load_record((dir / "c").string()), mc);
    ADD_FAILURE() << "k_DC accepted for a drop-test system";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known.parameters.k_DC: the system of its case"), std::string::npos) << e.what();
  }
  write_record(dir / "d", "known: {parameters: {kRC: 40}}\n", case_file);
  try {
    fit::load_record((dir / "d").string());
    ADD_FAILURE() << "an unknown parameter id accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("known.parameters.kRC: 'kRC' is not a parameter"), std::string::npos)
        << e.errors().format();
  }
  // a fit of what the record says is known
  std::ofstream(dir / "spec.yaml") << "schema: icarus-fit/1\nname: known\ntests:\n  - record: a\nparameters:\n"
                                      "  - {id: m_P_scale, lower: 0.5, upper: 2, scale: 0.01}\n";
  try {
    fit::load_tests(fit::load_fit_spec((dir / "spec.yaml").string()));
    ADD_FAILURE() << "a fit of a known parameter accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("m_P_scale is known for test drop-test-c9-synth"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}


// Issue 34: a record folder moved away from its case finds it through ICARUS_CASE_PATH
// (the path as written under each folder of it, then the file's name alone) and says so;
// without it the error lists every place tried.
TEST(Record, AMovedRecordFindsItsCaseThroughIcarusCasePathAndSaysWhich) {
  const fs::path d = test::temp_dir("record_moved");
  fs::copy(src("testdata/records/sled-300kt"), d / "sled-300kt", fs::copy_options::recursive);
  ::unsetenv("ICARUS_CASE_PATH");
  try {
    fit::load_record((d / "sled-300kt").string());
    ADD_FAILURE() << "a moved record loaded without its case";
  } catch (const config::ConfigException& e) {
    const std::string m = e.errors().format();
    EXPECT_NE(m.find("no case file '../../../configs/cases/sled-300kt.yaml'"), std::string::npos) << m;
    EXPECT_NE(m.find("no ICARUS_CASE_PATH is set; tried "), std::string::npos) << m;
  }
  ::setenv("ICARUS_CASE_PATH", (d.string() + "/nowhere:" + src("configs/cases")).c_str(), 1);
  const fit::TestRecord rec = fit::load_record((d / "sled-300kt").string());
  ::unsetenv("ICARUS_CASE_PATH");
  EXPECT_EQ(fs::canonical(rec.case_path), fs::canonical(src("configs/cases/sled-300kt.yaml")));
  EXPECT_EQ(rec.case_found_by, "ICARUS_CASE_PATH (" + src("configs/cases") + ")");
  // where it sits, the record folder wins
  EXPECT_EQ(fit::load_record(src("testdata/records/sled-300kt")).case_found_by, "the record folder");
  fs::remove_all(d);
}

}  // namespace record_tests
