// The bank's node outputs, two blocks of 4 nodes at a time. This file is
// compiled with -fno-trapping-math (src/CMakeLists.txt) so the exponential's
// selects are blends, and -ffp-contract=off; with GCC on x86-64 each loop is
// built for x86-64-v3 (AVX2, a block per register) and the baseline (SSE2),
// bit-identical, the build chosen by active_vector_path() (numerics/fast_math.hpp).
#include "biped/control/wavelet_bank.hpp"

#include "biped/numerics/fast_math.hpp"
#include "biped/numerics/fast_math_kernels.hpp"

#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <stdexcept>

namespace biped {
namespace {

// A block of 4 nodes is one Block4 (fast_math_kernels.hpp). The exponential
// is a chain of dependent multiply-adds, so its latency, not the arithmetic,
// sets the cost: the loop takes two blocks at a time, written out, so their
// chains interleave (a generic 8-wide vector instead makes GCC 12 spill every
// operation).
using fast_math::Block4;
using fast_math::load4;

BIPED_KERNEL void bank_outputs_body(const double* x, int inputs, int nets, int npad, int stride, const double* centre,
                                    const double* inv_d, double* gamma) {
  // Blocks of 4 padded nodes run over all networks (block b is network
  // b / per_net's); the table holds an even number of blocks (stride is a
  // multiple of 8), so pairs never run past it. A padding block after the
  // last network reads that network's inputs and is never stored.
  const int per_net = npad / 4;
  const int real = nets * per_net;
  for (int b = 0; b < real; b += 2) {
    const int l0 = b / per_net, l1 = b + 1 < real ? (b + 1) / per_net : l0;
    Block4 prod0 = Block4{} + 1.0, prod1 = prod0, sq0 = Block4{}, sq1 = Block4{};
    for (int q = 0; q < inputs; ++q) {
      const double* m = centre + q * stride + 4 * b;
      const double* id = inv_d + q * stride + 4 * b;
      const double* xq = x + q * WaveletBank::kMaxNetworks;
      // -z = (m - x) / d, exactly the negated (x - m) / d: the factor -z directly.
      const Block4 nz0 = (load4(m) - xq[l0]) * load4(id);
      const Block4 nz1 = (load4(m + 4) - xq[l1]) * load4(id + 4);
      prod0 *= nz0;  // prod_p -z_p
      prod1 *= nz1;
      sq0 += nz0 * nz0;  // |z|^2, summed in input order
      sq1 += nz1 * nz1;
    }
    const Block4 g0 = prod0 * fast_math::exp_nonpositive_kernel<Block4, fast_math::Block4Bits>(-0.5 * sq0);
    const Block4 g1 = prod1 * fast_math::exp_nonpositive_kernel<Block4, fast_math::Block4Bits>(-0.5 * sq1);
    fast_math::store4(gamma + 4 * b, g0);  // gamma has the table's padded layout
    if (b + 1 < real) fast_math::store4(gamma + 4 * b + 4, g1);
  }
}

// x[p * 4 + l] = input p of network l: one 4-wide operation per input (in
// the AVX2 build one register; GCC's SSE2 lowering of the 32-byte vector goes
// through the stack).
BIPED_KERNEL void scale_inputs_body(const double* signals, const WnnInput* in, const double* inv_scale, int inputs,
                                    double* x) {
  static_assert(WaveletBank::kMaxNetworks == 4, "one Block4 per input");
  for (int p = 0; p < inputs; ++p) {
    Block4 v = load4(signals + static_cast<int>(in[p]) * WaveletBank::kMaxNetworks);
    if (in[p] == WnnInput::Phase) v = 2.0 * v - 1.0;  // [0, 1] -> [-1, 1], as wnn_input_value
    fast_math::store4(x + p * WaveletBank::kMaxNetworks, v * inv_scale[p]);
  }
}

// The two builds of each loop (see VectorPath).
void bank_outputs_base(const double* x, int inputs, int nets, int npad, int stride, const double* centre,
                       const double* inv_d, double* gamma) {
  bank_outputs_body(x, inputs, nets, npad, stride, centre, inv_d, gamma);
}
void scale_inputs_base(const double* signals, const WnnInput* in, const double* inv_scale, int inputs, double* x) {
  scale_inputs_body(signals, in, inv_scale, inputs, x);
}
#if BIPED_HAVE_V3_PATH
BIPED_TARGET_V3 void bank_outputs_v3(const double* x, int inputs, int nets, int npad, int stride, const double* centre,
                                     const double* inv_d, double* gamma) {
  bank_outputs_body(x, inputs, nets, npad, stride, centre, inv_d, gamma);
}
BIPED_TARGET_V3 void scale_inputs_v3(const double* signals, const WnnInput* in, const double* inv_scale, int inputs,
                                     double* x) {
  scale_inputs_body(signals, in, inv_scale, inputs, x);
}
#endif

}  // namespace

WaveletBank::WaveletBank(const WnnParams& p, int networks) {
  if (networks < 0 || networks > kMaxNetworks)
    throw std::invalid_argument(fmt::format("WaveletBank: networks must lie in 0..{}, got {}", kMaxNetworks, networks));
  for (int l = 0; l < networks; ++l) nets_.emplace_back(p, l);  // validates p
  nodes_ = p.nodes;
  inputs_ = static_cast<int>(p.inputs.size());
  in_ = p.inputs;
  for (double sc : p.input_scale) inv_scale_.push_back(1.0 / sc);
  npad_ = (nodes_ + 3) / 4 * 4;
  stride_ = (networks * npad_ + 7) / 8 * 8;  // an even number of blocks (bank_outputs takes pairs)
  const auto stride = static_cast<std::size_t>(stride_);
  centre_.assign(static_cast<std::size_t>(inputs_) * stride, 0.0);
  inv_dilation_.assign(centre_.size(), 0.0);
  for (int l = 0; l < networks; ++l)
    for (int j = 0; j < nodes_; ++j)
      for (int q = 0; q < inputs_; ++q) {
        const std::size_t at = static_cast<std::size_t>(q) * stride + static_cast<std::size_t>(l * npad_ + j);
        centre_[at] = nets_[static_cast<std::size_t>(l)].centre(j, q);
        inv_dilation_[at] = nets_[static_cast<std::size_t>(l)].inverse_dilation(j, q);
      }
}

void WaveletBank::outputs(const double* x, double* gamma) const {
  if (nets_.empty()) return;
#if BIPED_HAVE_V3_PATH
  if (uses_v3_kernels(active_vector_path()))
    return bank_outputs_v3(x, inputs_, networks(), npad_, stride_, centre_.data(), inv_dilation_.data(), gamma);
#endif
  bank_outputs_base(x, inputs_, networks(), npad_, stride_, centre_.data(), inv_dilation_.data(), gamma);
}

void WaveletBank::inputs_from(const Signals& sig, double* x) const {
#if BIPED_HAVE_V3_PATH
  if (uses_v3_kernels(active_vector_path()))
    return scale_inputs_v3(sig.v[0], in_.data(), inv_scale_.data(), inputs_, x);
#endif
  scale_inputs_base(sig.v[0], in_.data(), inv_scale_.data(), inputs_, x);
}

}  // namespace biped
