#include "biped/control/ctc.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "biped/control/laws.hpp"
#include "biped/control/registry.hpp"

namespace biped {

void describe(schema::Visitor& v, CtcParams& p) {
  const schema::Range gain = io::yaml::at_least(0.0);
  v.numbers({"kp", "1/s^2", "proportional gain per joint (one number: all four)"}, p.kp.data(), 4, true, gain);
  v.numbers({"kd", "1/s", "derivative gain per joint (one number: all four)"}, p.kd.data(), 4, true, gain);
  v.numbers({"ki", "1/s^3", "integral gain per joint (one number: all four; 0: no integral action)"}, p.ki.data(), 4,
            true, gain);
}

ControllerType ctc_controller_type() {
  ControllerType t;
  t.kind = "ctc";
  t.display_name = "CTC";
  t.params_key = "ctc";
  t.doc =
      "computed-torque control on the nominal model, U = ddq_d - Kd de - Kp e - Ki int e (paper: Kp 1000, Kd 500, no "
      "Ki)";
  t.style = {{"#D55E00", "#E69F00", "#8C3A00", "#FF6F6F"}, "dt (12,5,2,5)", 2.0};  // orange, dash-dot
  return make_controller_type<CtcParams>(
      t, CtcParams{}, describe,
      [](const CtcParams& p, const std::string&) -> std::unique_ptr<Controller> {
        return std::make_unique<ComputedTorqueController>(p);
      },
      [](const CtcParams& p, const std::string& prefix) { return p.problems(prefix); });
}

std::vector<std::string> CtcParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  for (int l = 0; l < 4; ++l) {
    if (!std::isfinite(kp[l]) || kp[l] < 0.0)
      out.push_back(fmt::format("{}kp[{}]: must be >= 0, got {}", prefix, l, kp[l]));
    if (!std::isfinite(kd[l]) || kd[l] < 0.0)
      out.push_back(fmt::format("{}kd[{}]: must be >= 0, got {}", prefix, l, kd[l]));
    if (!std::isfinite(ki[l]) || ki[l] < 0.0)
      out.push_back(fmt::format("{}ki[{}]: must be >= 0, got {}", prefix, l, ki[l]));
  }
  return out;
}

ComputedTorqueController::ComputedTorqueController(const CtcParams& p) : p_(p) {
  const auto pr = p_.problems("ctc.");
  if (!pr.empty()) throw std::invalid_argument("invalid CTC parameters: " + pr.front());
  integral_ = (p_.ki.array() != 0.0).any();
}

void ComputedTorqueController::initial_state(std::span<double> x) const {
  for (double& v : x) v = 0.0;
}

void ComputedTorqueController::reset_at_impact(std::span<double> x) const { initial_state(x); }

void ComputedTorqueController::compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
                                       std::span<double> dx) const {
  Vec4 Ua;
  laws::ctc(p_, integral_, ctx.q->data(), ctx.dq->data(), *ctx.ref, x.data(), Ua.data(), dx.data());
  close_loop(*ctx.nominal, *ctx.ref, Ua, out.U, out.tau_q);
  out.s.setZero();
  out.upsilon_hat.setZero();
  out.e_hat.setZero();
  out.wnn_weight_norm = 0.0;
}

}  // namespace biped
