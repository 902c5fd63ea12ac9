#pragma once
// The scalar kernels behind numerics/fast_math.hpp, inline so that a loop over
// arrays in any translation unit can be vectorised by the compiler (no libm
// call, no branches: every select becomes a blend). How they work and how
// accurate they are: src/numerics/fast_math.cpp.
//
// A file with such a loop must be compiled with -fno-trapping-math (see
// src/CMakeLists.txt), or GCC keeps the selects as branches and does not
// vectorise, and with -ffp-contract=off, so that its x86-64-v3 build does not
// fuse a*b+c into one FMA rounding: both builds then round identically
// (numerics/fast_math.hpp, VectorPath).
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

// Always inlined: a vector-typed kernel called out of line from an AVX2 build
// would meet a copy compiled for another target, with another calling
// convention for 32-byte vectors (GCC's -Wpsabi note; it crashed).
#if defined(__GNUC__)
#define BIPED_KERNEL inline __attribute__((always_inline))
#else
#define BIPED_KERNEL inline
#endif

// BIPED_TARGET_V3 marks the x86-64-v3 build of a kernel loop (GCC on x86-64);
// BIPED_HAVE_V3_PATH says whether there is one.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define BIPED_HAVE_V3_PATH 1
#define BIPED_TARGET_V3 __attribute__((target("arch=x86-64-v3")))
#define BIPED_TARGET_V4 __attribute__((target("arch=x86-64-v4")))
#else
#define BIPED_HAVE_V3_PATH 0
#define BIPED_TARGET_V3
#define BIPED_TARGET_V4
#endif

namespace biped::fast_math {

constexpr double kShift = 0x1.8p52;  // x + shift - shift rounds to an integer

// exp(x) = 2^k exp(r) after the reduction below: k (as a double) and exp(r).
// D = double (U = std::uint64_t) or a GCC/Clang vector of doubles (U the
// matching unsigned vector): the same operations lane by lane.
template <typename D>
BIPED_KERNEL D exp_reduced(D xc, D& kd) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits: k ln2_hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  kd = (xc * kLog2e + kShift) - kShift;
  const D r = (xc - kd * kLn2Hi) - kd * kLn2Lo;
  // exp(r) = 1 + (r + r^2 P(r)), P(r) = sum_{k=0..10} r^k / (k + 2)!, P by
  // Estrin's scheme: depth 4 instead of Horner's 11 dependent steps (the
  // exponential's latency bounds the WNN). P's rounding is scaled by
  // r^2 <= 0.12 before it meets the leading terms, so the result keeps about
  // one rounding of 1 + t (tests: within 3 ulp of std::exp).
  const D r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const D p01 = r * (1.0 / 6.0) + 0.5;
  const D p23 = r * (1.0 / 120.0) + 1.0 / 24.0;
  const D p45 = r * (1.0 / 5040.0) + 1.0 / 720.0;
  const D p67 = r * (1.0 / 362880.0) + 1.0 / 40320.0;
  const D p89 = r * (1.0 / 39916800.0) + 1.0 / 3628800.0;
  const D e0 = p23 * r2 + p01, e1 = p67 * r2 + p45, e2 = r2 * (1.0 / 479001600.0) + p89;
  const D poly = (e1 * r4 + e0) + e2 * r8;
  const D p = (r2 * poly + r) + 1.0;
  return p;
}

// 2^k for an integer-valued k in [-1022, 1023], from the exponent bits: the
// low 11 bits of (k + shift) are k + 2^51's tail, + 1023 the bias.
template <typename D, typename U>
BIPED_KERNEL D exp2_int(D k) {
  return std::bit_cast<D>((std::bit_cast<U>(k + kShift) + 1023u) << 52);
}

// exp over the whole double range.
template <typename D = double, typename U = std::uint64_t>
BIPED_KERNEL D exp_kernel(D x) {
  const D lo = D{} + -708.0, hi = D{} + 710.0;  // D{} + v: v in every lane
  const D xc = x < -708.0 ? lo : (x > 710.0 ? hi : x);
  D kd;
  const D p = exp_reduced(xc, kd);
  // 2^k = 2^k1 2^(k - k1), k1 = round(k / 2), so k up to 1024 stays normal.
  const D k1 = (kd * 0.5 + kShift) - kShift, k2 = kd - k1;
  const D y = (p * exp2_int<D, U>(k1)) * exp2_int<D, U>(k2);
  const D zero = D{}, inf = D{} + std::numeric_limits<double>::infinity();
  return x < -708.0 ? zero : (x > 709.782712893384 ? inf : y);
}

// exp for x <= 0 (or NaN), e.g. the WNN's -|z|^2 / 2: k >= -1022 needs one
// scale factor and no overflow branch. Equal to exp_kernel bit for bit there
// (both scalings are exact but for the one final rounding).
template <typename D = double, typename U = std::uint64_t>
BIPED_KERNEL D exp_nonpositive_kernel(D x) {
  const D lo = D{} + -708.0;
  const D xc = x < -708.0 ? lo : x;
  D kd;
  const D y = exp_reduced(xc, kd) * exp2_int<D, U>(kd);
  return x < -708.0 ? D{} : y;
}

// sin(x), cos(x): reduction to |r| <= pi/4, then the fdlibm __kernel_sin /
// __kernel_cos polynomials (y = 0) and the quadrant. D = double, or a vector
// of doubles (Block4), lane by lane.
template <typename D = double>
BIPED_KERNEL void sincos_kernel(D x, D& s_out, D& c_out) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPio2_3 = 2.02226624871116645580e-21;  // the rest
  const D kd = (x * kTwoOverPi + kShift) - kShift;
  const D r = ((x - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
  const D z = r * r;
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03, S3 = -1.98412698298579493134e-04,
                   S4 = 2.75573137070700676789e-06, S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const D sin_r = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03, C3 = 2.48015872894767294178e-05,
                   C4 = -2.75573143513906633035e-07, C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const D hz = 0.5 * z;
  const D w = 1.0 - hz;
  const D cos_r = w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
  // Quadrant q = k - 4 round(k / 4) in {-2, -1, 0, 1, 2} (q = -1 is 3 mod 4, -2 is 2).
  // `|` of the comparisons (not `||`) so the same code serves vector masks.
  const D q = kd - 4.0 * ((kd * 0.25 + kShift) - kShift);
  const auto odd = (q == 1.0) | (q == -1.0);
  const auto sin_negative = (q == 2.0) | (q == -2.0) | (q == -1.0);
  const auto cos_negative = (q == 1.0) | (q == 2.0) | (q == -2.0);
  const D s = odd ? cos_r : sin_r;
  const D c = odd ? sin_r : cos_r;
  s_out = sin_negative ? -s : s;
  c_out = cos_negative ? -c : c;
}

// Four doubles in one vector (GCC/Clang vector extensions): one AVX2
// register in the x86-64-v3 build, two SSE2 registers otherwise.
typedef double Block4 __attribute__((vector_size(32)));
typedef std::uint64_t Block4Bits __attribute__((vector_size(32)));

BIPED_KERNEL Block4 load4(const double* p) {
  Block4 b;
  std::memcpy(&b, p, sizeof b);
  return b;
}
BIPED_KERNEL void store4(double* p, const Block4& b) { std::memcpy(p, &b, sizeof b); }

// Eight doubles in one vector: one AVX-512 register in the x86-64-v4 build.
typedef double Block8 __attribute__((vector_size(64)));
typedef std::uint64_t Block8Bits __attribute__((vector_size(64)));

}  // namespace biped::fast_math
