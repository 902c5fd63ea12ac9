#pragma once
// The single-support dynamics linearised at a state and input, in relative
// coordinates (docs/MODEL.md §3): x = (q0..q4, dq0..dq4), u = the four joint
// torques (N m), x_dot = f(x, u) = (dq, H_q^-1 ([0, u] - B_q - G_q)), stance foot
// pinned. A = df/dx and B = df/du are exact to rounding: forward-mode automatic
// differentiation (numerics/dual.hpp) through the same kernel as Model::dynamics
// (model/dynamics_kernel.hpp), rotors included.
#include <Eigen/Core>

#include "biped/model/model.hpp"

namespace biped {

struct Linearization {
  Eigen::Matrix<double, 10, 10> A;  // df/dx
  Eigen::Matrix<double, 10, 4> B;   // df/du
  Vec5 ddq;                         // f's second half at the point: q_dd (rad/s^2)
};

// Throws std::invalid_argument when a value is not finite or H_q is not positive
// definite there.
Linearization linearize(const Model& model, const Vec5& q, const Vec5& dq, const Vec4& u);

}  // namespace biped
