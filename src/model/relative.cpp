#include "biped/model/relative.hpp"
#include "biped/numerics/spd_solve.hpp"

namespace biped {

const Mat5& T_matrix() {
  static const Mat5 T = [] {
    Mat5 m;
    m << 1, 0, 0, 0, 0,  //
        1, -1, 0, 0, 0,  //
        0, 1, -1, 0, 0,  //
        0, 0, 1, 1, 0,   //
        0, 0, 0, 1, -1;
    return m;
  }();
  return T;
}

const Mat5& S_matrix() {
  // theta1 = q0, theta2 = q0 - q1, theta3 = q0 - q1 - q2,
  // theta4 = q3 - theta3 = -q0 + q1 + q2 + q3, theta5 = theta4 - q4.
  static const Mat5 S = [] {
    Mat5 m;
    m << 1, 0, 0, 0, 0,   //
        1, -1, 0, 0, 0,   //
        1, -1, -1, 0, 0,  //
        -1, 1, 1, 1, 0,   //
        -1, 1, 1, 1, -1;
    return m;
  }();
  return S;
}

const Mat54& E_matrix() {
  static const Mat54 E = [] {
    Mat54 m;
    m << 1, 0, 0, 0,  //
        -1, 1, 0, 0,  //
        0, -1, 1, 0,  //
        0, 0, 1, 1,   //
        0, 0, 0, -1;
    return m;
  }();
  return E;
}

void to_relative(const Dynamics& abs, RelativeDynamics& out) {
  // A = S^T H (rows), then H_q = A S = (S^T A^T)^T; H_q is symmetric, so
  // H_q = S^T (S^T H)^T with the same structured product applied twice.
  Mat5 A;  // A.col(j) = S^T H.col(j) = (S^T H)(:, j)
  for (int j = 0; j < 5; ++j) st_times(abs.H.col(j), A.col(j));
  // H_q(i, :) = (A S)(i, :) = (S^T A^T)(:, i)^T
  for (int i = 0; i < 5; ++i) st_times(A.row(i), out.H.row(i));
  st_times(abs.B, out.B);
  st_times(abs.G, out.G);
}

RelativeDynamics relative_dynamics(const Model& model, const Vec5& q, const Vec5& dq) {
  Dynamics d;
  model.dynamics(Trig::of(to_absolute(q)), to_absolute(dq), d);
  RelativeDynamics r;
  to_relative(d, r);
  return r;
}

Vec5 relative_forward_dynamics(const Model& model, const Vec5& q, const Vec5& dq, const Vec5& tau_q) {
  const RelativeDynamics r = relative_dynamics(model, q, dq);
  return solve_spd(r.H, tau_q - r.B - r.G);
}

const Mat5& relabel_matrix_absolute() {
  static const Mat5 R = [] {
    Mat5 m = Mat5::Zero();
    m(0, 4) = -1;
    m(1, 3) = -1;
    m(2, 2) = 1;
    m(3, 1) = -1;
    m(4, 0) = -1;
    return m;
  }();
  return R;
}

const Mat5& relabel_matrix_relative() {
  static const Mat5 Rq = [] { return Mat5(T_matrix() * relabel_matrix_absolute() * S_matrix()); }();
  return Rq;
}

}  // namespace biped
