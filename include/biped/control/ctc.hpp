#pragma once
// Computed-torque control (docs/MODEL.md §6): U_l = q_dd,d,l - Kd e_dot_l - Kp e_l
// (- Ki int e_l dt with integral action), closed on the unactuated row by
// eq. (14), with the nominal model only.
// Paper gains: Kp = 1000, Kd = 500 (the paper swaps the words "proportional"
// and "derivative" when it introduces them; these are the values it means).
#include <vector>

#include "biped/control/controller.hpp"

namespace biped {
namespace schema {
class Visitor;
}

struct CtcParams {
  Vec4 kp = Vec4::Constant(1000.0);  // 1/s^2
  Vec4 kd = Vec4::Constant(500.0);   // 1/s
  Vec4 ki = Vec4::Zero();            // 1/s^3; 0: no integral (the paper's CTC, no controller state)
  std::vector<std::string> problems(const std::string& prefix = "") const;
};
// Its keys (schema/visitor.hpp); the kind `ctc` is registered in ctc.cpp.
void describe(schema::Visitor& v, CtcParams& p);

class ComputedTorqueController final : public Controller {
 public:
  LaneLaw lane_law() const override { return LaneLaw::Ctc; }
  explicit ComputedTorqueController(const CtcParams& p);  // throws std::invalid_argument
  std::string name() const override { return "ctc"; }
  // x = int e dt (4 values) when any ki is non-zero; no state otherwise.
  int state_size() const override { return integral_ ? 4 : 0; }
  void initial_state(std::span<double> x) const override;
  void reset_at_impact(std::span<double> x) const override;  // clears int e
  void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
               std::span<double> dx) const override;
  std::unique_ptr<Controller> clone() const override { return std::make_unique<ComputedTorqueController>(*this); }
  const CtcParams& params() const { return p_; }

 private:
  CtcParams p_;
  bool integral_ = false;
};

}  // namespace biped
