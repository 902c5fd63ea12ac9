#include "biped/control/controller.hpp"

#include <fmt/format.h>

#include <cmath>

#include <Eigen/LU>

#include "biped/control/laws.hpp"
#include "biped/schema/visitor.hpp"

namespace biped {

void close_unactuated_row(const RelativeDynamics& n, const Vec4& Ua, Vec5& U, Vec5& tau_q) {
  // Rows 1..4 only: row 0 is zero by construction, so its rounding residue is not computed at all.
  laws::close_unactuated_row_of(n, Ua.data(), U.data(), tau_q.data());
}

void close_phase_indexed(const RelativeDynamics& n, const GaitSample& ref, const Vec4& Ua, Vec5& U, Vec5& tau_q) {
  Mat5 K;
  K.topRows<1>() = n.H.row(0);
  K.bottomRows<4>().setZero();
  K.bottomRightCorner<4, 4>().setIdentity();
  K.bottomRows<4>() -= ref.dq_dphase.tail<4>() * ref.grad_phase.transpose();
  Vec5 rhs;
  rhs[0] = -(n.B[0] + n.G[0]);
  rhs.tail<4>() = Ua;
  U = K.partialPivLu().solve(rhs);
  tau_q.noalias() = n.H * U;
  tau_q += n.B + n.G;
  tau_q[0] = 0.0;
}

void gain_problems(std::vector<std::string>& out, const std::string& prefix, const char* key, const Vec4& v,
                   bool positive) {
  for (int l = 0; l < 4; ++l)
    if (!std::isfinite(v[l]) || v[l] < 0.0 || (positive && v[l] == 0.0))
      out.push_back(fmt::format("{}{}[{}]: must be {} 0, got {}", prefix, key, l, positive ? ">" : ">=", v[l]));
}

void describe_sliding_surface(schema::Visitor& v, Vec4& lambda1, Vec4& lambda2) {
  const schema::Range gain = io::yaml::at_least(0.0);
  v.numbers({"lambda1", "1/s", "sliding surface s = de + lambda1 e + lambda2 int(e), per joint"}, lambda1.data(), 4,
            true, gain);
  v.numbers({"lambda2", "1/s^2", "integral weight of the sliding surface, per joint"}, lambda2.data(), 4, true, gain);
}

}  // namespace biped
