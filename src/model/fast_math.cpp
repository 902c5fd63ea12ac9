// exp and sin/cos over arrays, written so the compiler vectorises them (no
// libm call, no branches). The WNN takes 4 x nodes exponentials per controller
// evaluation (16 per RK4 stage at the paper's size) and every model evaluation
// the sines and cosines of the 5 link angles; with glibc's scalar functions the
// two were a third of a closed-loop step.
//
// exp(x) = 2^k exp(r), k = round(x / ln 2), r = x - k ln 2 (Cody-Waite, ln 2 in
// two parts so k ln2_hi is exact), |r| <= ln 2 / 2, exp(r) by its Taylor
// polynomial to degree 12 (truncation < 1.7e-16 relative). 2^k is built from
// the exponent bits in two factors so k up to 1024 stays normal. Measured
// against std::exp over [-745, 710] (tests/test_learning.cpp): within 3 ulp;
// exp(x < -708) = 0 (true value < 3.3e-308), exp(x > 709.78) = inf, NaN -> NaN.
//
// sin/cos: k = round(x 2/pi), r = x - k pi/2 with pi/2 in three parts
// (fdlibm's pio2_1..3, exact products for |k| < 2^20), the fdlibm kernel
// polynomials for sin and cos on |r| <= pi/4 (< 1 ulp), then the quadrant
// k mod 4 by selects. For |x| >= 1e5 (never a link angle) the array falls back
// to std::sin / std::cos. Within 2 ulp of libm over [-1e5, 1e5] (tests/test_model.cpp).
//
// This file is compiled with -fno-trapping-math (src/CMakeLists.txt) so the
// selects become vector blends; with GCC on x86-64 the loop is cloned for
// x86-64-v3 (AVX2 + FMA, 4 lanes) and the default target (SSE2, 2 lanes), the
// clone chosen once at load time from the CPU.
#include <bit>
#include <cstdint>
#include <limits>

#include "biped/model/fast_math.hpp"

#include <cmath>

namespace biped {
namespace {

constexpr double kShift = 0x1.8p52;  // x + shift - shift rounds to an integer

inline double exp_kernel(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits: k ln2_hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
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

// sin(r), cos(r) for |r| <= pi/4 (fdlibm __kernel_sin / __kernel_cos, y = 0).
inline void sincos_kernel(double x, double& s_out, double& c_out) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_3 = 2.02226624871116645580e-21;   // the rest
  const double kd = (x * kTwoOverPi + kShift) - kShift;
  const double r = ((x - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
  const double z = r * r;
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double sin_r = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cos_r = w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
  // Quadrant q = k - 4 round(k / 4) in {-2, -1, 0, 1, 2} (q = -1 is 3 mod 4, -2 is 2).
  const double q = kd - 4.0 * ((kd * 0.25 + kShift) - kShift);
  const bool odd = q == 1.0 || q == -1.0;
  const bool sin_negative = q == 2.0 || q == -2.0 || q == -1.0;
  const bool cos_negative = q == 1.0 || q == 2.0 || q == -2.0;
  const double s = odd ? cos_r : sin_r;
  const double c = odd ? sin_r : cos_r;
  s_out = sin_negative ? -s : s;
  c_out = cos_negative ? -c : c;
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void sincos_vector(const double* x, double* s, double* c, int n) {
  for (int i = 0; i < n; ++i) sincos_kernel(x[i], s[i], c[i]);
}

}  // namespace

void sincos_in_place(const double* x, double* s, double* c, int n) {
  bool small = true;
  for (int i = 0; i < n; ++i) small = small && std::abs(x[i]) < 1e5;
  if (small) {
    sincos_vector(x, s, c, n);
    return;
  }
  for (int i = 0; i < n; ++i) {  // huge or non-finite angles: libm (NaN in, NaN out)
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void exp_in_place(double* v, int n) {
  for (int i = 0; i < n; ++i) v[i] = exp_kernel(v[i]);
}

}  // namespace biped
