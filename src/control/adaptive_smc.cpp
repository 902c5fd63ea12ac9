#include "biped/control/adaptive_smc.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "biped/control/laws.hpp"
#include "biped/control/registry.hpp"

namespace biped {

void describe(schema::Visitor& v, AdaptiveSmcParams& p) {
  const schema::Range gain = io::yaml::at_least(0.0);
  const schema::Range positive = io::yaml::above(0.0);
  describe_sliding_surface(v, p.lambda1, p.lambda2);
  v.number({"phi", "rad/s", "boundary-layer thickness Phi of sat(s / Phi)"}, p.phi, positive);
  v.numbers({"k0", "rad/s^2", "switching gain at the start"}, p.k0.data(), 4, true, positive);
  v.numbers({"gain_rate", "", "K_bar of dK/dt = K_bar |s| sign(|s| - epsilon)"}, p.gain_rate.data(), 4, true, gain);
  v.numbers({"epsilon", "rad/s", "the gain grows while |s| > epsilon and shrinks below it"}, p.epsilon.data(), 4, true,
            positive);
  v.numbers({"k_min", "rad/s^2", "the gain never falls below this"}, p.k_min.data(), 4, true, positive);
}

ControllerType adaptive_smc_controller_type() {
  ControllerType t;
  t.kind = "adaptive_smc";
  t.display_name = "adaptive-gain SMC";
  t.params_key = "adaptive_smc";
  t.doc =
      "adaptive-gain SMC (Plestan et al. 2010): the SMC's surface and boundary layer, "
      "dK/dt = K_bar |s| sign(|s| - epsilon)";
  t.style = {{"#E69F00", "#F5C76A", "#8A5F00", "#C9A227"}, "dt (8,4,2,4)", 2.5};  // amber, dash-dot
  return make_controller_type_of<AdaptiveSmcParams, AdaptiveSmcController>(t, AdaptiveSmcParams{}, describe);
}

std::vector<std::string> AdaptiveSmcParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto check = [&](const char* key, const Vec4& v, bool positive) { gain_problems(out, prefix, key, v, positive); };
  check("lambda1", lambda1, false);
  check("lambda2", lambda2, false);
  if (!std::isfinite(phi) || !(phi > 0.0)) out.push_back(fmt::format("{}phi: must be > 0, got {}", prefix, phi));
  check("k0", k0, true);
  check("gain_rate", gain_rate, false);
  check("epsilon", epsilon, true);
  check("k_min", k_min, true);
  return out;
}

AdaptiveSmcController::AdaptiveSmcController(const AdaptiveSmcParams& p, std::string name)
    : p_(p), name_(std::move(name)) {
  const auto pr = p_.problems("adaptive_smc.");
  if (!pr.empty()) throw std::invalid_argument("invalid adaptive SMC parameters: " + pr.front());
}

void AdaptiveSmcController::initial_state(std::span<double> x) const {
  for (int l = 0; l < 4; ++l) {
    x[static_cast<std::size_t>(l)] = 0.0;
    x[static_cast<std::size_t>(4 + l)] = p_.k0[l];
  }
}

void AdaptiveSmcController::reset_at_impact(std::span<double> x) const {
  for (int l = 0; l < 4; ++l) x[static_cast<std::size_t>(l)] = 0.0;
}

void AdaptiveSmcController::compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
                                    std::span<double> dx) const {
  Vec4 Ua, s, K_used;
  laws::adaptive_smc(p_.lambda1, p_.lambda2, p_.k_min, p_.gain_rate, p_.epsilon, p_.phi, ctx.q->data(), ctx.dq->data(),
                     *ctx.ref, x.data(), Ua.data(), dx.data(), s.data(), K_used.data());
  close_loop(*ctx.nominal, *ctx.ref, Ua, out.U, out.tau_q);
  out.s = s;
  out.upsilon_hat.setZero();
  out.e_hat = K_used;  // the switching gain applied, in the compensator's column (e_hat1..4 of the CSV)
  out.wnn_weight_norm = 0.0;
}

}  // namespace biped
