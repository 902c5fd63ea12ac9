#pragma once
// H, B, G of the model in absolute angles (docs/MODEL.md §2) from the state's
// trigonometric products, as templates over the value type D (double: one
// robot; lanes::Lane4: four robots of a batch, sim/batch.hpp), so the batch
// computes every lane with exactly the operations of Model::dynamics_with.
//
// Loops unrolled (`#pragma GCC unroll`) so the pair indices are constants and
// B accumulates in registers: GCC otherwise keeps the table loop.
#include "biped/model/model.hpp"
#include "biped/numerics/lanes.hpp"

namespace biped::dynamics_kernel {

// Pairs (i, j), i < j, with a non-zero inertial coupling, and their sigma:
// -1 for stance-swing pairs (the swing angles are measured from the downward
// vertical), +1 otherwise. Torso and swing leg (2,3), (2,4) do not couple
// through the links. `rotor`: the pair's entry of R = sum_j e_j e_j^T, the
// rotors' J N^2 dq_j^2 / 2 in absolute angles (docs/MODEL.md §2): -1 for the
// links a knee or the stance hip joins (q = theta_i - theta_j).
struct Pair {
  int i, j;
  double sigma;
  bool rotor;
};
inline constexpr Pair kPairs[8] = {{0, 1, 1.0, true}, {0, 2, 1.0, false},  {0, 3, -1.0, false}, {0, 4, -1.0, false},
                                   {1, 2, 1.0, true}, {1, 3, -1.0, false}, {1, 4, -1.0, false}, {3, 4, 1.0, true}};
// R's diagonal: each of the four joint rates q1..q4 holds the angle of the links
// it joins, once each: theta_1 and theta_5 one joint, theta_2..4 two.
inline constexpr double kRotorDiagonal[5] = {1.0, 2.0, 2.0, 2.0, 1.0};

// What H, B, G take from the state alone: cos / sin of (theta_i - sigma theta_j)
// for the coupled pairs, sin theta_i for G, dtheta_i^2 for B. Shared by every
// model evaluated at the same state (the nominal and the true robot).
template <typename D>
struct StateProducts {
  D cij[8], sij[8], w2[5], s[5];
};

// s, c: the five sines and cosines; dth: the five angular velocities.
template <typename D, typename S, typename V>
BIPED_KERNEL StateProducts<D> state_products(const S& s, const S& c, const V& dth) {
  StateProducts<D> sp;
#pragma GCC unroll 8
  for (int k = 0; k < 8; ++k) {
    const int i = kPairs[k].i, j = kPairs[k].j;
    const double sg = kPairs[k].sigma;
    sp.cij[k] = c[i] * c[j] + sg * s[i] * s[j];
    sp.sij[k] = s[i] * c[j] - sg * c[i] * s[j];
  }
#pragma GCC unroll 5
  for (int i = 0; i < 5; ++i) {
    sp.w2[i] = dth[i] * dth[i];
    sp.s[i] = s[i];
  }
  return sp;
}

// H, B, G of one set of inertial constants k (Model::Inertial, or one whose
// members are lanes) from the shared products. Out has H(i, j), B[i], G[i].
// The rotors' part of H is constant, so B (from dH/dtheta) has none of it.
template <typename D, typename K, typename Out>
BIPED_KERNEL void fill_dynamics(const K& k, double g, const StateProducts<D>& sp, Out& out) {
  D b[5];
#pragma GCC unroll 5
  for (int i = 0; i < 5; ++i) {
    b[i] = lanes::splat<D>(0.0);
    out.H(i, i) = lanes::splat<D>(0.0) + k.h_diag[i];
    out.G[i] = -g * k.mu[i] * kLinkUp[i] * sp.s[i];
  }
  // The swing hip q3 = theta_3 + theta_4 couples torso and swing thigh through R only (+1).
  out.H(2, 3) = out.H(3, 2) = lanes::splat<D>(0.0) + k.rotor;
  out.H(2, 4) = out.H(4, 2) = lanes::splat<D>(0.0);
#pragma GCC unroll 8
  for (int c = 0; c < 8; ++c) {
    const int i = kPairs[c].i, j = kPairs[c].j;
    D hij = k.coupling[c] * sp.cij[c];
    // R's -1 (x - (+0.0) is x to the bit, -0.0 included: no rotor, no change)
    if (kPairs[c].rotor) hij = hij - k.rotor;
    out.H(i, j) = hij;
    out.H(j, i) = hij;
    // B_i = sum_j dH_ij/dtheta_j * dtheta_j^2 (docs/MODEL.md §2)
    b[i] += k.coupling[c] * kPairs[c].sigma * sp.sij[c] * sp.w2[j];
    b[j] -= k.coupling[c] * sp.sij[c] * sp.w2[i];
  }
#pragma GCC unroll 5
  for (int i = 0; i < 5; ++i) out.B[i] = b[i];
}

}  // namespace biped::dynamics_kernel
