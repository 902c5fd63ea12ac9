#pragma once
// x = H^-1 b for the symmetric positive definite 5x5 mass matrices of the
// model: H = L D L^T (unit lower L, no square roots: one division per column
// on the critical path) written out for n = 5 so the compiler unrolls it, then
// the two triangular solves. Reads only the lower triangle. Eigen's generic
// LLT on a fixed 5x5 costs ~150 ns here; this about a third (bench_dynamics).
//
// A matrix that is not numerically positive definite (a pivot <= 0 or not
// finite) gives an all-NaN x, so a run stops with a non-finite state instead
// of continuing with a wrong acceleration.
#include <cmath>
#include <limits>

#include "biped/model/types.hpp"

namespace biped {

inline Vec5 solve_spd(const Mat5& H, const Vec5& b) {
  constexpr int n = 5;
  double L[n][n] = {};
  double d[n], inv_d[n];
  bool ok = true;
  for (int j = 0; j < n; ++j) {
    double v[n];  // L_jk d_k
    double dj = H(j, j);
    for (int k = 0; k < j; ++k) {
      v[k] = L[j][k] * d[k];
      dj -= L[j][k] * v[k];
    }
    ok = ok && dj > 0.0 && dj < std::numeric_limits<double>::infinity();
    d[j] = dj;
    inv_d[j] = 1.0 / dj;
    for (int i = j + 1; i < n; ++i) {
      double lij = H(i, j);
      for (int k = 0; k < j; ++k) lij -= L[i][k] * v[k];
      L[i][j] = lij * inv_d[j];
    }
  }
  if (!ok) return Vec5::Constant(std::numeric_limits<double>::quiet_NaN());
  double y[n];
  for (int i = 0; i < n; ++i) {  // L y = b
    double t = b[i];
    for (int k = 0; k < i; ++k) t -= L[i][k] * y[k];
    y[i] = t;
  }
  Vec5 x;
  for (int i = n - 1; i >= 0; --i) {  // D L^T x = y
    double t = y[i] * inv_d[i];
    for (int k = i + 1; k < n; ++k) t -= L[k][i] * x[k];
    x[i] = t;
  }
  return x;
}

}  // namespace biped
