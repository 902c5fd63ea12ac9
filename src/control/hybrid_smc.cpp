#include "biped/control/hybrid_smc.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace biped {

SmcParams SmcParams::classical() {
  SmcParams p;
  p.observer = false;
  p.compensator = false;
  return p;
}

std::vector<std::string> SmcParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto vec_check = [&](const char* name, const Vec4& v, bool strictly) {
    for (int l = 0; l < 4; ++l)
      if (!std::isfinite(v[l]) || (strictly ? !(v[l] > 0.0) : v[l] < 0.0))
        out.push_back(fmt::format("{}{}[{}]: must be {} 0, got {}", prefix, name, l, strictly ? ">" : ">=", v[l]));
  };
  vec_check("lambda1", lambda1, false);
  vec_check("lambda2", lambda2, false);
  vec_check("k", k, false);
  vec_check("lambda_c", lambda_c, false);
  vec_check("lambda_e", lambda_e, false);
  vec_check("sigma", sigma, false);
  vec_check("dead_zone", dead_zone, false);
  if (!std::isfinite(phi) || !(phi > 0.0)) out.push_back(fmt::format("{}phi: must be > 0, got {}", prefix, phi));
  if (observer) {
    auto w = wnn.problems(prefix + "wnn.");
    out.insert(out.end(), w.begin(), w.end());
  }
  return out;
}

SlidingModeController::SlidingModeController(const SmcParams& p, std::string name) : p_(p), name_(std::move(name)) {
  const auto pr = p_.problems(name_ + ".");
  if (!pr.empty()) {
    std::string msg = "invalid " + name_ + " parameters:";
    for (const auto& s : pr) msg += "\n  " + s;
    throw std::invalid_argument(msg);
  }
  if (p_.observer) {
    nodes_ = p_.wnn.nodes;
    bank_ = WaveletBank(p_.wnn, 4);
  }
  state_size_ = 4 + 4 * nodes_ + 4;
}

void SlidingModeController::initial_state(std::span<double> x) const {
  for (double& v : x) v = 0.0;  // int e = 0, w = 0, E_hat = 0 (paper)
}

void SlidingModeController::compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
                                    std::span<double> dx) const {
  // Everything is read into locals before dx is written, through restrict
  // pointers: otherwise every store into dx may alias q, the reference or x,
  // and GCC versions each loop with runtime overlap checks (callgrind: they
  // were a third of this function's instructions).
  const Vec5& q = *ctx.q;
  const Vec5& dq = *ctx.dq;
  const GaitSample& r = *ctx.ref;
  const double* __restrict xs = x.data();
  double* __restrict dxs = dx.data();
  const int eh = e_hat_offset();
  double e[4], de[4], s[4], ddqd[4];
  for (int l = 0; l < 4; ++l) {
    const int j = l + 1;  // index into the 5-vectors (q0 is the ankle)
    e[l] = q[j] - r.q[j];
    de[l] = dq[j] - r.dq[j];
    s[l] = de[l] + p_.lambda1[l] * e[l] + p_.lambda2[l] * xs[l];
    ddqd[l] = r.ddq[j];
  }
  double ups_hat[4] = {0.0, 0.0, 0.0, 0.0};
  double wnorm2 = 0.0;
  if (p_.observer) {
    // Node outputs of the four networks in one pass (WaveletBank).
    double xin[WaveletBank::kMaxNetworks * WnnParams::kMaxInputs];
    double gamma[WaveletBank::kMaxNetworks * WnnParams::kMaxNodes];
    WaveletBank::Signals sig;
    for (int l = 0; l < 4; ++l) {
      const int j = l + 1;
      sig.set(l, {e[l], de[l], q[j], dq[j], r.q[j], r.dq[j], ddqd[l], r.phase, q[0], dq[0]});
    }
    bank_.inputs_from(sig, xin);
    bank_.outputs(xin, gamma);
    const int n_nodes = nodes_;
    for (int l = 0; l < 4; ++l) {
      const double* g = gamma + l * bank_.node_stride();
      const double* __restrict w = xs + weights_offset(l);
      double* __restrict dw = dxs + weights_offset(l);
      const double gain = std::abs(s[l]) > p_.dead_zone[l] ? p_.lambda_c[l] * s[l] : 0.0;
      const double leak = p_.lambda_c[l] * p_.sigma[l];  // sigma-modification (option; 0 by default)
      double y = 0.0;
      if (leak > 0.0) {
        for (int n = 0; n < n_nodes; ++n) {
          y += w[n] * g[n];
          dw[n] = gain * g[n] - leak * w[n];
        }
      } else {
        for (int n = 0; n < n_nodes; ++n) {
          y += w[n] * g[n];
          dw[n] = gain * g[n];
        }
      }
      ups_hat[l] = y;
    }
    const double* w = xs + weights_offset(0);
    for (int i = 0; i < 4 * n_nodes; ++i) wnorm2 += w[i] * w[i];
  }
  Vec4 Ua;
  for (int l = 0; l < 4; ++l) {
    const double e_hat = p_.compensator ? xs[eh + l] : 0.0;
    Ua[l] = ddqd[l] - p_.lambda1[l] * de[l] - p_.lambda2[l] * e[l] - ups_hat[l] - (e_hat + p_.k[l]) * sat(s[l] / p_.phi);
    dxs[l] = e[l];
    dxs[eh + l] = p_.compensator ? p_.lambda_e[l] * std::abs(s[l]) : 0.0;
    out.s[l] = s[l];
    out.upsilon_hat[l] = ups_hat[l];
    out.e_hat[l] = e_hat;
  }
  out.wnn_weight_norm = std::sqrt(wnorm2);
  close_unactuated_row(*ctx.nominal, Ua, out.U, out.tau_q);
}

}  // namespace biped
