#pragma once
// Relative (joint) coordinates and the maps between them (docs/MODEL.md §3).
//
//   q0 = theta1            the unactuated "hypothetical joint" at the ground
//   q1 = theta1 - theta2   stance knee
//   q2 = theta2 - theta3   stance hip
//   q3 = theta3 + theta4   swing hip   (the paper prints theta3 - theta4, which
//                                       contradicts its own E; E wins)
//   q4 = theta4 - theta5   swing knee
//
// q = T theta, theta = S q, tau_theta = E u with E = (dq_{1..4}/dtheta)^T
// (the paper's "tau_q = E tau_theta" is written backwards). In q:
//   H_q = S^T H S, B_q = S^T B, G_q = S^T G, H_q q_dd + B_q + G_q = [0, u].
#include "biped/model/model.hpp"
#include "biped/numerics/fast_math_kernels.hpp"

namespace biped {

const Mat5& T_matrix();   // q = T theta
const Mat5& S_matrix();   // theta = S q  (S = T^-1)
const Mat54& E_matrix();  // tau_theta = E u

// q = T theta with T's structure (each row has at most two entries of +-1):
// the same values as T_matrix() * theta, without the 5x5 product.
inline Vec5 to_relative(const Vec5& theta) {
  Vec5 q;
  q[0] = theta[0];
  q[1] = theta[0] - theta[1];
  q[2] = theta[1] - theta[2];
  q[3] = theta[2] + theta[3];
  q[4] = theta[3] - theta[4];
  return q;
}
inline Vec5 to_absolute(const Vec5& q) { return S_matrix() * q; }

// tau_q = S^T tau_theta; for tau_theta = E u this is exactly [0, u].
inline Vec5 torque_to_relative(const Vec5& tau_theta) { return S_matrix().transpose() * tau_theta; }
// tau_theta = T^T tau_q, with T's structure as to_relative.
inline Vec5 torque_to_absolute(const Vec5& tau_q) {
  Vec5 t;
  t[0] = tau_q[0] + tau_q[1];
  t[1] = tau_q[2] - tau_q[1];
  t[2] = tau_q[3] - tau_q[2];
  t[3] = tau_q[3] + tau_q[4];
  t[4] = -tau_q[4];
  return t;
}

// S^T v for theta = S q, using S's structure (entries 0, +-1; each column of S
// is the next one minus a unit vector): 8 additions instead of a 5x5 product.
//   (S^T v)_4 = -v4, _3 = v3 + v4, _2 = _3 - v2, _1 = _2 - v1, _0 = v0 - _1.
// v and r: anything indexed by [0..4] (Eigen vectors and rows, arrays of lanes).
template <typename In, typename Out>
BIPED_KERNEL void st_times(const In& v, Out&& r) {
  const auto r3 = v[3] + v[4];
  const auto r2 = r3 - v[2];
  const auto r1 = r2 - v[1];
  r[4] = -v[4];
  r[3] = r3;
  r[2] = r2;
  r[1] = r1;
  r[0] = v[0] - r1;
}

// H_q q_dd + B_q + G_q = tau_q
struct RelativeDynamics {
  Mat5 H;
  Vec5 B;
  Vec5 G;
};

// Transform absolute-angle dynamics into q coordinates.
void to_relative(const Dynamics& abs, RelativeDynamics& out);

// Evaluate the model directly at a relative state.
RelativeDynamics relative_dynamics(const Model& model, const Vec5& q, const Vec5& dq);

// q_dd = H_q^-1 (tau_q - B_q - G_q)
Vec5 relative_forward_dynamics(const Model& model, const Vec5& q, const Vec5& dq, const Vec5& tau_q);

// Relabelling of the legs at a step (docs/MODEL.md §8): the swing leg becomes the
// stance leg. In theta: theta+ = R theta-, R the anti-diagonal (-1,-1,1,-1,-1).
const Mat5& relabel_matrix_absolute();
// The same in q: q0+ = q0 - q1 - q2 - q3 + q4, q1+ = q4, q2+ = -q3, q3+ = -q2, q4+ = q1.
const Mat5& relabel_matrix_relative();

}  // namespace biped
