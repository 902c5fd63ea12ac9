#pragma once
// The wavelet neural network of the paper (eqs. 7-9), one per joint:
//
//   Upsilon_hat = sum_j w_j y_j,   y_j = prod_p phi((x_p - m_jp) / d_jp),
//   phi(z) = -z exp(-z^2 / 2)      (first derivative of a Gaussian)
//
// Translations m_jp and dilations d_jp are drawn once from a seeded generator
// and then fixed; only the output weights w adapt (law 15, in the controller).
// The product of the node's Gaussian factors is computed with one exponential
// per node: prod_p exp(-z_p^2/2) = exp(-sum_p z_p^2 / 2).
//
// Inputs ([decision], docs/MODEL.md §6: the paper does not say what they are) are
// named signals of the joint the network serves, each divided by a scale so it
// is of order one before the translations (drawn in [centre_min, centre_max])
// apply.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/numerics/fast_math.hpp"
#include "biped/model/types.hpp"

namespace biped {

enum class WnnInput {
  Error,            // e_l (rad)
  ErrorRate,        // de_l (rad/s)
  Position,         // q_l (rad)
  Velocity,         // dq_l (rad/s)
  RefPosition,      // q_d,l (rad)
  RefVelocity,      // dq_d,l (rad/s)
  RefAcceleration,  // ddq_d,l (rad/s^2)
  Phase,            // 2 * phase - 1, in [-1, 1] over the step
  AnklePosition,    // q0 (rad)
  AnkleVelocity,    // dq0 (rad/s)
};
const char* to_string(WnnInput in);
bool wnn_input_from_string(const std::string& s, WnnInput& out);

struct WnnParams {
  std::vector<WnnInput> inputs{WnnInput::Error, WnnInput::ErrorRate, WnnInput::RefPosition, WnnInput::RefVelocity,
                               WnnInput::RefAcceleration};
  std::vector<double> input_scale{0.01, 0.1, 0.5, 3.0, 30.0};  // divide each input by this
  int nodes = 4;
  double centre_min = -1.0, centre_max = 1.0;
  double dilation_min = 0.5, dilation_max = 1.5;
  std::uint64_t seed = 1;
  // [option, not in the paper; default off = the paper's random draws] Indices
  // of inputs whose translations are evenly spaced instead of random: node j
  // gets m_jp = centre_min + (centre_max - centre_min) j / (nodes - 1) (the
  // centre of the range for one node). Their dilations stay random in
  // [dilation_min, dilation_max]; the generator is still drawn for every
  // (node, input), so the other inputs get the same values as without the
  // option. Several grid inputs share the node index (a diagonal, not a tensor
  // grid). Used by the learning configuration (docs/RESULTS.md): a 1-D grid
  // over the phase covers the step evenly, where random centres leave gaps.
  std::vector<int> grid_inputs{};

  static constexpr int kMaxInputs = 8;
  static constexpr int kMaxNodes = 256;
  std::vector<std::string> problems(const std::string& prefix = "") const;
};

inline constexpr int kWnnSignalKinds = static_cast<int>(WnnInput::AnkleVelocity) + 1;  // WnnInput's enumerators

// The signals a network may read, for one joint, in WnnInput's order.
struct WnnSignals {
  double e, de, q, dq, qd, dqd, ddqd, phase, q0, dq0;
};
static_assert(sizeof(WnnSignals) == kWnnSignalKinds * sizeof(double), "one WnnSignals field per WnnInput");

// The signal of kind `in` (a table of members, not a switch: no branch).
inline double wnn_signal(const WnnSignals& sg, WnnInput in) {
  static constexpr double WnnSignals::*kField[kWnnSignalKinds] = {
      &WnnSignals::e,   &WnnSignals::de,   &WnnSignals::q,     &WnnSignals::dq, &WnnSignals::qd,
      &WnnSignals::dqd, &WnnSignals::ddqd, &WnnSignals::phase, &WnnSignals::q0, &WnnSignals::dq0};
  return sg.*kField[static_cast<int>(in)];
}
// The value input `in` takes before scaling: the signal, the phase as
// 2 * phase - 1 (in [-1, 1] over the step).
inline double wnn_input_value(const WnnSignals& sg, WnnInput in) {
  const double v = wnn_signal(sg, in);
  return in == WnnInput::Phase ? 2.0 * v - 1.0 : v;
}

class WaveletNetwork {
 public:
  // `joint` (0..3) decorrelates the draws of the four per-joint networks.
  WaveletNetwork(const WnnParams& p, int joint);

  int nodes() const { return nodes_; }
  int inputs() const { return inputs_; }
  double centre(int node, int input) const { return m_[node * inputs_ + input]; }
  double dilation(int node, int input) const { return 1.0 / inv_d_[node * inputs_ + input]; }
  double inverse_dilation(int node, int input) const { return inv_d_[node * inputs_ + input]; }

  // Normalised input vector x (size inputs()) from the joint's signals.
  void inputs_from(const WnnSignals& sig, double* x) const;
  // Node outputs Gamma (size nodes()) at x; returns sum_j w_j Gamma_j. The
  // controllers evaluate their four networks together (WaveletBank); this is
  // the one-network form, node by node.
  double evaluate(const double* x, const double* w, double* gamma) const;

 private:
  std::vector<WnnInput> in_;
  std::vector<double> inv_scale_;
  int inputs_ = 0, nodes_ = 0;
  std::vector<double> m_;      // nodes x inputs, row-major
  std::vector<double> inv_d_;  // 1 / d, nodes x inputs
};

// Portable uniform draw in [0, 1) from a 64-bit generator (the standard
// distributions differ between library implementations; this does not).
double uniform01(std::uint64_t bits);

}  // namespace biped
