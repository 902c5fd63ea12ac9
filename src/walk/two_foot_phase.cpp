// From a touchdown with gait.double_support_fraction > 0 to the rear foot's
// lift-off (docs/WALKING.md, "Double support" and "Exact contact"): the
// touchdown's contact LCP, the double support, the feet's micro-flights and
// slides with their events, and the lift-off. The modes after an event are
// decided in contact_modes.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "walker_impl.hpp"

namespace biped {

// The controller at the phase's state and its torques on the true robot (absolute angles).
Vec5 Walker::Impl::ds_torque(double t_ds, const Vec5& q, const Vec5& dq, std::span<const double> x,
                             std::span<double> dx, DsEval& e) {
  dsref.at(t_ds, e.ref);
  const RelativeDynamics nom = relative_dynamics(*s.nominal, q, dq);
  const ControlContext ctx{t_ds, &q, &dq, &e.ref, &nom};
  s.controller->compute(ctx, x.first(nc), e.control, dx.first(nc));
  e.tau_q = double_support_torque(*s.nominal, q, dq, nom, e.control.U).tau_q;
  for (int l = 0; l < 4; ++l)
    e.tau_q[l + 1] = std::clamp(e.tau_q[l + 1], -o.sim.torque_limit[l], o.sim.torque_limit[l]);
  return torque_to_absolute(e.tau_q - s.plant->disturbance(ds_t0 + t_ds));
}

// A push (sim/environment.hpp) on the true torso's centre of mass: J^T F on the angles
// (the rear foot the origin), and F itself on the rear foot's rows (model/contact_lcp.hpp).
Vec5 Walker::Impl::push_torque(const Model& m, const Vec5& th) const {
  if (ds_push == Vec2::Zero()) return Vec5::Zero();
  return m.link_com_jacobian(2, th).transpose() * ds_push;
}

Model Walker::Impl::true_model_at(double t) const { return s.plant->model_at(t); }

// The closed loop at t_ds into the phase (plant time ds_t0 + t_ds), writing dx
// (the controller's state rates, then the rear foot's velocity and acceleration).
void Walker::Impl::ds_evaluate(double t_ds, const Vec5& q, const Vec5& dq, std::span<const double> x,
                               std::span<double> dx, DsEval& e) {
  const Vec5 tau_theta = ds_torque(t_ds, q, dq, x, dx, e);
  std::optional<Model> varying;
  if (s.plant->law().time_varying()) varying.emplace(true_model_at(ds_t0 + t_ds));
  const Model& m = varying ? *varying : true0;
  const Vec5 th = to_absolute(q), dth = to_absolute(dq);
  const Vec5 tau = ds_push == Vec2::Zero() ? tau_theta : Vec5(tau_theta + push_torque(m, th));
  e.painleve = false;
  if (both_stuck()) {  // the closed chain, the rear foot at rest where it stands
    const DoubleSupportDynamics d = double_support_dynamics(m, th, dth, tau);
    e.ddq = to_relative(d.ddtheta);
    // The robot's momentum balance carries the push: the rear foot's share is less by it.
    e.foot[0].force = ds_push == Vec2::Zero() ? d.rear_force : Vec2(d.rear_force - ds_push);
    e.foot[1].force = d.front_force;
    for (std::size_t i = nc; i < nc + 4; ++i) dx[i] = 0.0;
    return;
  }
  const Vec2 pb(x[nc], x[nc + 1]), vb(x[nc + 2], x[nc + 3]);
  const ContactSolution c = contact_dynamics(m, FloatingState{th, dth, vb}, tau, modes[0], modes[1], o.mu, ds_push);
  e.painleve = !c.solvable;
  const Vec5 ddth = c.solution.head<5>();
  const Vec2 ab = c.solution.tail<2>();
  e.ddq = to_relative(ddth);
  dx[nc] = vb[0], dx[nc + 1] = vb[1], dx[nc + 2] = ab[0], dx[nc + 3] = ab[1];
  const Mat25 J = m.jacobian(Point::SwingFoot, th);
  e.foot[0] = {pb, vb, ab, c.rear.force};
  e.foot[1] = {pb + m.position(Point::SwingFoot, th), vb + J * dth,
               ab + J * ddth + m.jacobian_dot_times_velocity(Point::SwingFoot, th, dth), c.front.force};
  e.foot[1].p[1] -= front_ground_y;  // heights above each foot's own ground
}

// One RK4 step of size h from the phase's state (its stage 1 in ds_e, ds_k1) into ds_q1, ds_dq1, ds_x1.
void Walker::Impl::ds_step(double t_ds, double h) {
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

void Walker::Impl::foot_sample(StepStats::Foot& f, const Vec2& force) {
  f.min_normal_force_N = std::min(f.min_normal_force_N, force[1]);
  if (force[1] > 0.0) f.max_friction_ratio = std::max(f.max_friction_ratio, friction_ratio(force));
}

// A sample of the phase: the contact of every foot on the ground (the rear foot is
// the stance foot of the step's contact verdict, the front foot is checked by the
// same rule; a foot in the air carries no force and is not sampled), and the record.
void Walker::Impl::ds_sample(double t_ds, double weight) {
  const double t = ds_t0 + t_ds;
  const Vec5 th = to_absolute(ds_q);
  const double tau = (s.nominal->position(Point::Hip, th)[0] + 0.5 * s.phase->params().step_length_m) /
                     s.phase->params().step_length_m;
  // Both feet stuck: the closed chain's forces as they are; otherwise the LCP's,
  // within its sign tolerance (kForceZero_N) of the cone.
  const bool lcp = !both_stuck();
  if (phase_pushes) st.push_schedule().at_phase(step, tau, t + weight);
  const Vec2 rear = lcp ? onto_cone(ds_e.foot[0].force, o.mu) : ds_e.foot[0].force;
  const Vec2 front = lcp ? onto_cone(ds_e.foot[1].force, o.mu) : ds_e.foot[1].force;
  if (modes[0] != FootMode::Air) {
    contact_sample(rear, t, tau, weight);
    foot_sample(cur.ds_rear, rear);
  }
  if (modes[1] != FootMode::Air) {
    foot_sample(cur.ds_front, front);
    const ContactCheck c = check_contact(front, o.mu);
    if (c.normal_violated) cur.time_normal_violated_s += weight;
    if (c.friction_violated) cur.time_friction_violated_s += weight;
    if (c.violated() && cur.contact_valid) {
      cur.contact_valid = false;
      cur.first_violation = ContactViolation{step, t, tau, c.normal_violated ? front[1] : friction_ratio(front),
                                             c.normal_violated ? "front_normal_force" : "front_friction_ratio"};
    }
  }
  const Vec4 y = ds_q.tail<4>() - ds_e.ref.q.tail<4>();
  cur.max_abs_y = std::max(cur.max_abs_y, y.cwiseAbs().maxCoeff());
  for (int k = 0; k < 2; ++k)
    if (modes[k] == FootMode::Air)
      cur.micro_flight_max_height_m = std::max(cur.micro_flight_max_height_m, ds_e.foot[k].p[1]);
  if (!both_stuck()) return;  // a micro-flight's or slide's short steps are checked, not recorded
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

// The touchdown's impact statistics are in `cur`; the phase starts from (q, dq) in
// rear labels, both feet stuck, the rear foot at rest at its place, at plant time te.
void Walker::Impl::start_phase(const Vec5& q, const Vec5& dq, double te) {
  cur.double_support = true;
  cur.x_stance_world_m = xs;
  cur.ds_rear.min_normal_force_N = cur.ds_front.min_normal_force_N = 1e300;
  ds_q = q;
  ds_dq = dq;
  std::copy(st.controller_state().begin(), st.controller_state().end(), ds_x.begin());
  std::fill(ds_x.begin() + static_cast<std::ptrdiff_t>(nc), ds_x.end(), 0.0);
  if (o.reset_integral_at_impact) s.controller->reset_at_impact(std::span<double>(ds_x).first(nc));
  ds_t0 = te;
  modes[0] = modes[1] = FootMode::Stick;
  mode_t0[0] = mode_t0[1] = 0.0;
  front_ground_y = point(Point::SwingFoot, q)[1];
  transitions = 0;
}

bool Walker::Impl::two_foot_touchdown_phase(const Model& mt, double te) {
  const Vec5 th = to_absolute(st.q()), dth = to_absolute(st.dq());
  const Vec2 pf = mt.position(Point::SwingFoot, th);
  // Angular momentum about the rear foot (the front impulse's moment changes it,
  // the rear's acts there), from link COMs and inertias.
  const double L0 = angular_momentum_about(mt, th, dth, Vec2::Zero(), Vec2::Zero());
  auto impact_stats = [&](const Vec2& front, const Vec2& rear, const Vec5& dth_plus, const Vec2& v_rear, double ke0,
                          double ke1) {
    const double L1 = angular_momentum_about(mt, th, dth_plus, v_rear, Vec2::Zero());
    cur.momentum_error = std::abs(L1 - L0 - (pf[0] * front[1] - pf[1] * front[0]));
    cur.impulse = front;
    cur.rear_impulse = rear;
    cur.ke_before_J = ke0;
    cur.ke_after_J = ke1;
    cur.impact_valid = true;
  };
  const auto reference = [&] {
    if (dsref.start(*s.nominal, s.phase->params(), ds_q, ds_dq, why)) return true;
    finish(WalkStatus::Fell, fmt::format("double support at t = {:.6f} s (step {}): {}", te, step, why), &ds_q, &ds_dq);
    return false;
  };
  // walk.double_support_pull_tol_Ns > 0: the named approximation (off by default):
  // a rear impulse up to that size is accepted whatever its direction.
  if (o.double_support_pull_tol_Ns > 0.0) {
    const DoubleSupportImpact di = double_support_impact(mt, th, dth, o.mu, o.double_support_pull_tol_Ns);
    if (di.valid()) {
      impact_stats(di.front_impulse, di.rear_impulse, di.dtheta_plus, Vec2::Zero(), di.ke_before_J, di.ke_after_J);
      start_phase(st.q(), to_relative(di.dtheta_plus), te);
      if (reference()) run_double_support(0.0);
      return true;
    }
  }
  const ContactLcp lcp = contact_impact_lcp(mt, FloatingState{th, dth, Vec2::Zero()}, o.mu, LcpFeet{});
  if (lcp.consistent_modes == 0) {
    cur.touchdown_problem = lcp.problems;  // the single-foot impact decides
    return false;
  }
  const ContactSolution& c = lcp.chosen;
  impact_stats(c.front.force, c.rear.force, c.solution.head<5>(), c.solution.tail<2>(), c.ke_before_J, c.ke_after_J);
  start_phase(st.q(), to_relative(c.solution.head<5>()), te);
  ds_x[nc + 2] = c.solution[5];
  ds_x[nc + 3] = c.solution[6];
  if (!reference()) return true;
  // The modes after the impact: a foot it left moving up is in the air.
  modes[0] = c.rear.mode == FootMode::Air ? FootMode::Air : FootMode::Stick;
  modes[1] = c.front.mode == FootMode::Air ? FootMode::Air : FootMode::Stick;
  const FootMode before[2] = {FootMode::Stick, FootMode::Stick};
  if (!resolve(0.0, -1, before)) return true;
  run_double_support(0.0);
  return true;
}

// From the touchdown (at t_start) to the lift-off: at the reference's end
// (scheduled) or, both feet stuck, when the rear foot's normal force reaches zero
// (located by Illinois on the step size, like the touchdown), whichever comes
// first. With exact contact every foot's events are located the same way (to
// walk.event_tol_s) and resolve() decides the modes after them: a foot in the air
// meets its ground; a stuck foot's normal force or friction margin mu F_y - |F_x|
// reaches zero; a sliding foot's normal force or speed along the ground does.
void Walker::Impl::run_double_support(double t_start) {
  const double h = o.sim.dt_s, T = dsref.duration_s();
  const bool exact = o.double_support_pull_tol_Ns == 0.0, pushes = !o.environment.pushes.empty();
  double t = t_start;
  bool force_zero = false;
  // A guard against a phase that stops advancing (events at the tolerance's spacing):
  // far more steps than its grid and its micro-impacts can need.
  const long max_iterations = 100 * static_cast<long>(std::ceil(T / h)) + 1000000;
  long iterations = 0;
  for (;;) {
    if (++iterations > max_iterations)
      return finish(WalkStatus::Stalled,
                    fmt::format("double support at t = {:.9f} s (step {}): more than {} integration steps (the "
                                "feet's events no longer advance the phase; modes {}, {})",
                                ds_t0 + t, step, max_iterations, to_string(modes[0]), to_string(modes[1])),
                    &ds_q, &ds_dq);
    // The pushes' force over the phase's step from t (its midpoint's pulses, as in single
    // support), held through the events and micro-impacts within it.
    if (pushes) ds_push = st.push_schedule().force_over(ds_t0 + t, std::min(h, std::max(T - t, 0.0)));
    ds_evaluate(t, ds_q, ds_dq, ds_x, ds_k1, ds_e);
    if (!ds_e.ddq.allFinite() || !ds_q.allFinite() || !ds_dq.allFinite() ||
        !std::all_of(ds_x.begin(), ds_x.end(), [](double v) { return std::isfinite(v); }))
      return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", ds_t0 + t), &ds_q, &ds_dq);
    if (ds_e.painleve)
      return finish(WalkStatus::InvalidImpact,
                    fmt::format("contact at t = {:.6f} s (step {}): the feet's modes ({}, {}) have no regular solution",
                                ds_t0 + t, step, to_string(modes[0]), to_string(modes[1])),
                    &ds_q, &ds_dq);
    // A flight or slide that begins here: steps of an eighth of its duration predicted
    // at its start (constant acceleration), so that its end is resolved and bracketed;
    // one predicted shorter than kInstant_s ends at once.
    int instant = -1;
    double instant_s = 0.0;
    for (int k = 0; k < 2; ++k) {
      if (mode_t0[k] != t || modes[k] == FootMode::Stick) continue;
      const FootState& f = ds_e.foot[k];
      const int sd = slide_dir(modes[k]);
      const double v = modes[k] == FootMode::Air ? f.v[1] : sd * f.v[0];
      const double a = modes[k] == FootMode::Air ? f.a[1] : sd * f.a[0];
      const double d = a < 0.0 ? (modes[k] == FootMode::Air ? 2.0 : 1.0) * std::max(v, 0.0) / -a
                               : std::numeric_limits<double>::infinity();
      mode_dt[k] = std::isfinite(d) ? std::max(0.125 * d, kInstant_s) : h;
      if (d < kInstant_s) instant = k, instant_s = d;
    }
    if (instant >= 0) {
      const FootMode was[2] = {modes[0], modes[1]};
      if (modes[instant] == FootMode::Air) {
        // The flight in one explicit Euler step of its predicted length (its apex is
        // below 1e-16 m), then its landing, the foot held: the Zeno sequences of
        // micro-impacts end this way, their velocities shrinking to kRestTol_mps.
        const double d = instant_s;
        ds_q += d * ds_dq + 0.5 * d * d * ds_e.ddq;
        ds_dq += d * ds_e.ddq;
        ds_x[nc] += d * ds_x[nc + 2];
        ds_x[nc + 1] += d * ds_x[nc + 3];
        for (std::size_t i = 0; i < ds_x.size(); ++i)
          if (i < nc || i >= nc + 2) ds_x[i] += d * ds_k1[i];
        t += d;
        if (!resolve(t, instant, was, true)) return;
      } else {  // the slide stops here: the foot held, then the modes decided
        ds_dq = to_relative(
            contact_impact(true0,
                           FloatingState{to_absolute(ds_q), to_absolute(ds_dq), Vec2(ds_x[nc + 2], ds_x[nc + 3])},
                           instant == 0 ? FootMode::Stick : modes[0], instant == 1 ? FootMode::Stick : modes[1], o.mu)
                .solution.head<5>());
        if (!resolve(t, -1, was)) return;
      }
      continue;
    }
    const bool end = force_zero || t >= T - 1e-12 || (both_stuck() && ds_e.foot[0].force[1] <= 0.0);
    // A foot in the air or sliding bounds the step by an eighth of the time its flight
    // or slide is predicted to last from here (constant acceleration), never below the
    // eighth predicted at its start: a flight or slide that turns out long is taken in
    // longer steps, and its end is still bracketed.
    double hs = std::min(h, T - t);
    for (int k = 0; k < 2; ++k) {
      if (modes[k] == FootMode::Stick) continue;
      const FootState& f = ds_e.foot[k];
      double left = std::numeric_limits<double>::infinity();
      if (modes[k] == FootMode::Air) {
        if (f.a[1] < 0.0) {
          const double d = f.p[1] - mode_ref[k], v = f.v[1];
          left = (v + std::sqrt(std::max(0.0, v * v - 2.0 * f.a[1] * std::max(d, 0.0)))) / -f.a[1];
        }
      } else {
        const int sd = slide_dir(modes[k]);
        if (sd * f.a[0] < 0.0) left = std::max(sd * f.v[0], 0.0) / -(sd * f.a[0]);
      }
      hs = std::min(hs, std::isfinite(left) ? std::max(mode_dt[k], 0.125 * left) : h);
    }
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
      return finish(WalkStatus::TimeLimit,
                    fmt::format("walk.max_time_s = {} s reached after {} of {} steps", o.max_time_s, step, o.max_steps),
                    &ds_q, &ds_dq);
    if (end) {
      if (modes[1] != FootMode::Stick)
        return finish(WalkStatus::InvalidImpact,
                      fmt::format("the front foot was {} at the double support's end (t = {:.6f} s, step {})",
                                  modes[1] == FootMode::Air ? "in the air" : "sliding", ds_t0 + t, step),
                      &ds_q, &ds_dq);
      cur.liftoff_cause = modes[0] == FootMode::Air ? "in_flight" : t >= T - 1e-12 ? "scheduled" : "rear_force_zero";
      return lift_off(t);
    }
    ds_step(t, hs);
    ds_evaluate(t + hs, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
    double taken = hs;
    int event_foot = -1;                // the foot whose event ends the step (exact contact)
    const auto rear_force_zero = [&] {  // Illinois on sigma -> F_y,rear: the last bracket end with F_y >= 0
      return illinois(0.0, ds_e.foot[0].force[1], hs, ds_e2.foot[0].force[1], o.event_tol_s,
                      [&](double c) {
                        ds_step(t, c);
                        ds_evaluate(t + c, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
                        return ds_e2.foot[0].force[1];
                      })
          .a;
    };
    if (exact) {
      // Each foot's event function at phase time t + sigma (> 0 before the event). A
      // flight, or a slide that began at rest, starts at zero: in its first step the
      // function is divided by sigma (its start value the rate: v_y, or s a_x). The
      // earliest event ends the step; both feet stuck, the rear foot's force reaching
      // zero is the lift-off (unless its friction margin reaches zero first: it slips).
      const auto divided = [&](int k, int kind) {
        return mode_t0[k] == t && (modes[k] == FootMode::Air || (is_slide(modes[k]) && kind == 1 && from_rest[k]));
      };
      const auto g = [&](int k, int kind, const DsEval& e, double sigma) {
        const FootState& f = e.foot[k];
        double v = 0.0;
        if (modes[k] == FootMode::Air)
          v = f.p[1] - mode_ref[k];
        else if (kind == 0)
          v = f.force[1];
        else if (modes[k] == FootMode::Stick)
          v = o.mu * f.force[1] - std::abs(f.force[0]);
        else
          v = slide_dir(modes[k]) * f.v[0];
        return divided(k, kind) ? v / sigma : v;
      };
      const DsEval end_eval = ds_e2;  // the trial step's end (the searches below overwrite ds_e2)
      double best = hs;
      bool liftoff = false;
      for (int k = 0; k < 2; ++k)
        for (int kind = 0; kind < 2; ++kind) {
          if (modes[k] == FootMode::Air && kind == 1) continue;
          const bool rear_liftoff = both_stuck() && k == 0 && kind == 0;
          const double g1 = g(k, kind, end_eval, hs);
          const bool touch = modes[k] == FootMode::Air || (is_slide(modes[k]) && kind == 1);
          if (!(touch ? g1 <= 0.0 : g1 < 0.0)) continue;
          double c = 0.0;
          if (rear_liftoff) {
            ds_e2 = end_eval;
            c = rear_force_zero();
          } else {
            const FootState& f0 = ds_e.foot[k];
            double g0 = divided(k, kind) ? (modes[k] == FootMode::Air ? f0.v[1] : slide_dir(modes[k]) * f0.a[0])
                                         : g(k, kind, ds_e, 1.0);
            if (divided(k, kind)) g0 = std::max(g0, 1e-300);
            // Already at its bound at t (the modes hold there, not beyond): resolved a tolerance later.
            c = std::min(hs, o.event_tol_s);
            if (g0 > 0.0)
              c = illinois(0.0, g0, hs, g1, o.event_tol_s, [&](double sg) {
                    ds_step(t, sg);
                    ds_evaluate(t + sg, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
                    return g(k, kind, ds_e2, sg);
                  }).b;
          }
          if (c <= best) best = c, event_foot = rear_liftoff ? -1 : k, liftoff = rear_liftoff;
        }
      if (event_foot >= 0 || liftoff) {
        taken = best;
        force_zero = liftoff;
        if (taken > 0.0) ds_step(t, taken);
      }
    } else if (both_stuck() && ds_e2.foot[0].force[1] < 0.0) {
      const double a = rear_force_zero();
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
    if (event_foot >= 0) {
      const FootMode was[2] = {modes[0], modes[1]};
      const bool lands = modes[event_foot] == FootMode::Air;
      if (!resolve(t, lands ? event_foot : -1, was, false, lands ? -1 : event_foot)) return;
    }
  }
}

// The rear foot lifts: the step ends, the legs are relabelled (no impact: the
// state is continuous) and single support starts on the front foot. From both
// feet down it is valid when the rear foot did not pull (F_y >= 0) and, under the
// single-support loop that takes over, it accelerates up (it is at rest: a
// downward acceleration would put it into the ground, the complementarity of the
// contact). A rear foot already in the air (a micro-flight at the phase's end) lifts as it is.
void Walker::Impl::lift_off(double t_ds) {
  const double tl = ds_t0 + t_ds;
  const bool in_air = modes[0] == FootMode::Air;
  cur.ds_duration_s = t_ds;
  cur.liftoff_rear_force_N = ds_e.foot[0].force[1];
  // Every impulse of the sequence is the friction LCP's (consistent to kImpulseZero_Ns):
  // their sums push inside the cone to that tolerance (the approximation's rear impulse may not).
  const auto pushes = [&](const Vec2& p) {
    return p[1] >= -kImpulseZero_Ns && std::abs(p[0]) <= o.mu * p[1] + kImpulseZero_Ns;
  };
  cur.impulses_push = pushes(cur.impulse) && pushes(cur.rear_impulse);
  if (in_air) cur.micro_flight_s += t_ds - mode_t0[0];
  if (is_slide(modes[0])) {  // the rear foot leaves the ground from a slide
    cur.micro_slide_s += t_ds - mode_t0[0];
    cur.micro_slide_dist_m += std::abs(ds_x[nc] - mode_ref[0]);
  }
  const double pf = ds_x[nc] + point(Point::SwingFoot, ds_q)[0];  // the front foot from the rear's place
  const double x_front = xs + pf;
  const Vec5 qp = relabel_relative(ds_q), dqp = relabel_relative(ds_dq);
  std::copy(ds_x.begin(), ds_x.begin() + static_cast<std::ptrdiff_t>(nc), st.controller_state_mut().begin());
  if (o.reset_integral_at_impact) s.controller->reset_at_impact(st.controller_state_mut());
  cur.index = step;
  cur.t_start_s = t_step;
  cur.duration_s = tl - t_step;
  // (xs - x_stance) is 0 unless the rear foot stood again elsewhere: then the length is pf to the bit.
  cur.length_m = (xs - cur.x_stance_world_m) + pf;
  cur.speed_mps = cur.length_m / cur.duration_s;
  cur.q_plus = qp;
  cur.dq_plus = dqp;
  cur.tracking = step_metrics.result();
  res.steps.push_back(cur);
  xs = x_front;
  ++step;
  t_step = tl;
  modes[0] = modes[1] = FootMode::Stick;
  ds_push.setZero();
  st.push_schedule().start_step(step, tl);
  new_step();
  if (st.restart({qp, dqp}, tl, why) != RunStatus::Completed) return finish(WalkStatus::NonFinite, why, &qp, &dqp);
  ref.start_step(qp, dqp);
  st.evaluate();
  const Vec5 th = to_absolute(qp), dth = to_absolute(dqp), ddth = to_absolute(st.evaluation().ddq);
  StepStats& done = res.steps.back();
  done.liftoff_foot_accel_mps2 =
      (true0.jacobian(Point::SwingFoot, th) * ddth + true0.jacobian_dot_times_velocity(Point::SwingFoot, th, dth))[1];
  done.liftoff_valid = in_air || (done.liftoff_rear_force_N >= 0.0 && done.liftoff_foot_accel_mps2 >= 0.0);
  if (!done.liftoff_valid && o.stop_on_invalid_impact)
    return finish(WalkStatus::InvalidImpact,
                  fmt::format("lift-off at t = {:.6f} s (step {}): rear F_y = {:.4g} N, lifting foot's acceleration "
                              "{:.4g} m/s^2 (must be >= 0: it would go into the ground)",
                              tl, done.index, done.liftoff_rear_force_N, done.liftoff_foot_accel_mps2));
}

}  // namespace biped
