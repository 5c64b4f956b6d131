// icarus import (fit/import.cpp): a logger's own file to a test record. Each supported
// layout round-trips a record to the same times and values; the release is found from
// the free fall of |f|; every malformed log or map is refused with file, line, column.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "fit/import.hpp"
#include "fit/record.hpp"
#include "fit/synth.hpp"
#include "sim/config/loader.hpp"
#include "sim/core/atmosphere.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace import_tests {

using namespace icarus;
namespace fs = std::filesystem;
using test::src;

namespace {

// A noise-free drop record: the 20 Hz box (|f|, one gyro) over 0-8 s and the 20 Hz
// track over 0-20 s, so the box's cells are empty after 8 s.
fit::TestRecord drop_record() {
  const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/drop-c9-box.yaml"));
  std::vector<fit::ChannelSpec> keep;
  for (const auto& c : spec.channels)
    if (c.name == "box_a" || c.name == "box_p" || c.name == "payload_track_y") keep.push_back(c);
  spec.channels = keep;
  spec.case_path = src("configs/cases/drop-test-c9.yaml");
  fit::SynthRequest req;
  req.noise = false;
  return fit::synthesize(spec, m, m.nominal(), req);
}

std::string map_text(const std::string& format, const std::string& time, const std::string& extra = "") {
  return fmt::format(R"(schema: icarus-import/1
format: {}
time: {}
record: {{id: drop-imported, kind: drop, case: {}}}
channels:
  box_a: {{column: AccAbs, quantity: specific_force, body: payload, axis: magnitude, location_ft: [0.3, 0.2, -0.4], unit: g, sigma: 0.05}}
  box_p: {{column: GyroX, raw_unit: "°/s", quantity: angular_rate, body: payload, axis: x, unit: deg/s, sigma: 1.0}}
  payload_track_y: {{column: Height, scale: 0.3048, quantity: position, body: payload, axis: y, unit: m, sigma: 0.6}}
{})",
                     format, time, src("configs/cases/drop-test-c9.yaml"), extra);
}

// the record's cell as the logger writes it (empty when not sampled)
std::string cell(double v, char decimal) {
  if (std::isnan(v)) return "";
  std::string s = fmt::format("{:.10g}", v);
  if (decimal == ',') std::replace(s.begin(), s.end(), '.', ',');
  return s;
}

void expect_same(const fit::TestRecord& a, const fit::TestRecord& b, double time_tol) {
  ASSERT_EQ(a.t_s.size(), b.t_s.size());
  for (std::size_t i = 0; i < a.t_s.size(); ++i) ASSERT_NEAR(a.t_s[i], b.t_s[i], time_tol) << "row " << i;
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t c = 0; c < a.channels.size(); ++c)
    for (std::size_t i = 0; i < a.t_s.size(); ++i) {
      const double x = a.values[c][i], y = b.values[c][i];
      // the track is logged in ft and imported in m: compare in the record's own unit
      const double yy = a.channels[c].unit == b.channels[c].unit ? y : y / 0.3048;
      if (std::isnan(x)) {
        EXPECT_TRUE(std::isnan(yy)) << a.channels[c].name << " row " << i;
        continue;
      }
      EXPECT_NEAR(yy, x, 1e-8 * (1.0 + std::abs(x))) << a.channels[c].name << " row " << i;
    }
}

struct Dir {
  fs::path p;
  explicit Dir(const std::string& name) : p(test::temp_dir("import_" + name)) {}
  ~Dir() { fs::remove_all(p); }
};

std::string first_errors(const fs::path& log, const fs::path& map) {
  try {
    fit::import_log(log.string(), map.string());
  } catch (const config::ConfigException& e) {
    return e.errors().format();
  }
  return "";
}

}  // namespace

// Seconds (in ms) with ';' and a decimal comma, a names line and a Latin-1 units line
// ("\xb0/s"), a column the map does not use.
TEST(Import, SemicolonDecimalCommaMillisecondsAndALatin1UnitsLine) {
  const fit::TestRecord rec = drop_record();
  Dir d("ms");
  {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time;AccAbs;GyroX;Temp;Height\n" << "ms;g;\xb0/s;\xb0" "C;ft\n";
    for (std::size_t i = 0; i < rec.t_s.size(); ++i)
      f << cell(rec.t_s[i] * 1000.0, ',') << ';' << cell(rec.values[0][i], ',') << ';' << cell(rec.values[1][i], ',')
        << ";21,5;" << cell(rec.values[2][i], ',') << "\n";
  }
  std::ofstream(d.p / "map.yaml") << map_text(
      "{separator: ';', decimal: ',', header_lines: 2, names_line: 1, units_line: 2, encoding: latin1}",
      "{column: Time, format: seconds, unit: ms}");
  const auto r = test::run_icarus("import " + (d.p / "log.csv").string() + " --map " + (d.p / "map.yaml").string() +
                                  " -o " + (d.p / "rec").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const fit::TestRecord back = fit::load_record((d.p / "rec").string());
  EXPECT_EQ(back.id, "drop-imported");
  expect_same(rec, back, 1e-9);
}

// Tab separated, epoch seconds plus a 20 Hz sample counter.
TEST(Import, TabSeparatedEpochSecondsAndASampleCounter) {
  const fit::TestRecord rec = drop_record();
  Dir d("epoch");
  {
    std::ofstream f(d.p / "log.tsv", std::ios::binary);
    f << "Epoch\tCount\tAccAbs\tGyroX\tHeight\n";
    for (std::size_t i = 0; i < rec.t_s.size(); ++i) {
      const long k = std::lround(rec.t_s[i] * 20.0);
      f << 1765000000L + k / 20 << '\t' << k % 20 << '\t' << cell(rec.values[0][i], '.') << '\t'
        << cell(rec.values[1][i], '.') << '\t' << cell(rec.values[2][i], '.') << "\n";
    }
  }
  std::ofstream(d.p / "map.yaml") << map_text("{separator: tab}",
                                              "{column: Epoch, format: epoch_counter, counter_column: Count, "
                                              "counter_rate_hz: 20}");
  const fit::ImportResult res = fit::import_log((d.p / "log.tsv").string(), (d.p / "map.yaml").string());
  expect_same(rec, res.record, 1e-9);
}

// Clock times with a date across midnight, and without one (the next day inferred).
TEST(Import, ClockTimesAcrossMidnightWithAndWithoutADate) {
  const fit::TestRecord rec = drop_record();
  for (const bool with_date : {true, false}) {
    Dir d(with_date ? "clock_date" : "clock");
    {
      std::ofstream f(d.p / "log.csv", std::ios::binary);
      f << "Clock,AccAbs,GyroX,Height\n";
      const double start = 23 * 3600.0 + 59 * 60.0 + 55.0;  // 23:59:55
      for (std::size_t i = 0; i < rec.t_s.size(); ++i) {
        const long ms = std::lround((start + rec.t_s[i]) * 1000.0);
        const long day = ms / 86400000, in_day = ms % 86400000;
        const std::string clock = fmt::format("{:02d}:{:02d}:{:02d}.{:03d}", in_day / 3600000, in_day / 60000 % 60,
                                              in_day / 1000 % 60, in_day % 1000);
        f << (with_date ? fmt::format("2026-12-{:02d} ", 15 + day) : "") << clock << ',' << cell(rec.values[0][i], '.')
          << ',' << cell(rec.values[1][i], '.') << ',' << cell(rec.values[2][i], '.') << "\n";
      }
    }
    std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Clock, format: clock}");
    const fit::ImportResult res = fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
    expect_same(rec, res.record, 1e-9);
  }
}

// The release: |f| about 1 g hanging under the aircraft, about 0 in free fall; the
// first sample that stays under the threshold for hold_s starts the fall, and the
// release is where |f| fell through onset_g (0.6 g) between the last hanging sample and
// it, interpolated (a step between 3.95 and 4.00 s: near its middle). A window cuts the
// file first.
TEST(Import, TheReleaseIsTheStartOfTheFreeFall) {
  Dir d("release");
  {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time,AccAbs,GyroX,Height\n";
    for (int k = 0; k <= 200; ++k) {
      const double t = k * 0.05;
      const double a = t < 4.0 ? 1.0 + 0.05 * std::sin(7.0 * t) : t < 5.5 ? 0.04 : 2.5;
      f << fmt::format("{:.2f},{:.6f},0.0,{:.3f}\n", t, a, 3000.0 - (t > 4 ? 16.0 * (t - 4) * (t - 4) : 0.0));
    }
  }
  std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Time}",
                                              "window_s: [1.0, 9.0]\nrelease: {channel: box_a, threshold_g: 0.3, hold_s: 0.5}\n");
  const fit::ImportResult res = fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
  ASSERT_TRUE(res.release_s.has_value());
  const double g_hang = std::stod(fmt::format("{:.6f}", 1.0 + 0.05 * std::sin(7.0 * 3.95)));  // as logged
  const double expected = 3.95 + 0.05 * (g_hang - 0.6) / (g_hang - 0.04);
  EXPECT_NEAR(*res.release_s, expected, 1e-9);
  EXPECT_GT(*res.release_s, 3.95);
  EXPECT_LT(*res.release_s, 4.0);
  // the record's time counts from the release: its time zero
  EXPECT_EQ(res.record.time_zero_s, 0.0);
  EXPECT_NEAR(res.record.t_s.front(), 1.0 - *res.release_s, 1e-9);
  EXPECT_NEAR(res.record.t_s.back(), 9.0 - *res.release_s, 1e-9);
  EXPECT_EQ(res.rows_read, 201u);
  EXPECT_EQ(res.rows_kept, 161u);
}

// A knock just after release (two samples at 1.4 g, 0.1 s after it) breaks a strict
// hold: with spike_s 0 the release is found after the knock, 0.2 s late; with the default
// spike tolerance (0.1 s) at the fall itself. A 20 Hz box released at 80 kt drags at
// about 0.3 g, so the default threshold is 0.5 g (0.3 g finds no release here).
TEST(Import, AKnockJustAfterReleaseDoesNotDelayIt) {
  Dir d("knock");
  {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time,AccAbs,GyroX,Height\n";
    for (int k = 0; k <= 200; ++k) {
      const double t = k * 0.05;
      double a = t < 4.0 ? 1.0 : t < 5.5 ? 0.32 : 2.5;
      if (k == 82 || k == 83) a = 1.4;  // the knock at 4.10-4.15 s
      f << fmt::format("{:.2f},{:.6f},0.0,{:.3f}\n", t, a, 3000.0);
    }
  }
  auto release = [&](const std::string& keys) {
    std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Time}", "release: {channel: box_a" + keys + "}\n");
    return fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string()).release_s;
  };
  const auto tolerant = release("");
  ASSERT_TRUE(tolerant);
  EXPECT_NEAR(*tolerant, 3.95 + 0.05 * 0.4 / 0.68, 1e-9);  // 1 g -> 0.32 g, through 0.6 g
  const auto strict = release(", spike_s: 0");
  ASSERT_TRUE(strict);
  EXPECT_GT(*strict, 4.15) << "a strict hold starts after the knock";
  EXPECT_THROW(release(", threshold_g: 0.3, onset_g: 0.6"), config::ConfigException);
}

// Derived channels: |(X, Y, Z)| of three axis columns, and a sum, each then scaled; a
// cell missing in any axis is a missing sample of the channel.
TEST(Import, AMagnitudeOrASumOfColumnsIsAChannel) {
  Dir d("derived");
  {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time,Acc_X,Acc_Y,Acc_Z,GyroX,H1,H2\n";
    for (int k = 0; k < 40; ++k) {
      const double t = k * 0.05, x = 0.1 * k, y = -0.5, z = 2.0 - 0.05 * k;
      f << fmt::format("{:.2f},{},{:.6f},{:.6f},0.0,{:.3f},{:.3f}\n", t, k == 7 ? std::string() : fmt::format("{:.6f}", x), y, z,
                       1000.0, 0.5 * k);
    }
  }
  std::string map = map_text("{separator: ','}", "{column: Time}");
  map = test::replace_all(map, "{column: AccAbs,", "{magnitude_of: [Acc_X, Acc_Y, Acc_Z], scale: 2.0,");
  map = test::replace_all(map, "{column: Height,", "{sum_of: [H1, H2],");
  std::ofstream(d.p / "map.yaml") << map;
  const fit::ImportResult res = fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
  ASSERT_EQ(res.record.t_s.size(), 40u);
  const int a = res.record.channel_index("box_a"), h = res.record.channel_index("payload_track_y");
  for (int k = 0; k < 40; ++k) {
    const double x = 0.1 * k, y = -0.5, z = 2.0 - 0.05 * k;
    if (k == 7) EXPECT_TRUE(std::isnan(res.record.values[static_cast<std::size_t>(a)][7]));
    else EXPECT_NEAR(res.record.values[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)], 2.0 * std::sqrt(x * x + y * y + z * z), 1e-5) << k;
    EXPECT_NEAR(res.record.values[static_cast<std::size_t>(h)][static_cast<std::size_t>(k)], (1000.0 + 0.5 * k) * 0.3048, 1e-9) << k;
  }
  // one source only, and a list of names
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "{sum_of: [H1, H2],", "{column: H1, sum_of: [H1, H2],");
  try {
    fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
    ADD_FAILURE() << "two sources accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("channels.payload_track_y.column: give one of column, magnitude_of"), std::string::npos)
        << e.errors().format();
  }
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "magnitude_of: [Acc_X, Acc_Y, Acc_Z]", "magnitude_of: [Acc_X, Acc_W]");
  try {
    fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
    ADD_FAILURE() << "a missing axis column accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("channels.box_a.magnitude_of: " + (d.p / "log.csv").string() + " (line 1) has no column 'Acc_W'"),
              std::string::npos)
        << e.errors().format();
  }
}

// A barometer that logs pressure (hPa) imports as the standard atmosphere's pressure
// altitude in the channel's unit, as the model's barometer reads it: pressures made
// from US 1976 at known heights come back as those heights (to the 8 digits written).
TEST(Import, APressureColumnImportsAsPressureAltitude) {
  Dir d("pressure");
  std::vector<double> h_ft;
  {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time,AccAbs,GyroX,P\n";
    for (int k = 0; k < 30; ++k) {
      h_ft.push_back(3000.0 - 25.0 * k);
      const double p_hpa = atmosphere(AtmosphereModel::us1976, h_ft.back()).pressure_psf / 2.08854342;
      f << fmt::format("{:.2f},1.0,0.0,{:.8g}\n", 0.05 * k, p_hpa);
    }
  }
  std::string map = map_text("{separator: ','}", "{column: Time}");
  map = test::replace_all(map, "{column: Height, scale: 0.3048, quantity: position, body: payload, axis: y, unit: m, sigma: 0.6}",
                          "{column: P, from_pressure: hPa, quantity: pressure_altitude, body: payload, unit: m, sigma: 0.5}");
  std::ofstream(d.p / "map.yaml") << map;
  const fit::ImportResult res = fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
  const int c = res.record.channel_index("payload_track_y");
  ASSERT_GE(c, 0);
  for (std::size_t k = 0; k < h_ft.size(); ++k)
    EXPECT_NEAR(res.record.values[static_cast<std::size_t>(c)][k], h_ft[k] * 0.3048, 2e-3) << k;
  // only onto a pressure altitude, and in a unit of pressure
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "from_pressure: hPa", "from_pressure: bar");
  EXPECT_THROW(fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string()), config::ConfigException);
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "quantity: pressure_altitude, body: payload, unit: m",
                                                       "quantity: position, body: payload, axis: y, unit: m");
  try {
    fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
    ADD_FAILURE() << "a pressure onto a position accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("channels.payload_track_y.from_pressure: a pressure converts to a pressure_altitude"),
              std::string::npos)
        << e.errors().format();
  }
}

// A line longer than the CSV reader's limit (16 MiB) is the file's error with its line,
// not an abort.
TEST(Import, ALineLongerThanTheReadersLimitIsRefusedWithItsLine) {
  Dir d("long_line");
  {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time,AccAbs,GyroX,Height\n0,1,0,100\n0.05," << std::string(std::size_t{1} << 24, '7') << ",0,100\n";
  }
  std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Time}");
  const std::string e = first_errors(d.p / "log.csv", d.p / "map.yaml");
  EXPECT_NE(e.find("log.csv:3:1: (file): Line number 3"), std::string::npos) << e.substr(0, 400);
}

// A FIFO where the log is expected would block the read for ever: refused at once.
TEST(Import, AFifoInPlaceOfTheLogIsRefusedNotWaitedOn) {
  Dir d("fifo");
  ASSERT_EQ(::mkfifo((d.p / "log.csv").c_str(), 0600), 0);
  std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Time}");
  const std::string e = first_errors(d.p / "log.csv", d.p / "map.yaml");
  EXPECT_NE(e.find("log.csv: (log): is not a regular file (a FIFO, a device)"), std::string::npos) << e;
}

// ... and so is a FIFO where a record's telemetry.csv is expected.
TEST(Import, AFifoInPlaceOfARecordsTelemetryIsRefusedNotWaitedOn) {
  Dir d("fifo_record");
  fs::create_directories(d.p / "rec");
  std::string yaml = test::slurp(src("testdata/records/drop-test-c9/record.yaml"));
  yaml = test::replace_all(yaml, "../../../configs/cases/drop-test-c9.yaml", src("configs/cases/drop-test-c9.yaml"));
  std::ofstream(d.p / "rec" / "record.yaml") << yaml;
  ASSERT_EQ(::mkfifo((d.p / "rec" / "telemetry.csv").c_str(), 0600), 0);
  try {
    fit::load_record((d.p / "rec").string());
    ADD_FAILURE() << "a FIFO read as telemetry";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find("telemetry.csv: (file): is not a regular file"), std::string::npos)
        << e.errors().format();
  }
}

// A flight computer's two files joined on its clock (docs/fitting.md, "Importing a logger
// file", `join:`): an IMU file at 100 Hz in ms since boot, opening with 511 pad rows that
// share one time stamp, and a barometer file at 20 Hz logging pressure in Pa, 0.005 s off
// the IMU's samples. The record has one row per instant of either file (a channel empty
// where its file has no sample), the pad rows dropped outside the window, the pressure
// as its altitude, the release found on the IMU's |f| and the window from it.
TEST(Import, AnImuFileAndABarometerFileAreJoinedOnTheirClock) {
  Dir d("join");
  const auto h_ft = [](double t) { return 4000.0 - 30.0 * t; };
  {
    std::ofstream f(d.p / "imu.csv", std::ios::binary);
    f << "t_ms,ax,ay,az,gx\n";
    for (int k = 0; k < 511; ++k) f << "1000,0,0,1,0\n";  // the pad rows: one stamp, far before the data
    for (int k = 0; k <= 500; ++k) {  // 5 s at 100 Hz from 10 s: hanging (1 g) to 2 s, then falling
      const double t = 10.0 + 0.01 * k;
      const double g = t < 12.0 ? 1.0 : 0.05;
      f << fmt::format("{:.0f},0,0,{:.3f},{:.3f}\n", t * 1000.0, g, 0.5 * k);
    }
  }
  {
    std::ofstream f(d.p / "baro.csv", std::ios::binary);
    f << "time_ms;p_Pa\n";
    for (int k = 0; k < 100; ++k) {  // 10.005 s on, 20 Hz
      const double t = 10.005 + 0.05 * k;
      const double p_pa = atmosphere(AtmosphereModel::us1976, h_ft(t)).pressure_psf / 0.0208854342;
      f << fmt::format("{:.0f};{:.3f}\n", t * 1000.0, p_pa);
    }
  }
  const std::string map = fmt::format(R"(schema: icarus-import/1
time: {{column: t_ms, unit: ms}}
window_s: {{from: release - 1.0, to: release + 2.0}}
release: {{channel: box_a}}
record: {{id: fc-joined, kind: drop, case: {}}}
channels:
  box_a: {{magnitude_of: [ax, ay, az], quantity: specific_force, body: payload, axis: magnitude, unit: g, sigma: 0.05}}
  box_p: {{column: gx, quantity: angular_rate, body: payload, axis: x, unit: deg/s, sigma: 1.0}}
join:
  - file: baro.csv
    format: {{separator: ';'}}
    time: {{column: time_ms, unit: ms}}
    channels:
      baro_alt: {{column: p_Pa, from_pressure: Pa, quantity: pressure_altitude, body: payload, unit: ft, sigma: 2.0}}
)",
                                      src("configs/cases/drop-test-c9.yaml"));
  std::ofstream(d.p / "map.yaml") << map;
  const fit::ImportResult res = fit::import_log((d.p / "imu.csv").string(), (d.p / "map.yaml").string());
  const fit::TestRecord& rec = res.record;
  // record time from the IMU's first row (its pad stamp, 1 s): the data from 9 s, the
  // release at 11 s of record time (between the samples at 1 g and 0.05 g)
  ASSERT_TRUE(res.release_s);
  EXPECT_GT(*res.release_s, 10.99);
  EXPECT_LT(*res.release_s, 11.0 + 1e-9);
  EXPECT_EQ(res.dropped.size(), 510u) << "the pad rows after the first: outside the window";
  const int a = rec.channel_index("box_a"), b = rec.channel_index("baro_alt");
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  int imu = 0, baro = 0;
  for (std::size_t i = 0; i < rec.t_s.size(); ++i) {
    if (i > 0) {
      ASSERT_GT(rec.t_s[i], rec.t_s[i - 1]);
    }
    const bool has_a = !std::isnan(rec.values[static_cast<std::size_t>(a)][i]);
    const bool has_b = !std::isnan(rec.values[static_cast<std::size_t>(b)][i]);
    EXPECT_NE(has_a, has_b) << "row " << i << ": the files never share an instant (5 ms apart)";
    imu += has_a;
    baro += has_b;
    if (has_b) {  // the pressure altitude of the standard atmosphere at the logged instant
      const double t_log = rec.t_s[i] + *res.release_s + 1.0;  // record time from the release
      EXPECT_NEAR(rec.values[static_cast<std::size_t>(b)][i], h_ft(t_log), 0.05) << "row " << i;
      EXPECT_NEAR(std::fmod(t_log * 1000.0 + 1e-6, 50.0), 5.0, 1e-3) << "row " << i;
    }
  }
  // the window [release - 1, release + 2] s, the release at 10.9942 s of record time (where
  // |f| fell through 0.6 g between 10.99 and 11.00): the IMU's samples at 10.00-12.99 s, the
  // barometer's at 10.005-12.955 s
  EXPECT_EQ(imu, 300);
  EXPECT_EQ(baro, 60);
  // a time offset moves the joined file on the main one's clock
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "    time: {column: time_ms, unit: ms}",
                                                       "    time: {column: time_ms, unit: ms}\n    time_offset_s: 0.005");
  const fit::ImportResult moved = fit::import_log((d.p / "imu.csv").string(), (d.p / "map.yaml").string());
  int shared = 0;
  for (std::size_t i = 0; i < moved.record.t_s.size(); ++i)
    shared += !std::isnan(moved.record.values[static_cast<std::size_t>(a)][i]) &&
              !std::isnan(moved.record.values[static_cast<std::size_t>(b)][i]);
  EXPECT_EQ(shared, 60) << "every barometer sample now on an IMU instant: one row";
  // a channel named twice, and a joined file's missing column, named by their keys
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "      baro_alt:", "      box_p:");
  EXPECT_NE(first_errors(d.p / "imu.csv", d.p / "map.yaml").find("join[0].channels.box_p: channel 'box_p' is named twice"),
            std::string::npos)
      << first_errors(d.p / "imu.csv", d.p / "map.yaml");
  std::ofstream(d.p / "map.yaml") << test::replace_all(map, "column: p_Pa", "column: p_hPa");
  const std::string missing = first_errors(d.p / "imu.csv", d.p / "map.yaml");
  EXPECT_NE(missing.find("join[0].channels.baro_alt.column"), std::string::npos) << missing;
  EXPECT_NE(missing.find("baro.csv (line 1) has no column 'p_hPa' (its columns: time_ms, p_Pa)"), std::string::npos)
      << missing;
}

// The bad-row policy: a row that cannot be read (a duplicated instant, a cell that is not
// a number) outside the window is dropped and listed with file:line:column; inside it,
// refused with file:line:column. Windows from the data: [release - 1.0, peak(box_a) + 2.0].
TEST(Import, BadRowsOutsideTheWindowAreDroppedAndListedInsideRefused) {
  Dir d("badrows");
  auto write_log = [&](int bad_at) {
    std::ofstream f(d.p / "log.csv", std::ios::binary);
    f << "Time,AccAbs,GyroX,Height\n";
    for (int k = 0; k <= 400; ++k) {
      const double t = k * 0.05;
      const double a = t < 12.0 ? 1.0 : t < 13.0 ? 0.1 : t < 13.5 ? 1.0 + 6.0 * (t - 13.0) : 1.0;  // release 12 s, peak 13.5 s
      f << fmt::format("{:.2f},{:.6f},0.0,3000.0\n", t, a);
      if (k == bad_at) f << fmt::format("{:.2f},{:.6f},0.0,3000.0\n", t, a);  // the same instant again
      if (k == 10) f << "0.55,x,0.0,3000.0\n";                                   // at 0.5 s: not a number
    }
  };
  std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Time}",
                                              "window_s: [release - 1.0, peak(box_a) + 2.0]\n"
                                              "release: {channel: box_a}\n");
  write_log(100);  // a duplicated instant at 5 s, outside [11, 15.5]
  const fit::ImportResult res = fit::import_log((d.p / "log.csv").string(), (d.p / "map.yaml").string());
  ASSERT_TRUE(res.release_s);
  EXPECT_NEAR(*res.release_s, 11.95 + 0.05 * 0.4 / 0.9, 1e-9);
  ASSERT_TRUE(res.window_s);
  EXPECT_NEAR(res.window_s->first, *res.release_s - 1.0, 1e-12);
  EXPECT_NEAR(res.window_s->second, 13.45 + 2.0, 1e-9);  // the last sample before 13.5 s: 1 + 6 x 0.45 g
  EXPECT_NEAR(res.record.t_s.front() + *res.release_s, 11.0, 0.05 + 1e-9);  // from the release
  EXPECT_LE(res.record.t_s.back() + *res.release_s, 15.45 + 1e-9);
  ASSERT_EQ(res.dropped.size(), 2u);
  const std::string log = (d.p / "log.csv").string();
  EXPECT_NE(res.dropped[0].find(log + ":13:6: channels.box_a: column 'AccAbs': 'x' is not a number"), std::string::npos)
      << res.dropped[0];
  EXPECT_NE(res.dropped[1].find(log + ":104:1: time: time 5 s does not increase"), std::string::npos) << res.dropped[1];
  {  // the command says what it dropped, writes the record and exits 0
    const test::CmdResult r = test::run_icarus("import " + log + " --map " + (d.p / "map.yaml").string() + " -o " +
                                               (d.p / "rec").string());
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find(log + ":13:6: channels.box_a"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("icarus: dropped 2 row(s) of " + log + " outside the window"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(d.p / "rec" / "record.yaml"));
  }
  write_log(250);  // at 12.5 s: inside the window
  try {
    fit::import_log(log, (d.p / "map.yaml").string());
    ADD_FAILURE() << "a bad row inside the window accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(e.errors().format().find(log + ":254:1: time: time 12.5 s does not increase (the row before is at 12.5 s) "
                                             "(inside window_s)"),
              std::string::npos)
        << e.errors().format();
  }
  // a window end that is neither a time nor an anchor; an anchor with no release block
  for (const auto& [window, expect] : std::vector<std::pair<std::string, std::string>>{
           {"window_s: [release - 1.0, top + 2]\nrelease: {channel: box_a}\n", "window_s[1]: expected a time (s), or release"},
           {"window_s: [release - 1.0, 20]\n", "window_s: 'release - 1.0': the map has no release: block"},
           {"window_s: [peak(box_q), 20]\nrelease: {channel: box_a}\n", "'peak(box_q)': 'box_q' is not a channel of the map"}}) {
    std::ofstream(d.p / "map.yaml") << map_text("{separator: ','}", "{column: Time}", window);
    try {
      fit::import_log(log, (d.p / "map.yaml").string());
      ADD_FAILURE() << window;
    } catch (const config::ConfigException& e) {
      EXPECT_NE(e.errors().format().find(expect), std::string::npos) << e.errors().format();
    }
  }
}

// Malformed logs and maps: each problem with the file, line and column.
TEST(Import, MalformedLogsAndMapsAreRefusedWithFileLineAndColumn) {
  Dir d("bad");
  const fs::path map = d.p / "map.yaml", log = d.p / "log.csv";
  std::ofstream(map) << map_text("{separator: ','}", "{column: Time}");
  auto with_log = [&](const std::string& text) {
    std::ofstream(log, std::ios::binary) << text;
    return first_errors(log, map);
  };
  const std::string head = "Time,AccAbs,GyroX,Height\n";
  std::string e = with_log(head + "0.0,1.0,0.0,100\n0.05,1.x,0.0,100\n");
  EXPECT_NE(e.find(log.string() + ":3:6: channels.box_a: column 'AccAbs': '1.x' is not a number"), std::string::npos) << e;
  e = with_log(head + "0.0,1.0,0.0,100\n0.05,1.0,0.0\n");
  EXPECT_NE(e.find(":3:1: (row): 3 fields; the header (line 1) has 4"), std::string::npos) << e;
  e = with_log(head + "0.0,1.0,0.0,100\n0.10,1.0,0.0,100\n0.05,1.0,0.0,100\n");
  EXPECT_NE(e.find(":4:1: time: time 0.05 s does not increase"), std::string::npos) << e;
  e = with_log("Time,Acc,GyroX,Height\n0.0,1.0,0.0,100\n");
  EXPECT_NE(e.find("channels.box_a.column: " + log.string() + " (line 1) has no column 'AccAbs' (its columns: Time, Acc, "
                   "GyroX, Height)"),
            std::string::npos)
      << e;
  e = with_log(head);
  EXPECT_NE(e.find("no data rows after the header"), std::string::npos) << e;
  // the map: an unknown key, a bad separator, a units check that fails
  std::ofstream(map) << map_text("{separator: '|'}", "{column: Time, colour: red}");
  e = with_log(head + "0.0,1.0,0.0,100\n");
  EXPECT_NE(e.find("format.separator: '|' is not a separator"), std::string::npos) << e;
  EXPECT_NE(e.find("time.colour"), std::string::npos) << e;
  std::ofstream(map) << map_text("{separator: ',', header_lines: 2, units_line: 2}", "{column: Time}");
  e = with_log(head + "s,g,rad/s,ft\n0.0,1.0,0.0,100\n");
  EXPECT_NE(e.find(":2:5: channels.box_p.raw_unit: column 'GyroX' is in 'rad/s' here, the map says '°/s'"),
            std::string::npos)
      << e;
  // a clock time that is not one
  std::ofstream(map) << map_text("{separator: ','}", "{column: Time, format: clock}");
  e = with_log(head + "12:00:00.000,1.0,0.0,100\n12:61:00.000,1.0,0.0,100\n");
  EXPECT_NE(e.find(":3:1: time: '12:61:00.000' is not a clock time"), std::string::npos) << e;
  // the command: exit 2, nothing written
  const auto r = test::run_icarus("import " + log.string() + " --map " + map.string() + " -o " + (d.p / "rec").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(d.p / "rec"));
}

// The bundled campaigns (scripts/make-drop-campaign.sh): each raw log with its map
// imports to the bundled record, times, values, observations and time zero alike.
// `icarus check MAP` reads an import map as import does, without its log: the bundled
// maps pass; a bad one is refused at each key's line and column, exit 2.
TEST(Import, CheckReadsAMapWithoutItsLog) {
  for (const std::string stem : {"drop-1", "pop-3", "release-1"}) {
    const test::CmdResult r = test::run_icarus("check " + src("testdata/logs/" + stem + "-map.yaml"));
    EXPECT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("ok (import map)"), std::string::npos) << r.out;
  }
  Dir d("check-map");
  std::ofstream(d.p / "map.yaml") << "schema: icarus-import/1\nformat: {separator: ';'}\ntime: {column: Zeit, format: clok}\n"
                                     "record: {id: x, kind: drop, case: "
                                  << src("configs/cases/drop-test-c9.yaml")
                                  << "}\nchannels:\n  a: {column: A, quantity: specific_force, body: payloadd, axis: "
                                     "magnitude, unit: g, sigma: 0.1}\n";
  const test::CmdResult r = test::run_icarus("check " + (d.p / "map.yaml").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("map.yaml:3:30: time.format: unknown time format 'clok'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("map.yaml:6:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("channels.a.body: the model has no body 'payloadd'"), std::string::npos) << r.out;
}

TEST(Import, TheBundledLogsImportToTheBundledRecords) {
  // the one-canopy campaign's three drops and the population campaign's five
  for (int i = 1; i <= 8; ++i) {
    const bool pop = i > 3;
    const int d = pop ? i - 3 : i;
    const std::string stem = (pop ? "testdata/logs/pop-" : "testdata/logs/drop-") + std::to_string(d);
    const fit::ImportResult res = fit::import_log(src(stem + ".csv"), src(stem + "-map.yaml"));
    const fit::TestRecord bundled = fit::load_record(
        src((pop ? "testdata/records/drop-population-" : "testdata/records/drop-c9-campaign-") + std::to_string(d)));
    EXPECT_EQ(res.record.id, bundled.id);
    EXPECT_EQ(res.record.time_zero_s, bundled.time_zero_s);
    expect_same(bundled, res.record, 1e-9);  // telemetry.csv keeps 9 decimals of time
    ASSERT_EQ(res.record.observations.size(), bundled.observations.size());
    for (std::size_t j = 0; j < bundled.observations.size(); ++j)
      EXPECT_EQ(res.record.observations[j].value, bundled.observations[j].value) << bundled.observations[j].name;
    EXPECT_EQ(fs::canonical(res.record.case_path), fs::canonical(bundled.case_path));
  }
  {  // the drop logged from before its release: its time from the detected release
    const fit::ImportResult res = fit::import_log(src("testdata/logs/release-1.csv"), src("testdata/logs/release-1-map.yaml"));
    const fit::TestRecord bundled = fit::load_record(src("testdata/records/drop-c9-release-1"));
    EXPECT_EQ(res.record.time_zero_s, 0.0);
    expect_same(bundled, res.record, 1e-9);
    ASSERT_EQ(res.dropped.size(), 1u);  // the duplicated instant 25 s before the release
    EXPECT_NE(res.dropped[0].find("release-1.csv:104:1: time:"), std::string::npos) << res.dropped[0];
    ASSERT_TRUE(res.release_s);
    EXPECT_NEAR(*res.release_s, 30.0, 0.05) << "within a sample of the release, despite the knock after it";
  }
}
}  // namespace import_tests
