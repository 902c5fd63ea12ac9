#pragma once
// x = H^-1 b for the symmetric positive definite 5x5 mass matrices of the
// model: H = L D L^T (unit lower L, no square roots: one division per column
// on the critical path) written out for n = 5 so the compiler unrolls it, then
// the two triangular solves. Reads only the lower triangle. Several times
// faster than Eigen's generic LLT on a fixed 5x5 (BM_MassMatrixSolve;
// docs/PERFORMANCE.md).
//
// A matrix that is not numerically positive definite (a pivot <= 0 or not
// finite) gives an all-NaN x, so a run stops with a non-finite state instead
// of continuing with a wrong acceleration.
#include <cmath>
#include <limits>
#include <type_traits>

#include "biped/numerics/lanes.hpp"

#include "biped/numerics/types.hpp"

namespace biped {

// The factorisation alone, so a caller can start it before independent work
// (the closed loop factors the true H before the controller runs). A template
// over the value type D (numerics/lanes.hpp): double, or lanes::Lane4 for four
// robots of a batch, each lane with exactly the double operations; a lane
// whose matrix is not positive definite solves to NaN.
template <typename D>
class BasicSpdFactor {
 public:
  // H(i, j) for i >= j: a Mat5, or a 5x5 of lanes.
  template <typename M>
  BIPED_KERNEL explicit BasicSpdFactor(const M& H) {
    // `#pragma GCC unroll`: without it GCC keeps the j loop and its
    // data-dependent inner trip counts.
    D d[n];
    lanes::Mask<D> ok = lanes::Mask<D>{} == lanes::Mask<D>{};  // true in every lane
#pragma GCC unroll 5
    for (int j = 0; j < n; ++j) {
      D v[n];  // L_jk d_k
      D dj = H(j, j);
#pragma GCC unroll 5
      for (int k = 0; k < j; ++k) {
        v[k] = L_[j][k] * d[k];
        dj -= L_[j][k] * v[k];
      }
      ok = ok & (dj > 0.0) & (dj < std::numeric_limits<double>::infinity());
      d[j] = dj;
      const D inv = 1.0 / dj;
      inv_d_[j] = inv;
#pragma GCC unroll 5
      for (int i = j + 1; i < n; ++i) {
        D lij = H(i, j);
#pragma GCC unroll 5
        for (int k = 0; k < j; ++k) lij -= L_[i][k] * v[k];
        L_[i][j] = lij * inv;
      }
    }
    ok_ = ok;
  }
  lanes::Mask<D> ok() const { return ok_; }
  // x = H^-1 b, b and x of n values each (x may not be b); NaN where not ok().
  BIPED_KERNEL void solve(const D* b, D* x) const {
    D y[n];
#pragma GCC unroll 5
    for (int i = 0; i < n; ++i) {  // L y = b
      D t = b[i];
#pragma GCC unroll 5
      for (int k = 0; k < i; ++k) t -= L_[i][k] * y[k];
      y[i] = t;
    }
#pragma GCC unroll 5
    for (int i = n - 1; i >= 0; --i) {  // D L^T x = y
      D t = y[i] * inv_d_[i];
#pragma GCC unroll 5
      for (int k = i + 1; k < n; ++k) t -= L_[k][i] * x[k];
      x[i] = t;
    }
    if constexpr (!std::is_same_v<D, double>)
      for (int i = 0; i < n; ++i)
        x[i] = lanes::select(ok_, x[i], lanes::splat<D>(std::numeric_limits<double>::quiet_NaN()));
  }
  Vec5 solve(const Vec5& b) const requires std::is_same_v<D, double> {
    if (!ok_) return Vec5::Constant(std::numeric_limits<double>::quiet_NaN());
    Vec5 x;
    solve(b.data(), x.data());
    return x;
  }

 private:
  static constexpr int n = 5;
  // Only the strict lower triangle of L_ is written and read; left
  // uninitialised on purpose (zeroing it would put a `rep stos` in every
  // factorisation).
  D L_[n][n];
  D inv_d_[n];
  lanes::Mask<D> ok_{};
};

using SpdFactor = BasicSpdFactor<double>;

inline Vec5 solve_spd(const Mat5& H, const Vec5& b) { return SpdFactor(H).solve(b); }

}  // namespace biped
