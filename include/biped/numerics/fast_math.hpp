#pragma once
// Vectorised elementary functions for the hot paths (src/numerics/fast_math.cpp):
// the WNN's exponentials and the link angles' sines and cosines. Accuracy is
// that of libm to a few ulp (tested against it); results differ from libm's
// only in the last bits.

namespace biped {

// v[i] = exp(v[i]) for i < n; within 3 ulp of std::exp (0 below -708, inf above 709.78).
void exp_in_place(double* v, int n);

// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n; within 2 ulp of libm.
void sincos_in_place(const double* x, double* s, double* c, int n);

// The vectorised kernels (these two and the WNN bank, control/wavelet_bank.cpp)
// are built twice with GCC on x86-64: for x86-64-v3 (AVX2, 4 lanes) and for the
// x86-64 baseline (SSE2, 2 lanes). Both builds compute every lane with the same
// IEEE operations in the same order (no fused multiply-add: the kernel files are
// compiled with -ffp-contract=off), so the two paths give bit-identical results
// (tests/test_vector_path.cpp). The path is chosen once per process from the CPU,
// or forced with the environment variable BIPED_VECTOR_PATH=x86-64 | x86-64-v3 |
// x86-64-v4. x86-64-v4 (AVX-512) adds an 8-lane build of the several-robots-per-
// step engine (sim/batch.hpp); its other kernels are the x86-64-v3 ones. It is
// chosen only when forced: measured slower than x86-64-v3 on this project's CPU.
enum class VectorPath { Portable, X86_64, X86_64_V3, X86_64_V4 };
VectorPath active_vector_path();
// The path runs the x86-64-v3 (AVX2) builds of the kernels (x86-64-v3 or v4).
inline bool uses_v3_kernels(VectorPath p) { return p == VectorPath::X86_64_V3 || p == VectorPath::X86_64_V4; }
// "portable" (no x86-64 builds: another compiler or architecture), "x86-64", "x86-64-v3" or "x86-64-v4".
const char* vector_path();
const char* to_string(VectorPath p);
// Selects a path for this process (tests). False, and nothing changes, when this
// build or this CPU does not have it.
bool select_vector_path(VectorPath p);

}  // namespace biped
