#pragma once
// Internal to src/design: the hybrid zero dynamics of a Bezier gait
// (include/biped/design/zero_dynamics.hpp has the equations), templated on the
// scalar T (double, or Dual<N> for the exact Jacobian of the design problem).
//
// On the constraint surface q = Phi(s) (q_{1..4} = h_d(s), q_0 from theta = c . q)
// with q_dot = Phi'(s) s_dot, q_ddot = Phi'' s_dot^2 + Phi' s_ddot, the relative
// dynamics H_q q_ddot + B_q + G_q = [0, u] (H_q = S^T H S, B_q = S^T B, G_q = S^T G,
// docs/MODEL.md §3; B quadratic in the rates, so B_q(q, Phi' s_dot) = s_dot^2 B_q(q, Phi')) give
//   row 0:  I s_ddot + a0 s_dot^2 + g0 = 0,  I = (H_q Phi')_0,  a0 = (H_q Phi'' + B_q(q, Phi'))_0,  g0 = G_q,0,
//   rows 1..4: u = Ua s_dot^2 + Ub  (s_ddot eliminated),
// and the ground's force on the stance foot F = M (a_com + g e_y) = Fa s_dot^2 + Fb.
// sigma = (H_q q_dot)_0 = I s_dot is the momentum conjugate to the ankle angle q0
// (H does not depend on q0: sigma_dot = -g0), so zeta = sigma^2 / 2 obeys
// d zeta / ds = -I g0, a quadrature in s alone.
#include <vector>

#include "biped/gait/bezier_gait.hpp"
#include "biped/model/dynamics_kernel.hpp"
#include "biped/model/impact_kernel.hpp"
#include "biped/model/kinematics_kernel.hpp"
#include "biped/model/relative.hpp"
#include "biped/numerics/dual.hpp"

namespace biped::design_detail {

using std::abs;
using std::cos;
using std::sin;
using std::sqrt;

// What the surface needs of the robot.
struct Robot {
  Model::Inertial k;
  double g = 9.81, mass = 0.0;
  Vec5 foot, com;  // point coefficients of the swing foot and of the COM
  Mat5 relabel;    // q+ = relabel q- (relative coordinates)
  explicit Robot(const Model& m)
      : k(m.inertial()),
        g(m.params().gravity_mps2),
        mass(m.total_mass()),
        foot(m.point_coefficients(Point::SwingFoot)),
        com(m.point_coefficients(Point::Com)),
        relabel(relabel_matrix_relative()) {}
};

// theta = S q (docs/MODEL.md §3): theta0 = q0, theta1 = q0 - q1, theta2 = theta1 - q2,
// theta3 = q3 - theta2, theta4 = theta3 - q4.
template <class T>
void absolute(const T q[5], T th[5]) {
  th[0] = q[0];
  th[1] = q[0] - q[1];
  th[2] = th[1] - q[2];
  th[3] = q[3] - th[2];
  th[4] = th[3] - q[4];
}
template <class T>
void relative(const T th[5], T q[5]) {
  q[0] = th[0];
  q[1] = th[0] - th[1];
  q[2] = th[1] - th[2];
  q[3] = th[2] + th[3];
  q[4] = th[3] - th[4];
}

template <class T>
struct Dyn {
  T h[5][5], B[5], G[5];
  T& H(int i, int j) { return h[i][j]; }
};

// H, B, G in absolute angles at theta with rates w (the model's kernel).
template <class T>
Dyn<T> dynamics(const Robot& r, const T th[5], const T w[5], T s[5], T c[5]) {
  for (int i = 0; i < 5; ++i) {
    s[i] = sin(th[i]);
    c[i] = cos(th[i]);
  }
  Dyn<T> d;
  dynamics_kernel::fill_dynamics(r.k, r.g, dynamics_kernel::state_products<T>(s, c, w), d);
  return d;
}

// A Bezier gait over the scalar T: coefficients a[j][0..M], theta = c . q, theta_plus and the span.
template <class T>
struct Gait {
  T a[4][21];
  int M = 0;
  Vec5 c;
  T theta_plus, span;
};

template <class T>
Gait<T> gait_of(const BezierGaitParams& p) {
  Gait<T> g;
  g.M = p.degree();
  g.c = p.phase_c;
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k <= g.M; ++k) g.a[j][k] = T(p.coefficients[j][static_cast<std::size_t>(k)]);
  g.theta_plus = T(p.theta_plus_rad);
  g.span = T(p.theta_minus_rad - p.theta_plus_rad);
  return g;
}

// Phi(s), Phi'(s), Phi''(s).
template <class T>
void surface(const Gait<T>& g, double s, T q[5], T d1[5], T d2[5]) {
  T cq(0.0), cd1(0.0), cd2(0.0);
  for (int j = 0; j < 4; ++j) {
    bezier_jet(g.a[j], g.M + 1, T(s), q[j + 1], d1[j + 1], d2[j + 1]);
    cq += g.c[j + 1] * q[j + 1];
    cd1 += g.c[j + 1] * d1[j + 1];
    cd2 += g.c[j + 1] * d2[j + 1];
  }
  q[0] = (g.theta_plus + s * g.span - cq) / g.c[0];
  d1[0] = (g.span - cd1) / g.c[0];
  d2[0] = -cd2 / g.c[0];
}

// One point of the surface, as the design's constraints and cost need it.
template <class T>
struct SurfacePoint {
  double s = 0.0;
  T q[5], d1[5];
  T I, a0, g0;     // row 0: I s_ddot + a0 s_dot^2 + g0 = 0
  T Ua[4], Ub[4];  // u = Ua s_dot^2 + Ub
  T Fa[2], Fb[2];  // F = Fa s_dot^2 + Fb
  T foot_y;        // swing-foot height
  T dzeta_ds() const { return -(I * g0); }
};

template <class T>
SurfacePoint<T> surface_point(const Robot& r, const Gait<T>& g, double s) {
  SurfacePoint<T> p;
  p.s = s;
  T d2[5], th[5], a1[5], a2[5], sn[5], cs[5];
  surface(g, s, p.q, p.d1, d2);
  absolute(p.q, th);
  absolute(p.d1, a1);
  absolute(d2, a2);
  Dyn<T> d = dynamics(r, th, a1, sn, cs);
  T y1[5], y2[5], R1[5], R2[5], Rg[5];
  for (int i = 0; i < 5; ++i) {
    y1[i] = T(0.0);
    y2[i] = d.B[i];
    for (int j = 0; j < 5; ++j) {
      y1[i] += d.h[i][j] * a1[j];
      y2[i] += d.h[i][j] * a2[j];
    }
  }
  st_times(y1, R1);
  st_times(y2, R2);
  st_times(d.G, Rg);
  p.I = R1[0];
  p.a0 = R2[0];
  p.g0 = Rg[0];
  const T ka = p.a0 / p.I, kg = p.g0 / p.I;  // s_ddot = -(ka s_dot^2 + kg)
  for (int j = 0; j < 4; ++j) {
    p.Ua[j] = R2[j + 1] - R1[j + 1] * ka;
    p.Ub[j] = Rg[j + 1] - R1[j + 1] * kg;
  }
  T Jc[2][5], jdv[2], fp[2];
  kinematics_kernel::jacobian(r.com, sn, cs, Jc);
  kinematics_kernel::jdot_v(r.com, sn, cs, a1, jdv);
  for (int k = 0; k < 2; ++k) {
    T ja2(0.0), ja1(0.0);
    for (int i = 0; i < 5; ++i) {
      ja2 += Jc[k][i] * a2[i];
      ja1 += Jc[k][i] * a1[i];
    }
    p.Fa[k] = r.mass * (ja2 + jdv[k] - ja1 * ka);
    p.Fb[k] = r.mass * (-(ja1 * kg));
  }
  p.Fb[1] += r.mass * r.g;
  kinematics_kernel::position(r.foot, sn, cs, fp);
  p.foot_y = fp[1];
  return p;
}

// The impact at the end of the step (s = 1) per unit pre-impact phase rate: the
// post-impact relative rates (new labels) v_plus, the impulse, the old stance
// foot's velocity and the landing foot's velocity before, all times s_dot-.
template <class T>
struct EndImpact {
  T q_minus[5], v_minus[5], q_plus[5], v_plus[5];
  T impulse[2], base_velocity[2], foot_velocity[2], foot_position[2];
};

template <class T>
EndImpact<T> end_impact(const Robot& r, const Gait<T>& g) {
  EndImpact<T> e;
  T d2[5], th[5], w[5], sn[5], cs[5];
  surface(g, 1.0, e.q_minus, e.v_minus, d2);
  absolute(e.q_minus, th);
  absolute(e.v_minus, w);
  const Dyn<T> d = dynamics(r, th, w, sn, cs);
  T Jc[2][5], Jf[2][5];
  kinematics_kernel::jacobian(r.com, sn, cs, Jc);
  kinematics_kernel::jacobian(r.foot, sn, cs, Jf);
  kinematics_kernel::position(r.foot, sn, cs, e.foot_position);
  for (int k = 0; k < 2; ++k) {
    e.foot_velocity[k] = T(0.0);
    for (int i = 0; i < 5; ++i) e.foot_velocity[k] += Jf[k][i] * w[i];
  }
  const impact_kernel::Unit<T> u = impact_kernel::impact(d.h, Jc, Jf, r.mass, w);
  T vr[5];
  relative(u.dtheta_plus, vr);
  for (int i = 0; i < 5; ++i) {
    e.q_plus[i] = T(0.0);
    e.v_plus[i] = T(0.0);
    for (int j = 0; j < 5; ++j) {
      e.q_plus[i] += r.relabel(i, j) * e.q_minus[j];
      e.v_plus[i] += r.relabel(i, j) * vr[j];
    }
  }
  for (int k = 0; k < 2; ++k) {
    e.impulse[k] = u.impulse[k];
    e.base_velocity[k] = u.base_velocity[k];
  }
  return e;
}

// The step's sample points s = 0, h/2, h, ..., 1 (2N + 1 of them, h = 1/N) and
// V(s) = -int_0^s dzeta/ds at each: Simpson over each interval to its end, the
// quadratic through the interval's three points to its middle.
template <class T>
void potential(const std::vector<SurfacePoint<T>>& pts, std::vector<T>& V) {
  const int n = static_cast<int>(pts.size());
  V.assign(static_cast<std::size_t>(n), T(0.0));
  const double h = pts[2].s - pts[0].s;
  for (int i = 0; i + 2 < n; i += 2) {
    const T f0 = pts[i].dzeta_ds(), fm = pts[i + 1].dzeta_ds(), f1 = pts[i + 2].dzeta_ds();
    V[i + 1] = V[i] - (h / 24.0) * (5.0 * f0 + 8.0 * fm - f1);
    V[i + 2] = V[i] - (h / 6.0) * (f0 + 4.0 * fm + f1);
  }
}

}  // namespace biped::design_detail
