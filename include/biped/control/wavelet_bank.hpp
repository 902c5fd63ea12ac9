#pragma once
// The four per-joint wavelet networks of a controller, evaluated together.
//
// A controller needs all four networks' node outputs Gamma at every
// evaluation (16 nodes x 5 inputs at the paper's size). One network at a time
// is four calls, four short loops and four small exp passes, a large part of
// a hybrid closed-loop step (docs/PERFORMANCE.md). The bank keeps every network's
// translations and inverse dilations in one input-major table, nodes padded
// to blocks of 4, and computes each block's product of -z factors, |z|^2 and
// exponential in registers, two blocks at a time (the exponential's latency
// chains interleave), in one pass over all networks
// (src/control/wavelet_bank.cpp).
//
// The draws are those of WaveletNetwork(p, l) for l = 0..networks-1, so a bank
// and separately built networks give the same Gamma (to the last bits of the
// exponential; tests/test_wavelet_bank.cpp).
#include <vector>

#include "biped/control/wavelet_network.hpp"

namespace biped {

class WaveletBank {
 public:
  static constexpr int kMaxNetworks = 4;  // one per actuated joint

  // The signals of every network, by kind: v[static_cast<int>(WnnInput::X)][l]
  // is signal X of network l (the phase as in WnnSignals, in [0, 1]). Kind-major,
  // so scaling one input for all networks is one 4-wide operation.
  struct Signals {
    double v[kWnnSignalKinds][kMaxNetworks];
    // Network l's column from one joint's signals (inline: the member table
    // folds away and this is ten stores).
    void set(int l, const WnnSignals& sg) {
      for (int k = 0; k < kWnnSignalKinds; ++k) v[k][l] = wnn_signal(sg, static_cast<WnnInput>(k));
    }
    // Signal `kind` of every network at once: four values, or one for all.
    void set(WnnInput kind, const double* four) {
      for (int l = 0; l < kMaxNetworks; ++l) v[static_cast<int>(kind)][l] = four[l];
    }
    void set_all(WnnInput kind, double value) {
      for (int l = 0; l < kMaxNetworks; ++l) v[static_cast<int>(kind)][l] = value;
    }
  };

  WaveletBank() = default;  // no networks
  // Throws std::invalid_argument for invalid parameters (as WaveletNetwork)
  // or networks outside 0..kMaxNetworks.
  WaveletBank(const WnnParams& p, int networks);

  int networks() const { return static_cast<int>(nets_.size()); }
  int nodes() const { return nodes_; }
  int inputs() const { return inputs_; }
  // Distance between two networks' first nodes in `outputs`' gamma: nodes()
  // rounded up to a multiple of 4.
  int node_stride() const { return npad_; }
  const WaveletNetwork& network(int l) const { return nets_[static_cast<std::size_t>(l)]; }

  // Normalised inputs of every network, input-major: x[p * kMaxNetworks + l]
  // is input p of network l, as WaveletNetwork::inputs_from gives it. x holds
  // inputs() * kMaxNetworks values.
  void inputs_from(const Signals& sig, double* x) const;
  // Node outputs of every network: gamma[l * node_stride() + j] = Gamma_j of
  // network l at the inputs x (the layout of inputs_from), j < nodes(); the
  // padding entries up to node_stride() are written and meaningless.
  // gamma must hold networks() * node_stride() values. Never allocates.
  void outputs(const double* x, double* gamma) const;

  // The tables behind outputs(), for a batch that evaluates the bank of
  // several robots at once (sim/batch.hpp): entry (p, l * node_stride() + j)
  // of the row-major inputs() x table_stride() tables is input p of node j of
  // network l.
  const double* centre_table() const { return centre_.data(); }
  const double* inverse_dilation_table() const { return inv_dilation_.data(); }
  int table_stride() const { return stride_; }
  const std::vector<WnnInput>& input_kinds() const { return in_; }
  const std::vector<double>& inverse_scales() const { return inv_scale_; }

 private:
  std::vector<WaveletNetwork> nets_;
  int nodes_ = 0, inputs_ = 0, npad_ = 0, stride_ = 0;
  std::vector<WnnInput> in_;       // the networks' inputs (the same for all)
  std::vector<double> inv_scale_;  // 1 / input_scale
  // inputs x stride_ (networks * npad_ rounded up to a multiple of 8),
  // row-major: entry (p, l * npad_ + j) is node j of network l; padding nodes
  // have centre 0 and 1/d 0 (never stored).
  std::vector<double> centre_, inv_dilation_;
};

}  // namespace biped
