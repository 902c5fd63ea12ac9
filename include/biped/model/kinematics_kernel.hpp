#pragma once
// The point kinematics of docs/MODEL.md §1 as templates over the value type T
// (double: Model::position_from and its siblings are these; Dual<N>: the gait
// design's exact derivatives, numerics/dual.hpp). A point of the robot (stance
// foot at the origin) is p = sum_i coef_i (sin theta_i, up_i cos theta_i).
// s, c: the five sines and cosines; dth: the five angular velocities.
#include "biped/model/model.hpp"

namespace biped::kinematics_kernel {

template <typename T, typename S>
void position(const Vec5& coef, const S& s, const S& c, T out[2]) {
  out[0] = T(0.0);
  out[1] = T(0.0);
  for (int i = 0; i < 5; ++i) {
    out[0] += coef[i] * s[i];
    out[1] += coef[i] * kLinkUp[i] * c[i];
  }
}

// J(0, i) = d x / d theta_i, J(1, i) = d y / d theta_i.
template <typename T, typename S>
void jacobian(const Vec5& coef, const S& s, const S& c, T J[2][5]) {
  for (int i = 0; i < 5; ++i) {
    J[0][i] = coef[i] * c[i];
    J[1][i] = -coef[i] * kLinkUp[i] * s[i];
  }
}

// d/dt(J) dtheta: the point's acceleration is J theta_dd + this.
template <typename T, typename S, typename V>
void jdot_v(const Vec5& coef, const S& s, const S& c, const V& dth, T out[2]) {
  out[0] = T(0.0);
  out[1] = T(0.0);
  for (int i = 0; i < 5; ++i) {
    const T w2 = dth[i] * dth[i];
    out[0] -= coef[i] * s[i] * w2;
    out[1] -= coef[i] * kLinkUp[i] * c[i] * w2;
  }
}

}  // namespace biped::kinematics_kernel
