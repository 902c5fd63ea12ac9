#include "biped/model/linearize.hpp"

#include <cmath>
#include <stdexcept>

#include "biped/model/dynamics_kernel.hpp"
#include "biped/numerics/dual.hpp"

namespace biped {

namespace {

using AD = Dual<14>;  // d/d(q0..q4, dq0..dq4, u1..u4)

struct DynAD {
  AD h[5][5], B[5], G[5];
  AD& H(int i, int j) { return h[i][j]; }
};

// x = H^-1 b for a symmetric positive definite H (L D L^T, as numerics/spd_solve.hpp,
// over the dual numbers); false when a pivot is not positive.
bool spd_solve(const AD (&H)[5][5], const AD (&b)[5], AD (&x)[5]) {
  AD L[5][5], d[5];
  for (int j = 0; j < 5; ++j) {
    AD dj = H[j][j];
    for (int k = 0; k < j; ++k) dj -= L[j][k] * L[j][k] * d[k];
    if (!(dj.v > 0.0) || !std::isfinite(dj.v)) return false;
    d[j] = dj;
    for (int i = j + 1; i < 5; ++i) {
      AD lij = H[i][j];
      for (int k = 0; k < j; ++k) lij -= L[i][k] * L[j][k] * d[k];
      L[i][j] = lij / dj;
    }
  }
  AD y[5];
  for (int i = 0; i < 5; ++i) {
    y[i] = b[i];
    for (int k = 0; k < i; ++k) y[i] -= L[i][k] * y[k];
  }
  for (int i = 4; i >= 0; --i) {
    x[i] = y[i] / d[i];
    for (int k = i + 1; k < 5; ++k) x[i] -= L[k][i] * x[k];
  }
  return true;
}

}  // namespace

Linearization linearize(const Model& model, const Vec5& q, const Vec5& dq, const Vec4& u) {
  if (!q.allFinite() || !dq.allFinite() || !u.allFinite())
    throw std::invalid_argument("linearize: q, dq and u must be finite");
  AD qa[5], wa[5], ua[4];
  for (int i = 0; i < 5; ++i) {
    qa[i] = AD::variable(q[i], i);
    wa[i] = AD::variable(dq[i], 5 + i);
  }
  for (int j = 0; j < 4; ++j) ua[j] = AD::variable(u[j], 10 + j);
  // theta = S q (relative.hpp: theta0 = q0, theta1 = q0 - q1, theta2 = theta1 - q2,
  // theta3 = q3 - theta2, theta4 = theta3 - q4), and the rates alike.
  auto absolute = [](const AD(&r)[5], AD(&th)[5]) {
    th[0] = r[0];
    th[1] = r[0] - r[1];
    th[2] = th[1] - r[2];
    th[3] = r[3] - th[2];
    th[4] = th[3] - r[4];
  };
  AD th[5], w[5], s[5], c[5];
  absolute(qa, th);
  absolute(wa, w);
  for (int i = 0; i < 5; ++i) s[i] = sin(th[i]), c[i] = cos(th[i]);
  DynAD d;
  dynamics_kernel::fill_dynamics(model.inertial(), model.params().gravity_mps2,
                                 dynamics_kernel::state_products<AD>(s, c, w), d);
  // Absolute angles: H theta_dd = E u - B - G with E u = T^T [0, u] (relative.hpp's
  // torque_to_absolute); then q_dd = T theta_dd.
  AD tau[5] = {ua[0], ua[1] - ua[0], ua[2] - ua[1], ua[2] + ua[3], -ua[3]};
  AD rhs[5], thdd[5];
  for (int i = 0; i < 5; ++i) rhs[i] = tau[i] - d.B[i] - d.G[i];
  if (!spd_solve(d.h, rhs, thdd))
    throw std::invalid_argument("linearize: the mass matrix is not positive definite at this state");
  const AD qdd[5] = {thdd[0], thdd[0] - thdd[1], thdd[1] - thdd[2], thdd[2] + thdd[3], thdd[3] - thdd[4]};
  Linearization out;
  out.A.setZero();
  out.B.setZero();
  for (int i = 0; i < 5; ++i) {
    out.A(i, 5 + i) = 1.0;  // d(q_dot)/d(dq)
    out.ddq[i] = qdd[i].v;
    for (int k = 0; k < 10; ++k) out.A(5 + i, k) = qdd[i].d[static_cast<std::size_t>(k)];
    for (int j = 0; j < 4; ++j) out.B(5 + i, j) = qdd[i].d[static_cast<std::size_t>(10 + j)];
  }
  return out;
}

}  // namespace biped
