#include "biped/control/super_twisting.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "biped/control/laws.hpp"
#include "biped/control/registry.hpp"

namespace biped {

void describe(schema::Visitor& v, SuperTwistingParams& p) {
  const schema::Range gain = io::yaml::at_least(0.0);
  describe_sliding_surface(v, p.lambda1, p.lambda2);
  v.numbers({"lipschitz", "rad/s^3", "L, the bound of |dUpsilon/dt| the gains are chosen for (Levant's rule)"},
            p.lipschitz.data(), 4, true, io::yaml::above(0.0));
  v.numbers({"k1", "", "gain of -k1 |s|^(1/2) sign(s); 0: 1.5 sqrt(L)"}, p.k1.data(), 4, true, gain);
  v.numbers({"k2", "rad/s^3", "gain of dv/dt = -k2 sign(s); 0: 1.1 L"}, p.k2.data(), 4, true, gain);
  v.numbers({"k3", "1/s",
             "linear term of the generalized super-twisting (Moreno-Osorio): u = -k1 phi1(s) + v, phi1 = |s|^(1/2) "
             "sign(s) + k3 s, dv/dt = -2 k2 phi1'(s) phi1(s); 0: Levant's algorithm"},
            p.k3.data(), 4, true, gain);
}

ControllerType super_twisting_controller_type() {
  ControllerType t;
  t.kind = "super_twisting";
  t.display_name = "super-twisting SMC";
  t.params_key = "super_twisting";
  t.doc =
      "super-twisting SMC (Levant): the SMC's surface driven by u = -k1 |s|^(1/2) sign(s) + v, dv/dt = -k2 sign(s); "
      "k1 = 1.5 sqrt(L), k2 = 1.1 L";
  t.style = {{"#CC79A7", "#E8A6CF", "#7A3A63", "#B07AA1"}, "dt (6,3)", 2.5};  // purple, dashed
  return make_controller_type_of<SuperTwistingParams, SuperTwistingController>(t, SuperTwistingParams{}, describe);
}

Vec4 SuperTwistingParams::k1_used() const {
  Vec4 k;
  for (int l = 0; l < 4; ++l) k[l] = k1[l] > 0.0 ? k1[l] : 1.5 * std::sqrt(lipschitz[l]);
  return k;
}

Vec4 SuperTwistingParams::k2_used() const {
  Vec4 k;
  for (int l = 0; l < 4; ++l) k[l] = k2[l] > 0.0 ? k2[l] : 1.1 * lipschitz[l];
  return k;
}

std::vector<std::string> SuperTwistingParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto check = [&](const char* key, const Vec4& v, bool positive) { gain_problems(out, prefix, key, v, positive); };
  check("lambda1", lambda1, false);
  check("lambda2", lambda2, false);
  check("lipschitz", lipschitz, true);
  check("k1", k1, false);
  check("k2", k2, false);
  check("k3", k3, false);
  return out;
}

SuperTwistingController::SuperTwistingController(const SuperTwistingParams& p, std::string name)
    : p_(p), name_(std::move(name)) {
  const auto pr = p_.problems("super_twisting.");
  if (!pr.empty()) throw std::invalid_argument("invalid super-twisting parameters: " + pr.front());
  k1_ = p_.k1_used();
  k2_ = p_.k2_used();
}

void SuperTwistingController::initial_state(std::span<double> x) const {
  for (double& v : x) v = 0.0;
}

void SuperTwistingController::reset_at_impact(std::span<double> x) const {
  for (int l = 0; l < 4; ++l) x[static_cast<std::size_t>(l)] = 0.0;
}

void SuperTwistingController::compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
                                      std::span<double> dx) const {
  Vec4 Ua, s;
  laws::super_twisting(p_.lambda1, p_.lambda2, k1_, k2_, p_.k3, ctx.q->data(), ctx.dq->data(), *ctx.ref, x.data(),
                       Ua.data(), dx.data(), s.data());
  close_loop(*ctx.nominal, *ctx.ref, Ua, out.U, out.tau_q);
  out.s = s;
  out.upsilon_hat = -Eigen::Map<const Vec4>(x.data() + 4);  // v -> -Upsilon on the sliding surface
  out.e_hat.setZero();
  out.wnn_weight_norm = 0.0;
}

}  // namespace biped
