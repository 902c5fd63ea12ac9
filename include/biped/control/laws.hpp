#pragma once
// Every controller's law written once, over the type D of one value: `double`
// for one robot (the controllers' compute()) and a vector of lanes for several
// robots per step (sim/batch.cpp, numerics/lanes.hpp), each lane doing exactly
// the double instance's IEEE operations in the same order. The nominal
// dynamics `Dyn` is anything with H(i, j), B[i], G[i] of that type (Eigen's
// RelativeDynamics for double, the lanes' own struct).
//
// Each law fills the commanded accelerations of the actuated joints Ua[0..3]
// and dx/dt of its adaptive state; the ankle row is then closed by
// close_unactuated_row_of (paper eq. 14). A kind's lanes capability is
// Controller::lane_law() (control/controller.hpp).
#include "biped/control/ctc.hpp"
#include "biped/numerics/lanes.hpp"

namespace biped::laws {

using lanes::select;
using lanes::splat;

// sat (control/controller.hpp)
template <typename D>
BIPED_KERNEL D sat(D v) {
  return v > 1.0 ? splat<D>(1.0) : (v < -1.0 ? splat<D>(-1.0) : v);
}

// sign(v): 1, -1 or 0.
template <typename D>
BIPED_KERNEL D sign(D v) {
  return v > 0.0 ? splat<D>(1.0) : (v < 0.0 ? splat<D>(-1.0) : splat<D>(0.0));
}

// Paper eq. (14): U_0 so that the unactuated row carries no torque under the
// nominal model, tau_q = H_q U + B_q + G_q, tau_q[0] = 0 exactly. The products
// of rows 1..4 are summed in column order, first product first (what Eigen's
// H.bottomRows<4>() * U does).
template <typename D, typename Dyn>
BIPED_KERNEL void close_unactuated_row_of(const Dyn& n, const D* Ua, D* U, D* tau) {
  for (int l = 0; l < 4; ++l) U[l + 1] = Ua[l];
  D acc = n.B[0] + n.G[0];
  for (int l = 1; l < 5; ++l) acc += n.H(0, l) * U[l];
  U[0] = -acc / n.H(0, 0);
  tau[0] = splat<D>(0.0);
  for (int i = 1; i < 5; ++i) {
    D s = n.H(i, 0) * U[0];
    for (int k = 1; k < 5; ++k) s += n.H(i, k) * U[k];
    tau[i] = s + (n.B[i] + n.G[i]);
  }
}

// The errors of the actuated joints against the reference: e = q - q_d, de = dq - dq_d.
template <typename D>
BIPED_KERNEL void tracking_errors(const D* q, const D* dq, const GaitSample& r, D* e, D* de) {
  for (int l = 0; l < 4; ++l) {
    e[l] = q[l + 1] - r.q[l + 1];
    de[l] = dq[l + 1] - r.dq[l + 1];
  }
}

// The sliding surface (eq. 11): s = de + lambda1 e + lambda2 int(e), the integral x[0..3].
template <typename D>
BIPED_KERNEL void sliding_surface(const Vec4& lambda1, const Vec4& lambda2, const D* e, const D* de, const D* x, D* s) {
  for (int l = 0; l < 4; ++l) s[l] = de[l] + lambda1[l] * e[l] + lambda2[l] * x[l];
}

// Computed-torque control: Ua = ddq_d - Kd de - Kp e (- Ki int e, x[0..3], with
// integral action; d/dt int e = e).
template <typename D>
BIPED_KERNEL void ctc(const CtcParams& p, bool integral, const D* q, const D* dq, const GaitSample& r, const D* x,
                      D* Ua, D* dx) {
  D e[4], de[4];
  tracking_errors(q, dq, r, e, de);
  for (int l = 0; l < 4; ++l) {
    Ua[l] = r.ddq[l + 1] - p.kd[l] * de[l] - p.kp[l] * e[l];
    if (integral) {
      Ua[l] -= p.ki[l] * x[l];
      dx[l] = e[l];
    }
  }
}

// Generalised super-twisting (Moreno & Osorio; control/super_twisting.hpp): with
// phi1 = |s|^(1/2) sign s + k3 s, u = -k1 phi1 + v and dv/dt = -2 k2 phi1' phi1 =
// -k2 (sign s + 3 k3 |s|^(1/2) sign s + 2 k3^2 s); x = (int e, v). v -> -Upsilon
// on the surface (v_out, the observer's column).
template <typename D>
BIPED_KERNEL void super_twisting(const Vec4& lambda1, const Vec4& lambda2, const Vec4& k1, const Vec4& k2,
                                 const Vec4& k3, const D* q, const D* dq, const GaitSample& r, const D* x, D* Ua, D* dx,
                                 D* s) {
  D e[4], de[4];
  tracking_errors(q, dq, r, e, de);
  sliding_surface(lambda1, lambda2, e, de, x, s);
  for (int l = 0; l < 4; ++l) {
    const D sg = sign(s[l]);
    const D root = lanes::sqrt(lanes::abs(s[l])) * sg;
    const D u = -k1[l] * (root + k3[l] * s[l]) + x[4 + l];
    const D dv = k3[l] == 0.0 ? -k2[l] * sg : -k2[l] * (sg + 3.0 * k3[l] * root + 2.0 * k3[l] * k3[l] * s[l]);
    Ua[l] = r.ddq[l + 1] - lambda1[l] * de[l] - lambda2[l] * e[l] + u;
    dx[l] = e[l];
    dx[4 + l] = dv;
  }
}

// Sliding-mode control with a boundary layer (eq. 8-12), the observer's
// estimate ups_hat and the compensator's gain E_hat (x[eh..eh+3]; law 16,
// dE_hat/dt = lambda_E |s|): Ua = ddq_d - lambda1 de - lambda2 e - Upsilon_hat -
// (E_hat + k) sat(s / Phi); d/dt int e = e.
template <typename D>
BIPED_KERNEL void smc(const Vec4& lambda1, const Vec4& lambda2, const Vec4& k, double phi, bool compensator,
                      const Vec4& lambda_e, int eh, const GaitSample& r, const D* e, const D* de, const D* s,
                      const D* ups_hat, const D* x, D* Ua, D* dx, D* e_hat_out) {
  for (int l = 0; l < 4; ++l) {
    D e_hat = splat<D>(0.0), de_hat = splat<D>(0.0);
    if (compensator) {
      e_hat = x[eh + l];
      de_hat = lambda_e[l] * lanes::abs(s[l]);
    }
    e_hat_out[l] = e_hat;
    Ua[l] = r.ddq[l + 1] - lambda1[l] * de[l] - lambda2[l] * e[l] - ups_hat[l] - (e_hat + k[l]) * sat(s[l] / phi);
    dx[l] = e[l];
    dx[eh + l] = de_hat;
  }
}

// Adaptive-gain SMC (control/adaptive_smc.hpp): the switching gain K (x[4..7])
// grows with |s| above epsilon and shrinks below it, never applied below k_min:
// Ua = ddq_d - lambda1 de - lambda2 e - max(K, k_min) sat(s / Phi).
template <typename D>
BIPED_KERNEL void adaptive_smc(const Vec4& lambda1, const Vec4& lambda2, const Vec4& k_min, const Vec4& gain_rate,
                               const Vec4& epsilon, double phi, const D* q, const D* dq, const GaitSample& r,
                               const D* x, D* Ua, D* dx, D* s, D* k_used) {
  D e[4], de[4];
  tracking_errors(q, dq, r, e, de);
  sliding_surface(lambda1, lambda2, e, de, x, s);
  for (int l = 0; l < 4; ++l) {
    const D K = x[4 + l];
    // A sampled (or coarse) integration of dK/dt can step below k_min; the gain applied never does.
    k_used[l] = lanes::max(K, splat<D>(k_min[l]));
    const D sw = k_used[l] * sat(s[l] / phi);
    const D a = lanes::abs(s[l]);
    const D dir = a > epsilon[l] ? splat<D>(1.0) : (a < epsilon[l] ? splat<D>(-1.0) : splat<D>(0.0));
    dx[4 + l] = K > k_min[l] ? gain_rate[l] * a * dir : splat<D>(gain_rate[l] * k_min[l]);
    Ua[l] = r.ddq[l + 1] - lambda1[l] * de[l] - lambda2[l] * e[l] - sw;
    dx[l] = e[l];
  }
}

}  // namespace biped::laws
