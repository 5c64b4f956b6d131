// Synthetic records that look real (issue "Honest uncertainty"): correlated errors in
// `icarus synth`, each per channel in the channel spec. Each is checked on the
// difference between a noisy and a noise-free record of the same model, against the
// statistic that defines it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>

#include "fit/adequacy.hpp"
#include "fit/bootstrap.hpp"
#include "fit/problem.hpp"
#include "fit/random.hpp"
#include "fit/record.hpp"
#include "fit/solve.hpp"
#include "fit/spec.hpp"
#include "fit/uncertainty.hpp"
#include "fit/synth.hpp"
#include "sim/config/loader.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace synth_noise_tests {

using namespace icarus;
using icarus::test::src;

// fit/random.hpp (issue 34: the same bytes with any standard library): on a libstdc++
// build its draws are libstdc++'s own, draw for draw and bit for bit (so the records and
// fits made with std::normal_distribution keep their bytes), through 200,000 normals,
// uniforms and integers in ranges that take Lemire's rejection branch (n near 2^63); on
// any build the normals have mean 0 and variance 1 and the integers of [0, 10) each
// their tenth, within 4 standard errors.
TEST(PortableRandom, TheDrawsAreLibstdcxxsOwnAndHaveTheirMoments) {
  const int N = 200000;
  std::seed_seq seq{7u, 0u, 42u, 1u};
  std::mt19937_64 a(seq), b(seq);
  fit::random::StandardNormal mine;
  double m = 0.0, v = 0.0;
  std::vector<int> count(10, 0);
  std::mt19937_64 c(seq);
  for (int k = 0; k < N; ++k) {
    const double z = mine(a);
    m += z / N;
    v += z * z / N;
    ++count[static_cast<std::size_t>(fit::random::below(c, 10))];
  }
  EXPECT_LT(std::abs(m), 4.0 / std::sqrt(N));
  EXPECT_LT(std::abs(v - 1.0), 4.0 * std::sqrt(2.0 / N));
  for (int n : count) EXPECT_LT(std::abs(n - N / 10.0), 4.0 * std::sqrt(N * 0.1 * 0.9)) << n;
#if defined(__GLIBCXX__)
  std::mt19937_64 g1(seq), g2(seq);
  fit::random::StandardNormal ours;
  std::normal_distribution<double> theirs(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int differ = 0;
  for (int k = 0; k < N; ++k) {
    if (ours(g1) != theirs(g2)) ++differ;
    if (fit::random::canonical(g1) != u(g2)) ++differ;
    for (std::uint64_t n : {std::uint64_t{1}, std::uint64_t{7}, std::uint64_t{3000}, (std::uint64_t{1} << 63) + 12345}) {
      std::uniform_int_distribution<std::uint64_t> pick(0, n - 1);
      if (fit::random::below(g1, n) != pick(g2)) ++differ;
    }
    std::uniform_int_distribution<int> block(0, 2999);
    if (static_cast<int>(fit::random::below(g1, 3000)) != block(g2)) ++differ;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(g1(), g2());  // and the engines drew as many numbers
#else
  GTEST_SKIP() << "not libstdc++: the moments above are checked; the draw-for-draw identity is libstdc++'s";
#endif
}

namespace {

// The errors synth adds to one channel of the C-9 drop record (500 Hz, 0-6 s) with
// this noise: noisy minus exact, at the channel's sampled rows.
struct Errors {
  std::vector<double> t, e;
};
Errors errors_of(const fit::SynthNoise& noise, double sigma, std::uint64_t seed = 7) {
  const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/drop-c9.yaml"));
  spec.case_path = src("configs/cases/drop-test-c9.yaml");
  std::size_t c = 0;
  while (spec.channels[c].name != "payload_az") ++c;
  spec.channels[c].noise = noise;
  spec.channels[c].sigma = sigma;
  fit::SynthRequest req;
  req.seed = seed;
  const fit::TestRecord noisy = fit::synthesize(spec, m, m.nominal(), req);
  req.noise = false;
  const fit::TestRecord exact = fit::synthesize(spec, m, m.nominal(), req);
  Errors out;
  for (std::size_t i = 0; i < noisy.t_s.size(); ++i) {
    const double a = noisy.values[c][i], b = exact.values[c][i];
    if (std::isnan(a) || std::isnan(b)) continue;
    out.t.push_back(noisy.t_s[i]);
    out.e.push_back(a - b);
  }
  return out;
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double stdev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
double lag1(const std::vector<double>& v) {
  const double m = mean(v);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    den += (v[i] - m) * (v[i] - m);
    if (i) num += (v[i] - m) * (v[i - 1] - m);
  }
  return num / den;
}

}  // namespace

TEST(SynthNoise, Ar1ErrorsHaveTheirSigmaAndTheLagOneCorrelationOfTheirCorrelationTime) {
  fit::SynthNoise n;
  n.correlation_time_s = 0.01;  // at 500 Hz: phi = exp(-0.002 / 0.01) = 0.819
  const Errors er = errors_of(n, 0.5);
  ASSERT_EQ(er.e.size(), 3001u);
  const double phi = std::exp(-0.002 / 0.01);
  // n = 3001 samples of an AR(1) with phi 0.82: the effective sample size is
  // n (1 - phi) / (1 + phi) = 300, so the sample sd is within ~3 / sqrt(2 * 300) = 12 %
  // and the lag-1 estimate within ~3 sqrt((1 - phi^2) / n) = 3 %
  EXPECT_NEAR(stdev(er.e), 0.5, 0.12 * 0.5);
  EXPECT_NEAR(lag1(er.e), phi, 0.03);
  // white (the default): lag-1 near 0 (3 / sqrt(n) = 0.055)
  const Errors w = errors_of(fit::SynthNoise{}, 0.5);
  EXPECT_NEAR(lag1(w.e), 0.0, 0.055);
  EXPECT_NEAR(stdev(w.e), 0.5, 0.04 * 0.5);
}

TEST(SynthNoise, VibrationDriftAndQuantisationAreWhatTheSpecSays) {
  fit::SynthNoise n;
  n.vibration_hz = 37.0;
  n.vibration_amplitude = 0.8;
  n.drift_per_s = 0.05;
  const Errors er = errors_of(n, 0.1);
  // least squares of e on [1, t, sin(w t), cos(w t)]: drift slope and vibration amplitude
  const double w = 2.0 * 3.14159265358979323846 * 37.0;
  Eigen::MatrixXd X(er.e.size(), 4);
  Eigen::VectorXd y(er.e.size());
  for (std::size_t i = 0; i < er.e.size(); ++i) {
    X.row(i) << 1.0, er.t[i], std::sin(w * er.t[i]), std::cos(w * er.t[i]);
    y(i) = er.e[i];
  }
  const Eigen::VectorXd b = X.colPivHouseholderQr().solve(y);
  // white noise 0.1 over 3001 samples over 6 s: slope se 0.1 / (6 sqrt(3001 / 12)) = 0.001
  EXPECT_NEAR(b(1), 0.05, 0.005);
  EXPECT_NEAR(std::hypot(b(2), b(3)), 0.8, 0.02);  // amplitude se 0.1 sqrt(2 / 3001) = 0.003
  EXPECT_NEAR(b(0), 0.0, 0.02);                    // the drift starts at the first sample
  // quantisation: every noisy value is a multiple of the step
  fit::SynthNoise q;
  q.quantisation = 0.25;
  const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/drop-c9.yaml"));
  spec.case_path = src("configs/cases/drop-test-c9.yaml");
  spec.channels[0].noise = q;
  const fit::TestRecord r = fit::synthesize(spec, m, m.nominal(), fit::SynthRequest{});
  int checked = 0;
  for (double v : r.values[0])
    if (!std::isnan(v)) {
      EXPECT_NEAR(std::remainder(v, 0.25), 0.0, 1e-12) << v;
      ++checked;
    }
  EXPECT_EQ(checked, 3001);
}

TEST(SynthNoise, TheSpecReadsTheKeysAndARecordWritesThemBack) {
  const std::string yaml = R"(noise: {correlation_time_s: 0.02, vibration_hz: 50, vibration_amplitude: 0.3, drift_per_s: -0.01, quantisation: 0.05})";
  // through the file: a spec whose payload_az carries the block
  std::string text = test::slurp(src("testdata/specs/drop-c9.yaml"));
  const std::string key = "sigma: 0.2, lowpass_hz: 100, sampling: {rate_hz: 500, t_start_s: 0.0, t_end_s: 6.0}}\n  payload_q";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + std::string("sigma: 0.2, lowpass_hz: 100, ").size(), yaml + ", ");
  const std::string case_line = "case: ../../configs/cases/drop-test-c9.yaml";
  text.replace(text.find(case_line), case_line.size(), "case: " + src("configs/cases/drop-test-c9.yaml"));
  const auto dir = std::filesystem::temp_directory_path() / ("icarus_synthnoise_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "spec.yaml") << text;
  const fit::TestRecord spec = fit::load_record_spec((dir / "spec.yaml").string());
  const fit::SynthNoise* got = nullptr;
  for (const auto& c : spec.channels)
    if (c.name == "payload_az") got = &c.noise;
  ASSERT_TRUE(got);
  EXPECT_EQ(got->correlation_time_s, 0.02);
  EXPECT_EQ(got->vibration_hz, 50.0);
  EXPECT_EQ(got->vibration_amplitude, 0.3);
  EXPECT_EQ(got->drift_per_s, -0.01);
  EXPECT_EQ(got->quantisation, 0.05);
  // an amplitude without its frequency is an error of the file
  std::string bad = text;
  bad.replace(bad.find("vibration_hz: 50, "), 18, "");
  std::ofstream(dir / "bad.yaml") << bad;
  EXPECT_THROW(fit::load_record_spec((dir / "bad.yaml").string()), std::exception);
  std::filesystem::remove_all(dir);
}

// Coverage under correlated errors: 20 drop records of the C-9 system with AR(1)
// errors (correlation time 0.02 s: phi = 0.90 at the 500 Hz channels, several samples)
// and small accelerometer biases the spec does not fit (0.02 g against sigma 0.2 g),
// fitted for k_RC and n. The default method (`auto`) sees the residuals fail the
// whiteness tests and takes the Newey-West sandwich; the classic s^2 (J^T J)^-1
// intervals, computed from the same fits, assume white residuals: with phi = 0.9 the
// variance of a mean is (1 + phi) / (1 - phi) = 19 times the white one, so they are
// about 4 times too narrow and cover the truth about 1 time in 3.
TEST(SynthNoise, TheDefaultIntervalsCoverUnderAr1ErrorsWhereTheClassicOnesDoNot) {
#ifdef ICARUS_SANITIZED
  GTEST_SKIP() << "20 fits: the optimized build runs it";
#endif
  namespace fs = std::filesystem;
  const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
  ParameterSet truth = m.nominal();
  truth[Param::k_RC] = 135.0;
  truth[Param::n_RC] = 2.2;
  int classic[2] = {0, 0}, chosen[2] = {0, 0}, newey_west_chosen = 0;
  double width_ratio = 0.0;
  const fs::path dir = fs::temp_directory_path() / ("icarus_ar1_" + std::to_string(::getpid()));
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    fit::TestRecord spec = fit::load_record_spec(src("testdata/specs/drop-c9.yaml"));
    spec.case_path = src("configs/cases/drop-test-c9.yaml");
    spec.id = "ar1";
    for (auto& c : spec.channels) {
      c.noise.correlation_time_s = 0.02;
      if (c.sensor.quantity == fit::Quantity::specific_force) c.noise.bias = 0.02;
    }
    fit::SynthRequest req;
    req.seed = seed;
    fs::remove_all(dir);
    fit::write_record(fit::synthesize(spec, m, truth, req), (dir / "rec").string(), {});
    std::ofstream(dir / "fit.yaml") << "schema: icarus-fit/1\nname: ar1\ntests:\n  - record: " << (dir / "rec").string()
                                    << R"(
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
channels:
  default: {window_s: [0.0, 3.0]}
optimizer: {threads: 2}
)";
    const fit::FitSpec fs_spec = fit::load_fit_spec((dir / "fit.yaml").string());
    const fit::FitRun run = fit::run_fit(fs_spec, fit::load_tests(fs_spec), fit::Progress());
    ASSERT_TRUE(run.result.usable) << "seed " << seed;
    const fit::FitProblem& p = *run.problem;
    std::vector<double> r(static_cast<std::size_t>(p.num_residuals()));
    p.residuals(run.result.z.data(), r.data(), 2);
    std::vector<double> J(r.size() * static_cast<std::size_t>(p.num_params()));
    p.jacobian(run.result.z.data(), r.data(), J.data(), 2);
    // the default method, decided as `icarus fit` decides it
    const fit::Adequacy ad = fit::assess_adequacy(p, r, fit::informative_residuals(r, J, p.num_params()) - p.num_params());
    bool any_correlated = false;
    for (const auto& c : ad.channels) any_correlated |= !c.white;
    const fit::Uncertainty uc = fit::estimate_uncertainty(p, run.result.z, r, J, fit::IntervalMethod::classic);
    const fit::Uncertainty ud =
        fit::estimate_uncertainty(p, run.result.z, r, J, fit::IntervalMethod::automatic, any_correlated);
    newey_west_chosen += ud.method == fit::IntervalMethod::newey_west;
    for (int j = 0; j < p.num_params(); ++j) {
      const double v = p.free_params()[j].label == "k_RC" ? 135.0 : 2.2;
      classic[j] += uc.ci95[j].first <= v && v <= uc.ci95[j].second;
      chosen[j] += ud.ci95[j].first <= v && v <= ud.ci95[j].second;
      width_ratio += ud.std_error[j] / uc.std_error[j] / 40.0;
    }
  }
  fs::remove_all(dir);
  std::cout << "coverage under AR(1) errors and unfitted biases: default (newey_west " << newey_west_chosen
            << "/20) k_RC " << chosen[0] << "/20, n " << chosen[1] << "/20; classic k_RC " << classic[0] << "/20, n "
            << classic[1] << "/20; mean width ratio " << width_ratio << "\n";
  EXPECT_EQ(newey_west_chosen, 20);
  for (int j = 0; j < 2; ++j) {
    // at a true coverage of 0.95, 16 or fewer of 20 has probability 1.6 %
    EXPECT_GE(chosen[j], 17) << j;
    // at the classic's ~1/3, 12 or more of 20 has probability 1.3 %
    EXPECT_LE(classic[j], 11) << j;
  }
}

namespace {
// A fitted C-9 drop record (k_RC and n over the opening) with white or AR(1) errors.
struct FittedDrop {
  std::filesystem::path dir;
  fit::FitSpec spec;
  std::vector<std::pair<fit::TestRecord, Model>> tests;
  fit::FitRun run;
  std::vector<double> r, J;
  FittedDrop(const std::string& name, double correlation_time_s) {
    namespace fs = std::filesystem;
    dir = fs::temp_directory_path() / ("icarus_boot_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
    ParameterSet truth = m.nominal();
    truth[Param::k_RC] = 135.0;
    fit::TestRecord s = fit::load_record_spec(src("testdata/specs/drop-c9.yaml"));
    s.case_path = src("configs/cases/drop-test-c9.yaml");
    s.id = name;
    for (auto& c : s.channels) c.noise.correlation_time_s = correlation_time_s;
    fit::SynthRequest req;
    req.seed = 11;
    fit::write_record(fit::synthesize(s, m, truth, req), (dir / "rec").string(), {});
    std::ofstream(dir / "fit.yaml") << "schema: icarus-fit/1\nname: " << name << "\ntests:\n  - record: "
                                    << (dir / "rec").string() << R"(
parameters:
  - {id: k_RC, lower: 50, upper: 300, scale: 1}
  - {id: n, lower: 0.5, upper: 4, scale: 0.01}
channels:
  default: {window_s: [0.0, 2.0]}
optimizer: {threads: 1}
)";
    spec = fit::load_fit_spec((dir / "fit.yaml").string());
    tests = fit::load_tests(spec);
    run = fit::run_fit(spec, tests, fit::Progress());
    const fit::FitProblem& p = *run.problem;
    r.assign(static_cast<std::size_t>(p.num_residuals()), 0.0);
    p.residuals(run.result.z.data(), r.data(), 1);
    J.assign(r.size() * static_cast<std::size_t>(p.num_params()), 0.0);
    p.jacobian(run.result.z.data(), r.data(), J.data(), 1);
  }
  ~FittedDrop() { std::filesystem::remove_all(dir); }
  fit::Uncertainty classic() const {
    return fit::estimate_uncertainty(*run.problem, run.result.z, r, J, fit::IntervalMethod::classic);
  }
};
}  // namespace

TEST(Bootstrap, BlockLengthsFollowTheCorrelationAndTheResultDoesNotDependOnTheThreads) {
  EXPECT_EQ(fit::bootstrap_block_length(3000, 0.0), 1);
  EXPECT_EQ(fit::bootstrap_block_length(3000, -0.3), 1);
  // rho 0.9: alpha = 4 0.81 / (0.01 3.61) = 89.75, l = 1.1447 (89.75 3000)^(1/3) = 73.8
  EXPECT_EQ(fit::bootstrap_block_length(3000, 0.9), 74);
  EXPECT_EQ(fit::bootstrap_block_length(10, 0.97), 10);  // at most the block
  const FittedDrop d("threads", 0.0);
  ASSERT_TRUE(d.run.result.usable);
#ifdef ICARUS_SANITIZED
  const int n = 2;  // the same code paths, two refits each
#else
  const int n = 20;
#endif
  const fit::BootstrapResult a = fit::moving_block_bootstrap(d.run, d.r, n, 5, 1, fit::Progress());
  const fit::BootstrapResult b = fit::moving_block_bootstrap(d.run, d.r, n, 5, 2, fit::Progress());
  EXPECT_EQ(a.failed, 0);
  ASSERT_EQ(a.samples.size(), 2u);
  EXPECT_EQ(a.samples, b.samples);  // bitwise: replicate b draws from its own stream
  const fit::BootstrapResult c = fit::moving_block_bootstrap(d.run, d.r, n, 6, 2, fit::Progress());
  EXPECT_NE(a.samples, c.samples);  // another seed, other replicates
}

// On white errors the bootstrap's standard errors agree with the classic ones; on AR(1)
// errors (phi 0.82 at 500 Hz) its blocks carry the correlation and its standard errors
// grow with it, as the classic ones do not.
TEST(Bootstrap, StandardErrorsMatchTheClassicOnWhiteErrorsAndGrowUnderCorrelatedOnes) {
#ifdef ICARUS_SANITIZED
  GTEST_SKIP() << "80 refits: the optimized build runs it";
#endif
  const FittedDrop white("white", 0.0), ar1("ar1", 0.01);
  ASSERT_TRUE(white.run.result.usable && ar1.run.result.usable);
  const fit::Uncertainty uw = white.classic(), ua = ar1.classic();
  const fit::BootstrapResult bw = fit::moving_block_bootstrap(white.run, white.r, 40, 1, 2, fit::Progress());
  const fit::BootstrapResult ba = fit::moving_block_bootstrap(ar1.run, ar1.r, 40, 1, 2, fit::Progress());
  for (int j = 0; j < 2; ++j) {
    std::cout << "bootstrap / classic se, white " << bw.std_error[j] / uw.std_error[j] << ", AR(1) "
              << ba.std_error[j] / ua.std_error[j] << "\n";
    // 40 replicates: the sample sd is within ~3 / sqrt(80) = 34 % of its expectation
    EXPECT_NEAR(bw.std_error[j] / uw.std_error[j], 1.0, 0.35) << j;
    // (1 + phi) / (1 - phi) = 10 for phi 0.82: the se of a mean grows ~3 times; the
    // Bartlett-rate blocks catch part of it (measured 1.68 and 2.02 since the fill by
    // distance, docs P-11; 1.5 is above the white case's band, 1 + 0.35)
    EXPECT_GT(ba.std_error[j] / ua.std_error[j], 1.5) << j;
    EXPECT_LT(ba.ci95[j].first, ba.ci95[j].second);
  }
  EXPECT_GT(*std::max_element(ba.block_lengths.begin(), ba.block_lengths.end()), 10);
  EXPECT_EQ(*std::max_element(bw.block_lengths.begin(), bw.block_lengths.end()) <= 3, true);
}
}  // namespace synth_noise_tests

namespace synth_noise_tests {

// docs/fitting.md "System validation": the consider covariance of a held value. For a linear
// model r_i = (a + b t_i + c t_i^2 - y_i) / sigma fitted in (a, b) with c held, the
// least-squares estimate moves with c by exactly S = d(a, b)/dc, so refitting with c
// moved by dc (an independent normal-equations solve) moves it by S dc, and the carried
// covariance is S var(c) S^T: checked against those refits.
TEST(HeldCovariance, TheConsiderCovarianceIsHowTheEstimateMovesWithTheHeldValue) {
  const int N = 50;
  const double sigma = 0.3, var_c = 0.04;
  std::vector<double> t(N), J(2 * N), Jh(N);
  for (int i = 0; i < N; ++i) {
    t[i] = 0.1 * i;
    J[2 * i] = 1.0 / sigma;
    J[2 * i + 1] = t[i] / sigma;
    Jh[i] = t[i] * t[i] / sigma;
  }
  // the refit: minimise sum (a + b t + c t^2 - y)^2 over (a, b), y = 0, at c and c + dc
  auto refit = [&](double c) {
    Eigen::MatrixXd A(N, 2);
    Eigen::VectorXd rhs(N);
    for (int i = 0; i < N; ++i) {
      A(i, 0) = 1.0;
      A(i, 1) = t[i];
      rhs[i] = -c * t[i] * t[i];
    }
    return Eigen::VectorXd(A.colPivHouseholderQr().solve(rhs));
  };
  const double dc = 0.5;
  const Eigen::VectorXd S = (refit(1.0 + dc) - refit(1.0)) / dc;
  Eigen::MatrixXd C(1, 1);
  C(0, 0) = var_c;
  const Eigen::MatrixXd got = fit::consider_covariance_z(J, 2, Jh, C);
  const Eigen::MatrixXd want = S * var_c * S.transpose();
  ASSERT_EQ(got.rows(), 2);
  EXPECT_LT((got - want).norm(), 1e-10 * want.norm()) << got << "\nvs\n" << want;
  // a held value the residuals do not depend on carries nothing
  EXPECT_LT(fit::consider_covariance_z(J, 2, std::vector<double>(N, 0.0), C).norm(), 1e-300);
}

}  // namespace synth_noise_tests
