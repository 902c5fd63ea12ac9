// The engine of several robots per step, written once over the lane type: this
// file is included by sim/batch.cpp inside a namespace that defines
//   D          the lane vector (lanes::Lane4 or lanes::Lane8),
//   Bits       the unsigned vector of the same width,
//   kL         its lane count, and
//   kLaneAlign the alignment its loads need (32 or 64 bytes),
// once for each width; every function is the lane form of the one-robot code
// it names, the same IEEE operations in the same order, so each lane rounds as
// simulate() does. Not a header: it has no include guard on purpose.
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
  D rotor;
};
struct LaneTrig {
  D s[5], c[5];
};
// A five-vector of lanes (a joint per element), what rk4_step_of (sim/integrator.hpp) steps.
struct V5 {
  D v[5];
  BIPED_KERNEL D& operator[](int i) { return v[i]; }
  BIPED_KERNEL const D& operator[](int i) const { return v[i]; }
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

// What each lane's robot brings: its true plant's constants and terms.
struct alignas(kLaneAlign) Robots {
  int n = 0;  // lanes in use; the others repeat the last robot
  const TruePlant* plant[kL] = {};
  D hip_coef[5], foot_coef[5];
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
    sn_mass[l] =
        l > 0 && r.period[l] == r.period[l - 1] ? sn_mass[l - 1] : std::sin(2.0 * std::numbers::pi * t / r.period[l]);
  const D m3 = r.m3_base * (1.0 + r.amplitude * sn_mass);
  const D w = m3 - r.m3_base;
  // Model::Inertial::plus_scaled, or the constant set where the mass does not vary.
  const auto tv = r.time_varying;
  out.k.total_mass = lanes::select(tv, r.k0.total_mass + w * r.dk.total_mass, r.k0.total_mass);
  for (int i = 0; i < 5; ++i) {
    out.k.mu[i] = lanes::select(tv, r.k0.mu[i] + w * r.dk.mu[i], r.k0.mu[i]);
    out.k.h_diag[i] = lanes::select(tv, r.k0.h_diag[i] + w * r.dk.h_diag[i], r.k0.h_diag[i]);
  }
  for (int c = 0; c < 8; ++c)
    out.k.coupling[c] = lanes::select(tv, r.k0.coupling[c] + w * r.dk.coupling[c], r.k0.coupling[c]);
  out.k.rotor = lanes::select(tv, r.k0.rotor + w * r.dk.rotor, r.k0.rotor);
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

#include "batch_lanes_control.inc"

struct alignas(kLaneAlign) Batch {
  const Model* nominal = nullptr;
  const ReferenceTable* table = nullptr;
  const SimOptions* opt = nullptr;
  Robots robots;
  LaneController ctrl;
};

// true_acceleration (closed_loop.cpp): H theta_dd = T^T (tau_q - d) - B - G, q_dd = T theta_dd.
BIPED_KERNEL void true_acceleration(const BasicSpdFactor<D>& true_mass, const LaneDynamics& truth, const D* tau,
                                    const D* disturbance, D* ddq) {
  D a[5], t[5], rhs[5], thdd[5];
  for (int i = 0; i < 5; ++i) a[i] = tau[i] - disturbance[i];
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

// One closed-loop evaluation (ClosedLoopStepper::evaluate_at): the nominal
// and true dynamics, the controller, the torque limits and the true
// acceleration ddq; tau the applied torque.
// What a stage-1 evaluation gives the metrics beside ddq and tau.
struct LaneEvaluation {
  LaneControlOut control;
  lanes::Mask<D> saturated[4];  // u_{l+1} was clipped
};

BIPED_KERNEL void evaluate_at(const Batch& b, const PlantLanes& pt, const GaitSample& ref, const LaneTrig& trig,
                              const D* q, const D* dq, const D* x, D* dx, D* ddq, D* tau, LaneEvaluation& ev) {
  D dth[5];
  absolute_of(dq, dth);
  const auto sp = dynamics_kernel::state_products<D>(trig.s, trig.c, dth);
  LaneDynamics nom_abs, nom, truth;
  dynamics_kernel::fill_dynamics(b.nominal->inertial(), b.nominal->params().gravity_mps2, sp, nom_abs);
  dynamics_kernel::fill_dynamics(pt.k, b.robots.gravity, sp, truth);
  to_relative(nom_abs, nom);
  const BasicSpdFactor<D> true_mass(truth.H);
  control_lanes(b.ctrl, ref, q, dq, nom, x, tau, dx, ev.control);
  for (int l = 0; l < 4; ++l) {
    const double lim = b.opt->torque_limit[l];
    D& u = tau[l + 1];
    ev.saturated[l] = (u > lim) | (u < -lim);
    u = ev.saturated[l] ? (u > lim ? lanes::splat<D>(lim) : lanes::splat<D>(-lim)) : u;
  }
  true_acceleration(true_mass, truth, tau, pt.disturbance, ddq);
}

// The true acceleration under a held torque tau (ClosedLoopStepper::held_acceleration, sampled mode).
BIPED_KERNEL void held_acceleration(const Batch& b, const PlantLanes& pt, const LaneTrig& trig, const D* dq,
                                    const D* tau, D* ddq) {
  D dth[5];
  absolute_of(dq, dth);
  const auto sp = dynamics_kernel::state_products<D>(trig.s, trig.c, dth);
  LaneDynamics truth;
  dynamics_kernel::fill_dynamics(pt.k, b.robots.gravity, sp, truth);
  true_acceleration(BasicSpdFactor<D>(truth.H), truth, tau, pt.disturbance, ddq);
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

// n lanes of controller state for each of the run's seven arrays (x, the
// four RK4 slopes, the stage state, the trial state), kLaneAlign-aligned.
class LaneBuffer {
 public:
  explicit LaneBuffer(std::size_t n)
      : n_(n), p_(static_cast<D*>(::operator new (7 * (n ? n : 1) * sizeof(D), std::align_val_t{kLaneAlign}))) {
    for (std::size_t i = 0; i < 7 * n_; ++i) p_[i] = lanes::splat<D>(0.0);
  }
  ~LaneBuffer() { ::operator delete (p_, std::align_val_t{kLaneAlign}); }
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
  using Bits = Bits;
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

// Stages 2..4 of the continuous closed loop (continuous_step's Rhs): each
// stage's sines and cosines when its position is known, then the controller
// and the true plant at the stage's time and reference.
struct LoopStages {
  const Batch& b;
  const PlantLanes &mid, &end;
  const GaitSample &ref_mid, &ref_end;
  LaneTrig trig[3];
  BIPED_KERNEL void position(int k, const V5& qk) {
    D th[5];
    absolute_of(qk.v, th);
    trig_of(th, trig[k - 2]);
  }
  BIPED_KERNEL V5 stage(int k, const V5& qk, const V5& vk, const D* xk, D* fk) {
    V5 a;
    D tau_k[5];
    LaneEvaluation ev;
    evaluate_at(b, k == 4 ? end : mid, k == 4 ? ref_end : ref_mid, trig[k - 2], qk.v, vk.v, xk, fk, a.v, tau_k, ev);
    return a;
  }
};

// Stages 2..4 of a sampled-mode substep (sampled_step's Rhs): the true plant under the held torque.
struct HeldStages {
  BIPED_KERNEL HeldStages(const Batch& batch, const D* u, double t_mid, double t_end) : b(batch), tau(u) {
    plant_terms(b.robots, t_mid, mid);
    plant_terms(b.robots, t_end, end);
  }
  const Batch& b;
  const D* tau;
  PlantLanes mid, end;
  LaneTrig trig[3];
  BIPED_KERNEL void position(int k, const V5& qk) {
    D th[5];
    absolute_of(qk.v, th);
    trig_of(th, trig[k - 2]);
  }
  BIPED_KERNEL V5 stage(int k, const V5& /*q_k*/, const V5& vk, const D* /*x_k*/, D* /*f_k*/) {
    V5 a;
    held_acceleration(b, k == 4 ? end : mid, trig[k - 2], vk.v, tau, a.v);
    return a;
  }
};

// simulate() for every lane, on the grid of the table (continuous and sampled mode).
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
    b.ctrl.c->initial_state(x_init);
    for (std::size_t i = 0; i < nxs; ++i) x[i] = lanes::splat<D>(x_init[i]);
  }
  V5 q, dq;
  for (int i = 0; i < 5; ++i) {
    q[i] = lanes::splat<D>(x0.q[i]);
    dq[i] = lanes::splat<D>(x0.dq[i]);
  }
  RunStatus status[kL] = {};
  std::string why[kL];
  LaneTrig trig;
  lanes::Mask<D> done = check_lanes(b, 0.0, q.v, dq.v, x, nxs, trig, status, why);
  for (int l = 0; l < kL; ++l)
    if (done[l]) why[l] = "initial state: " + why[l];
  MetricsCore<D> m;
  // The terms at the step's start and end swap places as the step is accepted.
  PlantLanes terms[2], pt_mid;
  PlantLanes* pt_now = &terms[0];
  PlantLanes* pt_end = &terms[1];
  plant_terms(b.robots, 0.0, *pt_now);
  V5 a1;
  D tau[5];
  for (std::size_t n = 0; n <= n_steps; ++n) {
    const auto live = ~done;
    if (!lanes::any(live)) break;
    const double t = static_cast<double>(n) * h;
    const GaitSample& ref1 = table.start(n);
    // Stage 1, also the sample at t.
    LaneEvaluation ev;
    evaluate_at(b, *pt_now, ref1, trig, q.v, dq.v, x, k1, a1.v, tau, ev);
    {
      // ClosedLoopStepper::sample() and the accumulator's add.
      D dth[5], ddth[5], fx, fy, foot_x, foot_y, upsilon[5];
      absolute_of(dq.v, dth);
      absolute_of(a1.v, ddth);
      ground_reaction(pt_now->k, b.robots.gravity, trig, dth, ddth, fx, fy);
      position_from(b.robots.foot_coef, trig, foot_x, foot_y);
      for (int i = 0; i < 5; ++i) upsilon[i] = a1[i] - ev.control.U[i];
      m.add(live, t, q.v, ref1.q.data(), dq.v, tau, upsilon, ev.control.ups_hat, fx, fy, foot_y, ev.saturated,
            opt.contact.mu);
    }
    if (n == n_steps) break;
    const double t_end = static_cast<double>(n + 1) * h;
    V5 q_try, dq_try;
    if (opt.mode == SimMode::Continuous) {
      // rk4_step_of (sim/integrator.hpp) with the closed loop as its right-hand side (continuous_step).
      plant_terms(b.robots, t + 0.5 * h, pt_mid);
      plant_terms(b.robots, t_end, *pt_end);
      LoopStages rhs{b, pt_mid, *pt_end, table.midpoint(n), table.start(n + 1), {}};
      rk4_step_of(rhs, h, q, dq, a1, x, k1, nxs, xt, k2, k3, k4, q_try, dq_try, x_try);
    } else {
      // sampled_step (closed_loop.cpp): the torque held over the sample, the
      // plant's RK4 in substeps, the adaptation by one forward-Euler step.
      // The plant's terms are a function of the time alone: a substep starting
      // where the last one ended (or at the sample) reuses them.
      const double hs = h / opt.substeps;
      q_try = q;
      dq_try = dq;
      PlantLanes pt_sub;
      double t_sub = t;  // the time of pt_sub's terms
      pt_sub = *pt_now;
      for (int k = 0; k < opt.substeps; ++k) {
        const double ts = t + k * hs;
        // The first substep starts at the sample, whose acceleration under tau stage 1 has.
        V5 a_s = a1;
        if (k > 0) {
          LaneTrig trig_s;
          D th[5];
          absolute_of(q_try.v, th);
          trig_of(th, trig_s);
          if (ts != t_sub) plant_terms(b.robots, ts, pt_sub);
          held_acceleration(b, pt_sub, trig_s, dq_try.v, tau, a_s.v);
        }
        HeldStages rhs(b, tau, ts + 0.5 * hs, ts + hs);
        rk4_step_of(rhs, hs, q_try, dq_try, a_s, static_cast<const D*>(nullptr), static_cast<const D*>(nullptr),
                    std::size_t{0}, xt, k2, k3, k4, q_try, dq_try, static_cast<D*>(nullptr));
        pt_sub = rhs.end;
        t_sub = ts + hs;
      }
      // pt_end: the next sample's terms, as continuous mode leaves them.
      if (t_sub == t_end)
        *pt_end = pt_sub;
      else
        plant_terms(b.robots, t_end, *pt_end);
      for (std::size_t i = 0; i < nxs; ++i) x_try[i] = x[i] + h * k1[i];
    }
    // accept(): the new state's check (its trig is the next stage 1's).
    RunStatus st_new[kL] = {};
    std::string why_new[kL];
    LaneTrig trig_new;
    const auto fail = check_lanes(b, t_end, q_try.v, dq_try.v, x_try, nxs, trig_new, st_new, why_new) & live;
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
    const MetricsCore<double> ml = lane_of(m, l);
    r.metrics = metrics_of(ml, opt.contact);
    r.end_time_s = ml.n > 0.0 ? ml.last_t : 0.0;
    r.steps = ml.n > 0.0 ? static_cast<std::size_t>(ml.n) - 1 : 0;
  }
}

// The batch of a simulate_batch() call: the options, the table, each lane's
// robot (a lane past plants.size() repeats the last) and the controller.
void fill_batch(Batch& b, const Model& nominal, const ReferenceTable& table, const Controller& controller,
                std::span<const TruePlant* const> plants, const SimOptions& opt) {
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
    b.robots.k0.rotor[l] = k0.rotor;
    b.robots.dk.rotor[l] = dk.rotor;
    b.robots.m3_base[l] = p->torso_mass_base();
    b.robots.amplitude[l] = p->law().torso_mass_amplitude;
    b.robots.time_varying[l] = p->law().time_varying() ? -1 : 0;
    b.robots.period[l] = p->law().torso_mass_period_s;
    const Vec5 hip = p->model_at_zero().point_coefficients(Point::Hip);
    const Vec5 foot = p->model_at_zero().point_coefficients(Point::SwingFoot);
    for (int i = 0; i < 5; ++i) {
      b.robots.hip_coef[i][l] = hip[i];
      b.robots.foot_coef[i][l] = foot[i];
      const Sinusoid& s = p->law().disturbance[static_cast<std::size_t>(i)];
      b.robots.amp[i][l] = s.amplitude;
      b.robots.omega[i][l] = s.omega_radps;
      b.robots.phase[i][l] = s.phase_rad;
    }
  }
  b.ctrl.law = controller.lane_law();
  b.ctrl.c = &controller;
  b.ctrl.integral = b.ctrl.law == LaneLaw::Ctc && controller.state_size() > 0;
  b.ctrl.nx = controller.state_size();
}
