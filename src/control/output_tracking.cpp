#include "biped/control/output_tracking.hpp"

#include <cmath>
#include <stdexcept>

namespace biped {

const char* to_string(TrackingLaw k) {
  switch (k) {
    case TrackingLaw::Pd: return "ctc";
    case TrackingLaw::Smc: return "smc";
    case TrackingLaw::HybridSmc: return "hybrid_smc";
  }
  return "?";
}

bool tracking_law_from_string(const std::string& s, TrackingLaw& out) {
  if (s == "ctc" || s == "pd") out = TrackingLaw::Pd;
  else if (s == "smc") out = TrackingLaw::Smc;
  else if (s == "hybrid_smc") out = TrackingLaw::HybridSmc;
  else return false;
  return true;
}

std::vector<std::string> OutputTrackingParams::problems(const std::string& prefix) const {
  if (law == TrackingLaw::Pd) return pd.problems(prefix + "ctc.");
  SmcParams s = smc;
  s.observer = s.compensator = (law == TrackingLaw::HybridSmc);
  return s.problems(prefix + "smc.");
}

OutputTrackingController::OutputTrackingController(const OutputTrackingParams& p) : p_(p) {
  const auto pr = p_.problems("controller.");
  if (!pr.empty()) {
    std::string msg = "invalid output-tracking controller:";
    for (const auto& s : pr) msg += "\n  " + s;
    throw std::invalid_argument(msg);
  }
  const bool hybrid = p_.law == TrackingLaw::HybridSmc;
  p_.smc.observer = p_.smc.compensator = hybrid;
  if (hybrid) {
    nodes_ = p_.smc.wnn.nodes;
    bank_ = WaveletBank(p_.smc.wnn, 4);
  }
  state_size_ = 4 + 4 * nodes_ + 4;
}

void OutputTrackingController::initial_state(std::span<double> x) const {
  for (double& v : x) v = 0.0;
}

void OutputTrackingController::reset_integral(std::span<double> x) const {
  for (int l = 0; l < 4; ++l) x[l] = 0.0;
}

void OutputTrackingController::compute(const RelativeDynamics& n, const Vec5& q, const Vec5& dq,
                                       const OutputReference& r, std::span<const double> x,
                                       OutputTrackingOutput& out, std::span<double> dx) const {
  const Vec4 y = q.tail<4>() - r.hd;
  const Vec4 dy = dq.tail<4>() - r.hd1 * r.dtau;
  const Vec4 b = -r.hd2 * (r.dtau * r.dtau) - r.hd1 * r.kappa;
  Vec4 v;
  for (double& d : dx) d = 0.0;
  out.s.setZero();
  out.upsilon_hat.setZero();
  out.e_hat.setZero();
  if (p_.law == TrackingLaw::Pd) {
    v = -p_.pd.kd.cwiseProduct(dy) - p_.pd.kp.cwiseProduct(y);
  } else {
    const SmcParams& sp = p_.smc;
    const int eh = 4 + 4 * nodes_;
    const bool hybrid = p_.law == TrackingLaw::HybridSmc;
    Vec4 s;
    for (int l = 0; l < 4; ++l) {
      s[l] = dy[l] + sp.lambda1[l] * y[l] + sp.lambda2[l] * x[l];
      dx[l] = y[l];
    }
    double gamma[4 * WnnParams::kMaxNodes];
    if (hybrid) {  // the four networks' node outputs in one pass
      double xin[WaveletBank::kMaxNetworks * WnnParams::kMaxInputs];
      WaveletBank::Signals sig;
      for (int l = 0; l < 4; ++l) {
        const int j = l + 1;
        sig.set(l, {y[l], dy[l], q[j], dq[j], r.hd[l], r.hd1[l] * r.dtau, r.hd2[l] * r.dtau * r.dtau, r.tau, q[0],
                    dq[0]});
      }
      bank_.inputs_from(sig, xin);
      bank_.outputs(xin, gamma);
    }
    for (int l = 0; l < 4; ++l) {
      double ups = 0.0, ehat = 0.0;
      if (hybrid) {
        const double* g = gamma + l * bank_.node_stride();
        const double* w = x.data() + 4 + l * nodes_;
        double* dw = dx.data() + 4 + l * nodes_;
        for (int k = 0; k < nodes_; ++k) {
          ups += w[k] * g[k];
          dw[k] = sp.lambda_c[l] * s[l] * g[k];
        }
        ehat = x[eh + l];
        dx[eh + l] = sp.lambda_e[l] * std::abs(s[l]);
      }
      v[l] = -sp.lambda1[l] * dy[l] - sp.lambda2[l] * y[l] - ups - (ehat + sp.k[l]) * sat(s[l] / sp.phi);
      out.s[l] = s[l];
      out.upsilon_hat[l] = ups;
      out.e_hat[l] = ehat;
    }
  }
  // [A; H_q row 0] U = [v - b; -(B_q + G_q)_0]
  Mat5 K;
  K.topRows<1>() = n.H.row(0);
  K.bottomRows<4>().setZero();
  K.bottomRightCorner<4, 4>().setIdentity();
  K.bottomRows<4>() -= r.hd1 * r.grad_q.transpose();
  Vec5 rhs;
  rhs[0] = -(n.B[0] + n.G[0]);
  rhs.tail<4>() = v - b;
  out.U = K.partialPivLu().solve(rhs);
  out.tau_q.noalias() = n.H * out.U;
  out.tau_q += n.B + n.G;
  out.tau_q[0] = 0.0;
  out.y = y;
  out.dy = dy;
}

}  // namespace biped
