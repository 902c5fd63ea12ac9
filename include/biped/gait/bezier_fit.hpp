#pragma once
// A Bezier gait (gait/bezier_gait.hpp) fitted to a phase gait (gait/phase_gait.hpp):
// the phase gait's q(tau) sampled at tau in [0, 1], each sample's phase variable
// theta = c . q, and per joint the degree-M Bezier polynomial in
// s = (theta - theta(0)) / (theta(1) - theta(0)) nearest in least squares to
// q_1..q_4. A starting point for gait design, and a walkable Bezier gait for tests.
#include "biped/gait/bezier_gait.hpp"
#include "biped/gait/phase_gait.hpp"

namespace biped {

// Throws std::invalid_argument when theta is not strictly monotone over the step
// or degree is outside 1..20.
BezierGaitParams fit_bezier(const PhaseGait& gait, const Vec5& phase_c, int degree, int samples = 201);

// The stance leg's angle from the upward vertical, foot to hip, linearised: the
// shank and thigh absolute angles weighted by their lengths,
//     theta = (l1 theta1 + l2 theta2) / (l1 + l2) = q0 - l2 / (l1 + l2) q1.
Vec5 stance_leg_phase(const ModelParams& model);

}  // namespace biped
