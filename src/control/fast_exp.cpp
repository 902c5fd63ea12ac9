// exp over an array, written so the compiler vectorises it (no libm call, no
// branches): the WNN takes 4 x nodes exponentials per controller evaluation,
// 16 per RK4 stage at the paper's size, which with glibc's scalar exp was a
// fifth of a closed-loop step.
//
// exp(x) = 2^k exp(r), k = round(x / ln 2), r = x - k ln 2 (Cody-Waite, ln 2 in
// two parts so k ln2_hi is exact), |r| <= ln 2 / 2, exp(r) by its Taylor
// polynomial to degree 12 (truncation < 1.7e-16 relative). 2^k is built from
// the exponent bits in two factors so k up to 1024 stays normal. Measured
// against std::exp over [-745, 710] (tests/test_learning.cpp): within 3 ulp;
// exp(x < -708) = 0 (true value < 3.3e-308), exp(x > 709.78) = inf, NaN -> NaN.
//
// This file is compiled with -fno-trapping-math (src/CMakeLists.txt) so the
// selects become vector blends; with GCC on x86-64 the loop is cloned for
// x86-64-v3 (AVX2 + FMA, 4 lanes) and the default target (SSE2, 2 lanes), the
// clone chosen once at load time from the CPU.
#include <bit>
#include <cstdint>
#include <limits>

#include "biped/control/wavelet_network.hpp"

namespace biped {
namespace {

inline double exp_kernel(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits: k ln2_hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShift = 0x1.8p52;  // x + shift - shift rounds to an integer
  const double xc = x < -708.0 ? -708.0 : (x > 710.0 ? 710.0 : x);
  const double kd = (xc * kLog2e + kShift) - kShift;
  const double r = (xc - kd * kLn2Hi) - kd * kLn2Lo;
  double p = 1.0 / 479001600.0;  // 1 / 12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k = 2^k1 2^(k - k1), k1 = round(k / 2); each factor from its exponent
  // bits: the low 11 bits of (k1 + shift) are k1 + 2^51's tail, + 1023 the bias.
  const double k1 = (kd * 0.5 + kShift) - kShift, k2 = kd - k1;
  const double s1 = std::bit_cast<double>((std::bit_cast<std::uint64_t>(k1 + kShift) + 1023u) << 52);
  const double s2 = std::bit_cast<double>((std::bit_cast<std::uint64_t>(k2 + kShift) + 1023u) << 52);
  const double y = (p * s1) * s2;
  return x < -708.0 ? 0.0 : (x > 709.782712893384 ? std::numeric_limits<double>::infinity() : y);
}

}  // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void exp_in_place(double* v, int n) {
  for (int i = 0; i < n; ++i) v[i] = exp_kernel(v[i]);
}

}  // namespace biped
