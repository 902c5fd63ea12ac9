// exp and sin/cos over arrays, written so the compiler vectorises them (no
// libm call, no branches). The WNN takes 4 x nodes exponentials per controller
// evaluation (16 per RK4 stage at the paper's size) and every model evaluation
// the sines and cosines of the 5 link angles; with glibc's scalar functions the
// two were a third of a closed-loop step.
//
// exp(x) = 2^k exp(r), k = round(x / ln 2), r = x - k ln 2 (Cody-Waite, ln 2 in
// two parts so k ln2_hi is exact), |r| <= ln 2 / 2, exp(r) by its Taylor
// polynomial to degree 12 (truncation < 1.7e-16 relative), evaluated as
// 1 + (r + r^2 P(r)) with P by Estrin's scheme (short dependency chains; the
// kernels are in numerics/fast_math_kernels.hpp). 2^k is built from the exponent
// bits in two factors so k up to 1024 stays normal. Measured against std::exp
// over [-745, 710] (tests/test_controllers.cpp): max relative error 3.1e-16;
// exp(x < -708) = 0 (true value < 3.3e-308), exp(x > 709.78) = inf, NaN -> NaN.
//
// sin/cos: k = round(x 2/pi), r = x - k pi/2 with pi/2 in three parts
// (fdlibm's pio2_1..3, exact products for |k| < 2^20), the fdlibm kernel
// polynomials for sin and cos on |r| <= pi/4 (< 1 ulp), then the quadrant
// k mod 4 by selects. For |x| >= 1e5 (never a link angle) the array falls back
// to std::sin / std::cos. Within 2 ulp of libm over [-1e5, 1e5] (tests/test_model.cpp).
//
// This file is compiled with -fno-trapping-math (src/CMakeLists.txt) so the
// selects become vector blends, and -ffp-contract=off; with GCC on x86-64 each
// loop is built for x86-64-v3 (AVX2, 4 lanes) and for the baseline (SSE2, 2
// lanes), bit-identical, the build chosen by active_vector_path().
#include "biped/numerics/fast_math.hpp"
#include "biped/numerics/fast_math_kernels.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace biped {
namespace {

using fast_math::Block4;
using fast_math::exp_kernel;
using fast_math::sincos_kernel;

BIPED_KERNEL void sincos_vector_body(const double* x, double* s, double* c, int n) {
  if (n == 5) {  // the five link angles (Trig::of): one 4-wide block and one scalar, no loop
    Block4 sb, cb;
    sincos_kernel(fast_math::load4(x), sb, cb);
    fast_math::store4(s, sb);
    fast_math::store4(c, cb);
    sincos_kernel(x[4], s[4], c[4]);
    return;
  }
  for (int i = 0; i < n; ++i) sincos_kernel(x[i], s[i], c[i]);
}

BIPED_KERNEL void exp_body(double* v, int n) {
  for (int i = 0; i < n; ++i) v[i] = exp_kernel(v[i]);
}

// The two builds of each loop (see VectorPath).
void sincos_vector_base(const double* x, double* s, double* c, int n) { sincos_vector_body(x, s, c, n); }
void exp_base(double* v, int n) { exp_body(v, n); }
#if BIPED_HAVE_V3_PATH
BIPED_TARGET_V3 void sincos_vector_v3(const double* x, double* s, double* c, int n) { sincos_vector_body(x, s, c, n); }
BIPED_TARGET_V3 void exp_v3(double* v, int n) { exp_body(v, n); }
#endif

bool cpu_has(VectorPath p) {
#if BIPED_HAVE_V3_PATH
  __builtin_cpu_init();
  if (p == VectorPath::X86_64_V3) return __builtin_cpu_supports("x86-64-v3");
  if (p == VectorPath::X86_64_V4) return __builtin_cpu_supports("x86-64-v4");
  return p == VectorPath::X86_64;
#else
  return p == VectorPath::Portable;
#endif
}

VectorPath detect_vector_path() {
#if BIPED_HAVE_V3_PATH
  if (const char* forced = std::getenv("BIPED_VECTOR_PATH")) {
    if (std::strcmp(forced, "x86-64") == 0) return VectorPath::X86_64;
    if (std::strcmp(forced, "x86-64-v3") == 0 && cpu_has(VectorPath::X86_64_V3)) return VectorPath::X86_64_V3;
    if (std::strcmp(forced, "x86-64-v4") == 0 && cpu_has(VectorPath::X86_64_V4)) return VectorPath::X86_64_V4;
  }
  // x86-64-v4 only when asked: on the AMD EPYC (Zen 4) this project measures on,
  // whose AVX-512 runs as two 256-bit halves, the 8-lane engine is ~12 % slower
  // than the 4-lane one (docs/PERFORMANCE.md); both give the same bits.
  return cpu_has(VectorPath::X86_64_V3) ? VectorPath::X86_64_V3 : VectorPath::X86_64;
#else
  return VectorPath::Portable;
#endif
}

// The baseline until the CPU has been asked (at load time, below): both give
// the same bits, so a kernel called before that is still right.
#if BIPED_HAVE_V3_PATH
std::atomic<VectorPath> g_path{VectorPath::X86_64};
#else
std::atomic<VectorPath> g_path{VectorPath::Portable};
#endif
const bool g_path_detected = (g_path.store(detect_vector_path(), std::memory_order_relaxed), true);

}  // namespace

void sincos_in_place(const double* x, double* s, double* c, int n) {
  bool small = true;
  for (int i = 0; i < n; ++i) small = small && std::abs(x[i]) < 1e5;
  if (small) {
#if BIPED_HAVE_V3_PATH
    if (uses_v3_kernels(active_vector_path())) return sincos_vector_v3(x, s, c, n);
#endif
    return sincos_vector_base(x, s, c, n);
  }
  for (int i = 0; i < n; ++i) {  // huge or non-finite angles: libm (NaN in, NaN out)
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

void exp_in_place(double* v, int n) {
#if BIPED_HAVE_V3_PATH
  if (uses_v3_kernels(active_vector_path())) return exp_v3(v, n);
#endif
  exp_base(v, n);
}

VectorPath active_vector_path() { return g_path.load(std::memory_order_relaxed); }

const char* to_string(VectorPath p) {
  switch (p) {
    case VectorPath::Portable: return "portable";
    case VectorPath::X86_64: return "x86-64";
    case VectorPath::X86_64_V3: return "x86-64-v3";
    case VectorPath::X86_64_V4: return "x86-64-v4";
  }
  return "portable";
}

const char* vector_path() { return to_string(active_vector_path()); }

bool select_vector_path(VectorPath p) {
  if (!cpu_has(p)) return false;
  g_path.store(p, std::memory_order_relaxed);
  return true;
}

}  // namespace biped
