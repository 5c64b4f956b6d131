#pragma once
// Explicit Runge-Kutta integrators: Dormand-Prince 5(4) with the 4th-order dense
// output of Shampine (the interpolant of DOPRI5 / scipy RK45), and classical RK4 for
// cross-checks. Event location lives in the caller (sim/simulate.cpp) and uses
// dense() with find_root() below.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace icarus {

struct StepControl {
  double rtol = 1e-8;
  double atol = 1e-8;
  double h_max = 0.01;    // s
  double h_min = 1e-12;   // s; a smaller step needed means the problem is ill-posed
  double h_init = 1e-4;   // s, after a start or restart
};

class DormandPrince {
 public:
  explicit DormandPrince(int n = 0) { resize(n); }
  void resize(int n);
  int size() const { return n_; }
  // Integrate only these index ranges [first, last): the other components must have a
  // zero derivative (absent bodies). They are carried unchanged and take no part in
  // the error norm, so the tolerance does not depend on how many bodies are absent.
  void set_active(std::vector<std::pair<int, int>> ranges);

  // One trial step from (t, y) with derivative k1 = f(t, y) already in k(0).
  // Fills y_new and returns the scaled RMS error norm (accept when <= 1).
  template <class F>
  double attempt(F& f, double t, const double* y, double h, const StepControl& c);

  // After attempt(): y at t0 + theta*h, theta in [0, 1].
  void dense(double theta, double* out) const;
  const double* y_new() const { return ynew_.data(); }
  // Derivative at the step end (FSAL: becomes k1 of the next step).
  const double* k_last() const { return k_[6].data(); }
  double* k_first() { return k_[0].data(); }
  void accept_fsal() { std::swap(k_[0], k_[6]); }
  // Proposed factor for the next step from the error norm.
  static double step_factor(double err) {
    if (err == 0.0) return 5.0;
    return std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
  }

 private:
  int n_ = 0;
  std::vector<std::pair<int, int>> active_;
  int n_active_ = 0;
  std::vector<double> k_[7];
  std::vector<double> y0_, ynew_, tmp_;
  double h_ = 0.0;
};

// Classical 4th-order Runge-Kutta step, fixed h.
template <class F>
void rk4_step(F& f, double t, std::vector<double>& y, double h, std::vector<double>& work);

// Brent's method on [a, b] with g(a), g(b) of opposite signs; returns the root to
// within tol. g is called with a time.
template <class G>
double find_root(G& g, double a, double b, double ga, double gb, double tol);

// ---- implementation ----------------------------------------------------------
namespace dp {
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                        a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                        a64 = 49.0 / 176, a65 = -5103.0 / 18656;
inline constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                        b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// e = b - b_hat (4th-order weights 5179/57600, 0, 7571/16695, 393/640,
// -92097/339200, 187/2100, 1/40)
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                        e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
}  // namespace dp

template <class F>
double DormandPrince::attempt(F& f, double t, const double* y, double h, const StepControl& c) {
  using namespace dp;
  h_ = h;
  double* k1 = k_[0].data();
  double *k2 = k_[1].data(), *k3 = k_[2].data(), *k4 = k_[3].data(), *k5 = k_[4].data(),
         *k6 = k_[5].data(), *k7 = k_[6].data();
  double* w = tmp_.data();
  double* yn = ynew_.data();
  std::copy(y, y + n_, y0_.begin());
  std::copy(y, y + n_, tmp_.begin());
  std::copy(y, y + n_, ynew_.begin());
  auto each = [&](auto&& body) {
    for (const auto& r : active_)
      for (int i = r.first; i < r.second; ++i) body(i);
  };
  each([&](int i) { w[i] = y[i] + h * a21 * k1[i]; });
  f(t + c2 * h, w, k2);
  each([&](int i) { w[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]); });
  f(t + c3 * h, w, k3);
  each([&](int i) { w[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]); });
  f(t + c4 * h, w, k4);
  each([&](int i) { w[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]); });
  f(t + c5 * h, w, k5);
  each([&](int i) { w[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]); });
  f(t + h, w, k6);
  each([&](int i) { yn[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]); });
  f(t + h, yn, k7);
  double sum = 0.0;
  each([&](int i) {
    const double err =
        h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    const double sc = c.atol + c.rtol * std::max(std::abs(y[i]), std::abs(yn[i]));
    const double r = err / sc;
    sum += r * r;
  });
  return n_active_ > 0 ? std::sqrt(sum / n_active_) : 0.0;
}

template <class F>
void rk4_step(F& f, double t, std::vector<double>& y, double h, std::vector<double>& work) {
  const std::size_t n = y.size();
  work.resize(5 * n);
  double *k1 = work.data(), *k2 = k1 + n, *k3 = k2 + n, *k4 = k3 + n, *w = k4 + n;
  f(t, y.data(), k1);
  for (std::size_t i = 0; i < n; ++i) w[i] = y[i] + 0.5 * h * k1[i];
  f(t + 0.5 * h, w, k2);
  for (std::size_t i = 0; i < n; ++i) w[i] = y[i] + 0.5 * h * k2[i];
  f(t + 0.5 * h, w, k3);
  for (std::size_t i = 0; i < n; ++i) w[i] = y[i] + h * k3[i];
  f(t + h, w, k4);
  for (std::size_t i = 0; i < n; ++i) y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

template <class G>
double find_root(G& g, double a, double b, double fa, double fb, double tol) {
  // Brent (1973): bisection, secant and inverse quadratic interpolation.
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  double c = a, fc = fa, d = b - a, e = d;
  for (int iter = 0; iter < 200; ++iter) {
    if ((fb > 0) == (fc > 0)) { c = a; fc = fa; d = e = b - a; }
    if (std::abs(fc) < std::abs(fb)) { a = b; b = c; c = a; fa = fb; fb = fc; fc = fa; }
    const double tol1 = 2.0 * 2.2e-16 * std::abs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::abs(xm) <= tol1 || fb == 0.0) return b;
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      double p, q, r;
      const double s = fb / fa;
      if (a == c) { p = 2.0 * xm * s; q = 1.0 - s; }
      else {
        q = fa / fc; r = fb / fc;
        p = s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(tol1 * q), std::abs(e * q))) { e = d; d = p / q; }
      else { d = xm; e = d; }
    } else { d = xm; e = d; }
    a = b; fa = fb;
    b += std::abs(d) > tol1 ? d : (xm > 0 ? tol1 : -tol1);
    fb = g(b);
  }
  return b;
}

}  // namespace icarus
