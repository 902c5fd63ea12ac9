// The bank's node outputs, two blocks of 4 nodes at a time. This file is
// compiled with -fno-trapping-math (src/CMakeLists.txt) so the exponential's
// selects are blends; GCC on x86-64 clones the loop for x86-64-v3 (AVX2, a
// block per register) and the default target (SSE2), chosen at load time.
#include "biped/control/wavelet_bank.hpp"

#include "biped/model/fast_math_kernels.hpp"

#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <stdexcept>

namespace biped {
namespace {

// Four doubles: one block of nodes (GCC/Clang vector extensions; one AVX2
// register in the x86-64-v3 clone, two SSE2 registers otherwise). The
// exponential is a chain of 13 dependent multiply-adds, so its latency, not
// the arithmetic, sets the cost: the loop takes two blocks at a time, written
// out, so their chains interleave (measured: a generic 8-wide vector instead
// made GCC 12 spill every operation and was 1.5x slower).
typedef double Block __attribute__((vector_size(32)));
typedef std::uint64_t BlockBits __attribute__((vector_size(32)));

BIPED_KERNEL Block load_block(const double* p) {
  Block b;
  std::memcpy(&b, p, sizeof b);
  return b;
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void bank_outputs(const double* x, int inputs, int nets, int npad, int stride, const double* centre,
                  const double* inv_d, double* gamma) {
  // Blocks of 4 padded nodes run over all networks (block b is network
  // b / per_net's); the table holds an even number of blocks (stride is a
  // multiple of 8), so pairs never run past it. A padding block after the
  // last network reads that network's inputs and is never stored.
  const int per_net = npad / 4;
  const int real = nets * per_net;
  for (int b = 0; b < real; b += 2) {
    const int l0 = b / per_net, l1 = b + 1 < real ? (b + 1) / per_net : l0;
    const double* x0 = x + l0 * WnnParams::kMaxInputs;
    const double* x1 = x + l1 * WnnParams::kMaxInputs;
    Block prod0 = Block{} + 1.0, prod1 = prod0, sq0 = Block{}, sq1 = Block{};
    for (int q = 0; q < inputs; ++q) {
      const double* m = centre + q * stride + 4 * b;
      const double* id = inv_d + q * stride + 4 * b;
      const Block z0 = (x0[q] - load_block(m)) * load_block(id);
      const Block z1 = (x1[q] - load_block(m + 4)) * load_block(id + 4);
      prod0 *= -z0;  // prod_p -z_p
      prod1 *= -z1;
      sq0 += z0 * z0;  // |z|^2, summed in input order
      sq1 += z1 * z1;
    }
    const Block g0 = prod0 * fast_math::exp_kernel<Block, BlockBits>(-0.5 * sq0);
    const Block g1 = prod1 * fast_math::exp_kernel<Block, BlockBits>(-0.5 * sq1);
    std::memcpy(gamma + 4 * b, &g0, sizeof g0);  // gamma has the table's padded layout
    if (b + 1 < real) std::memcpy(gamma + 4 * b + 4, &g1, sizeof g1);
  }
}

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
  bank_outputs(x, inputs_, networks(), npad_, stride_, centre_.data(), inv_dilation_.data(), gamma);
}

void WaveletBank::inputs_from(const WnnSignals* sig, double* x) const {
  for (int l = 0; l < networks(); ++l)
    for (int p = 0; p < inputs_; ++p)
      x[l * WnnParams::kMaxInputs + p] =
          wnn_input_value(sig[l], in_[static_cast<std::size_t>(p)]) * inv_scale_[static_cast<std::size_t>(p)];
}

}  // namespace biped
