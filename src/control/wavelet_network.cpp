#include "biped/control/wavelet_network.hpp"

#include <cmath>
#include <fmt/format.h>
#include <random>
#include <stdexcept>

namespace biped {
namespace {
struct Name {
  WnnInput in;
  const char* name;
};
constexpr Name kNames[] = {{WnnInput::Error, "e"},
                           {WnnInput::ErrorRate, "de"},
                           {WnnInput::Position, "q"},
                           {WnnInput::Velocity, "dq"},
                           {WnnInput::RefPosition, "qd"},
                           {WnnInput::RefVelocity, "dqd"},
                           {WnnInput::RefAcceleration, "ddqd"},
                           {WnnInput::Phase, "phase"},
                           {WnnInput::AnklePosition, "q0"},
                           {WnnInput::AnkleVelocity, "dq0"}};
}  // namespace

const char* to_string(WnnInput in) {
  for (const auto& n : kNames)
    if (n.in == in) return n.name;
  return "?";
}

bool wnn_input_from_string(const std::string& s, WnnInput& out) {
  for (const auto& n : kNames)
    if (s == n.name) {
      out = n.in;
      return true;
    }
  return false;
}

double uniform01(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

std::vector<std::string> WnnParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  if (inputs.empty() || inputs.size() > kMaxInputs)
    out.push_back(fmt::format("{}inputs: need 1..{} inputs, got {}", prefix, kMaxInputs, inputs.size()));
  if (input_scale.size() != inputs.size())
    out.push_back(
        fmt::format("{}input_scale: need one scale per input ({}), got {}", prefix, inputs.size(), input_scale.size()));
  for (std::size_t i = 0; i < input_scale.size(); ++i)
    if (!std::isfinite(input_scale[i]) || !(input_scale[i] > 0.0))
      out.push_back(fmt::format("{}input_scale[{}]: must be > 0, got {}", prefix, i, input_scale[i]));
  if (nodes < 1 || nodes > kMaxNodes)
    out.push_back(fmt::format("{}nodes: must lie in 1..{}, got {}", prefix, kMaxNodes, nodes));
  if (!std::isfinite(centre_min) || !std::isfinite(centre_max) || centre_min > centre_max)
    out.push_back(fmt::format("{}centre_min/centre_max: need finite centre_min <= centre_max, got [{}, {}]", prefix,
                              centre_min, centre_max));
  if (!std::isfinite(dilation_min) || !(dilation_min > 0.0) || !std::isfinite(dilation_max) ||
      dilation_min > dilation_max)
    out.push_back(fmt::format("{}dilation_min/dilation_max: need 0 < dilation_min <= dilation_max, got [{}, {}]",
                              prefix, dilation_min, dilation_max));
  for (std::size_t i = 0; i < grid_inputs.size(); ++i) {
    const int g = grid_inputs[i];
    if (g < 0 || g >= static_cast<int>(inputs.size()))
      out.push_back(fmt::format("{}grid_inputs[{}]: must be an input index in 0..{}, got {}", prefix, i,
                                static_cast<int>(inputs.size()) - 1, g));
    for (std::size_t k = 0; k < i; ++k)
      if (grid_inputs[k] == g)
        out.push_back(fmt::format("{}grid_inputs[{}]: must not repeat an index, got {}", prefix, i, g));
  }
  return out;
}

WaveletNetwork::WaveletNetwork(const WnnParams& p, int joint) {
  const auto pr = p.problems("wnn.");
  if (!pr.empty()) throw std::invalid_argument("invalid WNN parameters: " + pr.front());
  inputs_ = static_cast<int>(p.inputs.size());
  nodes_ = p.nodes;
  in_ = p.inputs;
  for (double s : p.input_scale) inv_scale_.push_back(1.0 / s);
  // One generator per joint, seeded from (seed, joint) so networks differ.
  std::seed_seq seq{static_cast<std::uint32_t>(p.seed), static_cast<std::uint32_t>(p.seed >> 32),
                    static_cast<std::uint32_t>(joint), 0x5eedu};
  std::mt19937_64 gen(seq);
  m_.resize(static_cast<std::size_t>(nodes_ * inputs_));
  inv_d_.resize(m_.size());
  for (std::size_t k = 0; k < m_.size(); ++k) {
    m_[k] = p.centre_min + (p.centre_max - p.centre_min) * uniform01(gen());
    const double d = p.dilation_min + (p.dilation_max - p.dilation_min) * uniform01(gen());
    inv_d_[k] = 1.0 / d;
  }
  for (int g : p.grid_inputs)  // evenly spaced translations (option; none by default)
    for (int j = 0; j < nodes_; ++j)
      m_[static_cast<std::size_t>(j * inputs_ + g)] =
          nodes_ == 1 ? 0.5 * (p.centre_min + p.centre_max)
                      : p.centre_min + (p.centre_max - p.centre_min) * j / (nodes_ - 1);
}

void WaveletNetwork::inputs_from(const WnnSignals& sg, double* x) const {
  for (int p = 0; p < inputs_; ++p)
    x[p] = wnn_input_value(sg, in_[static_cast<std::size_t>(p)]) * inv_scale_[static_cast<std::size_t>(p)];
}

double WaveletNetwork::evaluate(const double* x, const double* w, double* gamma) const {
  double ex[WnnParams::kMaxNodes];
  for (int j = 0; j < nodes_; ++j) {
    double prod = 1.0, sq = 0.0;
    for (int q = 0; q < inputs_; ++q) {
      const std::size_t k = static_cast<std::size_t>(j * inputs_ + q);
      const double z = (x[q] - m_[k]) * inv_d_[k];
      prod *= -z;
      sq += z * z;
    }
    gamma[j] = prod;
    ex[j] = -0.5 * sq;
  }
  exp_in_place(ex, nodes_);
  double y = 0.0;
  for (int j = 0; j < nodes_; ++j) {
    gamma[j] *= ex[j];
    y += w[j] * gamma[j];
  }
  return y;
}

}  // namespace biped
