#pragma once
// Virtual constraints as Bezier polynomials of a phase variable (hybrid zero
// dynamics: Westervelt, Grizzle & Koditschek, IEEE TAC 48(1), 2003; the book
// "Feedback Control of Dynamic Bipedal Robot Locomotion", CRC 2007, ch. 6).
//
// The phase variable is linear in the relative coordinates,
//     theta = c . q,   s = (theta - theta_plus) / (theta_minus - theta_plus),
// s = 0 at the start of a step (theta_plus), 1 at touchdown (theta_minus); its
// rate is s_dot = grad_q . dq with grad_q = c / (theta_minus - theta_plus) and
// no curvature term (s_ddot = grad_q . ddq). c_0 != 0, so (theta, q_1..q_4) are
// coordinates: q_0 = (theta - c_1 q_1 - ... - c_4 q_4) / c_0.
//
// The outputs of the four actuated joints follow
//     h_d(s) = sum_{k=0..M} alpha_k b_k(s),   b_k(s) = C(M, k) s^k (1 - s)^(M - k),
// alpha_k in R^4 (one row of coefficients per joint q1..q4), and
//     dh_d/ds   = M sum_{k<M} (alpha_{k+1} - alpha_k) b_{k,M-1}(s),
//     d2h_d/ds2 = M (M - 1) sum_{k<M-1} (alpha_{k+2} - 2 alpha_{k+1} + alpha_k) b_{k,M-2}(s),
// exact (de Casteljau on the difference polygons), also outside [0, 1] where
// the polynomial is continued as it is (a robot running late or early).
#include <string>
#include <vector>

#include "biped/model/types.hpp"

namespace biped {

struct BezierGaitParams {
  // theta = c . q over the relative coordinates q0..q4 (c_0 != 0).
  Vec5 phase_c = (Vec5() << 1.0, 0.0, 0.0, 0.0, 0.0).finished();
  double theta_plus_rad = -0.2, theta_minus_rad = 0.2;
  // coefficients[j] = (alpha_0 .. alpha_M) of joint q_{j+1}; the same length M + 1 >= 2 for all four.
  std::vector<double> coefficients[4];
  int degree() const { return static_cast<int>(coefficients[0].size()) - 1; }
  std::vector<std::string> problems(const std::string& prefix = "") const;
};

// The Bezier polynomial of degree M = n - 1 with coefficients a[0..n-1] at s (de Casteljau),
// templated on the scalar so the gait design differentiates it (double, Jet, AD scalars).
template <class T, class A>
T bezier_value(const A* a, int n, const T& s) {
  // b[k] <- (1 - s) b[k] + s b[k+1], n - 1 times; at most 21 coefficients (BezierGaitParams::problems).
  T b[21];
  for (int k = 0; k < n; ++k) b[k] = T(a[k]);
  const T u = T(1.0) - s;
  for (int r = n - 1; r > 0; --r)
    for (int k = 0; k < r; ++k) b[k] = u * b[k] + s * b[k + 1];
  return b[0];
}

// h_d and its first two s-derivatives of one joint, from its coefficients a[0..n-1].
template <class T, class A>
void bezier_jet(const A* a, int n, const T& s, T& h, T& h1, T& h2) {
  const int M = n - 1;
  T d1[21], d2[21];
  for (int k = 0; k < M; ++k) d1[k] = T(a[k + 1]) - T(a[k]);
  for (int k = 0; k + 1 < M; ++k) d2[k] = d1[k + 1] - d1[k];
  h = bezier_value(a, n, s);
  h1 = M >= 1 ? T(double(M)) * bezier_value(d1, M, s) : T(0.0);
  h2 = M >= 2 ? T(double(M * (M - 1))) * bezier_value(d2, M - 1, s) : T(0.0);
}

struct BezierSample {
  double s = 0.0;
  Vec4 h = Vec4::Zero(), h1 = Vec4::Zero(), h2 = Vec4::Zero();  // h_d, dh_d/ds, d2h_d/ds2 (q1..q4)
};

struct BezierPhase {
  double s = 0.0, ds = 0.0;
  Vec5 grad_q = Vec5::Zero();  // ds/dq; d2s/dt2 = grad_q . ddq
};

class BezierGait {
 public:
  // Throws std::invalid_argument naming every problem of p (keys under `gait.`).
  explicit BezierGait(const BezierGaitParams& p);
  const BezierGaitParams& params() const { return p_; }
  BezierSample at(double s) const;
  BezierPhase phase_of(const Vec5& q, const Vec5& dq) const;
  // The state on the constraint surface at phase s moving at s_dot: q_{1..4} = h_d(s),
  // q_0 from theta = c . q, dq = dq/ds s_dot.
  void state_at(double s, double s_dot, Vec5& q, Vec5& dq) const;
  // dq/ds on the surface at s (q_0's row from c . dq/ds = theta_minus - theta_plus).
  Vec5 dq_ds(double s) const;

 private:
  BezierGaitParams p_;
};

}  // namespace biped
