#include "walker_impl.hpp"

namespace biped {

const char* to_string(ReferenceKind k) {
  return k == ReferenceKind::Phase ? "phase" : k == ReferenceKind::Clock ? "clock" : "bezier";
}

const char* to_string(WalkStatus s) {
  switch (s) {
    case WalkStatus::Completed: return "completed";
    case WalkStatus::Fell: return "fell";
    case WalkStatus::InvalidImpact: return "invalid_impact";
    case WalkStatus::Stalled: return "stalled";
    case WalkStatus::NonFinite: return "non_finite";
    case WalkStatus::ContactLost: return "contact_lost";
    case WalkStatus::TimeLimit: return "time_limit";
    case WalkStatus::Zeno: return "zeno";
  }
  return "?";
}

std::vector<std::string> WalkOptions::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto pos = [&](const char* n, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) out.push_back(fmt::format("{}{}: must be > 0, got {}", prefix, n, v));
  };
  pos("dt_s", sim.dt_s);
  pos("max_time_s", max_time_s);
  pos("mu", mu);
  pos("max_step_time_s", max_step_time_s);
  pos("event_tol_s", event_tol_s);
  if (max_steps < 1) out.push_back(fmt::format("{}steps: must be >= 1, got {}", prefix, max_steps));
  // The walker's touchdown search takes partial fixed steps: the adaptive integrator is single support's for now.
  if (sim.integrator != Integrator::Rk4)
    out.push_back(fmt::format("{}integrator: walking integrates with rk4 (cvode_bdf is for single support), got {}",
                              prefix, to_string(sim.integrator)));
  if (sim.substeps < 1) out.push_back(fmt::format("{}substeps: must be >= 1, got {}", prefix, sim.substeps));
  if (sim.mode != SimMode::Sampled && sim.substeps != 1)
    out.push_back(fmt::format("{}substeps: needs mode sampled (continuous mode has one RK4 step per dt_s), got {}",
                              prefix, sim.substeps));
  if (record_every < 1) out.push_back(fmt::format("{}record_every: must be >= 1, got {}", prefix, record_every));
  if (!std::isfinite(min_hip_height_m)) out.push_back(fmt::format("{}min_hip_height_m: must be finite", prefix));
  if (!(scuff_report_m >= 0.0))
    out.push_back(fmt::format("{}scuff_report_m: must be >= 0, got {}", prefix, scuff_report_m));
  if (!(scuff_fall_m >= scuff_report_m))
    out.push_back(fmt::format("{}scuff_fall_m: must be >= scuff_report_m, got {}", prefix, scuff_fall_m));
  if (!std::isfinite(double_support_pull_tol_Ns) || double_support_pull_tol_Ns < 0.0)
    out.push_back(
        fmt::format("{}double_support_pull_tol_Ns: must be >= 0, got {}", prefix, double_support_pull_tol_Ns));
  if (max_contact_changes < 1)
    out.push_back(fmt::format("{}max_contact_changes: must be >= 1, got {}", prefix, max_contact_changes));
  for (int l = 0; l < 4; ++l)
    if (!(sim.torque_limit[l] > 0.0))
      out.push_back(
          fmt::format("{}torque_limit[{}]: must be > 0 (use .inf for none), got {}", prefix, l, sim.torque_limit[l]));
  if (!std::isfinite(post_impact_blend_tau) || post_impact_blend_tau < 0.0 || post_impact_blend_tau > 1.0)
    out.push_back(
        fmt::format("{}post_impact_blend_tau: must be in [0, 1] (0 = off), got {}", prefix, post_impact_blend_tau));
  // The scenario's environment, sensing and actuation sections, not walk.
  const auto env = environment_problems(environment, true);
  out.insert(out.end(), env.begin(), env.end());
  const auto sa = sensing_problems(sim.sensing, sim.actuation, sim.dt_s, sim.mode == SimMode::Sampled,
                                   sim.integrator == Integrator::Rk4, "walk");
  out.insert(out.end(), sa.begin(), sa.end());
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

OutputReference bezier_reference(const BezierGait& gait, const Vec5& q, const Vec5& dq) {
  const BezierPhase ph = gait.phase_of(q, dq);
  const BezierSample b = gait.at(std::clamp(ph.s, -0.2, 1.2));
  OutputReference r;
  r.tau = ph.s;
  r.dtau = ph.ds;
  r.grad_q = ph.grad_q;
  r.hd = b.h;
  r.hd1 = b.h1;
  r.hd2 = b.h2;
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
    if (!s.impulses_push) d.impulses_push = false;
    d.micro_flights += s.micro_flights;
    d.micro_flight_s += s.micro_flight_s;
    d.micro_flight_max_height_m = std::max(d.micro_flight_max_height_m, s.micro_flight_max_height_m);
    d.micro_slides += s.micro_slides;
    d.micro_slide_s += s.micro_slide_s;
    d.micro_slide_dist_m += s.micro_slide_dist_m;
  };
  for (const auto& s : steps) {
    add(s);
    total += s.duration_s;
    if (s.double_support) d.time_s += s.ds_duration_s;
  }
  if (unfinished) add(*unfinished);
  // No sample of a foot on the ground (no step, or a phase that ended in a micro-flight): 0.
  for (auto* f : {&d.rear, &d.front})
    if (f->min_normal_force_N >= 1e300) f->min_normal_force_N = 0.0;
  d.time_fraction = total > 0.0 ? d.time_s / total : 0.0;
  return d;
}

double WalkResult::mean_speed_mps() const {
  if (steps.empty()) return 0.0;
  double T = 0.0;
  for (const auto& s : steps) T += s.duration_s;
  return T > 0.0 ? distance_m() / T : 0.0;
}

namespace walker_detail {

std::string contact_lost_reason(const ContactViolation& v, double mu) {
  // Double support's front foot reports "front_normal_force" / "front_friction_ratio".
  const bool front = v.which.starts_with("front_");
  const bool normal = v.which == "normal_force" || v.which == "front_normal_force";
  const std::string what = normal ? fmt::format("F_y = {:.1f} N < 0 (the ground would pull)", v.value)
                                  : fmt::format("|F_x|/F_y = {:.3f} > mu = {} (slipping)", v.value, mu);
  return fmt::format("{} contact lost at t = {:.6f} s (step {}, tau = {:.4f}): {}", front ? "front-foot" : "stance",
                     v.t_s, v.step, v.tau, what);
}

SimOptions stepper_options(const WalkOptions& o) {
  SimOptions so = o.sim;  // mode, dt_s, substeps, integrator, torque limits, sensing, actuation, noise seed
  so.duration_s = std::max(o.max_time_s, o.sim.dt_s);  // no reference table: the walk ends by its own rules
  so.limits.lower.setConstant(-std::numeric_limits<double>::infinity());
  so.limits.upper.setConstant(std::numeric_limits<double>::infinity());
  so.min_hip_height_m = -std::numeric_limits<double>::infinity();
  so.contact.mu = o.mu;
  so.stop_on_contact_violation = false;  // the walk's own rule (WalkOptions::stop_on_contact_violation)
  so.record = false;
  so.pushes = o.environment.pushes;
  so.stop = nullptr;  // the walk reads its own stop token once per step
  return so;
}

void check_setup(const WalkSetup& setup, const WalkOptions& opt) {
  if (!setup.nominal || !setup.plant || !setup.controller ||
      (setup.reference == ReferenceKind::Phase   ? !setup.phase
       : setup.reference == ReferenceKind::Clock ? !setup.clock
                                                 : !setup.bezier))
    throw std::invalid_argument("simulate_walk: incomplete setup");
  if (opt.sim.mode == SimMode::Sampled && setup.reference == ReferenceKind::Phase &&
      setup.phase->params().double_support_fraction > 0.0)
    throw std::invalid_argument(
        "invalid walk options: walk.mode: sampled needs gait.double_support_fraction = 0 (double support runs the "
        "controller continuously)");
  const auto pr = opt.problems("walk.");
  if (!pr.empty()) throw std::invalid_argument("invalid walk options: " + pr.front());
}

}  // namespace walker_detail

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
  } else if (setup.reference == ReferenceKind::Bezier) {
    setup.bezier->state_at(0.0, rate, q, dq);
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
