#include "biped/sim/closed_loop.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace biped {

const char* to_string(SimMode m) { return m == SimMode::Continuous ? "continuous" : "sampled"; }
bool sim_mode_from_string(const std::string& s, SimMode& out) {
  if (s == "continuous") out = SimMode::Continuous;
  else if (s == "sampled") out = SimMode::Sampled;
  else return false;
  return true;
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Completed: return "completed";
    case RunStatus::NonFinite: return "non_finite";
    case RunStatus::JointLimit: return "joint_limit";
    case RunStatus::HipOnGround: return "hip_on_ground";
    case RunStatus::ContactLost: return "contact_lost";
  }
  return "?";
}

std::vector<std::string> SimOptions::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) out.push_back(fmt::format("{}dt_s: must be > 0, got {}", prefix, dt_s));
  if (!std::isfinite(duration_s) || !(duration_s > 0.0))
    out.push_back(fmt::format("{}duration_s: must be > 0, got {}", prefix, duration_s));
  else if (std::isfinite(dt_s) && dt_s > duration_s)
    out.push_back(fmt::format("{}dt_s: must not exceed duration_s = {}, got {}", prefix, duration_s, dt_s));
  if (substeps < 1) out.push_back(fmt::format("{}substeps: must be >= 1, got {}", prefix, substeps));
  if (record_every < 1) out.push_back(fmt::format("{}record_every: must be >= 1, got {}", prefix, record_every));
  for (int l = 0; l < 4; ++l)
    if (!(torque_limit[l] > 0.0))
      out.push_back(fmt::format("{}torque_limit[{}]: must be > 0 (use .inf for none), got {}", prefix, l,
                                torque_limit[l]));
  if (!std::isfinite(contact.mu) || !(contact.mu > 0.0))
    out.push_back(fmt::format("{}contact.mu: must be > 0, got {}", prefix, contact.mu));
  for (int i = 0; i < 5; ++i)
    if (!(limits.lower[i] < limits.upper[i]))
      out.push_back(fmt::format("{}limits[{}]: need lower < upper, got [{}, {}]", prefix, i, limits.lower[i],
                                limits.upper[i]));
  return out;
}

InitialState initial_state_on_reference(const ClockGait& ref) {
  const GaitSample g = ref.at(0.0);
  return {g.q, g.dq};
}

namespace {

// Everything evaluated at one (t, q, dq, x): the closed-loop right-hand side.
struct Evaluation {
  GaitSample ref;
  Trig trig;
  Dynamics abs;
  RelativeDynamics nominal, truth;
  ControlOutput control;
  Vec5 ddq;  // true acceleration
  unsigned saturated = 0;
};

class Loop {
 public:
  Loop(const ClosedLoopSetup& s, const SimOptions& o)
      : s_(s), opt_(o), true0_(s.plant->model_at(0.0)), nx_(s.controller->state_size()) {}

  int nx() const { return nx_; }

  // Plant dynamics at (t, q, dq): fills trig, nominal and true relative dynamics.
  void dynamics(double t, const Vec5& q, const Vec5& dq, Evaluation& ev) const {
    ev.trig = Trig::of(to_absolute(q));
    s_.nominal->dynamics(ev.trig, to_absolute(dq), ev.abs);
    to_relative(ev.abs, ev.nominal);
    s_.plant->relative_dynamics(ev.trig, dq, t, ev.truth);
  }

  // Full closed-loop evaluation; dx receives the adaptation rates.
  void evaluate(double t, const Vec5& q, const Vec5& dq, std::span<const double> x, Evaluation& ev,
                std::span<double> dx) const {
    ev.ref = s_.reference->at(t);
    dynamics(t, q, dq, ev);
    const ControlContext ctx{t, &q, &dq, &ev.ref, &ev.nominal};
    s_.controller->compute(ctx, x, ev.control, dx);
    ev.saturated = 0;
    for (int l = 0; l < 4; ++l) {
      const double lim = opt_.torque_limit[l];
      double& u = ev.control.tau_q[l + 1];
      if (u > lim || u < -lim) {
        u = u > lim ? lim : -lim;
        ev.saturated |= 1u << l;
      }
    }
    ev.ddq = true_acceleration(t, ev.truth, ev.control.tau_q);
  }

  Vec5 true_acceleration(double t, const RelativeDynamics& truth, const Vec5& tau_q) const {
    return truth.H.llt().solve(tau_q - s_.plant->disturbance(t) - truth.B - truth.G);
  }

  // Ground reaction from linear momentum balance of the true robot: F = M (a_com + g).
  Vec2 ground_reaction(double t, const Vec5& dq, const Evaluation& ev) const {
    const Model m = s_.plant->law().time_varying() ? s_.plant->model_at(t) : true0_;
    const Vec5 com = m.point_coefficients(Point::Com);
    const Vec5 dth = to_absolute(dq), ddth = to_absolute(ev.ddq);
    const Vec2 a_com = Model::jacobian_from(com, ev.trig) * ddth + Model::jdot_v_from(com, ev.trig, dth);
    return m.total_mass() * (a_com + Vec2(0.0, m.params().gravity_mps2));
  }

  // Empty when the contact holds, else why not.
  bool contact_violated(const Vec2& f, std::string& why, double t) const {
    if (f[1] < 0.0) {
      why = fmt::format("stance foot would be pulled: normal force {:.3f} N < 0 at t = {:.6f} s", f[1], t);
      return true;
    }
    if (std::abs(f[0]) > opt_.contact.mu * f[1]) {
      why = fmt::format("stance foot would slip: |F_x| / F_y = {:.3f} > mu = {} at t = {:.6f} s",
                        std::abs(f[0]) / f[1], opt_.contact.mu, t);
      return true;
    }
    return false;
  }

  void record(double t, const Vec5& q, const Vec5& dq, const Evaluation& ev, Trajectory& out) const {
    Sample sm;
    sm.t = t;
    sm.q = q;
    sm.dq = dq;
    sm.qd = ev.ref.q;
    sm.dqd = ev.ref.dq;
    sm.tau_q = ev.control.tau_q;
    sm.s = ev.control.s;
    sm.upsilon_hat = ev.control.upsilon_hat;
    sm.upsilon = ev.ddq - ev.control.U;  // q_dd = H^-1(tau - B - G) + Upsilon and H^-1(tau - B - G) = U
    sm.e_hat = ev.control.e_hat;
    sm.wnn_weight_norm = ev.control.wnn_weight_norm;
    sm.grf = ground_reaction(t, dq, ev);
    sm.saturated = ev.saturated;
    sm.hip = Model::position_from(true0_.point_coefficients(Point::Hip), ev.trig);
    sm.swing_foot = Model::position_from(true0_.point_coefficients(Point::SwingFoot), ev.trig);
    out.samples.push_back(sm);
  }

  // Returns Completed when (q, dq, x) is a valid state, else the failure and a reason.
  RunStatus check(double t, const Vec5& q, const Vec5& dq, std::span<const double> x, std::string& why) const {
    bool finite = q.allFinite() && dq.allFinite();
    for (double v : x) finite = finite && std::isfinite(v);
    if (!finite) {
      why = fmt::format("non-finite state at t = {:.6f} s", t);
      return RunStatus::NonFinite;
    }
    for (int i = 0; i < 5; ++i)
      if (q[i] < opt_.limits.lower[i] || q[i] > opt_.limits.upper[i]) {
        why = fmt::format("joint q{} = {:.4f} rad left its range [{}, {}] at t = {:.6f} s", i, q[i],
                          opt_.limits.lower[i], opt_.limits.upper[i], t);
        return RunStatus::JointLimit;
      }
    const Vec2 hip = Model::position_from(true0_.point_coefficients(Point::Hip), Trig::of(to_absolute(q)));
    if (hip[1] <= opt_.min_hip_height_m) {
      why = fmt::format("hip height {:.4f} m reached the limit {} m at t = {:.6f} s", hip[1], opt_.min_hip_height_m,
                        t);
      return RunStatus::HipOnGround;
    }
    return RunStatus::Completed;
  }

 private:
  const ClosedLoopSetup& s_;
  const SimOptions& opt_;
  Model true0_;  // true robot at t = 0: kinematics (lengths do not vary in time)
  int nx_;
};

}  // namespace

RunResult simulate(const ClosedLoopSetup& setup, const InitialState& x0, const SimOptions& opt) {
  if (!setup.nominal || !setup.plant || !setup.reference || !setup.controller)
    throw std::invalid_argument("simulate: incomplete setup");
  const auto pr = opt.problems("sim.");
  if (!pr.empty()) throw std::invalid_argument("invalid simulation options: " + pr.front());

  const Loop loop(setup, opt);
  const int nx = loop.nx();
  const double h = opt.dt_s;
  const auto n_steps = static_cast<std::size_t>(std::llround(opt.duration_s / h));

  RunResult res;
  res.controller = setup.controller->name();
  res.trajectory.reserve(n_steps / static_cast<std::size_t>(opt.record_every) + 2);

  Vec5 q = x0.q, dq = x0.dq;
  std::vector<double> x(nx), xt(nx), k1(nx), k2(nx), k3(nx), k4(nx), dx_rec(nx);
  if (setup.controller_initial_state.empty()) {
    setup.controller->initial_state(x);
  } else {
    if (static_cast<int>(setup.controller_initial_state.size()) != nx)
      throw std::invalid_argument(fmt::format("simulate: controller warm start has {} values, the controller needs {}",
                                              setup.controller_initial_state.size(), nx));
    std::copy(setup.controller_initial_state.begin(), setup.controller_initial_state.end(), x.begin());
  }
  Evaluation ev, ev2;

  auto axpy = [&](std::vector<double>& out, const std::vector<double>& k, double a) {
    for (int i = 0; i < nx; ++i) out[i] = x[i] + a * k[i];
  };

  std::string why;
  res.status = loop.check(0.0, q, dq, x, why);
  if (!res.ok()) {
    res.reason = "initial state: " + why;
    return res;
  }

  for (std::size_t n = 0; n <= n_steps; ++n) {
    const double t = static_cast<double>(n) * h;
    const bool last = n == n_steps;
    // Stage 1 (also the record at t): controller at the current state.
    loop.evaluate(t, q, dq, x, ev, k1);
    if (n % static_cast<std::size_t>(opt.record_every) == 0 || last) loop.record(t, q, dq, ev, res.trajectory);
    res.end_time_s = t;
    res.steps = n;
    if (opt.stop_on_contact_violation && loop.contact_violated(loop.ground_reaction(t, dq, ev), why, t)) {
      if (res.trajectory.samples.empty() || res.trajectory.samples.back().t != t) loop.record(t, q, dq, ev, res.trajectory);
      res.status = RunStatus::ContactLost;
      res.reason = why;
      return res;
    }
    if (last) {
      res.final_controller_state = x;
      break;
    }

    Vec5 q_new, dq_new;
    if (opt.mode == SimMode::Continuous) {
      const Vec5 kq1 = dq, kv1 = ev.ddq;
      axpy(xt, k1, 0.5 * h);
      const Vec5 q2 = q + 0.5 * h * kq1, v2 = dq + 0.5 * h * kv1;
      loop.evaluate(t + 0.5 * h, q2, v2, xt, ev2, k2);
      const Vec5 kq2 = v2, kv2 = ev2.ddq;
      axpy(xt, k2, 0.5 * h);
      const Vec5 q3 = q + 0.5 * h * kq2, v3 = dq + 0.5 * h * kv2;
      loop.evaluate(t + 0.5 * h, q3, v3, xt, ev2, k3);
      const Vec5 kq3 = v3, kv3 = ev2.ddq;
      axpy(xt, k3, h);
      const Vec5 q4 = q + h * kq3, v4 = dq + h * kv3;
      loop.evaluate(t + h, q4, v4, xt, ev2, k4);
      const Vec5 kq4 = v4, kv4 = ev2.ddq;
      q_new = q + (h / 6.0) * (kq1 + 2.0 * kq2 + 2.0 * kq3 + kq4);
      dq_new = dq + (h / 6.0) * (kv1 + 2.0 * kv2 + 2.0 * kv3 + kv4);
      for (int i = 0; i < nx; ++i) x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    } else {
      // Zero-order hold of tau over the sample; plant RK4 with substeps.
      const Vec5 tau = ev.control.tau_q;
      const double hs = h / opt.substeps;
      q_new = q;
      dq_new = dq;
      for (int k = 0; k < opt.substeps; ++k) {
        const double ts = t + k * hs;
        auto acc = [&](double tt, const Vec5& qq, const Vec5& vv) {
          loop.dynamics(tt, qq, vv, ev2);
          return loop.true_acceleration(tt, ev2.truth, tau);
        };
        const Vec5 a1 = acc(ts, q_new, dq_new);
        const Vec5 qa = q_new + 0.5 * hs * dq_new, va = dq_new + 0.5 * hs * a1;
        const Vec5 a2 = acc(ts + 0.5 * hs, qa, va);
        const Vec5 qb = q_new + 0.5 * hs * va, vb = dq_new + 0.5 * hs * a2;
        const Vec5 a3 = acc(ts + 0.5 * hs, qb, vb);
        const Vec5 qc = q_new + hs * vb, vc = dq_new + hs * a3;
        const Vec5 a4 = acc(ts + hs, qc, vc);
        q_new += (hs / 6.0) * (dq_new + 2.0 * va + 2.0 * vb + vc);
        dq_new += (hs / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
      }
      for (int i = 0; i < nx; ++i) x[i] += h * k1[i];  // adaptation: forward Euler per sample
    }
    res.status = loop.check(t + h, q_new, dq_new, x, why);
    if (!res.ok()) {
      res.reason = why;
      res.final_controller_state = x;
      return res;  // keeps everything recorded up to t
    }
    q = q_new;
    dq = dq_new;
  }
  return res;
}

}  // namespace biped
