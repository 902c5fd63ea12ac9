#pragma once
// The posture of the closed chain (both feet on the ground, docs/MODEL.md §8):
// the rear foot at the origin, the front foot at `front`, the hip at (x_h, y_h)
// and the torso at its angle fix the five absolute angles through the two legs'
// inverse kinematics (MODEL.md §5, knees flexed forward as in the phase gait).
// The inputs are Jets in time, so theta, dtheta and ddtheta are exact: the
// double-support phase's reference (walk/double_support.hpp).
#include "biped/gait/jet.hpp"
#include "biped/model/params.hpp"
#include "biped/model/types.hpp"

namespace biped {

struct ClosedChainPosture {
  Vec5 theta = Vec5::Zero(), dtheta = Vec5::Zero(), ddtheta = Vec5::Zero();
  bool reachable = false;  // both legs span their foot-to-hip distance with a bent knee
};

ClosedChainPosture closed_chain_posture(const ModelParams& model, const Jet& x_hip, const Jet& y_hip, const Jet& torso,
                                        const Vec2& front);

}  // namespace biped
