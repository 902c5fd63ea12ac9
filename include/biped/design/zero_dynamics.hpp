#pragma once
// The hybrid zero dynamics of a Bezier gait (gait/bezier_gait.hpp) and its
// restricted Poincare map (Westervelt, Grizzle & Koditschek, IEEE TAC 48(1),
// 2003, §IV-V; docs/DESIGN.md has the derivation in our coordinates).
//
// On the surface q = Phi(s) the momentum conjugate to the ankle angle,
// sigma = (H_q q_dot)_0 = I(s) s_dot, I(s) = (H_q(Phi) Phi')_0, obeys sigma_dot = -G_q,0
// (H_q does not depend on q0 and the ankle has no motor), so zeta = sigma^2 / 2 obeys
//     d zeta / ds = -I(s) G_q,0(Phi(s)),   zeta(s) = zeta_plus - V(s),   V(s) = -int_0^s d zeta / ds.
// The impact (model/impact.hpp) and the relabelling map the pre-impact state
// (Phi(1), Phi'(1) s_dot-) to post-impact rates v+ s_dot-; the gait is impact
// invariant when they lie on the surface again, q+ = Phi(0) and v+ parallel to
// Phi'(0). Then s_dot+ = r s_dot- with r = c . v+ / (theta_minus - theta_plus), sigma+ = delta sigma-,
// delta = I(0) r / I(1), and the restricted Poincare map on zeta- is
//     zeta-_{k+1} = delta^2 zeta-_k - V(1),
// with the fixed point zeta* = -V(1) / (1 - delta^2) and slope delta^2: a periodic
// orbit exists and is stable when 0 < delta^2 < 1, V(1) < 0 and zeta stays positive
// over the step (delta^2 zeta* > max V).
#include <vector>

#include "biped/gait/bezier_gait.hpp"
#include "biped/model/model.hpp"

namespace biped {

struct ZeroDynamics {
  // Impact invariance: |q+ - Phi(0)|_inf (rad) and |v+ / r - Phi'(0)|_inf (rad per unit s).
  double position_defect = 0.0, velocity_defect = 0.0;
  double I_plus = 0.0, I_minus = 0.0;        // I(0), I(1)
  double rate_ratio = 0.0;                   // r = s_dot+ / s_dot-
  double delta = 0.0, slope = 0.0;           // sigma+ / sigma-, delta^2
  double V_end = 0.0, V_max = 0.0;           // V(1), max over the step
  double zeta_minus = 0.0;                   // the fixed point zeta* (0 when none)
  double sdot_minus = 0.0, sdot_plus = 0.0;  // s_dot at the fixed point, before and after the impact
  double step_time_s = 0.0;
  bool exists = false;  // 0 < delta^2 < 1, V(1) < 0, zeta > 0 over the step
  // The orbit at 2 intervals + 1 points s = 0, 1/(2 intervals), ..., 1: s_dot, torques, ground force.
  std::vector<double> s, sdot;
  std::vector<Vec4> u;
  std::vector<Vec2> force;
};

// The zero dynamics of a gait on a robot, Simpson's rule over `intervals` intervals.
ZeroDynamics zero_dynamics(const Model& model, const BezierGaitParams& gait, int intervals = 400);

// The restricted Poincare map: zeta- of the next step from this step's.
double restricted_map(const ZeroDynamics& zd, double zeta_minus);

// zeta = sigma^2 / 2 of a state (relative coordinates): sigma = (H_q dq)_0.
double zeta_of(const Model& model, const Vec5& q, const Vec5& dq);

}  // namespace biped
