#include "biped/gait/closed_chain.hpp"

#include <cmath>

#include "biped/gait/leg_ik.hpp"

namespace biped {

ClosedChainPosture closed_chain_posture(const ModelParams& model, const Jet& xh, const Jet& yh, const Jet& torso,
                                        const Vec2& front) {
  const double l0 = model.link[0].length_m, l1 = model.link[1].length_m, l3 = model.link[3].length_m,
               l4 = model.link[4].length_m;
  ClosedChainPosture out;
  const Jet fx = xh - front[0], fy = yh - front[1];
  const double c_rear = detail::knee_cos(std::hypot(xh.v, yh.v), l0, l1);
  const double c_front = detail::knee_cos(std::hypot(fx.v, fy.v), l4, l3);
  out.reachable = c_rear > -1.0 && c_rear < 1.0 && c_front > -1.0 && c_front < 1.0;
  if (!out.reachable) return out;
  const auto rear = detail::two_link_ik(xh, yh, l0, l1);
  const auto fr = detail::two_link_ik(fx, fy, l4, l3);
  const Jet th[5] = {rear.shank, rear.thigh, torso, -fr.thigh, -fr.shank};
  for (int i = 0; i < 5; ++i) {
    out.theta[i] = th[i].v;
    out.dtheta[i] = th[i].d;
    out.ddtheta[i] = th[i].dd;
  }
  return out;
}

}  // namespace biped
