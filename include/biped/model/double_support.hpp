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
#include "biped/model/model.hpp"

namespace biped {

struct DoubleSupportDynamics {
  Vec5 ddtheta = Vec5::Zero();   // rad/s^2, absolute angles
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

}  // namespace biped
