// The controllers' vectorised wavelet bank against the paper's formula
// (eqs. 7-9, evaluated here with std::exp, node by node) and against each
// network evaluated on its own, for sizes that exercise the padding of the
// 4-node blocks and of the block pairs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "biped/control/hybrid_smc.hpp"
#include "biped/control/wavelet_bank.hpp"
#include "biped/numerics/fast_math_kernels.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;

// Gamma_j = prod_p phi(z_jp), phi(z) = -z exp(-z^2 / 2), z_jp = (x_p - m_jp) / d_jp.
double paper_gamma(const WaveletNetwork& net, const double* x, int j) {
  double g = 1.0;
  for (int p = 0; p < net.inputs(); ++p) {
    const double z = (x[p] - net.centre(j, p)) / net.dilation(j, p);
    g *= -z * std::exp(-0.5 * z * z);
  }
  return g;
}

WnnParams params_with(int inputs, int nodes) {
  WnnParams p;
  p.inputs.clear();
  p.input_scale.clear();
  for (int i = 0; i < inputs; ++i) {
    p.inputs.push_back(static_cast<WnnInput>(i));
    p.input_scale.push_back(0.5 + 0.1 * i);
  }
  p.nodes = nodes;
  p.seed = 11u + static_cast<std::uint64_t>(nodes);
  return p;
}

TEST(WaveletBank, MatchesThePaperFormulaAndEachNetworkForEverySize) {
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  double worst_formula = 0.0, worst_network = 0.0;
  for (int networks : {1, 2, 3, 4})
    for (int inputs : {1, 2, 5, 8})
      for (int nodes : {1, 3, 4, 5, 8, 9, 13}) {
        const WnnParams p = params_with(inputs, nodes);
        const WaveletBank bank(p, networks);
        ASSERT_EQ(bank.networks(), networks);
        ASSERT_EQ(bank.nodes(), nodes);
        for (int rep = 0; rep < 20; ++rep) {
          double x[WaveletBank::kMaxNetworks * WnnParams::kMaxInputs];
          for (double& v : x) v = u(rng);
          const int stride = bank.node_stride();
          ASSERT_GE(stride, nodes);
          ASSERT_EQ(stride % 4, 0);
          std::vector<double> gamma(static_cast<std::size_t>(networks * stride) + 8, 12345.0);
          bank.outputs(x, gamma.data());
          for (std::size_t k = static_cast<std::size_t>(networks * stride); k < gamma.size(); ++k)
            ASSERT_EQ(gamma[k], 12345.0) << "wrote past the last network";  // nothing past the end
          for (int l = 0; l < networks; ++l) {
            const WaveletNetwork& net = bank.network(l);
            double xl[WnnParams::kMaxInputs];  // network l's inputs, gathered from the input-major x
            for (int i = 0; i < inputs; ++i) xl[i] = x[i * WaveletBank::kMaxNetworks + l];
            std::vector<double> own(static_cast<std::size_t>(nodes)), w(static_cast<std::size_t>(nodes), 0.0);
            net.evaluate(xl, w.data(), own.data());
            for (int j = 0; j < nodes; ++j) {
              const double g = gamma[static_cast<std::size_t>(l * stride + j)];
              const double ref = paper_gamma(net, xl, j);
              // Gamma is O(1) at most (|phi| <= e^-1/2): absolute error, scaled by the factors' size.
              const double scale = std::max(std::abs(ref), 1e-300);
              worst_formula = std::max(worst_formula, std::abs(g - ref) / std::max(scale, 1e-3));
              worst_network =
                  std::max(worst_network, std::abs(g - own[static_cast<std::size_t>(j)]) / std::max(scale, 1e-3));
              ASSERT_NEAR(g, ref, 1e-13 * std::max(std::abs(ref), 1e-3))
                  << networks << " networks, " << inputs << " inputs, " << nodes << " nodes: network " << l << " node "
                  << j;
              ASSERT_NEAR(g, own[static_cast<std::size_t>(j)], 5e-14 * std::max(std::abs(ref), 1e-3));
            }
          }
        }
      }
  report("max error vs paper formula (relative, floor 1e-3)", worst_formula);
  report("max difference vs one network at a time", worst_network);
}

TEST(WaveletBank, InputsOfAllNetworksMatchEachNetworksOwn) {
  std::mt19937 rng(9u);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const WnnParams p = params_with(8, 4);  // every kind of input up to the phase
  const WaveletBank bank(p, 4);
  for (int rep = 0; rep < 50; ++rep) {
    WnnSignals sig[4];
    WaveletBank::Signals table;
    for (int l = 0; l < 4; ++l) {
      sig[l] = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
      table.set(l, sig[l]);
    }
    double x[WaveletBank::kMaxNetworks * WnnParams::kMaxInputs], own[WnnParams::kMaxInputs];
    bank.inputs_from(table, x);
    for (int l = 0; l < 4; ++l) {
      bank.network(l).inputs_from(sig[l], own);
      for (std::size_t i = 0; i < p.inputs.size(); ++i) EXPECT_EQ(x[i * WaveletBank::kMaxNetworks + l], own[i]);
      EXPECT_DOUBLE_EQ(own[7], (2.0 * sig[l].phase - 1.0) / p.input_scale[7]);  // the phase in [-1, 1], then scaled
      EXPECT_DOUBLE_EQ(own[0], sig[l].e / p.input_scale[0]);
    }
  }
}

TEST(WaveletBank, ControllerUsesTheSameDrawsAsSeparateNetworks) {
  const SmcParams sp = SmcParams::paper_hybrid();
  const SlidingModeController ctrl(sp, "hybrid_smc");
  for (int l = 0; l < 4; ++l) {
    const WaveletNetwork alone(sp.wnn, l);
    for (int j = 0; j < alone.nodes(); ++j)
      for (int p = 0; p < alone.inputs(); ++p) {
        EXPECT_EQ(ctrl.network(l).centre(j, p), alone.centre(j, p));
        EXPECT_EQ(ctrl.network(l).inverse_dilation(j, p), alone.inverse_dilation(j, p));
      }
  }
}

// The bank's exponential for x <= 0 (no overflow path, one scale factor)
// against the general kernel, which tests/test_controllers.cpp checks
// against std::exp: equal bit for bit wherever both apply.
TEST(WaveletBank, NonPositiveExpEqualsTheGeneralKernel) {
  std::mt19937_64 g(17u);
  std::uniform_real_distribution<double> wide(-745.0, 0.0), wnn(-60.0, 0.0);
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 ? wide(g) : wnn(g);
    ASSERT_EQ(fast_math::exp_nonpositive_kernel(x), fast_math::exp_kernel(x)) << "x = " << x;
  }
  for (double x : {0.0, -0.0, -1e-300, -708.0, -708.0000001, -709.0, -1e308, -HUGE_VAL})
    EXPECT_EQ(fast_math::exp_nonpositive_kernel(x), fast_math::exp_kernel(x)) << "x = " << x;
  EXPECT_TRUE(std::isnan(fast_math::exp_nonpositive_kernel(std::nan(""))));
  const fast_math::Block4 v = {-0.5, -3.0, -700.0, -800.0};
  const fast_math::Block4 e = fast_math::exp_nonpositive_kernel<fast_math::Block4, fast_math::Block4Bits>(v);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(e[i], fast_math::exp_kernel(v[i]));  // lanes as scalars
}

TEST(WaveletBank, RejectsMoreNetworksThanJoints) {
  EXPECT_THROW(WaveletBank(WnnParams{}, 5), std::invalid_argument);
  EXPECT_THROW(WaveletBank(WnnParams{}, -1), std::invalid_argument);
  WnnParams bad;
  bad.nodes = 0;
  EXPECT_THROW(WaveletBank(bad, 4), std::invalid_argument);
  const WaveletBank empty;
  EXPECT_EQ(empty.networks(), 0);
  empty.outputs(nullptr, nullptr);  // no networks: nothing read or written
}

}  // namespace
}  // namespace biped
