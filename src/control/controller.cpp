#include "biped/control/controller.hpp"

namespace biped {

void close_unactuated_row(const RelativeDynamics& n, const Vec4& Ua, Vec5& U, Vec5& tau_q) {
  U.tail<4>() = Ua;
  double acc = n.B[0] + n.G[0];
  for (int l = 1; l < 5; ++l) acc += n.H(0, l) * U[l];
  U[0] = -acc / n.H(0, 0);
  tau_q.noalias() = n.H * U;
  tau_q += n.B + n.G;
  tau_q[0] = 0.0;  // zero by construction; remove the rounding residue
}

}  // namespace biped
