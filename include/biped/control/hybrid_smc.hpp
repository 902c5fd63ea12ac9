#pragma once
// Sliding-mode control with a WNN uncertainty observer and an adaptive error
// compensator: the paper's hybrid SMC (eqs. 11-16, docs/MODEL.md §6), and, with the
// observer and compensator switched off, the classical (Tzafestas-style) SMC.
//
//   e = q - q_d,  s = de + lambda1 e + lambda2 int(e)                     (11)
//   U_l = ddq_d,l - lambda1 de_l - lambda2 e_l - Upsilon_hat_l
//         - (E_hat_l + k_l) sat(s_l / Phi)                                 (14)
//   dw_l/dt    = lambda_C s_l Gamma_l                                      (15)
//   dE_hat/dt  = lambda_E |s_l|                                            (16)
//
// then eq. (14)'s ankle row and tau_q = H_q U + B_q + G_q (nominal model).
//
// Departures from the paper, each deliberate:
//  - The paper's tau_s and tau_c print H^-1 where H is meant; we use H (docs/MODEL.md §6).
//  - sgn(s) is replaced by sat(s / Phi), as the paper itself does in §IV, in
//    the switching term only; the adaptation laws use the raw s, as printed.
//  - The sign of (15) was checked against the Lyapunov argument (17)-(21):
//    with q_dd = U + Upsilon, ds/dt = Upsilon - Upsilon_hat - (E_hat + k) sat,
//    and dV/dt loses the C-tilde term only for dw/dt = +lambda_C s Gamma.
//  - Optional (default off): sigma-modification and a dead zone in law (15),
//    evenly spaced WNN translations (WnnParams::grid_inputs); see SmcParams.
//  - The WNN inputs, their normalisation and the ranges of the random
//    translations and dilations are not given in the paper ([decision],
//    see WnnParams and docs/MODEL.md §6).
//
// Adaptive state layout x: [int e (4) | w joint 1 (n) | ... | w joint 4 (n) | E_hat (4)].
#include <vector>

#include "biped/control/controller.hpp"
#include "biped/control/ctc.hpp"
#include "biped/control/wavelet_bank.hpp"

namespace biped {
namespace schema {
class Visitor;
}

struct SmcParams {
  Vec4 lambda1 = Vec4::Constant(500.0);   // 1/s
  Vec4 lambda2 = Vec4::Constant(10.0);    // 1/s^2
  Vec4 k = Vec4::Constant(200.0);         // switching gain, rad/s^2
  double phi = 0.1;                       // boundary-layer thickness Phi, rad/s
  bool observer = true;                   // WNN uncertainty observer (Upsilon_hat)
  bool compensator = true;                // adaptive error compensator (E_hat)
  Vec4 lambda_c = Vec4::Constant(0.1);    // WNN learning rate
  Vec4 lambda_e = Vec4::Constant(0.001);  // compensator learning rate
  // [options, not in the paper; 0 = off = law (15) as printed] Robust
  // modifications of law (15) against parameter drift over repeated steps:
  //   dw_l/dt = lambda_C (s_l Gamma_l - sigma_l w_l)   when |s_l| > dead_zone_l,
  //   dw_l/dt = -lambda_C sigma_l w_l                  otherwise.
  // sigma is Ioannou's sigma-modification (leakage, 1/s per unit lambda_C, in
  // the units of s Gamma / w); dead_zone (rad/s) stops adaptation while s is
  // inside it. Used by the learning configuration (docs/RESULTS.md).
  Vec4 sigma = Vec4::Zero();
  Vec4 dead_zone = Vec4::Zero();
  WnnParams wnn{};

  // The paper's hybrid SMC (all of the above defaults).
  static SmcParams paper_hybrid() { return SmcParams{}; }
  // The classical SMC baseline: the same sliding surface, gain and boundary
  // layer, no observer, no compensator.
  static SmcParams classical();

  std::vector<std::string> problems(const std::string& prefix = "") const;
};

// Their keys (schema/visitor.hpp). Kind `smc` reads the sliding surface, gain
// and boundary layer only (describe_classical_smc); `hybrid_smc` everything.
// Both kinds are registered in hybrid_smc.cpp.
void describe(schema::Visitor& v, WnnParams& w);
void describe(schema::Visitor& v, SmcParams& s);
void describe_classical_smc(schema::Visitor& v, SmcParams& s);

// The CTC with the SMC's gains inside its boundary layer (|s| < Phi), where law
// (14) without observer and compensator is U = ddq_d - lambda1 de - lambda2 e -
// (k/Phi) s, a PID on the nominal model:
//   Kd = lambda1 + k/Phi,  Kp = lambda2 + lambda1 k/Phi,  Ki = lambda2 k/Phi.
// The equal-bandwidth baseline of a sliding-mode comparison (docs/RESULTS.md).
CtcParams boundary_layer_equivalent_ctc(const SmcParams& p);

class SlidingModeController final : public Controller {
 public:
  LaneLaw lane_law() const override { return LaneLaw::Smc; }
  SlidingModeController(const SmcParams& p, std::string name);  // throws std::invalid_argument
  std::string name() const override { return name_; }
  int state_size() const override { return state_size_; }
  void initial_state(std::span<double> x) const override;
  void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
               std::span<double> dx) const override;
  std::unique_ptr<Controller> clone() const override { return std::make_unique<SlidingModeController>(*this); }
  void reset_at_impact(std::span<double> x) const override;  // clears int e

  const SmcParams& params() const { return p_; }
  const WaveletNetwork& network(int joint) const { return bank_.network(joint); }
  const WaveletBank& bank() const { return bank_; }
  // Offsets into x.
  int weights_offset(int joint) const { return 4 + joint * nodes_; }
  int e_hat_offset() const { return 4 + 4 * nodes_; }
  int nodes() const { return nodes_; }

 private:
  SmcParams p_;
  std::string name_;
  WaveletBank bank_;  // the four joints' networks (none without the observer)
  int nodes_ = 0;
  int state_size_ = 0;
};

}  // namespace biped
