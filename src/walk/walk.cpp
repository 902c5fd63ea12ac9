#include "biped/walk/walk.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

#include "biped/model/double_support.hpp"
#include "biped/sim/contact.hpp"
#include "biped/sim/stepper.hpp"
#include "biped/walk/double_support.hpp"

namespace biped {

const char* to_string(ReferenceKind k) { return k == ReferenceKind::Phase ? "phase" : "clock"; }

const char* to_string(WalkStatus s) {
  switch (s) {
    case WalkStatus::Completed: return "completed";
    case WalkStatus::Fell: return "fell";
    case WalkStatus::InvalidImpact: return "invalid_impact";
    case WalkStatus::Stalled: return "stalled";
    case WalkStatus::NonFinite: return "non_finite";
    case WalkStatus::ContactLost: return "contact_lost";
    case WalkStatus::TimeLimit: return "time_limit";
  }
  return "?";
}

std::vector<std::string> WalkOptions::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto pos = [&](const char* n, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) out.push_back(fmt::format("{}{}: must be > 0, got {}", prefix, n, v));
  };
  pos("dt_s", dt_s);
  pos("max_time_s", max_time_s);
  pos("mu", mu);
  pos("max_step_time_s", max_step_time_s);
  pos("event_tol_s", event_tol_s);
  if (max_steps < 1) out.push_back(fmt::format("{}steps: must be >= 1, got {}", prefix, max_steps));
  if (record_every < 1) out.push_back(fmt::format("{}record_every: must be >= 1, got {}", prefix, record_every));
  if (!std::isfinite(min_hip_height_m)) out.push_back(fmt::format("{}min_hip_height_m: must be finite", prefix));
  if (!(scuff_report_m >= 0.0)) out.push_back(fmt::format("{}scuff_report_m: must be >= 0, got {}", prefix, scuff_report_m));
  if (!(scuff_fall_m >= scuff_report_m))
    out.push_back(fmt::format("{}scuff_fall_m: must be >= scuff_report_m, got {}", prefix, scuff_fall_m));
  if (!std::isfinite(double_support_pull_tol_Ns) || double_support_pull_tol_Ns < 0.0)
    out.push_back(fmt::format("{}double_support_pull_tol_Ns: must be >= 0, got {}", prefix, double_support_pull_tol_Ns));
  if (!std::isfinite(post_impact_blend_tau) || post_impact_blend_tau < 0.0 || post_impact_blend_tau > 1.0)
    out.push_back(fmt::format("{}post_impact_blend_tau: must be in [0, 1] (0 = off), got {}", prefix,
                              post_impact_blend_tau));
  return out;
}

GaitSample phase_indexed_sample(const OutputReference& r) {
  GaitSample g;
  g.q.setZero();
  g.dq.setZero();
  g.ddq.setZero();
  g.theta.setZero();
  g.dtheta.setZero();
  g.ddtheta.setZero();
  g.q.tail<4>() = r.hd;
  g.dq.tail<4>() = r.hd1 * r.dtau;
  g.ddq.tail<4>() = r.hd2 * (r.dtau * r.dtau) + r.hd1 * r.kappa;
  g.phase = r.tau;
  g.phase_indexed = true;
  g.dphase = r.dtau;
  g.grad_phase = r.grad_q;
  g.dq_dphase.tail<4>() = r.hd1;
  return g;
}

OutputReference phase_reference(const Model& nominal, const PhaseGait& gait, const Vec5& q, const Vec5& dq) {
  const PhaseState ps = phase_of(nominal, gait.params().step_length_m, q, dq);
  const PhaseSample g = gait.at(std::clamp(ps.tau, -0.1, 1.1));
  OutputReference r;
  r.tau = ps.tau;
  r.dtau = ps.dtau;
  r.kappa = ps.kappa;
  r.grad_q = ps.grad_q;
  r.hd = g.q.tail<4>();
  r.hd1 = g.dq_dtau.tail<4>();
  r.hd2 = g.ddq_dtau2.tail<4>();
  return r;
}

GaitSample clock_walk_reference(const ClockGait& gait, double t_step) {
  const double T = gait.params().period_s;
  GaitSample g = gait.at(std::min(t_step, T));
  if (t_step >= T) {
    g.dq.setZero();
    g.ddq.setZero();
  }
  return g;
}

PostImpactBlend PostImpactBlend::start(const OutputReference& r, const Vec5& q, const Vec5& dq, double width) {
  PostImpactBlend b;
  if (!(width > 0.0) || !(r.dtau > 1e-6)) return b;
  b.tau0 = r.tau;
  b.width = width;
  b.y0 = q.tail<4>() - r.hd;
  b.dy0_dtau = (dq.tail<4>() - r.hd1 * r.dtau) / r.dtau;
  return b;
}

void PostImpactBlend::at(double tau, Vec4& c, Vec4& c1, Vec4& c2) const {
  c.setZero();
  c1.setZero();
  c2.setZero();
  if (!active(tau)) return;
  // Below tau0 (the robot rolling back) the quintic is extended as it is.
  const double w = width, s = (tau - tau0) / w, s2 = s * s, s3 = s2 * s;
  const double h0 = 1.0 - s3 * (10.0 - 15.0 * s + 6.0 * s2), h0d = -s2 * (30.0 - 60.0 * s + 30.0 * s2),
               h0dd = -s * (60.0 - 180.0 * s + 120.0 * s2);
  const double h1 = s - s3 * (6.0 - 8.0 * s + 3.0 * s2), h1d = 1.0 - s2 * (18.0 - 32.0 * s + 15.0 * s2),
               h1dd = -s * (36.0 - 96.0 * s + 60.0 * s2);
  const Vec4 v = w * dy0_dtau;
  c = y0 * h0 + v * h1;
  c1 = (y0 * h0d + v * h1d) / w;
  c2 = (y0 * h0dd + v * h1dd) / (w * w);
}

void PostImpactBlend::apply(OutputReference& r) const {
  if (!active(r.tau)) return;
  Vec4 c, c1, c2;
  at(r.tau, c, c1, c2);
  r.hd += c;
  r.hd1 += c1;
  r.hd2 += c2;
}

double WalkResult::distance_m() const {
  double d = 0.0;
  for (const auto& s : steps) d += s.length_m;
  return d;
}

WalkContact WalkResult::contact() const {
  WalkContact c;
  if (steps.empty() && !unfinished) return c;
  c.min_normal_force_N = 1e300;
  c.max_normal_force_N = -1e300;
  std::vector<const StepStats*> all;
  for (const auto& s : steps) all.push_back(&s);
  if (unfinished) all.push_back(&*unfinished);
  for (const StepStats* p : all) {
    const StepStats& s = *p;
    c.min_normal_force_N = std::min(c.min_normal_force_N, s.min_normal_force_N);
    c.max_normal_force_N = std::max(c.max_normal_force_N, s.max_normal_force_N);
    c.max_friction_ratio = std::max(c.max_friction_ratio, s.max_friction_ratio);
    c.time_normal_violated_s += s.time_normal_violated_s;
    c.time_friction_violated_s += s.time_friction_violated_s;
    if (!s.contact_valid) {
      if (!c.first_violation.any()) c.first_violation = s.first_violation;
      c.steps_with_violation.push_back(s.index);
    }
  }
  c.valid = c.steps_with_violation.empty();
  return c;
}

WalkDoubleSupport WalkResult::double_support() const {
  WalkDoubleSupport d;
  d.rear.min_normal_force_N = d.front.min_normal_force_N = 1e300;
  double total = 0.0;
  auto add = [&](const StepStats& s) {
    if (!s.touchdown_problem.empty()) ++d.swap_touchdowns;
    if (!s.double_support) return;
    ++d.steps;
    d.rear.min_normal_force_N = std::min(d.rear.min_normal_force_N, s.ds_rear.min_normal_force_N);
    d.front.min_normal_force_N = std::min(d.front.min_normal_force_N, s.ds_front.min_normal_force_N);
    d.rear.max_friction_ratio = std::max(d.rear.max_friction_ratio, s.ds_rear.max_friction_ratio);
    d.front.max_friction_ratio = std::max(d.front.max_friction_ratio, s.ds_front.max_friction_ratio);
    if (!s.impact_valid || !s.liftoff_valid) d.transitions_valid = false;
  };
  for (const auto& s : steps) {
    add(s);
    total += s.duration_s;
    if (s.double_support) d.time_s += s.ds_duration_s;
  }
  if (unfinished) add(*unfinished);
  if (d.steps == 0) d.rear.min_normal_force_N = d.front.min_normal_force_N = 0.0;
  d.time_fraction = total > 0.0 ? d.time_s / total : 0.0;
  return d;
}

double WalkResult::mean_speed_mps() const {
  if (steps.empty()) return 0.0;
  double T = 0.0;
  for (const auto& s : steps) T += s.duration_s;
  return T > 0.0 ? distance_m() / T : 0.0;
}

namespace {

// Illinois (regula falsi halving the stale end) on f over [a, b], fa = f(a) > 0 >=
// fb = f(b): the final bracket, b - a <= tol (a = b at an exact zero).
struct Bracket {
  double a, b;
};
template <class F>
Bracket illinois(double a, double fa, double b, double fb, double tol, F&& f) {
  int side = 0;
  for (int it = 0; it < 200 && (b - a) > tol; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = f(c);
    if (fc == 0.0) return {c, c};
    if ((fc > 0.0) == (fa > 0.0)) {
      a = c, fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c, fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return {a, b};
}

// The reason of a ContactLost ending: step, time, phase and the offending value.
std::string contact_lost_reason(const ContactViolation& v, double mu) {
  // Double support's front foot reports "front_normal_force" / "front_friction_ratio".
  const bool front = v.which.starts_with("front_");
  const bool normal = v.which == "normal_force" || v.which == "front_normal_force";
  const std::string what = normal ? fmt::format("F_y = {:.1f} N < 0 (the ground would pull)", v.value)
                                  : fmt::format("|F_x|/F_y = {:.3f} > mu = {} (slipping)", v.value, mu);
  return fmt::format("{} contact lost at t = {:.6f} s (step {}, tau = {:.4f}): {}", front ? "front-foot" : "stance",
                     v.t_s, v.step, v.tau, what);
}

// The reference of a walking step as the stepper asks for it at every RK4
// stage: the phase (or clock) reference at the stage's state and the step's
// time, with the step's post-impact blend.
class WalkReference final : public ReferenceSource {
 public:
  WalkReference(const WalkSetup& s, double blend_width) : s_(s), width_(blend_width) {}

  // Starts (or, with width 0, clears) the post-impact blend from the state the step starts at.
  void start_step(const Vec5& q, const Vec5& dq) {
    blend_ = PostImpactBlend{};
    if (width_ > 0.0) blend_ = PostImpactBlend::start(gait_reference(0.0, q, dq), q, dq, width_);
  }

  void at(double t_step, const Vec5& q, const Vec5& dq, GaitSample& out) override {
    last_ = gait_reference(t_step, q, dq);
    blend_.apply(last_);
    out = controller_reference(t_step, last_);
  }
  // tau and h_d of the last at(): after ClosedLoopStepper::evaluate(), those of its stage 1.
  const OutputReference& last() const { return last_; }

 private:
  OutputReference gait_reference(double t_step, const Vec5& q, const Vec5& dq) const {
    OutputReference r;
    if (s_.reference == ReferenceKind::Phase) {
      r = phase_reference(*s_.nominal, *s_.phase, q, dq);
    } else {
      // tau = t / T: c = 0, kappa = 0. Past the period the reference holds its end posture.
      const double T = s_.clock->params().period_s;
      const double tt = std::min(t_step, T);
      const GaitSample g = s_.clock->at(tt);
      r.tau = t_step / T;
      r.dtau = 1.0 / T;
      r.hd = g.q.tail<4>();
      if (t_step < T) {
        r.hd1 = g.dq.tail<4>() * T;
        r.hd2 = g.ddq.tail<4>() * (T * T);
      }
    }
    return r;
  }

  // The reference the controller receives. A clock reference is the gait's own
  // sample (bit for bit what single support gives at that time); past the period
  // it holds the end posture at rest. A blend or the phase reference make it
  // phase-indexed.
  GaitSample controller_reference(double t_step, const OutputReference& r) const {
    if (s_.reference == ReferenceKind::Clock && !blend_.active(r.tau)) return clock_walk_reference(*s_.clock, t_step);
    GaitSample g = phase_indexed_sample(r);
    // The clock reference blended after an impact is still a function of time
    // only (tau = t / T): not phase-indexed, its derivatives are in time.
    if (s_.reference == ReferenceKind::Clock) g.phase_indexed = false;
    return g;
  }

  const WalkSetup& s_;
  double width_;
  PostImpactBlend blend_;
  OutputReference last_;
};

// The closed loop's options for walking: its step, friction and integrator;
// the falls are walking's own (hip height, knees, scuffing), so the stepper's
// joint-range and hip checks are open and only its finiteness check remains.
SimOptions stepper_options(const WalkOptions& o) {
  SimOptions so;
  so.mode = SimMode::Continuous;
  so.dt_s = o.dt_s;
  so.duration_s = std::max(o.max_time_s, o.dt_s);  // no reference table: the walk ends by its own rules
  so.integrator = o.integrator;
  so.limits.lower.setConstant(-std::numeric_limits<double>::infinity());
  so.limits.upper.setConstant(std::numeric_limits<double>::infinity());
  so.min_hip_height_m = -std::numeric_limits<double>::infinity();
  so.contact.mu = o.mu;
  so.record = false;
  return so;
}

void check_setup(const WalkSetup& setup, const WalkOptions& opt) {
  if (!setup.nominal || !setup.plant || !setup.controller ||
      (setup.reference == ReferenceKind::Phase ? !setup.phase : !setup.clock))
    throw std::invalid_argument("simulate_walk: incomplete setup");
  const auto pr = opt.problems("walk.");
  if (!pr.empty()) throw std::invalid_argument("invalid walk options: " + pr.front());
}

}  // namespace

// The walk: the closed-loop stepper (sim/stepper.hpp) on the step's
// reference, a touchdown search with partial steps of the same integrator, the
// impact map of the true robot and a restart of the stepper at the
// post-impact state.
struct Walker::Impl {
  Impl(const WalkSetup& setup, const Vec5& q0, const Vec5& dq0, const WalkOptions& opt)
      : s((check_setup(setup, opt), setup)),
        o(opt),
        ref(s, o.post_impact_blend_tau),
        st(ClosedLoopSetup{s.nominal, s.plant, nullptr, s.controller, {}, nullptr, &ref}, stepper_options(o)),
        true0(st.true_model()) {
    why.reserve(512);
    res.steps.reserve(static_cast<std::size_t>(o.max_steps));
    if (ds_fraction > 0.0) {
      const auto nx = static_cast<std::size_t>(s.controller->state_size());
      for (auto* v : {&ds_x, &ds_x1, &ds_k1, &ds_k2}) v->assign(nx, 0.0);
      ds_work.resize(nx);
    }
    new_step();
    // Only a non-finite start fails the stepper's open checks; walking reports it at its first sample.
    initial_bad = st.reset({q0, dq0}, why) != RunStatus::Completed;
    ref.start_step(q0, dq0);
  }

  void new_step() {
    step_metrics = MetricsAccumulator(metric_limits());
    cur = StepStats{};
    cur.min_normal_force_N = 1e300;
    cur.max_normal_force_N = -1e300;
  }

  ContactLimits metric_limits() const { return ContactLimits{o.mu, defaults::kSwingFootTolerance}; }

  // The evaluated state's sample (its ground reaction included) into the stance
  // contact at (t, tau), weighted `weight` s, and the step's and the walk's metrics.
  void contact_and_metrics_sample(double t, double tau, double weight) {
    const Sample sm = st.sample();
    contact_sample(sm.grf, t, tau, weight);
    step_metrics.add(sm);
    walk_metrics.add(sm);
  }

  Vec2 point(Point p, const Vec5& q) const { return true0.position(p, to_absolute(q)); }
  double foot_height(const Vec5& q) const { return point(Point::SwingFoot, q)[1]; }
  double foot_vy(const Vec5& q, const Vec5& dq) const {
    return (true0.jacobian(Point::SwingFoot, to_absolute(q)) * to_absolute(dq))[1];
  }

  // One stance-contact sample at (t, tau) standing for `weight` seconds (the rule of sim/contact.hpp).
  void contact_sample(const Vec2& f, double t, double tau, double weight) {
    cur.min_normal_force_N = std::min(cur.min_normal_force_N, f[1]);
    cur.max_normal_force_N = std::max(cur.max_normal_force_N, f[1]);
    const double ratio = friction_ratio(f);
    if (f[1] > 0.0) cur.max_friction_ratio = std::max(cur.max_friction_ratio, ratio);
    const ContactCheck c = check_contact(f, o.mu);
    if (c.normal_violated) cur.time_normal_violated_s += weight;
    if (c.friction_violated) cur.time_friction_violated_s += weight;
    if (c.violated() && cur.contact_valid) {
      cur.contact_valid = false;
      cur.first_violation = ContactViolation{step, t, tau, c.normal_violated ? f[1] : ratio,
                                             c.normal_violated ? "normal_force" : "friction_ratio"};
    }
  }

  WalkRow row(const StepEvaluation& ev, const Vec4& y) const {
    WalkRow r;
    r.t = ev.t;
    r.step = step;
    r.tau = ref.last().tau;
    r.q = st.q();
    r.dq = st.dq();
    r.u = ev.control.tau_q.tail<4>();
    r.y = y;
    r.grf = st.ground_reaction();
    place(r);
    return r;
  }

  // The world positions of a row's points (its q; the stance foot at xs).
  void place(WalkRow& r) const {
    const Vec2 off(xs, 0.0);
    r.stance_foot = off;
    r.stance_knee = off + point(Point::StanceKnee, r.q);
    r.hip = off + point(Point::Hip, r.q);
    r.torso_top = off + point(Point::TorsoTop, r.q);
    r.swing_knee = off + point(Point::SwingKnee, r.q);
    r.swing_foot = off + point(Point::SwingFoot, r.q);
  }

  // Ends the walk at the stepper's current state (or at q, dq when given).
  void finish(WalkStatus status, std::string reason, const Vec5* q = nullptr, const Vec5* dq = nullptr) {
    res.status = status;
    res.reason = std::move(reason);
    res.end_time_s = st.time();
    res.q_final = q ? *q : st.q();
    res.dq_final = dq ? *dq : st.dq();
    if (walk_metrics.samples() > 0) res.tracking = walk_metrics.result();
    if (cur.min_normal_force_N < 1e300) {  // the step in progress had samples
      if (step_metrics.samples() > 0) cur.tracking = step_metrics.result();
      cur.index = step;
      cur.t_start_s = t_step;
      cur.duration_s = st.step_time();
      res.unfinished = cur;
    }
    ended = true;
  }

  // The swing foot's crossing of the ground inside the step just integrated
  // (trial state), as the bracket [0, b] of the step size: b < 0 when none.
  double touchdown_bracket(double g0) const {
    const double h = o.dt_s;
    const double g1 = foot_height(st.trial_q());
    const bool past_mid = point(Point::Hip, st.trial_q())[0] > 0.0;
    if (past_mid && g1 <= 0.0) return g0 <= 0.0 ? 0.0 : h;  // already below ground when passing mid-step: now
    if (!(past_mid && g0 > 0.0 && g1 > 0.0)) return -1.0;
    // Cubic Hermite of the foot height: a dip below ground inside the step.
    const double v0 = foot_vy(st.q(), st.dq()) * h, v1 = foot_vy(st.trial_q(), st.trial_dq()) * h;
    if (!(v0 < 0.0 && v1 > 0.0)) return -1.0;
    double best = 1.0, gmin = g1;
    for (int k = 1; k < 64; ++k) {
      const double u = k / 64.0, u2 = u * u, u3 = u2 * u;
      const double g = (2 * u3 - 3 * u2 + 1) * g0 + (u3 - 2 * u2 + u) * v0 + (-2 * u3 + 3 * u2) * g1 + (u3 - u2) * v1;
      if (g < gmin) gmin = g, best = u;
    }
    return gmin < 0.0 ? best * h : -1.0;
  }

  // Illinois on sigma -> y_foot(RK4 step of size sigma) over the bracket [0, b]
  // (foot above ground at 0, height g0): the end of the final bracket at or just
  // below the ground. Negative when the integrator's solution stays above ground.
  double locate_touchdown(double b, double g0) {
    if (b == 0.0) return 0.0;
    st.integrate(b);
    const double fb = foot_height(st.trial_q());
    if (fb > 0.0) return -1.0;  // the interpolant dipped, the integrator's solution does not
    return illinois(0.0, g0, b, fb, o.event_tol_s, [&](double c) {
             st.integrate(c);
             return foot_height(st.trial_q());
           }).b;
  }

  // The impact of the TRUE robot at the current (touchdown) state, the step's
  // statistics, and the restart of the stepper in the new step.
  void impact() {
    const double te = st.time();
    const Model mt = s.plant->law().time_varying() ? s.plant->model_at(te) : true0;
    if (ds_fraction > 0.0) {
      const DoubleSupportImpact di = double_support_impact(mt, to_absolute(st.q()), to_absolute(st.dq()), o.mu,
                                                         o.double_support_pull_tol_Ns);
      if (di.valid()) return enter_double_support(mt, di, te);
      cur.touchdown_problem = di.problem();  // the rear foot cannot stay down: it lifts at the impact

    }
    const ImpactTransition tr = impact_and_relabel(mt, st.q(), st.dq(), o.mu);
    const Vec5 th = to_absolute(st.q());
    const Vec2 pfoot = mt.position(Point::SwingFoot, th);
    const double L0 = angular_momentum_about(mt, th, to_absolute(st.dq()), Vec2::Zero(), pfoot);
    const double L1 = angular_momentum_about(mt, th, tr.impact.dtheta_plus, tr.impact.base_velocity_plus, pfoot);
    cur.index = step;
    cur.t_start_s = t_step;
    cur.duration_s = st.step_time();
    cur.length_m = pfoot[0];
    cur.speed_mps = cur.length_m / cur.duration_s;
    cur.impulse = tr.impact.impulse;
    cur.ke_before_J = tr.impact.ke_before_J;
    cur.ke_after_J = tr.impact.ke_after_J;
    cur.impact_valid = tr.impact.valid();
    if (!cur.impact_valid) cur.impact_problem = tr.impact.problem();
    cur.q_plus = tr.q_plus;
    cur.dq_plus = tr.dq_plus;
    cur.x_stance_world_m = xs;
    cur.momentum_error = std::abs(L1 - L0);
    cur.tracking = step_metrics.result();
    res.steps.push_back(cur);
    if (!cur.impact_valid && o.stop_on_invalid_impact) {
      // The reason first: new_step() clears the step in progress, its impact_problem included.
      const std::string reason = fmt::format("impact at t = {:.6f} s (step {}): {}", te, step, cur.impact_problem);
      new_step();  // the step is complete (in res.steps): nothing is in progress
      return finish(WalkStatus::InvalidImpact, reason, &tr.q_plus, &tr.dq_plus);
    }
    if (o.reset_integral_at_impact) s.controller->reset_at_impact(st.controller_state_mut());
    xs += pfoot[0];
    ++step;
    t_step = te;
    new_step();
    if (st.restart({tr.q_plus, tr.dq_plus}, te, why) != RunStatus::Completed)
      return finish(WalkStatus::NonFinite, why, &tr.q_plus, &tr.dq_plus);
    ref.start_step(tr.q_plus, tr.dq_plus);
  }

  // ---- Double support (walk/double_support.hpp) ----
  //
  // The phase runs in the walk's loop with the walk's integrator (rk4_step of
  // sim/integrator.hpp) on another right-hand side: the same controller on the
  // phase's reference, its command turned into torques by double_support_torque(),
  // and the true robot with both feet pinned (model/double_support.hpp). The
  // controller's adaptive state is integrated with it, as in single support.
  struct DsEval {
    GaitSample ref;
    ControlOutput control;
    Vec5 tau_q = Vec5::Zero(), ddq = Vec5::Zero();
    DoubleSupportDynamics truth;
  };

  // The closed loop at t_ds into the phase (plant time t_td + t_ds), writing dx.
  void ds_evaluate(double t_ds, const Vec5& q, const Vec5& dq, std::span<const double> x, std::span<double> dx,
                   DsEval& e) {
    dsref.at(t_ds, e.ref);
    const RelativeDynamics nom = relative_dynamics(*s.nominal, q, dq);
    const ControlContext ctx{t_ds, &q, &dq, &e.ref, &nom};
    s.controller->compute(ctx, x, e.control, dx);
    e.tau_q = double_support_torque(*s.nominal, q, dq, nom, e.control.U).tau_q;
    const double t = ds_t0 + t_ds;
    const Vec5 tau_theta = torque_to_absolute(e.tau_q - s.plant->disturbance(t));
    if (s.plant->law().time_varying()) {
      const Model mt = s.plant->model_at(t);
      e.truth = double_support_dynamics(mt, to_absolute(q), to_absolute(dq), tau_theta);
    } else {
      e.truth = double_support_dynamics(true0, to_absolute(q), to_absolute(dq), tau_theta);
    }
    e.ddq = to_relative(e.truth.ddtheta);
  }

  // One RK4 step of size h from the phase's state (its stage 1 in ds_e, ds_k1) into ds_q1, ds_dq1, ds_x1.
  void ds_step(double t_ds, double h) {
    struct Rhs {
      Impl& w;
      double t_mid, t_end;
      void position(int, const Vec5&) {}
      Vec5 stage(int k, const Vec5& q, const Vec5& v, std::span<const double> x, std::span<double> f) {
        w.ds_evaluate(k == 4 ? t_end : t_mid, q, v, x, f, w.ds_e2);
        return w.ds_e2.ddq;
      }
    } rhs{*this, t_ds + 0.5 * h, t_ds + h};
    rk4_step(rhs, h, ds_q, ds_dq, ds_e.ddq, ds_x, ds_k1, ds_work, ds_q1, ds_dq1, ds_x1);
  }

  static void foot_sample(StepStats::Foot& f, const Vec2& force) {
    f.min_normal_force_N = std::min(f.min_normal_force_N, force[1]);
    if (force[1] > 0.0) f.max_friction_ratio = std::max(f.max_friction_ratio, friction_ratio(force));
  }

  // A double-support sample: both feet's contact (the rear foot is the stance
  // foot of the step's contact verdict, the front foot is checked by the same rule), and the record.
  void ds_sample(double t_ds, double weight) {
    const double t = ds_t0 + t_ds;
    const Vec5 th = to_absolute(ds_q);
    const double tau = (s.nominal->position(Point::Hip, th)[0] + 0.5 * s.phase->params().step_length_m) /
                       s.phase->params().step_length_m;
    const Vec2 rear = ds_e.truth.rear_force, front = ds_e.truth.front_force;
    contact_sample(rear, t, tau, weight);
    foot_sample(cur.ds_rear, rear);
    foot_sample(cur.ds_front, front);
    const ContactCheck c = check_contact(front, o.mu);
    if (c.normal_violated) cur.time_normal_violated_s += weight;
    if (c.friction_violated) cur.time_friction_violated_s += weight;
    if (c.violated() && cur.contact_valid) {
      cur.contact_valid = false;
      cur.first_violation = ContactViolation{step, t, tau, c.normal_violated ? front[1] : friction_ratio(front),
                                             c.normal_violated ? "front_normal_force" : "front_friction_ratio"};
    }
    const Vec4 y = ds_q.tail<4>() - ds_e.ref.q.tail<4>();
    cur.max_abs_y = std::max(cur.max_abs_y, y.cwiseAbs().maxCoeff());
    if (o.record && n % o.record_every == 0) {
      WalkRow r;
      r.t = t;
      r.step = step;
      r.tau = tau;
      r.q = ds_q;
      r.dq = ds_dq;
      r.u = ds_e.tau_q.tail<4>();
      r.y = y;
      r.grf = rear;
      r.front_grf = front;
      r.double_support = true;
      place(r);
      res.rows.push_back(r);
    }
    ++n;
  }

  // The touchdown kept the rear foot down: the step's impact statistics, then the phase.
  void enter_double_support(const Model& mt, const DoubleSupportImpact& di, double te) {
    const Vec5 th = to_absolute(st.q());
    const Vec2 pf = mt.position(Point::SwingFoot, th);
    // Angular momentum about the rear foot changes by the front impulse's moment
    // (the rear impulse acts there), from link COMs and inertias: independent of the KKT.
    const double dL = angular_momentum_about(mt, th, di.dtheta_plus, Vec2::Zero(), Vec2::Zero()) -
                      angular_momentum_about(mt, th, to_absolute(st.dq()), Vec2::Zero(), Vec2::Zero());
    cur.momentum_error = std::abs(dL - (pf[0] * di.front_impulse[1] - pf[1] * di.front_impulse[0]));
    cur.impulse = di.front_impulse;
    cur.rear_impulse = di.rear_impulse;
    cur.ke_before_J = di.ke_before_J;
    cur.ke_after_J = di.ke_after_J;
    cur.impact_valid = true;
    cur.double_support = true;
    cur.x_stance_world_m = xs;
    cur.ds_rear.min_normal_force_N = cur.ds_front.min_normal_force_N = 1e300;
    ds_q = st.q();
    ds_dq = to_relative(di.dtheta_plus);
    std::copy(st.controller_state().begin(), st.controller_state().end(), ds_x.begin());
    if (o.reset_integral_at_impact) s.controller->reset_at_impact(ds_x);
    ds_t0 = te;
    if (!dsref.start(*s.nominal, s.phase->params(), ds_q, ds_dq, why))
      return finish(WalkStatus::Fell, fmt::format("double support at t = {:.6f} s (step {}): {}", te, step, why),
                    &ds_q, &ds_dq);
    run_double_support();
  }

  // From the touchdown to the lift-off: at the reference's end (scheduled) or
  // when the rear foot's normal force reaches zero (located by Illinois on the
  // step size, like the touchdown), whichever comes first.
  void run_double_support() {
    const double h = o.dt_s, T = dsref.duration_s();
    double t = 0.0;
    bool force_zero = false;
    for (;;) {
      ds_evaluate(t, ds_q, ds_dq, ds_x, ds_k1, ds_e);
      if (!ds_e.ddq.allFinite() || !ds_q.allFinite() || !ds_dq.allFinite())
        return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", ds_t0 + t), &ds_q, &ds_dq);
      const bool end = force_zero || t >= T - 1e-12 || ds_e.truth.rear_force[1] <= 0.0;
      const double hs = std::min(h, T - t);
      ds_sample(t, end ? 0.0 : hs);
      if (o.stop_on_contact_violation && !cur.contact_valid)
        return finish(WalkStatus::ContactLost, contact_lost_reason(cur.first_violation, o.mu), &ds_q, &ds_dq);
      const double hip_y = point(Point::Hip, ds_q)[1];
      if (hip_y < o.min_hip_height_m)
        return finish(WalkStatus::Fell,
                      fmt::format("hip height {:.4f} m below {} m at t = {:.6f} s (step {}, double support)", hip_y,
                                  o.min_hip_height_m, ds_t0 + t, step),
                      &ds_q, &ds_dq);
      if (ds_t0 + t >= o.max_time_s - 1e-12)
        return finish(WalkStatus::TimeLimit, fmt::format("walk.max_time_s = {} s reached after {} of {} steps",
                                                         o.max_time_s, step, o.max_steps),
                      &ds_q, &ds_dq);
      if (end) {
        cur.liftoff_cause = t >= T - 1e-12 ? "scheduled" : "rear_force_zero";
        return lift_off(t);
      }
      ds_step(t, hs);
      ds_evaluate(t + hs, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
      double taken = hs;
      if (ds_e2.truth.rear_force[1] < 0.0) {
        // Illinois on sigma -> F_y,rear(RK4 step of size sigma): the last bracket end with F_y >= 0.
        const double a = illinois(0.0, ds_e.truth.rear_force[1], hs, ds_e2.truth.rear_force[1], o.event_tol_s,
                                  [&](double c) {
                                    ds_step(t, c);
                                    ds_evaluate(t + c, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
                                    return ds_e2.truth.rear_force[1];
                                  }).a;
        taken = a;
        force_zero = true;
        if (a > 0.0) ds_step(t, a);
      }
      if (taken > 0.0) {
        ds_q = ds_q1;
        ds_dq = ds_dq1;
        ds_x.swap(ds_x1);
        t += taken;
      }
    }
  }

  // The rear foot lifts: the step ends, the legs are relabelled (no impact: the
  // state is continuous) and single support starts on the front foot. Valid when
  // the rear foot did not pull (F_y >= 0) and, under the single-support loop that
  // takes over, it accelerates up (it is at rest: a downward acceleration would
  // put it into the ground, the complementarity of the contact).
  void lift_off(double t_ds) {
    const double tl = ds_t0 + t_ds;
    cur.ds_duration_s = t_ds;
    cur.liftoff_rear_force_N = ds_e.truth.rear_force[1];
    const Vec2 pf = point(Point::SwingFoot, ds_q);
    const Vec5 qp = relabel_relative(ds_q), dqp = relabel_relative(ds_dq);
    std::copy(ds_x.begin(), ds_x.end(), st.controller_state_mut().begin());
    if (o.reset_integral_at_impact) s.controller->reset_at_impact(st.controller_state_mut());
    cur.index = step;
    cur.t_start_s = t_step;
    cur.duration_s = tl - t_step;
    cur.length_m = pf[0];
    cur.speed_mps = cur.length_m / cur.duration_s;
    cur.q_plus = qp;
    cur.dq_plus = dqp;
    cur.tracking = step_metrics.result();
    res.steps.push_back(cur);
    xs += pf[0];
    ++step;
    t_step = tl;
    new_step();
    if (st.restart({qp, dqp}, tl, why) != RunStatus::Completed) return finish(WalkStatus::NonFinite, why, &qp, &dqp);
    ref.start_step(qp, dqp);
    st.evaluate();
    const Vec5 th = to_absolute(qp), dth = to_absolute(dqp), ddth = to_absolute(st.evaluation().ddq);
    StepStats& done = res.steps.back();
    done.liftoff_foot_accel_mps2 =
        (true0.jacobian(Point::SwingFoot, th) * ddth + true0.jacobian_dot_times_velocity(Point::SwingFoot, th, dth))[1];
    done.liftoff_valid = done.liftoff_rear_force_N >= 0.0 && done.liftoff_foot_accel_mps2 >= 0.0;
    if (!done.liftoff_valid && o.stop_on_invalid_impact)
      return finish(WalkStatus::InvalidImpact,
                    fmt::format("lift-off at t = {:.6f} s (step {}): rear F_y = {:.4g} N, lifting foot's acceleration "
                                "{:.4g} m/s^2 (must be >= 0: it would go into the ground)",
                                tl, done.index, done.liftoff_rear_force_N, done.liftoff_foot_accel_mps2));
  }

  // One sample of the walk (the accepted state: checks, statistics, record)
  // and the step from it, up to and including an impact. False at the end.
  bool sample_and_step(bool& impacted) {
    const double h = o.dt_s;
    const double t = st.time();
    if (initial_bad)
      return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", t)), false;
    st.evaluate();
    const StepEvaluation& ev = st.evaluation();
    const Vec5& q = st.q();
    if (!ev.ddq.allFinite()) return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", t)), false;
    const double tau = ref.last().tau;
    const Vec2 hip = point(Point::Hip, q);
    const Vec2 foot = point(Point::SwingFoot, q);
    contact_and_metrics_sample(t, tau, h);
    const Vec4 y = q.tail<4>() - ev.ref->q.tail<4>();
    const double ymax = y.cwiseAbs().maxCoeff();
    cur.max_abs_y = std::max(cur.max_abs_y, ymax);
    if (tau > 0.25) cur.max_abs_y_late = std::max(cur.max_abs_y_late, ymax);
    if (o.record && n % o.record_every == 0) res.rows.push_back(row(ev, y));
    ++n;
    // Before the other checks: with the option, a completed walk is one whose contact held throughout.
    if (o.stop_on_contact_violation && !cur.contact_valid)
      return finish(WalkStatus::ContactLost, contact_lost_reason(cur.first_violation, o.mu)), false;
    if (hip[1] < o.min_hip_height_m)
      return finish(WalkStatus::Fell, fmt::format("hip height {:.4f} m below {} m at t = {:.6f} s (step {})", hip[1],
                                                  o.min_hip_height_m, t, step)),
             false;
    if (q[1] < o.knee_min_rad || q[4] < o.knee_min_rad)
      return finish(WalkStatus::Fell, fmt::format("knee hyperextended: q1 = {:.4f}, q4 = {:.4f} rad (< {}) at t = "
                                                  "{:.6f} s (step {})",
                                                  q[1], q[4], o.knee_min_rad, t, step)),
             false;
    if (hip[0] <= 0.0) {
      cur.min_foot_before_mid_m = std::min(cur.min_foot_before_mid_m, foot[1]);
      if (foot[1] < -o.scuff_report_m && !cur.scuffed) {
        cur.scuffed = true;
        ++res.scuff_count;
      }
      if (foot[1] < -o.scuff_fall_m)
        return finish(WalkStatus::Fell, fmt::format("swing foot {:.4f} m below ground before mid-step at t = {:.6f} s "
                                                    "(step {}): tripped",
                                                    foot[1], t, step)),
               false;
    }
    if (step >= o.max_steps) return finish(WalkStatus::Completed, ""), false;
    if (t >= o.max_time_s - 1e-12)
      return finish(WalkStatus::TimeLimit, fmt::format("walk.max_time_s = {} s reached after {} of {} steps",
                                                       o.max_time_s, step, o.max_steps)),
             false;
    if (st.step_time() > o.max_step_time_s)
      return finish(WalkStatus::Stalled, fmt::format("step {} lasted more than {} s without touchdown (tau = {:.3f})",
                                                     step, o.max_step_time_s, tau)),
             false;

    // --- integrate, then look for touchdown inside the step ---
    st.integrate(h);
    const double g0 = foot[1];
    const double b = touchdown_bracket(g0);
    const double sig = b < 0.0 ? -1.0 : locate_touchdown(b, g0);
    if (sig < 0.0) {
      if (b >= 0.0) st.integrate(h);  // the search replaced the full step's trial
      if (st.accept(why) != RunStatus::Completed) return finish(WalkStatus::NonFinite, why), false;
      return true;
    }
    if (sig > 0.0) {
      st.integrate(sig);
      if (st.accept(why) != RunStatus::Completed) return finish(WalkStatus::NonFinite, why), false;
    }
    st.evaluate();  // at the touchdown (again at the same state when sig = 0: the reference's stage 1)
    // The touchdown instant: its sample, then the impact.
    const double te = st.time();
    const StepEvaluation& eve = st.evaluation();
    const Vec4 ye = st.q().tail<4>() - eve.ref->q.tail<4>();
    if (o.record) res.rows.push_back(row(eve, ye));
    contact_and_metrics_sample(te, ref.last().tau, 0.0);
    // Lost at the touchdown instant: the run ends there, before the impact (the step stays unfinished).
    if (o.stop_on_contact_violation && !cur.contact_valid)
      return finish(WalkStatus::ContactLost, contact_lost_reason(cur.first_violation, o.mu)), false;
    impact();
    impacted = true;
    return !ended;
  }

  WalkSetup s;
  WalkOptions o;
  WalkReference ref;
  ClosedLoopStepper st;
  const Model& true0;
  WalkResult res;
  StepStats cur;
  MetricsAccumulator step_metrics, walk_metrics{metric_limits()};
  std::string why;
  double t_step = 0.0, xs = 0.0;  // plant time at the step's start; stance foot's world x
  int step = 0;
  long n = 0;  // samples so far (record_every)
  // Double support: the gait's fraction (0: none), the phase's reference, state and scratch.
  double ds_fraction = s.reference == ReferenceKind::Phase ? s.phase->params().double_support_fraction : 0.0;
  DoubleSupportReference dsref;
  double ds_t0 = 0.0;  // plant time of the touchdown
  Vec5 ds_q = Vec5::Zero(), ds_dq = Vec5::Zero(), ds_q1 = Vec5::Zero(), ds_dq1 = Vec5::Zero();
  std::vector<double> ds_x, ds_x1, ds_k1, ds_k2;
  Rk4Work ds_work;
  DsEval ds_e, ds_e2;
  bool ended = false, initial_bad = false;
};

Walker::Walker(const WalkSetup& setup, const Vec5& q0, const Vec5& dq0, const WalkOptions& opt)
    : impl_(std::make_unique<Impl>(setup, q0, dq0, opt)) {}
Walker::~Walker() = default;

bool Walker::next_step() {
  Impl& w = *impl_;
  bool impacted = false;
  while (!w.ended && !impacted) {
    if (w.o.stop && w.o.stop->load(std::memory_order_relaxed)) throw StopRequested();
    w.sample_and_step(impacted);
  }
  return !w.ended;
}

bool Walker::done() const { return impl_->ended; }
const WalkResult& Walker::result() const { return impl_->res; }
WalkResult Walker::take() { return std::move(impl_->res); }
void Walker::reserve_rows(std::size_t n) { impl_->res.rows.reserve(n); }

void initial_state_for_walk(const WalkSetup& setup, double rate, Vec5& q, Vec5& dq) {
  if (setup.reference == ReferenceKind::Phase) {
    const PhaseSample g = setup.phase->at(0.0);
    q = g.q;
    dq = g.dq_dtau * rate;
  } else {
    const GaitSample g = setup.clock->at(0.0);
    q = g.q;
    dq = g.dq;
  }
}

WalkResult simulate_walk(const WalkSetup& setup, const Vec5& q0, const Vec5& dq0, const WalkOptions& opt) {
  Walker w(setup, q0, dq0, opt);
  while (w.next_step()) {
  }
  return w.take();
}

}  // namespace biped
