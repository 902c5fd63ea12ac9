#pragma once
// Adaptive-gain sliding-mode control (Plestan, Shtessel, Bregeault and Poznyak,
// "New methodologies for adaptive sliding mode control", Int. J. Control
// 83(9):1907-1919, 2010; docs/MODEL.md §6): the classical SMC's surface and
// boundary layer with a switching gain that adapts to the uncertainty instead
// of being fixed at a bound chosen in advance.
//
//   e = q - q_d,  s = de + lambda1 e + lambda2 int(e)                 (paper eq. 11)
//   U_l = ddq_d,l - lambda1 de_l - lambda2 e_l - K_l sat(s_l / Phi)
//   dK_l/dt = gain_rate |s_l| sign(|s_l| - epsilon)   while K_l > k_min,
//   dK_l/dt = gain_rate k_min                           otherwise
//
// then eq. (14)'s ankle row and tau_q = H_q U + B_q + G_q (nominal model). The
// gain grows while |s| > epsilon and shrinks once |s| < epsilon, so it settles
// near the smallest gain that keeps the surface within epsilon (Plestan et al.'s
// law (11), there with sign(s); the boundary layer sat(s / Phi) here, as in the
// paper's SMC). K starts at k0; the gain applied is max(K, k_min), k_min > 0
// (a sampled integration of the law can step K itself below k_min). It is
// reported in the compensator's place (ControlOutput::e_hat, the e_hat columns).
//
// Adaptive state layout x: [int e (4) | K (4)].
#include <vector>

#include "biped/control/controller.hpp"

namespace biped {
namespace schema {
class Visitor;
}

struct AdaptiveSmcParams {
  Vec4 lambda1 = Vec4::Constant(500.0);  // 1/s
  Vec4 lambda2 = Vec4::Constant(10.0);   // 1/s^2
  double phi = 0.1;                      // boundary layer, rad/s
  Vec4 k0 = Vec4::Constant(20.0);        // initial switching gain, rad/s^2
  Vec4 gain_rate = Vec4::Constant(1e5);  // K_bar, rad/s^3 per rad/s of |s|
  Vec4 epsilon = Vec4::Constant(0.04);   // |s| the gain adapts to, rad/s
  Vec4 k_min = Vec4::Constant(1.0);      // rad/s^2, > 0
  std::vector<std::string> problems(const std::string& prefix = "") const;
};
// Its keys (schema/visitor.hpp); the kind `adaptive_smc` is registered in adaptive_smc.cpp.
void describe(schema::Visitor& v, AdaptiveSmcParams& p);

class AdaptiveSmcController final : public Controller {
 public:
  LaneLaw lane_law() const override { return LaneLaw::AdaptiveSmc; }
  AdaptiveSmcController(const AdaptiveSmcParams& p, std::string name);  // throws std::invalid_argument
  std::string name() const override { return name_; }
  int state_size() const override { return 8; }
  void initial_state(std::span<double> x) const override;  // int e = 0, K = k0
  void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
               std::span<double> dx) const override;
  std::unique_ptr<Controller> clone() const override { return std::make_unique<AdaptiveSmcController>(*this); }
  void reset_at_impact(std::span<double> x) const override;  // clears int e, keeps K
  const AdaptiveSmcParams& params() const { return p_; }

 private:
  AdaptiveSmcParams p_;
  std::string name_;
};

}  // namespace biped
