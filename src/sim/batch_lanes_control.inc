// The controllers of the several-robots-per-step engine: each kind's declared
// law (control/laws.hpp) on lanes, the WNN bank of the hybrid SMC with a robot
// per lane, and the ankle-row closure. Included by sim/batch_lanes.inc inside
// its per-width namespace (D, Bits, kL defined there). Not a header: it has no
// include guard on purpose.
// The controller: its declared law (Controller::lane_law) and, for that law,
// the object whose constants every lane shares.
struct LaneController {
  LaneLaw law = LaneLaw::None;
  const Controller* c = nullptr;
  bool integral = false;  // CTC: ki != 0
  int nx = 0;
};

// The WNN part of SlidingModeController::compute (control/hybrid_smc.hpp):
// joint l's estimate Upsilon_hat_l = w_l^T Gamma_l in (14), node j's Gamma_lj
// the product of its normalised inputs times exp(-|z_j|^2 / 2)
// (WaveletBank::outputs), and law (15), dw_l/dt = lambda_C s_l Gamma_l (with
// the options' dead zone and sigma-modification), with a robot per lane
// instead of a node per lane (each node's operations are the same). kInputs:
// the network's input count when known at compile time (0: bank.inputs()).
constexpr int kDefaultWnnInputs = 5;  // WnnParams' default inputs
template <int kInputs>
BIPED_KERNEL void wnn_outputs(const SlidingModeController& ctl, const SmcParams& p,
                              const D (&xin)[WnnParams::kMaxInputs][4], const D* s, const D* x, D* dx, D* ups_hat) {
  const WaveletBank& bank = ctl.bank();
  const int inputs = kInputs > 0 ? kInputs : bank.inputs(), npad = bank.node_stride(), stride = bank.table_stride();
  const int n_nodes = ctl.nodes();
  const double* centre = bank.centre_table();
  const double* inv_d = bank.inverse_dilation_table();
  for (int l = 0; l < 4; ++l) {
    const int w0 = ctl.weights_offset(l);
    const D gain = lanes::select(lanes::abs(s[l]) > p.dead_zone[l], p.lambda_c[l] * s[l], lanes::splat<D>(0.0));
    const double leak = p.lambda_c[l] * p.sigma[l];  // sigma-modification (option; 0 by default)
    D y = lanes::splat<D>(0.0);
    for (int nd = 0; nd < n_nodes; ++nd) {
      const int col = l * npad + nd;
      D prod = lanes::splat<D>(1.0), sq = lanes::splat<D>(0.0);
#pragma GCC unroll 8
      for (int pi = 0; pi < inputs; ++pi) {
        const D nz = (centre[pi * stride + col] - xin[pi][l]) * inv_d[pi * stride + col];
        prod *= nz;
        sq += nz * nz;
      }
      const D g = prod * fast_math::exp_nonpositive_kernel<D, Bits>(-0.5 * sq);
      const D w = x[w0 + nd];
      y += w * g;
      dx[w0 + nd] = leak > 0.0 ? gain * g - leak * w : gain * g;
    }
    ups_hat[l] = y;
  }
}

// SlidingModeController::compute: the surface and the law of control/laws.hpp, the network wnn_outputs.
BIPED_KERNEL void smc_compute(const SlidingModeController& ctl, const GaitSample& r, const D* q, const D* dq,
                              const D* x, D* Ua, D* dx, D* ups_hat) {
  const SmcParams& p = ctl.params();
  const int eh = ctl.e_hat_offset();
  D e[4], de[4], s[4], ddqd[4];
  laws::tracking_errors(q, dq, r, e, de);
  laws::sliding_surface(p.lambda1, p.lambda2, e, de, x, s);
  for (int l = 0; l < 4; ++l) ddqd[l] = lanes::splat<D>(r.ddq[l + 1]);
  if (p.observer) {
    const WaveletBank& bank = ctl.bank();
    const int inputs = bank.inputs();
    // Each network's inputs (WaveletBank::inputs_from): signal / scale, the phase mapped to [-1, 1].
    D xin[WnnParams::kMaxInputs][4];
    for (int pi = 0; pi < inputs; ++pi) {
      const WnnInput kind = bank.input_kinds()[static_cast<std::size_t>(pi)];
      for (int l = 0; l < 4; ++l) {
        const int j = l + 1;
        D v;
        switch (kind) {
          case WnnInput::Error: v = e[l]; break;
          case WnnInput::ErrorRate: v = de[l]; break;
          case WnnInput::Position: v = q[j]; break;
          case WnnInput::Velocity: v = dq[j]; break;
          case WnnInput::RefPosition: v = lanes::splat<D>(r.q[j]); break;
          case WnnInput::RefVelocity: v = lanes::splat<D>(r.dq[j]); break;
          case WnnInput::RefAcceleration: v = ddqd[l]; break;
          case WnnInput::Phase: v = lanes::splat<D>(r.phase); break;
          case WnnInput::AnklePosition: v = q[0]; break;
          case WnnInput::AnkleVelocity: v = dq[0]; break;
          default: v = lanes::splat<D>(kNaN); break;
        }
        if (kind == WnnInput::Phase) v = 2.0 * v - 1.0;
        xin[pi][l] = v * bank.inverse_scales()[static_cast<std::size_t>(pi)];
      }
    }
    // The paper's default network (five inputs) with its input loop unrolled; any other count at run time.
    if (inputs == kDefaultWnnInputs)
      wnn_outputs<kDefaultWnnInputs>(ctl, p, xin, s, x, dx, ups_hat);
    else
      wnn_outputs<0>(ctl, p, xin, s, x, dx, ups_hat);
  }
  D e_hat[4];
  laws::smc(p.lambda1, p.lambda2, p.k, p.phi, p.compensator, p.lambda_e, eh, r, e, de, s, ups_hat, x, Ua, dx, e_hat);
}

// What a law gives beside the torque (ControlOutput's U and upsilon_hat): the
// commanded accelerations, for the true Upsilon = ddq - U of the metrics, and the observer's estimate.
struct LaneControlOut {
  D U[5];
  D ups_hat[4];
};

// The controller's law for every lane (its kind's, control/laws.hpp), then the ankle row's closure (eq. 14).
BIPED_KERNEL void control_lanes(const LaneController& c, const GaitSample& r, const D* q, const D* dq,
                                const LaneDynamics& n, const D* x, D* tau, D* dx, LaneControlOut& out) {
  D Ua[4], s[4], k_used[4];
  for (int l = 0; l < 4; ++l) out.ups_hat[l] = lanes::splat<D>(0.0);
  switch (c.law) {
    case LaneLaw::Ctc:
      laws::ctc(static_cast<const ComputedTorqueController*>(c.c)->params(), c.integral, q, dq, r, x, Ua, dx);
      break;
    case LaneLaw::Smc:
      smc_compute(*static_cast<const SlidingModeController*>(c.c), r, q, dq, x, Ua, dx, out.ups_hat);
      break;
    case LaneLaw::SuperTwisting: {
      const auto& st = *static_cast<const SuperTwistingController*>(c.c);
      laws::super_twisting(st.params().lambda1, st.params().lambda2, st.k1(), st.k2(), st.params().k3, q, dq, r, x, Ua,
                           dx, s);
      for (int l = 0; l < 4; ++l) out.ups_hat[l] = -x[4 + l];  // v -> -Upsilon on the sliding surface
      break;
    }
    case LaneLaw::AdaptiveSmc: {
      const AdaptiveSmcParams& p = static_cast<const AdaptiveSmcController*>(c.c)->params();
      laws::adaptive_smc(p.lambda1, p.lambda2, p.k_min, p.gain_rate, p.epsilon, p.phi, q, dq, r, x, Ua, dx, s, k_used);
      break;
    }
    case LaneLaw::None: break;
  }
  laws::close_unactuated_row_of(n, Ua, out.U, tau);
}
