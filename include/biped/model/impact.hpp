#pragma once
// The rigid, instantaneous, no-slip impact at touchdown and the leg relabelling
// (docs/MODEL.md §8; Hurmuzlu & Marghitu 1994, Grizzle et al. 2001).
//
// Extended coordinates q_e = (theta, x_b, y_b), (x_b, y_b) the position of the
// (old) stance foot, which is free during the impact. Every point of the robot
// is p = (x_b, y_b) + f(theta), so the kinetic energy is
//   KE = 1/2 dtheta^T H dtheta + M v_b^T J_com dtheta + 1/2 M |v_b|^2,
// i.e. De = [[H, (M J_com)^T], [M J_com, M I2]]: the off-diagonal block is the
// total mass times d(v_com)/d(dtheta) (sum_i m_i J_com,i = M J_com).
// The landing foot stops dead: E2 = d(p_swing_foot)/d(q_e) = [J_foot(theta), I2].
// Impulse-momentum with the impulse F acting at the landing foot:
//   [De  -E2^T] [dq_e+]   [De dq_e-]
//   [E2    0  ] [  F  ] = [   0    ],   dq_e- = (dtheta-, 0, 0).
// The impact is physically valid when the ground pushes (F_y > 0), the impulse
// lies in the friction cone (|F_x| <= mu F_y) and the old stance foot leaves
// the ground (its post-impact vertical velocity is > 0); these are reported,
// not enforced: the walking simulator decides what an invalid impact means.
#include "biped/model/defaults.hpp"
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"

namespace biped {

struct ImpactResult {
  Vec5 dtheta_plus = Vec5::Zero();         // post-impact absolute rates, OLD labels
  Vec2 base_velocity_plus = Vec2::Zero();  // old stance foot velocity after the impact (m/s)
  Vec2 impulse = Vec2::Zero();             // F = (F_x, F_y) on the landing foot (N s)
  double ke_before_J = 0.0, ke_after_J = 0.0;
  double mu = defaults::kFriction;
  bool normal_ok = false;    // F_y > 0
  bool friction_ok = false;  // |F_x| <= mu F_y
  bool liftoff_ok = false;   // old stance foot vertical velocity > 0
  bool valid() const { return normal_ok && friction_ok && liftoff_ok; }
  double energy_lost_J() const { return ke_before_J - ke_after_J; }
  // Why the impact is invalid, empty when valid.
  std::string problem() const;
};

// Impact at configuration theta (the swing foot should be on the ground) with
// pre-impact rates dtheta (stance foot at rest). mu: friction coefficient.
ImpactResult impact_map(const Model& model, const Vec5& theta, const Vec5& dtheta, double mu = defaults::kFriction);

// The state after the impact and the relabelling, in relative coordinates.
struct ImpactTransition {
  ImpactResult impact;
  Vec5 q_plus, dq_plus;  // NEW labels: the landed foot is the stance foot
};
ImpactTransition impact_and_relabel(const Model& model, const Vec5& q_minus, const Vec5& dq_minus,
                                    double mu = defaults::kFriction);

// Leg exchange: theta+ = R theta, applied to positions or rates.
inline Vec5 relabel_absolute(const Vec5& theta) { return relabel_matrix_absolute() * theta; }
inline Vec5 relabel_relative(const Vec5& q) { return relabel_matrix_relative() * q; }

// Angular momentum of the robot about a world point p (z component, counter-
// clockwise positive), with the stance foot at the origin moving at v_base.
// An independent check of the impact (it is conserved about the landing foot).
double angular_momentum_about(const Model& model, const Vec5& theta, const Vec5& dtheta, const Vec2& v_base,
                              const Vec2& p);

}  // namespace biped
