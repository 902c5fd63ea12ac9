#pragma once
// A swing foot touching down while the stance foot is on the ground: the rigid,
// perfectly plastic impact with both feet unilateral (docs/MODEL.md §8, "Exact
// contact at a two-foot touchdown"). Its linear complementarity problem has two
// cases, and for the frictionless problem exactly one of them is consistent:
//   both down  the stance foot stays (double_support_impact): consistent when its
//              impulse pushes, Lambda_s,y >= 0;
//   lifts      the stance foot is free (impact_map): consistent when it leaves
//              the ground, v_s,y > 0 after the impact, and then Lambda_s = 0.
// Each case is also checked against the friction cone at every foot that carries
// an impulse. Neither case consistent (a foot would slip) is an invalid touchdown.
#include <string>

#include "biped/model/double_support.hpp"
#include "biped/model/impact.hpp"

namespace biped {

enum class TwoFootOutcome { BothDown, StanceLifts, Invalid };
const char* to_string(TwoFootOutcome o);

struct TwoFootTouchdown {
  TwoFootOutcome outcome = TwoFootOutcome::Invalid;
  DoubleSupportImpact both;     // the case with the stance foot held (strict: no pull tolerance)
  ImpactResult lifts;           // the case with the stance foot free (OLD labels)
  std::string problem() const;  // why neither case holds; empty otherwise
};

// theta, dtheta_minus: the touchdown state, the stance foot the origin and at rest.
TwoFootTouchdown two_foot_touchdown(const Model& m, const Vec5& theta, const Vec5& dtheta_minus, double mu);

}  // namespace biped
