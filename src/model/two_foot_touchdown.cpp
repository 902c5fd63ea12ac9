#include "biped/model/two_foot_touchdown.hpp"

#include <fmt/format.h>

namespace biped {

const char* to_string(TwoFootOutcome o) {
  switch (o) {
    case TwoFootOutcome::BothDown: return "both_down";
    case TwoFootOutcome::StanceLifts: return "stance_lifts";
    case TwoFootOutcome::Invalid: return "invalid";
  }
  return "?";
}

std::string TwoFootTouchdown::problem() const {
  if (outcome != TwoFootOutcome::Invalid) return "";
  return fmt::format("with the stance foot held: {}; with it free: {}", both.problem(), lifts.problem());
}

TwoFootTouchdown two_foot_touchdown(const Model& m, const Vec5& theta, const Vec5& dtheta_minus, double mu) {
  TwoFootTouchdown t;
  t.both = double_support_impact(m, theta, dtheta_minus, mu, 0.0);
  t.lifts = impact_map(m, theta, dtheta_minus, mu);
  if (t.both.valid())
    t.outcome = TwoFootOutcome::BothDown;
  else if (t.both.rear_impulse[1] < 0.0 && t.lifts.valid())
    t.outcome = TwoFootOutcome::StanceLifts;
  return t;
}

}  // namespace biped
