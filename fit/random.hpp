#pragma once
// Random numbers that are the same bytes with any standard library (issue 34). The C++
// standard specifies the engines (std::mt19937_64, std::seed_seq) bit for bit but not the
// distributions: std::normal_distribution, std::uniform_real_distribution and
// std::uniform_int_distribution give other numbers under libc++ or MSVC than under
// libstdc++. These are the algorithms libstdc++ (GCC 12) uses, written out once here, so
// that synth's records, the bootstrap's resamples and the multistart's starting points
// are the numbers every earlier record and fit was made with, on any build
// (tests/test_synth_noise.cpp: draw for draw equal to libstdc++'s own on a libstdc++
// build, and the moments of a normal and a uniform on any build). The sweep's Monte
// Carlo has its own portable stream (fit/sweep.hpp: uniform01, Box-Muller).
#include <cmath>
#include <cstdint>
#include <random>

namespace icarus::fit::random {

// A double in [0, 1): std::generate_canonical<double, 53> of a 64-bit engine, one draw
// scaled by 2^-64 (the nearest double below 1 when the rounding reaches 1).
inline double canonical(std::mt19937_64& g) {
  const double r = static_cast<double>(g()) / 18446744073709551616.0;  // 2^64
  return r >= 1.0 ? std::nextafter(1.0, 0.0) : r;
}

// A standard normal: Marsaglia's polar method, as libstdc++'s std::normal_distribution
// draws it (x, y uniform in (-1, 1) until 0 < x^2 + y^2 <= 1; y m returned, x m kept for
// the next call, m = sqrt(-2 ln(r2) / r2)). One object per stream, as a distribution.
class StandardNormal {
 public:
  double operator()(std::mt19937_64& g) {
    if (saved_) {
      saved_ = false;
      return value_;
    }
    double x, y, r2;
    do {
      x = 2.0 * canonical(g) - 1.0;
      y = 2.0 * canonical(g) - 1.0;
      r2 = x * x + y * y;
    } while (r2 > 1.0 || r2 == 0.0);
    const double mult = std::sqrt(-2 * std::log(r2) / r2);
    value_ = x * mult;
    saved_ = true;
    return y * mult;
  }

 private:
  bool saved_ = false;
  double value_ = 0.0;
};

// A whole number uniform in [0, n), n >= 1: Lemire's nearly divisionless method (ACM
// TOMACS 29(1), 2019), as libstdc++'s std::uniform_int_distribution downscales a 64-bit
// engine: the high 64 bits of g() n, a draw rejected while the low ones fall below
// 2^64 mod n.
__extension__ typedef unsigned __int128 uint128;  // (GCC and Clang)
inline std::uint64_t below(std::mt19937_64& g, std::uint64_t n) {
  uint128 product = static_cast<uint128>(g()) * n;
  std::uint64_t low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<uint128>(g()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

}  // namespace icarus::fit::random
