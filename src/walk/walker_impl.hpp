#pragma once
// The walker's state and its single-support loop (walk.cpp) and two-foot phase
// (two_foot_phase.cpp: the touchdown's contact cases, double support, the
// micro-flights and the lift-off), shared by the two files; not installed.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <optional>
#include <stdexcept>

#include "biped/model/double_support.hpp"
#include "biped/model/contact_lcp.hpp"
#include "biped/sim/contact.hpp"
#include "biped/sim/stepper.hpp"
#include "biped/walk/double_support.hpp"
#include "biped/walk/walk.hpp"

namespace biped {
namespace walker_detail {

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
std::string contact_lost_reason(const ContactViolation& v, double mu);

// The reference of a walking step as the stepper asks for it at every RK4
// stage: the phase (or clock) reference at the stage's state and the step's
// time, with the step's post-impact blend.
class WalkReference final : public ReferenceSource {
 public:
  WalkReference(const WalkSetup& s, double blend_width) : s_(s), width_(blend_width) {}

  // Starts (or, with width 0, clears) the post-impact blend from the state the step starts at.
  void start_step(const Vec5& q, const Vec5& dq, double t_step = 0.0) {
    blend_ = PostImpactBlend{};
    if (width_ > 0.0) blend_ = PostImpactBlend::start(gait_reference(t_step, q, dq), q, dq, width_);
  }
  // Sampled mode: the step starts at the next at(), from the state the controller reads there.
  void start_step_at_next_sample() { pending_start_ = true; }

  void at(double t_step, const Vec5& q, const Vec5& dq, GaitSample& out) override {
    if (pending_start_) {
      pending_start_ = false;
      start_step(q, dq, t_step);
    }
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
    } else if (s_.reference == ReferenceKind::Bezier) {
      r = bezier_reference(*s_.bezier, q, dq);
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
  bool pending_start_ = false;
};

// The closed loop's options for walking: its step, friction and integrator;
// the falls are walking's own (hip height, knees, scuffing), so the stepper's
// joint-range and hip checks are open and only its finiteness check remains.
// Exact contact in double support (two_foot_phase.cpp, contact_modes.cpp).
// A micro-flight or slide predicted (from its start's speed and acceleration) to
// last less than this ends at once: a flight's apex, v^2 / 2|a|, is then below
// 1e-16 m at the robot's accelerations, under the rounding of a foot's position.
inline constexpr double kInstant_s = 1e-9;
// A foot slower than this along the ground may stick: the speed left after the
// event that finds a slide's stop (walk.event_tol_s times the foot's acceleration).
inline constexpr double kRestTol_mps = 1e-8;

inline bool is_slide(FootMode m) { return m == FootMode::SlideForward || m == FootMode::SlideBack; }
inline int slide_dir(FootMode m) { return m == FootMode::SlideForward ? 1 : m == FootMode::SlideBack ? -1 : 0; }
inline const char* foot_name(int k) { return k == 0 ? "rear" : "front"; }

SimOptions stepper_options(const WalkOptions& o);

void check_setup(const WalkSetup& setup, const WalkOptions& opt);

}  // namespace walker_detail

using namespace walker_detail;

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
      nc = static_cast<std::size_t>(s.controller->state_size());
      for (auto* v : {&ds_x, &ds_x1, &ds_k1, &ds_k2}) v->assign(nc + 4, 0.0);
      ds_work.resize(nc + 4);
    }
    new_step();
    st.push_schedule().start_step(0, 0.0);
    first_swing_y = point(Point::SwingFoot, q0)[1];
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
    Sample sm = st.sample();
    sm.grf = grf();
    contact_sample(sm.grf, t, tau, weight);
    step_metrics.add(sm);
    walk_metrics.add(sm);
  }

  Vec2 point(Point p, const Vec5& q) const { return true0.position(p, to_absolute(q)); }
  // The ground (sim/environment.hpp) under the swing foot at x from the stance
  // foot, on foothold j (step + 1 ahead; behind, step - 1 or step); 0 on flat ground.
  double ground_y(double x, int foothold) const {
    return ground ? ground_world_y(o.environment, foothold, xs + x) - ys : 0.0;
  }
  // The swing foot's height above the landing foothold, and its rate.
  double foot_height(const Vec5& q) const {
    const Vec2 f = point(Point::SwingFoot, q);
    return ground ? f[1] - ground_y(f[0], step + 1) : f[1];
  }
  double foot_vy(const Vec5& q, const Vec5& dq) const {
    const Vec2 v = true0.jacobian(Point::SwingFoot, to_absolute(q)) * to_absolute(dq);
    return ground ? v[1] - v[0] * tan_slope : v[1];
  }
  // The stance foot's ground reaction, in the ground's frame (tangent, normal) on a slope.
  Vec2 grf() const {
    const Vec2 f = st.ground_reaction();
    return slope ? to_ground_frame(o.environment.slope_rad, f) : f;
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
    r.grf = grf();
    place(r);
    return r;
  }

  // The world positions of a row's points (its q; the stance foot at xs, or at `off`).
  void place(WalkRow& r) const { place(r, Vec2(xs, ys)); }
  void place(WalkRow& r, const Vec2& off) const {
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
  double touchdown_bracket(double g0, double h) const {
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
    return illinois(0.0, g0, b, fb, o.event_tol_s,
                    [&](double c) {
                      st.integrate(c);
                      return foot_height(st.trial_q());
                    })
        .b;
  }

  // The impact of the TRUE robot at the current (touchdown) state, the step's
  // statistics, and the restart of the stepper in the new step.
  void impact() {
    const double te = st.time();
    const Model mt = s.plant->law().time_varying() ? s.plant->model_at(te) : true0;
    if (ds_fraction > 0.0 && two_foot_touchdown_phase(mt, te)) return;
    ImpactTransition tr = impact_and_relabel(mt, st.q(), st.dq(), o.mu);
    const Vec5 th = to_absolute(st.q());
    const Vec2 pfoot = mt.position(Point::SwingFoot, th);
    const double L0 = angular_momentum_about(mt, th, to_absolute(st.dq()), Vec2::Zero(), pfoot);
    const double L1 = angular_momentum_about(mt, th, tr.impact.dtheta_plus, tr.impact.base_velocity_plus, pfoot);
    cur.index = step;
    cur.t_start_s = t_step;
    cur.duration_s = st.step_time();
    cur.length_m = pfoot[0];
    cur.speed_mps = cur.length_m / cur.duration_s;
    if (slope) grade_on_slope(tr.impact, o.environment.slope_rad);  // after L1: it needs the world-frame velocities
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
    // Sampled, the controller learns of the touchdown from its (delayed) sensors: switch_to_step() does this then.
    if (!sampled && o.reset_integral_at_impact) s.controller->reset_at_impact(st.controller_state_mut());
    if (sampled && lag >= 0) {  // a touchdown before the controller saw the last one: its sensors catch up
      st.relabel_controller();
      lag = -1;
    }
    x_left = xs;
    xs += pfoot[0];
    if (ground) ys = ground_world_y(o.environment, step + 1, xs);  // the foothold it landed on
    ++step;
    t_step = te;
    st.push_schedule().start_step(step, te);
    new_step();
    const RunStatus rs = sampled ? st.continue_after_impact({tr.q_plus, tr.dq_plus}, te, relabel_matrix_relative(), why)
                                 : st.restart({tr.q_plus, tr.dq_plus}, te, why);
    if (rs != RunStatus::Completed) return finish(WalkStatus::NonFinite, why, &tr.q_plus, &tr.dq_plus);
    if (sampled) {
      lag = static_cast<long>(st.sensor_delay_samples());  // `held`: the rest of the sample, set at the touchdown
    } else {
      ref.start_step(tr.q_plus, tr.dq_plus);
    }
  }

  // Sampled mode: the controller's own touchdown, at the first sample whose
  // (delayed) measurement is after the impact: its labels, its integral and its
  // step's reference (the blend from the state it reads) switch to the new step.
  void switch_to_step() {
    st.relabel_controller();
    if (o.reset_integral_at_impact) s.controller->reset_at_impact(st.controller_state_mut());
    ref.start_step_at_next_sample();
    lag = -1;
  }

  // ---- The touchdown, double support, micro-flights and slides, lift-off (two_foot_phase.cpp) ----
  //
  // The phase from a touchdown with gait.double_support_fraction > 0 to the rear
  // foot's lift-off runs in the walk's loop with the walk's integrator (rk4_step
  // of sim/integrator.hpp) on another right-hand side: the same controller on the
  // phase's reference, its command turned into torques by double_support_torque(),
  // and the true robot free (model/contact_lcp.hpp): the angles in rear labels and
  // the rear foot's position and velocity (from where it stood at the touchdown),
  // each foot sticking, sliding or in the air. With both feet stuck the robot is
  // the closed chain of model/double_support.hpp. The controller's adaptive state
  // is integrated with it, as in single support.
  struct FootState {
    Vec2 p = Vec2::Zero(), v = Vec2::Zero(), a = Vec2::Zero();  // world axes, from the rear foot's touchdown place
    Vec2 force = Vec2::Zero();                                  // N, the ground on the foot
  };
  struct DsEval {
    GaitSample ref;
    ControlOutput control;
    Vec5 tau_q = Vec5::Zero(), ddq = Vec5::Zero();  // rear labels
    FootState foot[2];                              // rear, front
    bool painleve = false;                          // the feet's modes have no regular solution
  };
  bool both_stuck() const { return modes[0] == FootMode::Stick && modes[1] == FootMode::Stick; }
  // The touchdown's contact LCP: false when no mode is consistent (the caller's
  // single-foot impact then decides), else the phase ran to its end (the next step
  // started, or the walk ended).
  bool two_foot_touchdown_phase(const Model& mt, double te);
  Model true_model_at(double t) const;
  Vec5 ds_torque(double t_ds, const Vec5& q, const Vec5& dq, std::span<const double> x, std::span<double> dx,
                 DsEval& e);
  void ds_evaluate(double t_ds, const Vec5& q, const Vec5& dq, std::span<const double> x, std::span<double> dx,
                   DsEval& e);
  Vec5 push_torque(const Model& m, const Vec5& th) const;
  void ds_step(double t_ds, double h);
  static void foot_sample(StepStats::Foot& f, const Vec2& force);
  void ds_sample(double t_ds, double weight);
  void start_phase(const Vec5& q, const Vec5& dq, double te);
  // The feet's modes decided again at phase time t_ds (model/contact_lcp.hpp): after
  // an impact of the feet that may not stay in the air (landing), or at the state as
  // it is (a force or a slide's speed reached zero). False when the walk ended.
  // forced: the landing foot may not stay in the air (a flight resolved at once).
  // event_foot: the foot whose force or slide speed reached its bound (its mode is not tried again).
  bool resolve(double t_ds, int landing, const FootMode (&was)[2], bool forced = false, int event_foot = -1);
  void zeno();  // ends the walk: too many contact changes after one touchdown
  void run_double_support(double t_start);
  void lift_off(double t_ds);

  // One sample of the walk (the accepted state: checks, statistics, record)
  // and the step from it, up to and including an impact. False at the end.
  // Sampled mode: a control sample every dt_s on one clock; after an impact the
  // rest of the sample it fell in runs first, under the held (relabelled) torque.
  bool sample_and_step(bool& impacted) {
    const bool holding = held > 0.0;
    const double h = holding ? held : o.sim.dt_s;
    held = 0.0;
    const double t = st.time();
    if (initial_bad) return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", t)), false;
    if (holding) {
      st.evaluate_held(h);
    } else {
      if (lag == 0) switch_to_step();
      if (lag > 0) --lag;
      st.evaluate();
    }
    const StepEvaluation& ev = st.evaluation();
    const Vec5& q = st.q();
    if (!ev.ddq.allFinite())
      return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", t)), false;
    const double tau = ref.last().tau;
    if (phase_pushes && lag < 0) st.push_schedule().at_phase(step, tau, t + h);  // (a lagging phase is the last step's)
    const Vec2 hip = point(Point::Hip, q);
    const Vec2 foot = point(Point::SwingFoot, q);
    contact_and_metrics_sample(t, tau, h);
    const Vec4 y = st.in_controller_labels(q).tail<4>() - ev.ref->q.tail<4>();  // the controller's error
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
      // The foothold it left up to halfway to the stance foot, the stance foot's from there (their patches meet halfway).
      const int under = xs + foot[0] < 0.5 * (x_left + xs) ? step - 1 : step;
      // (The first swing foot stands where the initial state puts it: its patch is level.)
      const double left = under < 0 ? first_swing_y : ground_y(foot[0], under);
      const double above = ground ? foot[1] - left : foot[1];
      cur.min_foot_before_mid_m = std::min(cur.min_foot_before_mid_m, above);
      if (above < -o.scuff_report_m && !cur.scuffed) {
        cur.scuffed = true;
        ++res.scuff_count;
      }
      if (above < -o.scuff_fall_m)
        return finish(WalkStatus::Fell, fmt::format("swing foot {:.4f} m below ground before mid-step at t = {:.6f} s "
                                                    "(step {}): tripped",
                                                    above, t, step)),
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
    const double g0 = ground ? foot[1] - ground_y(foot[0], step + 1) : foot[1];
    const double b = touchdown_bracket(g0, h);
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
    // At the touchdown (again at the same state when sig = 0: the reference's stage 1); sampled, under the held torque.
    if (sampled) {
      // The rest of the sample, under 1e-12 s: none (the next sample is due).
      held = h - sig > 1e-12 ? h - sig : 0.0;
      st.evaluate_held(held > 0.0 ? held : o.sim.dt_s);
    } else {
      st.evaluate();
    }
    // The touchdown instant: its sample, then the impact.
    const double te = st.time();
    const StepEvaluation& eve = st.evaluation();
    const Vec4 ye = st.in_controller_labels(st.q()).tail<4>() - eve.ref->q.tail<4>();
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
  double ys = 0.0;                // stance foot's world y (the foothold's ground, sim/environment.hpp)
  double x_left = 0.0;            // world x of the foothold the swing foot left
  double first_swing_y = 0.0;     // the first swing foot's height (its foothold, step -1)
  // The environment: the ground differs from y = 0; it is tilted (tan alpha); a push waits for a phase.
  bool ground = o.environment.ground_active(), slope = o.environment.slope_rad != 0.0;
  double tan_slope = std::tan(o.environment.slope_rad);
  bool phase_pushes = std::any_of(o.environment.pushes.begin(), o.environment.pushes.end(),
                                  [](const Push& p) { return p.step >= 0 && p.phase >= 0.0; });
  int step = 0;
  long n = 0;  // samples so far (record_every)
  // Double support: the gait's fraction (0: none), the phase's reference, state and scratch.
  // ds_q, ds_dq in rear labels; ds_x the controller's state, then the rear foot's
  // position and velocity (x, y, vx, vy) from its touchdown place.
  double ds_fraction = s.reference == ReferenceKind::Phase ? s.phase->params().double_support_fraction : 0.0;
  DoubleSupportReference dsref;
  double ds_t0 = 0.0;  // plant time of the touchdown
  std::size_t nc = 0;  // the controller's states in ds_x
  FootMode modes[2] = {FootMode::Stick, FootMode::Stick};
  double mode_t0[2] = {};       // phase time at which each foot's mode began
  double mode_ref[2] = {};      // a foot in the air: its height at the take-off; sliding: its x at the slide's start
  double mode_dt[2] = {};       // the step bound of a foot in the air or sliding (an eighth of its predicted duration)
  bool from_rest[2] = {};       // a slide that began at rest (slip): its speed starts at zero
  double front_ground_y = 0.0;  // the front foot's ground height, from the rear foot's touchdown place
  int transitions = 0;          // contact changes since the touchdown
  Vec2 ds_push = Vec2::Zero();  // the pushes' force on the true torso, held over the phase's current step
  Vec5 ds_q = Vec5::Zero(), ds_dq = Vec5::Zero(), ds_q1 = Vec5::Zero(), ds_dq1 = Vec5::Zero();
  std::vector<double> ds_x, ds_x1, ds_k1, ds_k2;
  Rk4Work ds_work;
  DsEval ds_e, ds_e2;
  bool ended = false, initial_bad = false;
  // Sampled mode (walk.mode): the rest of the sample after an impact, held (0: a sample is due).
  bool sampled = o.sim.mode == SimMode::Sampled;
  double held = 0.0;
  long lag = -1;  // samples until the controller sees the last touchdown (-1: it has)
};

}  // namespace biped
