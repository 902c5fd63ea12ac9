#include "biped/model/relative.hpp"

namespace biped {

const Mat5& T_matrix() {
  static const Mat5 T = [] {
    Mat5 m;
    m << 1, 0, 0, 0, 0,   //
        1, -1, 0, 0, 0,   //
        0, 1, -1, 0, 0,   //
        0, 0, 1, 1, 0,    //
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
  const Mat5& S = S_matrix();
  out.H.noalias() = S.transpose() * abs.H * S;
  out.B.noalias() = S.transpose() * abs.B;
  out.G.noalias() = S.transpose() * abs.G;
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
  return r.H.llt().solve(tau_q - r.B - r.G);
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
