#pragma once
// The rigid impact of model/impact.hpp (docs/MODEL.md §8) as a template over the
// value type T, for the gait design's exact derivatives (Dual<N>,
// numerics/dual.hpp): the same system
//   [De  -E2^T] [dq_e+]   [De dq_e-]
//   [E2    0  ] [  F  ] = [   0    ],   De = [[H, (M J_com)^T], [M J_com, M I2]],  E2 = [J_foot, I2],
// solved by Gaussian elimination with partial pivoting on the values (impact_map
// solves it in double by full-pivot LU; tests/test_design.cpp checks both agree).
#include <cmath>
#include <utility>

#include "biped/numerics/dual.hpp"

namespace biped::impact_kernel {

template <typename T>
struct Unit {
  T dtheta_plus[5];    // post-impact absolute rates, old labels
  T base_velocity[2];  // old stance foot's velocity after the impact
  T impulse[2];        // on the landing foot
};

// A x = b in place (n <= 9), partial pivoting on |value|.
template <typename T>
void solve_in_place(T A[9][9], T b[9], int n) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(value_of(A[i][k])) > std::abs(value_of(A[p][k]))) p = i;
    if (p != k) {
      for (int j = 0; j < n; ++j) std::swap(A[k][j], A[p][j]);
      std::swap(b[k], b[p]);
    }
    for (int i = k + 1; i < n; ++i) {
      const T f = A[i][k] / A[k][k];
      for (int j = k; j < n; ++j) A[i][j] -= f * A[k][j];
      b[i] -= f * b[k];
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    for (int j = k + 1; j < n; ++j) b[k] -= A[k][j] * b[j];
    b[k] = b[k] / A[k][k];
  }
}

// H (absolute angles), the Jacobians of the COM and of the landing foot, the
// total mass and the pre-impact rates (stance foot at rest).
template <typename T>
Unit<T> impact(const T H[5][5], const T Jc[2][5], const T Jf[2][5], double M, const T dth[5]) {
  T K[9][9], b[9];
  for (int i = 0; i < 9; ++i) {
    b[i] = T(0.0);
    for (int j = 0; j < 9; ++j) K[i][j] = T(0.0);
  }
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) K[i][j] = H[i][j];
  for (int r = 0; r < 2; ++r) {
    for (int i = 0; i < 5; ++i) {
      K[i][5 + r] = M * Jc[r][i];
      K[5 + r][i] = M * Jc[r][i];
      K[i][7 + r] = -Jf[r][i];
      K[7 + r][i] = Jf[r][i];
    }
    K[5 + r][5 + r] = T(M);
    K[5 + r][7 + r] = T(-1.0);
    K[7 + r][5 + r] = T(1.0);
  }
  // De dq_e- with dq_e- = (dth, 0, 0).
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) b[i] += K[i][j] * dth[j];
  solve_in_place(K, b, 9);
  Unit<T> u;
  for (int i = 0; i < 5; ++i) u.dtheta_plus[i] = b[i];
  for (int r = 0; r < 2; ++r) {
    u.base_velocity[r] = b[5 + r];
    u.impulse[r] = b[7 + r];
  }
  return u;
}

}  // namespace biped::impact_kernel
