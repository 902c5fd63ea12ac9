#pragma once
// Super-twisting sliding-mode control (Levant's second-order sliding-mode
// algorithm; docs/MODEL.md §6): the hybrid SMC's sliding surface driven to zero
// by a continuous law instead of the boundary-layer switch.
//
//   e = q - q_d,  s = de + lambda1 e + lambda2 int(e)                 (paper eq. 11)
//   U_l = ddq_d,l - lambda1 de_l - lambda2 e_l + u_l
//   u_l = -k1_l |s_l|^(1/2) sign(s_l) + v_l,   dv_l/dt = -k2_l sign(s_l)
//
// then eq. (14)'s ankle row and tau_q = H_q U + B_q + G_q (nominal model), as
// every controller here. With q_dd = U + Upsilon the surface obeys
//   ds/dt = -k1 |s|^(1/2) sign(s) + v + Upsilon,
// the super-twisting algorithm with the perturbation Upsilon (Levant, Int. J.
// Control 58(6):1247-1263, 1993): s and ds/dt reach zero in finite time when
// |dUpsilon/dt| <= L, and v converges to -Upsilon (it is the controller's
// estimate of the uncertainty, reported as upsilon_hat = -v).
//
// Gains by Levant's rule (Automatica 34(3):379-384, 1998): k1 = 1.5 sqrt(L),
// k2 = 1.1 L; Moreno and Osorio's strict Lyapunov function (IEEE Trans.
// Automatic Control 57(4):1035-1040, 2012) proves finite-time convergence for
// these gains. k1 or k2 given explicitly override the rule. The default
// L = 500 rad/s^3 bounds |dUpsilon/dt| on the paper's uncertain plant after the
// first 2 ms (measured on scenarios/paper.yaml: at most 461 rad/s^3, joint 1;
// the initial transient reaches 2.8e4 for 2 ms).
//
// The control is continuous in s (the discontinuity is integrated), so unlike
// sign(s) it does not chatter in continuous time, and a sampled loop converges
// to |s| = O(h^2) instead of O(h) (Levant 1993).
//
// With k3 > 0 the generalized super-twisting algorithm of Moreno and Osorio
// (2012; Moreno, "A linear framework for the robust stability analysis of a
// generalized super-twisting algorithm", CCE 2009): phi1(s) = |s|^(1/2) sign(s)
// + k3 s, u = -k1 phi1(s) + v, dv/dt = -2 k2 phi1'(s) phi1(s) = -k2 (sign(s) +
// 3 k3 |s|^(1/2) sign(s) + 2 k3^2 s). The linear terms act far from the
// surface (a fast reaching phase without a larger k2); k3 = 0 is Levant's law
// exactly.
//
// Adaptive state layout x: [int e (4) | v (4)].
#include <vector>

#include "biped/control/controller.hpp"

namespace biped {
namespace schema {
class Visitor;
}

struct SuperTwistingParams {
  Vec4 lambda1 = Vec4::Constant(500.0);    // 1/s
  Vec4 lambda2 = Vec4::Constant(10.0);     // 1/s^2
  Vec4 lipschitz = Vec4::Constant(500.0);  // L, bound of |dUpsilon/dt|, rad/s^3
  Vec4 k1 = Vec4::Zero();                  // rad^(1/2)/s^(3/2); 0: 1.5 sqrt(L)
  Vec4 k2 = Vec4::Zero();                  // rad/s^3; 0: 1.1 L
  Vec4 k3 = Vec4::Zero();                  // 1/s, the generalized algorithm's linear term; 0: Levant's
  // The gains in use: k1, k2 where given, Levant's rule elsewhere.
  Vec4 k1_used() const;
  Vec4 k2_used() const;
  std::vector<std::string> problems(const std::string& prefix = "") const;
};
// Its keys (schema/visitor.hpp); the kind `super_twisting` is registered in super_twisting.cpp.
void describe(schema::Visitor& v, SuperTwistingParams& p);

class SuperTwistingController final : public Controller {
 public:
  LaneLaw lane_law() const override { return LaneLaw::SuperTwisting; }
  SuperTwistingController(const SuperTwistingParams& p, std::string name);  // throws std::invalid_argument
  std::string name() const override { return name_; }
  int state_size() const override { return 8; }
  void initial_state(std::span<double> x) const override;
  void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
               std::span<double> dx) const override;
  std::unique_ptr<Controller> clone() const override { return std::make_unique<SuperTwistingController>(*this); }
  void reset_at_impact(std::span<double> x) const override;  // clears int e, keeps v (the estimate of Upsilon)
  const SuperTwistingParams& params() const { return p_; }
  const Vec4& k1() const { return k1_; }  // the gains in use (Levant's rule where not given)
  const Vec4& k2() const { return k2_; }

 private:
  SuperTwistingParams p_;
  std::string name_;
  Vec4 k1_, k2_;
};

}  // namespace biped
