// Fit adequacy (fit/adequacy.hpp): the chi-square test of SSR against its degrees of
// freedom and the whiteness tests per channel, on residual vectors of known law laid
// out as a real fit's (the bundled sled-300kt record, escape phase).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include <cmath>
#include <random>

#include <unsupported/Eigen/SpecialFunctions>

#include "fit/adequacy.hpp"
#include "fit/uncertainty.hpp"
#include "fit/solve.hpp"
#include "sim/config/loader.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace adequacy_tests {

namespace {
using namespace icarus;

struct Layout {
  fit::FitSpec spec;
  std::unique_ptr<fit::FitProblem> problem;
  Layout() {
    spec = fit::load_fit_spec(test::src("configs/fits/sled-300kt-catapult.yaml"));
    std::vector<std::pair<fit::TestRecord, Model>> tests;
    for (const auto& t : spec.tests) {
      fit::TestRecord rec = fit::load_record(t.record_dir);
      Model m = config::load_case(rec.case_path);
      tests.push_back({std::move(rec), std::move(m)});
    }
    problem = std::make_unique<fit::FitProblem>(spec, tests);
  }
  int n() const { return problem->num_residuals(); }
  int dof() const { return n() - problem->num_params(); }
};

// AR(1) with unit marginal variance, restarted for each channel: r_i = phi r_{i-1} + e
std::vector<double> ar1(const fit::FitProblem& p, double phi, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> r(static_cast<std::size_t>(p.num_residuals()));
  const auto& info = p.residual_info();
  double prev = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const bool restart = i == 0 || info[i].channel != info[i - 1].channel || info[i].test != info[i - 1].test;
    prev = restart ? z(rng) : phi * prev + std::sqrt(1.0 - phi * phi) * z(rng);
    r[i] = scale * prev;
  }
  return r;
}
}  // namespace

TEST(Adequacy, WhiteNoiseOfTheStatedSigmaPassesEveryTest) {
  const Layout L;
  // 0.1 % tests on ~10 channels and the chi-square: a false alarm has probability ~1 %
  // per seed; two fixed seeds
  for (unsigned seed : {11u, 12u}) {
    const fit::Adequacy a = fit::assess_adequacy(*L.problem, ar1(*L.problem, 0.0, 1.0, seed), L.dof());
    EXPECT_NEAR(a.s2, 1.0, 5.0 * std::sqrt(2.0 / L.dof())) << seed;
    EXPECT_TRUE(a.chi_square_passes) << a.p_upper;
    EXPECT_TRUE(a.adequate()) << (a.warnings.empty() ? "" : a.warnings.front());
    for (const auto& c : a.channels) {
      EXPECT_NEAR(c.durbin_watson, 2.0 * (1.0 - c.lag1_autocorrelation), 4.0 / c.n + 0.05);
      EXPECT_NEAR(c.rms_over_sigma, 1.0, 5.0 / std::sqrt(2.0 * c.n));
    }
  }
}

TEST(Adequacy, ChiSquareFlagsAnS2Of700ButNotOf1) {
  const Layout L;
  const fit::Adequacy bad = fit::assess_adequacy(*L.problem, ar1(*L.problem, 0.0, std::sqrt(700.0), 3), L.dof());
  EXPECT_NEAR(bad.s2, 700.0, 50.0);
  EXPECT_FALSE(bad.chi_square_passes);
  EXPECT_LT(bad.p_upper, 1e-100);
  ASSERT_FALSE(bad.warnings.empty());
  EXPECT_NE(bad.warnings.front().find("far above"), std::string::npos);
  EXPECT_FALSE(bad.adequate());
  // sigmas overstated fourfold: the lower tail
  const fit::Adequacy low = fit::assess_adequacy(*L.problem, ar1(*L.problem, 0.0, 0.25, 3), L.dof());
  EXPECT_FALSE(low.chi_square_passes);
  EXPECT_NE(low.warnings.front().find("far below"), std::string::npos);
}

// Chi-square tail against a textbook value: P(chi^2_10 >= 18.307) = 0.05.
TEST(Adequacy, ChiSquareTailMatchesTheTable) {
  EXPECT_NEAR(Eigen::numext::igammac(5.0, 18.307 / 2.0), 0.05, 1e-4);
}

TEST(Adequacy, CorrelatedResidualsAreFlaggedWithTheirEffectiveSampleSize) {
  const Layout L;
  const double phi = 0.8;  // an AR(1) of correlation time 4.5 samples
  const fit::Adequacy a = fit::assess_adequacy(*L.problem, ar1(*L.problem, phi, 1.0, 5), L.dof());
  EXPECT_FALSE(a.adequate());
  int flagged = 0;
  for (const auto& c : a.channels) {
    if (c.n < 300) continue;
    // rho_1 estimates phi within 4 standard errors sqrt((1 - phi^2) / n) (plus its
    // small-sample bias, ~(1 + 4 phi) / n); n_eff / n = (1 - rho) / (1 + rho) moves by
    // 2 / (1 + phi)^2 per unit of rho
    const double se_rho = std::sqrt((1 - phi * phi) / c.n);
    EXPECT_NEAR(c.lag1_autocorrelation, phi, 4.0 * se_rho + (1 + 4 * phi) / c.n);
    EXPECT_NEAR(c.n_effective / c.n, (1 - phi) / (1 + phi),
                2.0 / ((1 + phi) * (1 + phi)) * (4.0 * se_rho + (1 + 4 * phi) / c.n));
    flagged += !c.white;
  }
  EXPECT_GT(flagged, 0);
  EXPECT_NE(a.warnings.back().find("not white noise"), std::string::npos);
}

// The Newey-West sandwich on the mean of an AR(1) series (J a column of ones): the
// variance of the sample mean is (1/n) (1 + phi) / (1 - phi) for unit marginal variance
// (to O(1/n^2)). Over 200 series the HAC estimate finds it (the Bartlett kernel is
// biased low by a few percent at this n); the classic s^2 (J^T J)^-1 = s^2 / n misses
// it by the factor (1 + phi) / (1 - phi) = 9.
TEST(Sandwich, NeweyWestFindsTheVarianceOfAnAutocorrelatedMean) {
  const int n = 2000, series = 200;
  const double phi = 0.8;
  std::mt19937_64 rng(21);
  std::normal_distribution<double> z(0.0, 1.0);
  const Eigen::MatrixXd J = Eigen::MatrixXd::Ones(n, 1);
  double hac = 0, classic = 0, means2 = 0;
  for (int s = 0; s < series; ++s) {
    std::vector<double> r(n);
    double prev = z(rng), mean = 0;
    for (int i = 0; i < n; ++i) {
      prev = i == 0 ? prev : phi * prev + std::sqrt(1 - phi * phi) * z(rng);
      r[i] = prev;
      mean += prev / n;
    }
    means2 += mean * mean / series;
    // residuals about the fitted mean, as a fit sees them
    for (double& v : r) v -= mean;
    double ssr = 0;
    for (double v : r) ssr += v * v;
    classic += ssr / (n - 1) / n / series;
    hac += fit::hac_middle(J, r, {{0, n}})(0, 0) / (double(n) * n) / series;
  }
  const double truth = (1 + phi) / (1 - phi) / n;
  EXPECT_NEAR(means2 / truth, 1.0, 0.3);  // the Monte Carlo itself: 3 standard errors sqrt(2 / 200)
  // HAC: 0.87 of the truth here (the Bartlett kernel at phi = 0.8); 0.8 to 1.0 allowed
  EXPECT_NEAR(hac / truth, 0.9, 0.1);
  EXPECT_NEAR(classic / truth, 1.0 / 9.0, 0.02);
}

// On white residuals the sandwich agrees with the classic estimate within 15 %.
TEST(Sandwich, AgreesWithTheClassicIntervalOnWhiteResiduals) {
  const int n = 3000;
  std::mt19937_64 rng(22);
  std::normal_distribution<double> z(0.0, 1.0);
  Eigen::MatrixXd J(n, 2);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    J(i, 0) = 1.0;
    J(i, 1) = std::sin(0.01 * i);
    r[i] = z(rng);
  }
  std::vector<int> bw;
  const Eigen::MatrixXd omega = fit::hac_middle(J, r, {{0, n / 2}, {n / 2, n}}, &bw);
  const Eigen::MatrixXd inv = (J.transpose() * J).inverse();
  const Eigen::MatrixXd sandwich = inv * omega * inv;
  double ssr = 0;
  for (double v : r) ssr += v * v;
  const Eigen::MatrixXd classic = inv * (ssr / (n - 2));
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(std::sqrt(sandwich(k, k) / classic(k, k)), 1.0, 0.15) << k;
  ASSERT_EQ(bw.size(), 2u);
  for (int L : bw) EXPECT_LE(L, 3);  // rho_1 ~ 0: the plug-in bandwidth is a lag or two
}

// Issue 34: the README's first fit (configs/fits/sled-300kt-catapult.yaml on the bundled
// sled record) is adequate (`--require-adequate` exits 0) and each shared parameter's 95 %
// interval holds the record's truth (testdata/README.md). With the x and y accelerometer
// biases left unfitted it was not (s^2 1.09; CF_S_scale's interval missed 1.05).
TEST(Adequacy, TheReadmesFirstFitIsAdequateAndHoldsTheTruth) {
  const std::filesystem::path d = test::temp_dir("readme_fit");
  const auto r = test::run_icarus_in(test::src(""), "fit configs/fits/sled-300kt-catapult.yaml --no-report -q "
                                                    "--require-adequate -o " + (d / "fit").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(d / "fit" / "fit.json"));
  EXPECT_TRUE(j["adequacy"]["adequate"].get<bool>());
  const std::vector<std::pair<std::string, double>> truth = {{"T_C_scale", 1.03}, {"T_R_scale", 0.96},
                                                             {"F_ADART", 560.0},  {"CF_S_scale", 1.05},
                                                             {"k_DC", 46.0},      {"k_SDC", 850.0}};
  int checked = 0;
  for (const auto& p : j["parameters"])
    for (const auto& [id, value] : truth)
      if (p["id"] == id) {
        EXPECT_LE(p["ci95"][0].get<double>(), value) << id;
        EXPECT_GE(p["ci95"][1].get<double>(), value) << id;
        ++checked;
      }
  EXPECT_EQ(checked, 6);
  std::filesystem::remove_all(d);
}
}  // namespace adequacy_tests
