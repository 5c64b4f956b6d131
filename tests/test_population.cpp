// A campaign's population (issue 35, item 15; fit/population.*, docs/fitting.md "A
// campaign's population"): the random-effects estimates against their closed forms and
// their coverage, the population file read back and refused when bad, a campaign of
// five canopies fitted from nominal giving its population back, and a Monte Carlo
// drawing from it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <tuple>
#include <fmt/format.h>
#include <vector>

#include "fit/population.hpp"
#include "fit/record.hpp"
#include "fit/spec.hpp"
#include "fit/sweep.hpp"
#include "fit/validated.hpp"
#include "fit/synth.hpp"
#include "sim/config/loader.hpp"
#include "sim/config/yaml_reader.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace population_tests {

using namespace icarus;
using test::src;
namespace fs = std::filesystem;

// Equal variances v: REML's tau^2 is the sample variance less v (k - 1 in its
// denominator), the mean the plain mean, Q(tau^2) = S / (v + tau^2) with S the sum of
// squares, so the Q-profile's ends are S / chi2_{k-1}(0.975 or 0.025) - v in closed form
// (chi-square quantiles of 4 degrees of freedom: 11.1433, 0.48442).
TEST(RandomEffects, EqualVariancesHaveTheClosedForm) {
  const std::vector<double> y = {1, 2, 3, 4, 5}, v(5, 0.5);
  const fit::RandomEffects re = fit::random_effects(y, v);
  EXPECT_NEAR(re.tau * re.tau, 2.5 - 0.5, 1e-8);
  EXPECT_NEAR(re.mean, 3.0, 1e-12);
  // Hartung-Knapp: q = sum w (y - mu)^2 / (k - 1) = (10 / 2.5) / 4 = 1, se = sqrt(2.5 / 5)
  EXPECT_NEAR(re.mean_se, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(re.mean_ci95.first, 3.0 - 2.776445 * std::sqrt(0.5), 1e-5);  // t_4(0.975)
  EXPECT_NEAR(re.Q, 20.0, 1e-12);
  EXPECT_NEAR(re.Q_p, 4.99399e-4, 1e-8);  // P(chi2_4 > 20) = exp(-10) (1 + 10)
  EXPECT_NEAR(re.I2, 0.8, 1e-12);
  EXPECT_NEAR(re.tau_ci95.first, std::sqrt(10.0 / 11.143287 - 0.5), 1e-5);
  EXPECT_NEAR(re.tau_ci95.second, std::sqrt(10.0 / 0.4844186 - 0.5), 1e-4);
  EXPECT_NEAR(re.predictive_sd, std::sqrt(2.0 + 0.5), 1e-8);
}

// Tests that agree within their own errors: no spread between them (tau 0), an interval
// from 0, and the mean the inverse-variance mean; the REML optimum a stationary point
// when tau > 0 (unequal variances, no closed form).
TEST(RandomEffects, NoSpreadGivesTauZeroAndTheOptimumIsStationary) {
  const std::vector<double> y = {10.0, 10.1, 9.95, 10.05}, v = {0.04, 0.09, 0.01, 0.0625};
  const fit::RandomEffects h = fit::random_effects(y, v);
  EXPECT_EQ(h.tau, 0.0);
  EXPECT_EQ(h.tau_ci95.first, 0.0);
  EXPECT_GT(h.tau_ci95.second, 0.0);
  double sw = 0, swy = 0;
  for (std::size_t i = 0; i < y.size(); ++i) sw += 1 / v[i], swy += y[i] / v[i];
  EXPECT_NEAR(h.mean, swy / sw, 1e-12);
  const std::vector<double> y2 = {3.1, 7.4, 5.0, 9.8, 4.4, 6.6}, v2 = {0.3, 1.2, 0.5, 2.0, 0.8, 0.4};
  const fit::RandomEffects s = fit::random_effects(y2, v2);
  ASSERT_GT(s.tau, 0.5);
  const double t2 = s.tau * s.tau, d = 1e-4 * t2;
  const double slope = (fit::reml_log_likelihood(y2, v2, t2 + d) - fit::reml_log_likelihood(y2, v2, t2 - d)) / (2 * d);
  EXPECT_LT(std::abs(slope), 1e-5);
  EXPECT_LT(fit::reml_log_likelihood(y2, v2, 0.5 * t2), fit::reml_log_likelihood(y2, v2, t2));
  EXPECT_LT(fit::reml_log_likelihood(y2, v2, 2.0 * t2), fit::reml_log_likelihood(y2, v2, t2));
  // the Q-profile's ends are where Q meets the chi-square quantiles of 5 dof
  EXPECT_NEAR(fit::generalised_q(y2, v2, s.tau_ci95.first * s.tau_ci95.first), 12.8325, 1e-3);
  EXPECT_NEAR(fit::generalised_q(y2, v2, s.tau_ci95.second * s.tau_ci95.second), 0.831212, 1e-4);
  EXPECT_THROW(fit::random_effects({1.0}, {0.1}), std::invalid_argument);
  EXPECT_THROW(fit::random_effects({1.0, 2.0}, {0.1, 0.0}), std::invalid_argument);
}

// Coverage, the reason for the methods chosen: 4,000 campaigns of 8 tests with a true
// spread tau = 1 and unequal errors (se 0.3-1.0). The Q-profile interval of tau is exact
// under the model (95 %: the binomial se of a coverage over 4,000 is 0.34 %, so
// [93.6, 96.4] % is 4 se); the modified Hartung-Knapp interval of the mean is at least
// 95 % (conservative by construction); the plain normal interval with REML weights is
// shown low for k = 8 (the reason it is not used).
TEST(RandomEffects, TheIntervalsCoverAtTheirLevel) {
  std::mt19937_64 rng(35);
  std::normal_distribution<double> z(0.0, 1.0);
  const double mu = 10.0, tau = 1.0;
  const int campaigns = 4000, k = 8;
  int tau_in = 0, mean_in = 0, plain_in = 0;
  for (int c = 0; c < campaigns; ++c) {
    std::vector<double> y(k), v(k);
    for (int i = 0; i < k; ++i) {
      const double se = 0.3 + 0.1 * i;
      v[i] = se * se;
      y[i] = mu + tau * z(rng) + se * z(rng);
    }
    const fit::RandomEffects re = fit::random_effects(y, v);
    tau_in += re.tau_ci95.first <= tau && tau <= re.tau_ci95.second;
    mean_in += re.mean_ci95.first <= mu && mu <= re.mean_ci95.second;
    double sw = 0;
    for (int i = 0; i < k; ++i) sw += 1.0 / (v[i] + re.tau * re.tau);
    plain_in += std::abs(re.mean - mu) <= 1.959964 / std::sqrt(sw);
  }
  const double tau_cov = static_cast<double>(tau_in) / campaigns, mean_cov = static_cast<double>(mean_in) / campaigns;
  EXPECT_GT(tau_cov, 0.936);
  EXPECT_LT(tau_cov, 0.964);
  EXPECT_GT(mean_cov, 0.945);
  EXPECT_LT(static_cast<double>(plain_in) / campaigns, mean_cov);
}

namespace {
std::string population_text(const std::string& correlation) {
  return "schema: icarus-population/1\nfit: t\nparameters:\n"
         "  k_RC: {unit: ft, tests: 5, mean: 140, mean_se: 5, between_sd: 11, predictive_sd: 12, lower: 50, upper: 300}\n"
         "  n: {unit: '-', tests: 5, mean: 2.2, mean_se: 0.05, between_sd: 0.2, predictive_sd: 0.21, lower: 0.5, upper: 4}\n"
         "correlation:\n" + correlation;
}
}  // namespace

// A population file is what a Monte Carlo reads: its numbers read back, and a bad one
// refused with its file, line and key.
TEST(Population, AFileReadsBackAndABadOneIsRefusedAtItsLine) {
  const fs::path dir = test::temp_dir("population_file");
  fs::create_directories(dir);
  std::ofstream(dir / "good.yaml") << population_text("  - [1, -0.4]\n  - [-0.4, 1]\n");
  const fit::PopulationDraw d = fit::load_population((dir / "good.yaml").string());
  ASSERT_EQ(d.ids.size(), 2u);
  EXPECT_EQ(d.ids[0], "k_RC");
  EXPECT_EQ(d.mean[1], 2.2);
  EXPECT_EQ(d.sd[0], 12.0);
  EXPECT_NEAR(d.covariance()[0][1], -0.4 * 12 * 0.21, 1e-12);
  auto refused = [&](const std::string& name, const std::string& text, const std::string& needle) {
    std::ofstream(dir / name) << text;
    try {
      fit::load_population((dir / name).string());
      ADD_FAILURE() << name << " was accepted";
    } catch (const config::ConfigException& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name + ":"), std::string::npos) << e.what();
    }
  };
  refused("asym.yaml", population_text("  - [1, -0.4]\n  - [0.3, 1]\n"), "not symmetric");
  refused("rho.yaml", population_text("  - [1, 1.5]\n  - [1.5, 1]\n"), "correlation[0][1]");
  refused("rows.yaml", population_text("  - [1, 0]\n"), "expected 2 rows");
  refused("unknown.yaml", "schema: icarus-population/1\nparameters:\n  k_XX: {mean: 1, predictive_sd: 1}\n",
          "not a model parameter");
  refused("outside.yaml", "schema: icarus-population/1\nparameters:\n  k_RC: {mean: 400, predictive_sd: 1, lower: 50, upper: 300}\n",
          "parameters.k_RC.mean");
  refused("negative.yaml", "schema: icarus-population/1\nparameters:\n  k_RC: {mean: 140, predictive_sd: -1}\n",
          "predictive_sd");
  refused("case.yaml", "schema: icarus-case/1\nname: x\n", "this file is a case");
  fs::remove_all(dir);
}

// A population is of a per-test model parameter over at least three tests: a shared
// parameter, a nuisance or two tests are refused at the parameter's key.
TEST(Population, OnlyAPerTestModelParameterOverThreeTestsHasOne) {
  const fs::path dir = test::temp_dir("population_spec");
  fs::create_directories(dir);
  auto refused = [&](int tests, const std::string& param, const std::string& needle) {
    const fs::path p = dir / "fit.yaml";
    std::ofstream f(p);
    f << "schema: icarus-fit/1\nname: t\ntests:\n";
    for (int i = 1; i <= tests; ++i) f << "  - record: " << src("testdata/records/drop-c9-campaign-" + std::to_string(i)) << "\n";
    f << "parameters:\n  - " << param << "\n";
    f.close();
    try {
      fit::load_fit_spec(p.string());
      ADD_FAILURE() << param << " with " << tests << " tests was accepted";
    } catch (const config::ConfigException& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("parameters[0].population"), std::string::npos) << e.what();
    }
  };
  refused(3, "{id: k_RC, population: true, lower: 50, upper: 300}", "per_test: true");
  refused(3, "{id: time_offset, population: true, lower: -0.1, upper: 0.1}", "per_test: true");
  refused(2, "{id: k_RC, per_test: true, population: true, lower: 50, upper: 300}", "at least 3 tests");
  refused(3, "{id: k_RC, per_test: true, population: maybe, lower: 50, upper: 300}", "expected true or false");
  fs::remove_all(dir);
}

// The worked case of the issue: five drops, each another canopy (fill distances 128,
// 152, 139, 147 and 126 ft; sample mean 138.4, sample sd 11.3), through the campaign's
// box (|f|, |omega|, baro, the 200 Hz peak, the tracked descent) with its noise, fitted
// from the nominal 150 ft with k_RC per drop and `population: true`, n and the drag-area
// scale shared. Each drop's k_RC comes back within 4 of its se; the drops' own errors
// (0.3-0.5 ft) being small beside the spread, the population's mean is their mean and
// its between-test sd their sample sd (REML with k - 1), both within 2 %, inside their
// intervals; population.yaml reads back as a Monte Carlo's population.
TEST(Population, ACampaignOfCanopiesGivesItsPopulationBack) {
#ifdef ICARUS_SANITIZED
  GTEST_SKIP() << "a fit of five drops (half a minute in the optimized build); the statistics run under the "
                  "sanitizers in RandomEffects.*";
#endif
  const fs::path dir = test::temp_dir("population_campaign");
  fs::create_directories(dir);
  const std::vector<double> k_true = {128.0, 152.0, 139.0, 147.0, 126.0};
  std::ofstream spec(dir / "fit.yaml");
  spec << "schema: icarus-fit/1\nname: population\ntests:\n";
  for (std::size_t i = 0; i < k_true.size(); ++i) {
    Model m = config::load_case(src("configs/cases/drop-test-c9.yaml"));
    ParameterSet p = m.nominal();
    p[Param::k_RC] = k_true[i];
    p[Param::n_RC] = 2.3;
    fit::TestRecord rs = fit::load_record_spec(src("testdata/specs/drop-c9-campaign.yaml"));
    rs.case_path = src("configs/cases/drop-test-c9.yaml");
    rs.id = "drop-" + std::to_string(i + 1);
    fit::SynthRequest req;
    req.noise = true;
    req.seed = 40 + i;
    const fs::path rec = dir / rs.id;
    fit::write_record(fit::synthesize(rs, m, p, req), rec.string(), {});
    spec << "  - record: " << rec.string() << "\n";
  }
  spec << "parameters:\n"
          "  - {id: k_RC, per_test: true, population: true, lower: 50, upper: 300, scale: 1}\n"
          "  - {id: n, lower: 0.5, upper: 4, scale: 0.01}\n"
          "  - {id: CDS_RC_scale, lower: 0.5, upper: 1.5, scale: 0.01}\n"
          "channels:\n  default: {window_s: [0.0, 8.0]}\noptimizer: {threads: 2}\n";
  spec.close();
  const fs::path out = dir / "out";
  const auto r = test::run_icarus("fit " + (dir / "fit.yaml").string() + " -q --no-report -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json fj = nlohmann::json::parse(test::slurp(out / "fit.json"));
  ASSERT_TRUE(fj.contains("population")) << fj.dump(1).substr(0, 2000);
  const auto& pk = fj["population"]["parameters"][0];
  EXPECT_EQ(pk["id"], "k_RC");
  ASSERT_EQ(pk["per_test"].size(), k_true.size());
  double mean = 0, var = 0;
  for (double k : k_true) mean += k / k_true.size();
  for (double k : k_true) var += (k - mean) * (k - mean) / (k_true.size() - 1);
  for (std::size_t i = 0; i < k_true.size(); ++i) {
    const auto& t = pk["per_test"][i];
    EXPECT_LE(std::abs(t["value"].get<double>() - k_true[i]), 4.0 * t["std_error"].get<double>()) << t.dump();
  }
  const double m_hat = pk["mean"].get<double>(), tau_hat = pk["between_sd"].get<double>();
  EXPECT_NEAR(m_hat, mean, 0.02 * mean);
  EXPECT_NEAR(tau_hat, std::sqrt(var), 0.02 * std::sqrt(var));
  EXPECT_LE(pk["mean_ci95"][0].get<double>(), mean);
  EXPECT_GE(pk["mean_ci95"][1].get<double>(), mean);
  EXPECT_LE(pk["between_sd_ci95"][0].get<double>(), std::sqrt(var));
  EXPECT_GE(pk["between_sd_ci95"][1].get<double>(), std::sqrt(var));
  EXPECT_GT(pk["I2"].get<double>(), 0.99);  // the spread is the canopies', not the fits'
  const fit::PopulationDraw d = fit::load_population((out / "population.yaml").string());
  ASSERT_EQ(d.ids, std::vector<std::string>{"k_RC"});
  EXPECT_DOUBLE_EQ(d.mean[0], m_hat);
  EXPECT_GT(d.sd[0], tau_hat);  // the predictive sd carries the mean's own uncertainty
  // the report shows it: a table and a forest plot
  ASSERT_EQ(test::run_icarus("report " + out.string() + " -q").status, 0);
  const std::string md = test::slurp(out / "report.md");
  EXPECT_NE(md.find("## Population of the tests"), std::string::npos);
  EXPECT_NE(md.find("plots/population-k_RC.svg"), std::string::npos);
  EXPECT_NE(test::slurp(out / "plots" / "population-k_RC.svg").find("population"), std::string::npos);
  EXPECT_NE(test::slurp(out / "report.html").find("id=\"population-table\""), std::string::npos);
  fs::remove_all(dir);
}

// The worked example of docs/drop-campaign.md ("A campaign of different canopies"): the
// bundled logs of five drops of five canopies drawn from k_RC ~ N(140 ft, 12 ft), n ~
// N(2.2, 0.2), CDS_RC_scale ~ N(1.0, 0.05) (scripts/make-drop-campaign.sh), fitted from
// nominal by the bundled spec with every canopy parameter, mass and clock lag per drop:
// the fit is at the noise (s^2 within 10 % of 1), every drop's five truths lie within 4 of
// their standard errors (the starts combined drop by drop: from the best single start two
// drops kept a clock lag in a side basin, s^2 5.1), and the population's intervals hold
// the population's mean and spread.
TEST(Population, TheBundledCampaignOfFiveCanopiesGivesItsPopulation) {
#ifdef ICARUS_SANITIZED
  GTEST_SKIP() << "a fit of 100 s in the optimized build; the statistics run under the sanitizers in RandomEffects.*";
#endif
  const fs::path out = test::temp_dir("population_bundled");
  const auto r = test::run_icarus("fit " + src("configs/fits/drop-population.yaml") + " -q --no-report -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json fj = nlohmann::json::parse(test::slurp(out / "fit.json"));
  const double s2 = fj["uncertainty"]["s2"].get<double>();
  EXPECT_NEAR(s2, 1.0, 0.1);
  // i: k_RC, n, CDS_RC_scale, m_P_scale, lag (the script's table)
  const double truth[5][5] = {{120.9, 2.10, 0.998, 0.91, 0.047},
                              {116.0, 1.90, 0.966, 1.10, 0.043},
                              {138.3, 2.39, 0.986, 1.10, -0.014},
                              {124.4, 2.23, 0.998, 1.09, -0.013},
                              {157.8, 2.25, 1.035, 0.93, -0.034}};
  const char* ids[5] = {"k_RC", "n", "CDS_RC_scale", "m_P_scale", "time_offset"};
  for (int i = 0; i < 5; ++i)
    for (int a = 0; a < 5; ++a) {
      const std::string label = fmt::format("{}[drop-population-{}]", ids[a], i + 1);
      bool seen = false;
      for (const auto& p : fj["parameters"])
        if (p["id"].get<std::string>() == label) {
          seen = true;
          EXPECT_LE(std::abs(p["estimate"].get<double>() - truth[i][a]), 4.0 * p["std_error"].get<double>())
              << label << " = " << p["estimate"] << " +- " << p["std_error"] << ", truth " << truth[i][a];
        }
      EXPECT_TRUE(seen) << label;
    }
  const std::vector<std::tuple<std::string, double, double>> population = {
      {"k_RC", 140.0, 12.0}, {"n", 2.2, 0.2}, {"CDS_RC_scale", 1.0, 0.05}};
  ASSERT_EQ(fj["population"]["parameters"].size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& pp = fj["population"]["parameters"][a];
    const auto& [id, mu, tau] = population[a];
    EXPECT_EQ(pp["id"], id);
    EXPECT_LE(pp["mean_ci95"][0].get<double>(), mu) << id;
    EXPECT_GE(pp["mean_ci95"][1].get<double>(), mu) << id;
    EXPECT_LE(pp["between_sd_ci95"][0].get<double>(), tau) << id;
    EXPECT_GE(pp["between_sd_ci95"][1].get<double>(), tau) << id;
  }
  fs::remove_all(out);
}

// A Monte Carlo draws a population's parameters in place of the validated case's: with
// no spread at the validated value every sample is the nominal run; with the spread of a
// population of canopies (k_RC 150 +- 30 ft) the height of full inflation spreads. A
// population parameter the sweep also disperses, or one its system does not bind, is
// refused at the sweep's key.
TEST(Population, AMonteCarloDrawsFromAPopulation) {
  const fs::path dir = test::temp_dir("population_mc");
  fs::create_directories(dir);
  auto write = [&](const std::string& name, double mean, double sd) {
    std::ofstream(dir / name) << "schema: icarus-population/1\nparameters:\n  k_RC: {mean: " << mean
                              << ", predictive_sd: " << sd << ", lower: 50, upper: 300}\ncorrelation:\n  - [1]\n";
    return (dir / name).string();
  };
  const fit::ValidatedCase v = fit::load_validated(src("configs/validated/seu3a-escape"));
  double k_valid = 150.0;
  for (const auto& ap : v.parameters)
    if (ap.label == "k_RC") k_valid = ap.value;
  auto sweep = [&](const std::string& name, const std::string& pop, const std::string& extra = "") {
    const fs::path p = dir / (name + ".yaml");
    std::ofstream(p) << "schema: icarus-sweep/1\nname: " << name << "\ncase: " << src("configs/cases/flight-300kt-5000ft.yaml")
                     << "\nparams: " << src("configs/validated/seu3a-escape")
                     << "\naxes:\n  speed_keas: [300]\n  altitude_ft: [400]\nmonte_carlo:\n  samples: 6\n  seed: 2\n"
                        "  covariance: false\n  clearance_ft: 50\n  population: " << pop << "\n" << extra << "end_time_s: 6\n";
    return p.string();
  };
  const auto none = fit::run_sweep(fit::load_sweep_spec(sweep("none", write("pop-zero.yaml", k_valid, 0.0))), 2);
  ASSERT_EQ(none.size(), 1u);
  ASSERT_TRUE(none[0].ok) << none[0].reason;
  EXPECT_EQ(none[0].mc_full_height_ft.p5, none[0].full_inflation_height_ft);
  EXPECT_EQ(none[0].mc_full_height_ft.p95, none[0].full_inflation_height_ft);
  const auto wide = fit::run_sweep(fit::load_sweep_spec(sweep("wide", write("pop-wide.yaml", 150.0, 30.0))), 2);
  ASSERT_TRUE(wide[0].ok) << wide[0].reason;
  EXPECT_GT(wide[0].mc_full_height_ft.p95 - wide[0].mc_full_height_ft.p5, 5.0);
  try {
    fit::load_sweep_spec(sweep("both", write("pop-b.yaml", 150.0, 10.0), "  dispersions: {k_RC: {sd: 5}}\n"));
    ADD_FAILURE() << "a parameter both dispersed and drawn was accepted";
  } catch (const config::ConfigException& e) {
    EXPECT_NE(std::string(e.what()).find("monte_carlo.population"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace population_tests
