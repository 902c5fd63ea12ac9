#pragma once
// Double support: both feet on the ground (docs/MODEL.md §8, "Double support").
//
// The rear (stance) foot stays the origin of the single-support model and the
// front (swing) foot is held where it is: two constraints on the five absolute
// angles, so the closed chain has three degrees of freedom,
//   c(theta) = p_front(theta) - p_front(theta_0) = 0,
//   J theta_dd + Jdot theta_d = 0,            J = d p_front / d theta.
// With lambda the ground's force on the front foot (N, world axes, x forward,
// y up), Lagrange's equations of the single-support model gain J^T lambda:
//   H theta_dd + B + G = tau + J^T lambda,
// which with the constraint is one linear system, the KKT form
//   [ H  -J^T ] [theta_dd]   [tau - B - G ]
//   [ J   0   ] [lambda  ] = [-Jdot theta_d].
// The rear foot's force follows from the whole robot's linear momentum:
//   F_rear = M (a_com + g e_y) - lambda.
// double_support_dynamics() solves the KKT system; double_support_dynamics_projected()
// eliminates theta_dd first (lambda = (J H^-1 J^T)^-1 (-Jdot theta_d - J H^-1 (tau - B - G)))
// and is its independent twin in the tests.
#include <string>

#include "biped/model/model.hpp"

namespace biped {

struct DoubleSupportDynamics {
  Vec5 ddtheta = Vec5::Zero();      // rad/s^2, absolute angles
  Vec2 front_force = Vec2::Zero();  // N, the ground on the front (swing) foot
  Vec2 rear_force = Vec2::Zero();   // N, the ground on the rear (stance) foot
};

DoubleSupportDynamics double_support_dynamics(const Model& m, const Vec5& theta, const Vec5& dtheta,
                                              const Vec5& tau_theta);
DoubleSupportDynamics double_support_dynamics_projected(const Model& m, const Vec5& theta, const Vec5& dtheta,
                                                        const Vec5& tau_theta);

// The velocity of the closed chain nearest to dtheta in H's metric (the front
// foot at rest): dtheta - H^-1 J^T (J H^-1 J^T)^-1 J dtheta, the post-impact
// velocity of a perfectly plastic front-foot touchdown that keeps the rear foot down.
Vec5 double_support_velocity(const Model& m, const Vec5& theta, const Vec5& dtheta);

// The touchdown of the front foot that keeps the rear foot down (perfectly
// plastic, both feet at rest after it). Impulse-momentum with the impulses
// Lambda_f at the front foot and Lambda_r at the rear foot:
//   H (dtheta+ - dtheta-) = J^T Lambda_f           (the rear foot is the origin of
//                                                    theta: its impulse does no work there)
//   M (v_com+ - v_com-)   = Lambda_f + Lambda_r     (the whole robot's linear momentum)
// with J dtheta+ = 0, so Lambda_f = -(J H^-1 J^T)^-1 J dtheta- and dtheta+ =
// double_support_velocity(). Valid when both feet push (Lambda_y > 0 at the front,
// >= 0 at the rear: the rear foot may carry no impulse) and both impulses lie in
// the friction cone; otherwise the rear foot would have to pull or slide, and the
// touchdown is the swap impact of model/impact.hpp (the rear foot lifting).
// pull_tol_Ns >= 0: a rear impulse no larger than this (|Lambda_r| <= pull_tol) is
// accepted whatever its direction, as the limit of the micro-impacts by which a
// rear foot that is pressed down right after re-lands (docs/WALKING.md); 0 = strict.
struct DoubleSupportImpact {
  Vec5 dtheta_plus = Vec5::Zero();    // rad/s, the rear foot the origin, both feet at rest
  Vec2 front_impulse = Vec2::Zero();  // N s, the ground on the front foot
  Vec2 rear_impulse = Vec2::Zero();   // N s, the ground on the rear foot
  double ke_before_J = 0.0, ke_after_J = 0.0;
  double mu = 0.0;
  bool front_normal_ok = false, front_friction_ok = false;  // Lambda_f,y > 0, |Lambda_f,x| <= mu Lambda_f,y
  bool rear_normal_ok = false, rear_friction_ok = false;    // Lambda_r,y >= 0, |Lambda_r,x| <= mu Lambda_r,y
  bool rear_within_tol = false;                             // |Lambda_r| <= pull_tol_Ns (accepted as negligible)
  bool valid() const { return front_normal_ok && front_friction_ok && rear_normal_ok && rear_friction_ok; }
  // Why the touchdown cannot keep the rear foot down; empty when valid.
  std::string problem() const;
};
DoubleSupportImpact double_support_impact(const Model& m, const Vec5& theta, const Vec5& dtheta_minus, double mu,
                                          double pull_tol_Ns = 0.0);

}  // namespace biped
