// The closed loop of up to four robots per step, one per lane (sim/batch.hpp).
// Every function below is the lane form of the one-robot code it names, the
// same IEEE operations in the same order, so each lane rounds as simulate()
// does. This file is compiled with -ffp-contract=off (no fused multiply-add in
// its x86-64-v3 build) and -fno-trapping-math (selects as blends); with GCC on
// x86-64 the run is built for x86-64-v3 and for the baseline, chosen by
// active_vector_path() as the other vector kernels (numerics/fast_math.hpp).
// Everything the run calls on lanes is inline (BIPED_KERNEL): a vector
// argument never crosses a call between the two builds.
#include "biped/sim/batch.hpp"

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include "biped/control/ctc.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/model/dynamics_kernel.hpp"
#include "biped/numerics/fast_math.hpp"
#include "biped/numerics/lanes.hpp"
#include "biped/numerics/spd_solve.hpp"
#include "biped/sim/contact.hpp"
#include "biped/sim/stepper.hpp"

namespace biped {

BatchRunResult batch_result_of(const RunResult& r) {
  BatchRunResult b;
  b.status = r.status;
  b.reason = r.reason;
  b.max_abs_error = r.metrics.max_abs_error;
  b.rms_error = r.metrics.rms_error;
  b.max_abs_torque = r.metrics.max_abs_torque;
  b.ankle_drift = r.metrics.ankle_drift;
  b.contact_valid = r.metrics.contact_valid;
  return b;
}

bool batch_supports(const Controller& controller, const SimOptions& opt) {
  // The lanes take RK4's fixed steps: an adaptive integrator's run is simulate()'s, one robot at a time.
  if (opt.mode != SimMode::Continuous || opt.stop_on_contact_violation || opt.integrator != Integrator::Rk4)
    return false;
  return dynamic_cast<const ComputedTorqueController*>(&controller) ||
         dynamic_cast<const SlidingModeController*>(&controller);
}

bool batch_enabled() {
  static const bool on = [] {
    const char* env = std::getenv("BIPED_BATCH");
    if (env && std::strcmp(env, "off") == 0) return false;
#if BIPED_HAVE_V3_PATH
    return active_vector_path() == VectorPath::X86_64_V3;
#else
    return true;
#endif
  }();
  return on;
}

namespace {

using lanes::Lane4;
using D = Lane4;
constexpr int kL = lanes::kLanes;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LaneMat5 {
  D v[5][5];
  BIPED_KERNEL D& operator()(int i, int j) { return v[i][j]; }
  BIPED_KERNEL const D& operator()(int i, int j) const { return v[i][j]; }
};
struct LaneDynamics {  // Dynamics / RelativeDynamics
  LaneMat5 H;
  D B[5], G[5];
};
struct LaneInertial {  // Model::Inertial
  D total_mass;
  D mu[5], h_diag[5], coupling[8];
};
struct LaneTrig {
  D s[5], c[5];
};

// Row or column j of a lane matrix (M: LaneMat5, const or not), indexed as st_times wants.
template <typename M>
struct Line {
  M& m;
  int j;
  bool row;
  BIPED_KERNEL auto& operator[](int k) const { return row ? m.v[j][k] : m.v[k][j]; }
};

// absolute_of (closed_loop.cpp): theta = S q.
BIPED_KERNEL void absolute_of(const D* q, D* th) {
  th[0] = q[0];
  th[1] = q[0] - q[1];
  th[2] = th[1] - q[2];
  th[3] = q[3] - th[2];
  th[4] = th[3] - q[4];
}

// to_relative(const Dynamics&, RelativeDynamics&) (model/relative.cpp).
BIPED_KERNEL void to_relative(const LaneDynamics& a, LaneDynamics& out) {
  LaneMat5 A;
  for (int j = 0; j < 5; ++j) st_times(Line<const LaneMat5>{a.H, j, false}, Line<LaneMat5>{A, j, false});
  for (int i = 0; i < 5; ++i) st_times(Line<const LaneMat5>{A, i, true}, Line<LaneMat5>{out.H, i, true});
  st_times(a.B, out.B);
  st_times(a.G, out.G);
}

BIPED_KERNEL double lane(const D& v, int l) { return v[l]; }

// Trig::of (sincos_in_place): the kernel for angles below 1e5, libm otherwise,
// decided per robot over its five angles as sincos_in_place does.
BIPED_KERNEL void trig_of(const D* th, LaneTrig& t) {
  auto small = lanes::abs(th[0]) < 1e5;
  for (int i = 1; i < 5; ++i) small = small & (lanes::abs(th[i]) < 1e5);
  for (int i = 0; i < 5; ++i) fast_math::sincos_kernel(th[i], t.s[i], t.c[i]);
  for (int l = 0; l < kL; ++l)
    if (!small[l])
      for (int i = 0; i < 5; ++i) {
        t.s[i][l] = std::sin(lane(th[i], l));
        t.c[i][l] = std::cos(lane(th[i], l));
      }
}

// Model::position_from(coef, trig), coef per lane.
BIPED_KERNEL void position_from(const D* coef, const LaneTrig& t, D& x, D& y) {
  x = lanes::splat<D>(0.0);
  y = lanes::splat<D>(0.0);
  for (int i = 0; i < 5; ++i) {
    x += coef[i] * t.s[i];
    y += coef[i] * kLinkUp[i] * t.c[i];
  }
}

// The lanes' alignment. GCC aligns a 32-byte vector type to 32 bytes in the
// x86-64-v3 build but to 16 in the baseline one, so lane data that the
// baseline code allocates (the robots' constants, the state buffer) asks for
// 32 explicitly: the AVX2 build loads it with aligned moves.
constexpr std::size_t kLaneAlign = 32;

// What each lane's robot brings: its true plant's constants and terms.
struct alignas(kLaneAlign) Robots {
  int n = 0;  // lanes in use; the others repeat the last robot
  const TruePlant* plant[kL] = {};
  D hip_coef[5];
  D amp[5], omega[5], phase[5];
  double gravity = 0.0;
  // TruePlant::inertial_at: k0 + (m3(t) - m3_base) dk, m3(t) = m3_base (1 + a sin(2 pi t / P)).
  LaneInertial k0, dk;
  D m3_base, amplitude;
  lanes::Mask<D> time_varying;
  double period[kL];
};

// The true robot's state-independent terms at one plant time (the stepper's PlantTerms).
struct PlantLanes {
  D disturbance[5];
  LaneInertial k;
};

// TruePlant::inertial_at and disturbance(t) for every lane: the disturbance's
// sines in lanes (UncertaintyLaw::disturbance_torque: sincos_in_place of the
// five arguments), libm for a robot with an argument of 1e5 or more.
BIPED_KERNEL void plant_terms(const Robots& r, double t, PlantLanes& out) {
  // The sine of the torso mass once per distinct period (the lanes of a campaign share it).
  D sn_mass;
  for (int l = 0; l < kL; ++l)
    sn_mass[l] = l > 0 && r.period[l] == r.period[l - 1] ? sn_mass[l - 1]
                                                       : std::sin(2.0 * std::numbers::pi * t / r.period[l]);
  const D m3 = r.m3_base * (1.0 + r.amplitude * sn_mass);
  const D w = m3 - r.m3_base;
  // Model::Inertial::plus_scaled, or the constant set where the mass does not vary.
  const auto tv = r.time_varying;
  out.k.total_mass = lanes::select(tv, r.k0.total_mass + w * r.dk.total_mass, r.k0.total_mass);
  for (int i = 0; i < 5; ++i) {
    out.k.mu[i] = lanes::select(tv, r.k0.mu[i] + w * r.dk.mu[i], r.k0.mu[i]);
    out.k.h_diag[i] = lanes::select(tv, r.k0.h_diag[i] + w * r.dk.h_diag[i], r.k0.h_diag[i]);
  }
  for (int c = 0; c < 8; ++c) out.k.coupling[c] = lanes::select(tv, r.k0.coupling[c] + w * r.dk.coupling[c], r.k0.coupling[c]);
  D arg[5], sn[5], cs[5];
  for (int i = 0; i < 5; ++i) arg[i] = r.omega[i] * t + r.phase[i];
  auto small = lanes::abs(arg[0]) < 1e5;
  for (int i = 1; i < 5; ++i) small = small & (lanes::abs(arg[i]) < 1e5);
  for (int i = 0; i < 5; ++i) {
    fast_math::sincos_kernel(arg[i], sn[i], cs[i]);
    out.disturbance[i] = r.amp[i] * sn[i];
  }
  for (int l = 0; l < kL; ++l)
    if (!small[l]) {
      const Vec5 d = r.plant[l]->disturbance(t);
      for (int i = 0; i < 5; ++i) out.disturbance[i][l] = d[i];
    }
}

// The controller, its constants broadcast to every lane.
struct LaneController {
  enum Kind { Ctc, Smc } kind = Ctc;
  const ComputedTorqueController* ctc = nullptr;
  const SlidingModeController* smc = nullptr;
  bool integral = false;  // CTC: ki != 0
  int nx = 0;
};

// close_unactuated_row (control/controller.cpp); Eigen's H.bottomRows<4>() * U
// sums the products in column order, first product first.
BIPED_KERNEL void close_unactuated_row(const LaneDynamics& n, const D* Ua, D* tau) {
  D U[5];
  for (int l = 0; l < 4; ++l) U[l + 1] = Ua[l];
  D acc = n.B[0] + n.G[0];
  for (int l = 1; l < 5; ++l) acc += n.H(0, l) * U[l];
  U[0] = -acc / n.H(0, 0);
  tau[0] = lanes::splat<D>(0.0);
  for (int i = 1; i < 5; ++i) {
    D s = n.H(i, 0) * U[0];
    for (int k = 1; k < 5; ++k) s += n.H(i, k) * U[k];
    tau[i] = s + (n.B[i] + n.G[i]);
  }
}

// ComputedTorqueController::compute
BIPED_KERNEL void ctc_compute(const LaneController& c, const GaitSample& r, const D* q, const D* dq,
                              const LaneDynamics& n, const D* x, D* tau, D* dx) {
  const CtcParams& p = c.ctc->params();
  D Ua[4];
  for (int l = 0; l < 4; ++l) {
    const int j = l + 1;
    const D e = q[j] - r.q[j];
    const D de = dq[j] - r.dq[j];
    Ua[l] = r.ddq[j] - p.kd[l] * de - p.kp[l] * e;
    if (c.integral) {
      Ua[l] -= p.ki[l] * x[l];
      dx[l] = e;
    }
  }
  close_unactuated_row(n, Ua, tau);
}

// sat (control/controller.hpp)
BIPED_KERNEL D sat(D v) { return v > 1.0 ? lanes::splat<D>(1.0) : (v < -1.0 ? lanes::splat<D>(-1.0) : v); }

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
      const D g = prod * fast_math::exp_nonpositive_kernel<D, fast_math::Block4Bits>(-0.5 * sq);
      const D w = x[w0 + nd];
      y += w * g;
      dx[w0 + nd] = leak > 0.0 ? gain * g - leak * w : gain * g;
    }
    ups_hat[l] = y;
  }
}

// SlidingModeController::compute (its network: wnn_outputs).
BIPED_KERNEL void smc_compute(const LaneController& c, const GaitSample& r, const D* q, const D* dq,
                              const LaneDynamics& n, const D* x, D* tau, D* dx) {
  const SlidingModeController& ctl = *c.smc;
  const SmcParams& p = ctl.params();
  const int eh = ctl.e_hat_offset();
  D e[4], de[4], s[4], ddqd[4];
  for (int l = 0; l < 4; ++l) {
    const int j = l + 1;
    e[l] = q[j] - r.q[j];
    de[l] = dq[j] - r.dq[j];
    s[l] = de[l] + p.lambda1[l] * e[l] + p.lambda2[l] * x[l];
    ddqd[l] = lanes::splat<D>(r.ddq[j]);
  }
  D ups_hat[4] = {};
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
    if (inputs == kDefaultWnnInputs) wnn_outputs<kDefaultWnnInputs>(ctl, p, xin, s, x, dx, ups_hat);
    else wnn_outputs<0>(ctl, p, xin, s, x, dx, ups_hat);
  }
  D Ua[4];
  for (int l = 0; l < 4; ++l) {
    D e_hat = lanes::splat<D>(0.0), de_hat = lanes::splat<D>(0.0);
    if (p.compensator) {
      e_hat = x[eh + l];
      de_hat = p.lambda_e[l] * lanes::abs(s[l]);
    }
    Ua[l] = ddqd[l] - p.lambda1[l] * de[l] - p.lambda2[l] * e[l] - ups_hat[l] - (e_hat + p.k[l]) * sat(s[l] / p.phi);
    dx[l] = e[l];
    dx[eh + l] = de_hat;
  }
  close_unactuated_row(n, Ua, tau);
}

struct alignas(kLaneAlign) Batch {
  const Model* nominal = nullptr;
  const ReferenceTable* table = nullptr;
  const SimOptions* opt = nullptr;
  Robots robots;
  LaneController ctrl;
};

// One closed-loop evaluation (ClosedLoopStepper::evaluate_at): the nominal
// and true dynamics, the controller, the torque limits and the true
// acceleration ddq; tau the applied torque.
BIPED_KERNEL void evaluate_at(const Batch& b, const PlantLanes& pt, const GaitSample& ref, const LaneTrig& trig,
                              const D* q, const D* dq, const D* x, D* dx, D* ddq, D* tau) {
  D dth[5];
  absolute_of(dq, dth);
  const auto sp = dynamics_kernel::state_products<D>(trig.s, trig.c, dth);
  LaneDynamics nom_abs, nom, truth;
  dynamics_kernel::fill_dynamics(b.nominal->inertial(), b.nominal->params().gravity_mps2, sp, nom_abs);
  dynamics_kernel::fill_dynamics(pt.k, b.robots.gravity, sp, truth);
  to_relative(nom_abs, nom);
  const BasicSpdFactor<D> true_mass(truth.H);
  if (b.ctrl.kind == LaneController::Ctc) ctc_compute(b.ctrl, ref, q, dq, nom, x, tau, dx);
  else smc_compute(b.ctrl, ref, q, dq, nom, x, tau, dx);
  for (int l = 0; l < 4; ++l) {
    const double lim = b.opt->torque_limit[l];
    D& u = tau[l + 1];
    u = ((u > lim) | (u < -lim)) ? (u > lim ? lanes::splat<D>(lim) : lanes::splat<D>(-lim)) : u;
  }
  // true_acceleration (closed_loop.cpp): H theta_dd = T^T (tau_q - d) - B - G, q_dd = T theta_dd.
  D a[5], t[5], rhs[5], thdd[5];
  for (int i = 0; i < 5; ++i) a[i] = tau[i] - pt.disturbance[i];
  t[0] = a[0] + a[1];
  t[1] = a[2] - a[1];
  t[2] = a[3] - a[2];
  t[3] = a[3] + a[4];
  t[4] = -a[4];
  for (int i = 0; i < 5; ++i) rhs[i] = t[i] - truth.B[i] - truth.G[i];
  true_mass.solve(rhs, thdd);
  ddq[0] = thdd[0];
  ddq[1] = thdd[0] - thdd[1];
  ddq[2] = thdd[1] - thdd[2];
  ddq[3] = thdd[2] + thdd[3];
  ddq[4] = thdd[3] - thdd[4];
}

// ground_reaction (sim/contact.cpp) of every lane: F = M (a_com + g), a_com =
// J ddtheta + Jdot dtheta (Eigen's 2x5 product sums in column order).
BIPED_KERNEL void ground_reaction(const LaneInertial& k, double g, const LaneTrig& tr, const D* dth, const D* ddth,
                                  D& fx, D& fy) {
  D com[5];
  for (int i = 0; i < 5; ++i) com[i] = k.mu[i] / k.total_mass;
  D j0[5], j1[5];
  for (int i = 0; i < 5; ++i) {
    j0[i] = com[i] * tr.c[i];
    j1[i] = -com[i] * kLinkUp[i] * tr.s[i];
  }
  D p0 = j0[0] * ddth[0], p1 = j1[0] * ddth[0];
  for (int i = 1; i < 5; ++i) {
    p0 += j0[i] * ddth[i];
    p1 += j1[i] * ddth[i];
  }
  D r0 = lanes::splat<D>(0.0), r1 = lanes::splat<D>(0.0);
  for (int i = 0; i < 5; ++i) {
    const D w2 = dth[i] * dth[i];
    r0 -= com[i] * tr.s[i] * w2;
    r1 -= com[i] * kLinkUp[i] * tr.c[i] * w2;
  }
  fx = k.total_mass * ((p0 + r0) + 0.0);
  fy = k.total_mass * ((p1 + r1) + g);
}

// The metrics a campaign row keeps (MetricsAccumulator::add / result()).
struct LaneMetrics {
  D max_abs_error[4] = {}, sum_e2[4] = {}, max_abs_torque[4] = {};
  D ankle_drift = {};
  lanes::Mask<D> contact_violated = {};
  std::size_t n[kL] = {};
};

BIPED_KERNEL void add_sample(LaneMetrics& m, lanes::Mask<D> live, const GaitSample& ref, const D* q, const D* tau,
                             D fx, D fy, double mu) {
  for (int l = 0; l < 4; ++l) {
    const D e = q[l + 1] - ref.q[l + 1];
    m.max_abs_error[l] = lanes::select(live, lanes::max(m.max_abs_error[l], lanes::abs(e)), m.max_abs_error[l]);
    m.sum_e2[l] = lanes::select(live, m.sum_e2[l] + e * e, m.sum_e2[l]);
    m.max_abs_torque[l] = lanes::select(live, lanes::max(m.max_abs_torque[l], lanes::abs(tau[l + 1])), m.max_abs_torque[l]);
  }
  m.ankle_drift = lanes::select(live, lanes::max(m.ankle_drift, lanes::abs(q[0] - ref.q[0])), m.ankle_drift);
  // check_contact: F_y < 0, or F_y > 0 and |F_x| / F_y > mu.
  const auto violated = (fy < 0.0) | ((fy > 0.0) & (lanes::abs(fx) / fy > mu));
  m.contact_violated = m.contact_violated | (violated & live);
  for (int l = 0; l < kL; ++l)
    if (live[l]) ++m.n[l];
}

void finish_lane(const LaneMetrics& m, int l, BatchRunResult& r) {
  const double n = static_cast<double>(m.n[l]);
  for (int j = 0; j < 4; ++j) {
    r.max_abs_error[j] = m.max_abs_error[j][l];
    r.rms_error[j] = std::sqrt(m.sum_e2[j][l] / n);
    r.max_abs_torque[j] = m.max_abs_torque[j][l];
  }
  r.ankle_drift = m.ankle_drift[l];
  r.contact_valid = m.contact_violated[l] == 0;
}

// n lanes of controller state for each of the run's seven arrays (x, the
// four RK4 slopes, the stage state, the trial state), kLaneAlign-aligned.
class LaneBuffer {
 public:
  explicit LaneBuffer(std::size_t n)
      : n_(n), p_(static_cast<D*>(::operator new(7 * (n ? n : 1) * sizeof(D), std::align_val_t{kLaneAlign}))) {
    for (std::size_t i = 0; i < 7 * n_; ++i) p_[i] = lanes::splat<D>(0.0);
  }
  ~LaneBuffer() { ::operator delete(p_, std::align_val_t{kLaneAlign}); }
  LaneBuffer(const LaneBuffer&) = delete;
  LaneBuffer& operator=(const LaneBuffer&) = delete;
  D* array(int k) const { return p_ + static_cast<std::size_t>(k) * n_; }

 private:
  std::size_t n_;
  D* p_;
};

Vec5 lane_vec(const D* v, int l) {
  Vec5 r;
  for (int i = 0; i < 5; ++i) r[i] = v[i][l];
  return r;
}

// ClosedLoopStepper::check of every lane; the lanes that fail it get their
// status and reason from check_state itself (the same message).
BIPED_KERNEL lanes::Mask<D> check_lanes(const Batch& b, double t, const D* q, const D* dq, const D* x, std::size_t nx,
                                        LaneTrig& trig, RunStatus* status, std::string* why) {
  const SimOptions& opt = *b.opt;
  // A value is not finite exactly when its exponent bits are all ones (closed_loop.cpp, all_finite).
  using Bits = fast_math::Block4Bits;
  const Bits expo = Bits{} + 0x7ff0000000000000ull;
  Bits bad{};
  for (int i = 0; i < 5; ++i) {
    bad |= (std::bit_cast<Bits>(q[i]) & expo) == expo ? ~Bits{} : Bits{};
    bad |= (std::bit_cast<Bits>(dq[i]) & expo) == expo ? ~Bits{} : Bits{};
  }
  for (std::size_t k = 0; k < nx; ++k) bad |= (std::bit_cast<Bits>(x[k]) & expo) == expo ? ~Bits{} : Bits{};
  auto fail = std::bit_cast<lanes::Mask<D>>(bad);
  for (int i = 0; i < 5; ++i) fail = fail | (q[i] < opt.limits.lower[i]) | (q[i] > opt.limits.upper[i]);
  D th[5];
  absolute_of(q, th);
  trig_of(th, trig);
  D hx, hy;
  position_from(b.robots.hip_coef, trig, hx, hy);
  fail = fail | (hy <= opt.min_hip_height_m);
  if (lanes::any(fail)) {
    for (int l = 0; l < kL; ++l) {
      if (!fail[l]) continue;
      std::vector<double> xs(nx);
      for (std::size_t k = 0; k < nx; ++k) xs[k] = x[k][l];
      Vec5 hip;
      for (int i = 0; i < 5; ++i) hip[i] = b.robots.hip_coef[i][l];
      Trig tr;
      status[l] = ClosedLoopStepper::check_state(opt, hip, t, lane_vec(q, l), lane_vec(dq, l), xs, tr, why[l]);
      if (status[l] == RunStatus::Completed)
        throw std::logic_error("simulate_batch: a lane's check disagrees with check_state");
    }
  }
  return fail;
}

// simulate() for every lane, on the grid of the table (continuous mode).
BIPED_KERNEL void run_batch_body(const Batch& b, const InitialState& x0, BatchRunResult* out) {
  const SimOptions& opt = *b.opt;
  const ReferenceTable& table = *b.table;
  const std::size_t n_steps = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
  const double h = opt.dt_s;
  const auto nxs = static_cast<std::size_t>(b.ctrl.nx);
  const LaneBuffer buf(nxs);
  D* const x = buf.array(0);
  D* const k1 = buf.array(1);
  D* const k2 = buf.array(2);
  D* const k3 = buf.array(3);
  D* const k4 = buf.array(4);
  D* const xt = buf.array(5);
  D* const x_try = buf.array(6);
  {
    std::vector<double> x_init(nxs);
    (b.ctrl.ctc ? static_cast<const Controller*>(b.ctrl.ctc) : b.ctrl.smc)->initial_state(x_init);
    for (std::size_t i = 0; i < nxs; ++i) x[i] = lanes::splat<D>(x_init[i]);
  }
  D q[5], dq[5];
  for (int i = 0; i < 5; ++i) {
    q[i] = lanes::splat<D>(x0.q[i]);
    dq[i] = lanes::splat<D>(x0.dq[i]);
  }
  RunStatus status[kL] = {};
  std::string why[kL];
  LaneTrig trig;
  lanes::Mask<D> done = check_lanes(b, 0.0, q, dq, x, nxs, trig, status, why);
  for (int l = 0; l < kL; ++l)
    if (done[l]) why[l] = "initial state: " + why[l];
  LaneMetrics m;
  // The terms at the step's start and end swap places as the step is accepted.
  PlantLanes terms[2], pt_mid;
  PlantLanes* pt_now = &terms[0];
  PlantLanes* pt_end = &terms[1];
  plant_terms(b.robots, 0.0, *pt_now);
  D a1[5], tau[5], ddq_stage[5];
  for (std::size_t n = 0; n <= n_steps; ++n) {
    const auto live = ~done;
    if (!lanes::any(live)) break;
    const double t = static_cast<double>(n) * h;
    const GaitSample& ref1 = table.start(n);
    // Stage 1, also the sample at t.
    evaluate_at(b, *pt_now, ref1, trig, q, dq, x, k1, a1, tau);
    {
      D dth[5], ddth[5], fx, fy;
      absolute_of(dq, dth);
      absolute_of(a1, ddth);
      ground_reaction(pt_now->k, b.robots.gravity, trig, dth, ddth, fx, fy);
      add_sample(m, live, ref1, q, tau, fx, fy, opt.contact.mu);
    }
    if (n == n_steps) break;
    // rk4_step (sim/integrator.hpp) with the closed loop as its right-hand side (continuous_step).
    const double t_mid = t + 0.5 * h, t_end = static_cast<double>(n + 1) * h;
    plant_terms(b.robots, t_mid, pt_mid);
    plant_terms(b.robots, t_end, *pt_end);
    const GaitSample& ref_mid = table.midpoint(n);
    const GaitSample& ref_end = table.start(n + 1);
    D q2[5], v2[5], q3[5], v3[5], q4[5], v4[5], a2[5], a3[5], a4[5], th[5];
    LaneTrig trig2, trig3, trig4;
    for (std::size_t i = 0; i < nxs; ++i) xt[i] = x[i] + 0.5 * h * k1[i];
    for (int i = 0; i < 5; ++i) {
      q2[i] = q[i] + 0.5 * h * dq[i];
      v2[i] = dq[i] + 0.5 * h * a1[i];
    }
    for (int i = 0; i < 5; ++i) q3[i] = q[i] + 0.5 * h * v2[i];
    absolute_of(q2, th);
    trig_of(th, trig2);
    absolute_of(q3, th);
    trig_of(th, trig3);
    evaluate_at(b, pt_mid, ref_mid, trig2, q2, v2, xt, k2, a2, ddq_stage);
    for (std::size_t i = 0; i < nxs; ++i) xt[i] = x[i] + 0.5 * h * k2[i];
    for (int i = 0; i < 5; ++i) v3[i] = dq[i] + 0.5 * h * a2[i];
    for (int i = 0; i < 5; ++i) q4[i] = q[i] + h * v3[i];
    absolute_of(q4, th);
    trig_of(th, trig4);
    evaluate_at(b, pt_mid, ref_mid, trig3, q3, v3, xt, k3, a3, ddq_stage);
    for (std::size_t i = 0; i < nxs; ++i) xt[i] = x[i] + h * k3[i];
    for (int i = 0; i < 5; ++i) v4[i] = dq[i] + h * a3[i];
    evaluate_at(b, *pt_end, ref_end, trig4, q4, v4, xt, k4, a4, ddq_stage);
    D q_try[5], dq_try[5];
    for (int i = 0; i < 5; ++i) {
      q_try[i] = q[i] + (h / 6.0) * (dq[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
      dq_try[i] = dq[i] + (h / 6.0) * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
    }
    for (std::size_t i = 0; i < nxs; ++i)
      x_try[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    // accept(): the new state's check (its trig is the next stage 1's).
    RunStatus st_new[kL] = {};
    std::string why_new[kL];
    LaneTrig trig_new;
    const auto fail = check_lanes(b, t_end, q_try, dq_try, x_try, nxs, trig_new, st_new, why_new) & live;
    for (int l = 0; l < kL; ++l)
      if (fail[l]) {
        status[l] = st_new[l];
        why[l] = std::move(why_new[l]);
      }
    done = done | fail;
    // A lane that has ended continues with a live lane's state (its results
    // are kept already), so it never computes on a diverged robot.
    int donor = -1;
    for (int l = 0; l < kL; ++l)
      if (!done[l]) donor = l;
    if (donor < 0) break;
    for (int i = 0; i < 5; ++i) {
      q[i] = lanes::select(done, lanes::splat<D>(q_try[i][donor]), q_try[i]);
      dq[i] = lanes::select(done, lanes::splat<D>(dq_try[i][donor]), dq_try[i]);
    }
    for (std::size_t i = 0; i < nxs; ++i) x[i] = lanes::select(done, lanes::splat<D>(x_try[i][donor]), x_try[i]);
    for (int i = 0; i < 5; ++i) {
      trig.s[i] = lanes::select(done, lanes::splat<D>(trig_new.s[i][donor]), trig_new.s[i]);
      trig.c[i] = lanes::select(done, lanes::splat<D>(trig_new.c[i][donor]), trig_new.c[i]);
    }
    std::swap(pt_now, pt_end);
  }
  for (int l = 0; l < b.robots.n; ++l) {
    BatchRunResult& r = out[l];
    r.status = status[l];
    r.reason = why[l];
    if (m.n[l] == 0) {
      const RunMetrics u = undefined_metrics();
      r.max_abs_error = u.max_abs_error;
      r.rms_error = u.rms_error;
      r.max_abs_torque = u.max_abs_torque;
      r.ankle_drift = u.ankle_drift;
      r.contact_valid = u.contact_valid;
    } else {
      finish_lane(m, l, r);
    }
  }
}

void run_batch_base(const Batch& b, const InitialState& x0, BatchRunResult* out) { run_batch_body(b, x0, out); }
#if BIPED_HAVE_V3_PATH
BIPED_TARGET_V3 void run_batch_v3(const Batch& b, const InitialState& x0, BatchRunResult* out) {
  run_batch_body(b, x0, out);
}
#endif

}  // namespace

void simulate_batch(const Model& nominal, const ReferenceTable& table, const Controller& controller,
                    std::span<const TruePlant* const> plants, const InitialState& x0, const SimOptions& opt,
                    std::span<BatchRunResult> out) {
  if (!batch_supports(controller, opt)) throw std::invalid_argument("simulate_batch: not a batch run");
  if (plants.empty() || plants.size() > static_cast<std::size_t>(kL) || out.size() < plants.size())
    throw std::invalid_argument("simulate_batch: 1 to 4 plants, a result for each");
  const auto pr = opt.problems("sim.");
  if (!pr.empty()) throw std::invalid_argument("invalid simulation options: " + pr.front());
  const auto n_steps = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
  if (!table.serves(opt.dt_s, n_steps, true)) throw std::invalid_argument("simulate_batch: the table does not serve the run");
  Batch b;
  b.nominal = &nominal;
  b.table = &table;
  b.opt = &opt;
  b.robots.n = static_cast<int>(plants.size());
  b.robots.gravity = plants[0]->gravity();
  for (int l = 0; l < kL; ++l) {
    const TruePlant* p = plants[std::min<std::size_t>(static_cast<std::size_t>(l), plants.size() - 1)];
    if (p->gravity() != b.robots.gravity) throw std::invalid_argument("simulate_batch: the robots' gravity differs");
    b.robots.plant[l] = p;
    const Model::Inertial& k0 = p->model_at_zero().inertial();
    const Model::Inertial& dk = p->torso_mass_slope();
    b.robots.k0.total_mass[l] = k0.total_mass;
    b.robots.dk.total_mass[l] = dk.total_mass;
    for (int i = 0; i < 5; ++i) {
      b.robots.k0.mu[i][l] = k0.mu[i];
      b.robots.dk.mu[i][l] = dk.mu[i];
      b.robots.k0.h_diag[i][l] = k0.h_diag[i];
      b.robots.dk.h_diag[i][l] = dk.h_diag[i];
    }
    for (int c = 0; c < 8; ++c) {
      b.robots.k0.coupling[c][l] = k0.coupling[c];
      b.robots.dk.coupling[c][l] = dk.coupling[c];
    }
    b.robots.m3_base[l] = p->torso_mass_base();
    b.robots.amplitude[l] = p->law().torso_mass_amplitude;
    b.robots.time_varying[l] = p->law().time_varying() ? -1 : 0;
    b.robots.period[l] = p->law().torso_mass_period_s;
    const Vec5 hip = p->model_at_zero().point_coefficients(Point::Hip);
    for (int i = 0; i < 5; ++i) {
      b.robots.hip_coef[i][l] = hip[i];
      const Sinusoid& s = p->law().disturbance[static_cast<std::size_t>(i)];
      b.robots.amp[i][l] = s.amplitude;
      b.robots.omega[i][l] = s.omega_radps;
      b.robots.phase[i][l] = s.phase_rad;
    }
  }
  if (const auto* c = dynamic_cast<const ComputedTorqueController*>(&controller)) {
    b.ctrl.kind = LaneController::Ctc;
    b.ctrl.ctc = c;
    b.ctrl.integral = c->state_size() > 0;
  } else {
    b.ctrl.kind = LaneController::Smc;
    b.ctrl.smc = dynamic_cast<const SlidingModeController*>(&controller);
  }
  b.ctrl.nx = controller.state_size();
#if BIPED_HAVE_V3_PATH
  if (active_vector_path() == VectorPath::X86_64_V3) return run_batch_v3(b, x0, out.data());
#endif
  run_batch_base(b, x0, out.data());
}

}  // namespace biped
