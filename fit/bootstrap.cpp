#include "fit/bootstrap.hpp"
#include "fit/random.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <mutex>
#include <random>
#include <stdexcept>

namespace icarus::fit {

int bootstrap_block_length(int n, double rho) {
  rho = std::clamp(rho, 0.0, 0.97);
  if (n <= 1 || rho <= 0.0) return 1;
  const double alpha = 4.0 * rho * rho / ((1.0 - rho) * (1.0 - rho) * (1.0 + rho) * (1.0 + rho));
  const int l = static_cast<int>(std::ceil(1.1447 * std::cbrt(alpha * n)));
  return std::clamp(l, 1, n);
}

namespace {
double lag1(const std::vector<double>& r, int b0, int b1) {
  double m = 0.0;
  for (int i = b0; i < b1; ++i) m += r[static_cast<std::size_t>(i)];
  m /= std::max(1, b1 - b0);
  double num = 0.0, den = 0.0;
  for (int i = b0; i < b1; ++i) {
    const double d = r[static_cast<std::size_t>(i)] - m;
    den += d * d;
    if (i > b0) num += d * (r[static_cast<std::size_t>(i - 1)] - m);
  }
  return den > 0.0 ? num / den : 0.0;
}
double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}
}  // namespace

BootstrapResult moving_block_bootstrap(const FitRun& run, const std::vector<double>& r, int replicates,
                                       std::uint64_t seed, int threads, const Progress& progress) {
  const FitProblem& p = *run.problem;
  const auto& info = p.residual_info();
  const int N = static_cast<int>(r.size()), np = p.num_params();
  // blocks: a test's channel in time order; event markers pooled
  std::vector<std::pair<int, int>> blocks;
  std::vector<int> events;
  for (int i = 0; i < N;) {
    int j = i + 1;
    if (info[static_cast<std::size_t>(i)].channel < 0) {
      events.push_back(i);
    } else {
      while (j < N && info[static_cast<std::size_t>(j)].channel == info[static_cast<std::size_t>(i)].channel &&
             info[static_cast<std::size_t>(j)].test == info[static_cast<std::size_t>(i)].test)
        ++j;
      blocks.push_back({i, j});
    }
    i = j;
  }
  BootstrapResult out;
  out.replicates = replicates;
  for (const auto& [b0, b1] : blocks) out.block_lengths.push_back(bootstrap_block_length(b1 - b0, lag1(r, b0, b1)));
  // fail early, before any refit, on what cannot be resampled
  (void)p.pseudo_tests(r, r);

  std::vector<std::vector<double>> x_rep(static_cast<std::size_t>(replicates));
  std::vector<char> ok(static_cast<std::size_t>(replicates), 0);
  std::mutex progress_mutex;
  int done = 0;
  parallel_for(replicates, threads, [&](int b) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(b), 0x5eedu};
    std::mt19937_64 rng(seq);
    std::vector<double> rs(r.size(), 0.0);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const auto [b0, b1] = blocks[k];
      const int n = b1 - b0, L = out.block_lengths[k];
      for (int filled = 0; filled < n;) {
        // a block's start uniform in [0, n - L] (fit/random.hpp: any standard library)
        const int s = static_cast<int>(random::below(rng, static_cast<std::uint64_t>(n - L) + 1));
        for (int i = 0; i < L && filled < n; ++i) rs[static_cast<std::size_t>(b0 + filled++)] = r[static_cast<std::size_t>(b0 + s + i)];
      }
    }
    if (!events.empty()) {
      for (int e : events) rs[static_cast<std::size_t>(e)] = r[static_cast<std::size_t>(events[random::below(rng, events.size())])];
    }
    const FitProblem rep(p.spec(), p.pseudo_tests(r, rs), run.fixed);
    const SolveResult sr = solve_ceres(rep, run.result.z, Method::levenberg_marquardt, 1, Progress());
    if (sr.usable) {
      x_rep[static_cast<std::size_t>(b)] = rep.to_x(sr.z.data());
      ok[static_cast<std::size_t>(b)] = 1;
    }
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (done % std::max(1, replicates / 20) == 0 || done == replicates)
        progress(fmt::format("bootstrap: {} of {} refits", done, replicates));
    }
  });
  out.samples.assign(static_cast<std::size_t>(np), {});
  for (int b = 0; b < replicates; ++b) {
    if (!ok[static_cast<std::size_t>(b)]) {
      ++out.failed;
      continue;
    }
    for (int j = 0; j < np; ++j) out.samples[static_cast<std::size_t>(j)].push_back(x_rep[static_cast<std::size_t>(b)][static_cast<std::size_t>(j)]);
  }
  for (int j = 0; j < np; ++j) {
    const auto& v = out.samples[static_cast<std::size_t>(j)];
    if (v.size() < 2) {
      out.std_error.push_back(std::nan(""));
      out.ci95.push_back({std::nan(""), std::nan("")});
      continue;
    }
    double m = 0.0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - m) * (x - m);
    out.std_error.push_back(std::sqrt(ss / static_cast<double>(v.size() - 1)));
    out.ci95.push_back({percentile(v, 0.025), percentile(v, 0.975)});
  }
  return out;
}

}  // namespace icarus::fit
