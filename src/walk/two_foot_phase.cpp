// From a touchdown with gait.double_support_fraction > 0 to the rear foot's
// lift-off (docs/WALKING.md, "Double support" and "Exact contact"): the
// touchdown's two contact cases, the double support, the micro-flights of a foot
// that the rigid impact lifts and its re-landing, and the lift-off.
#include <algorithm>

#include "walker_impl.hpp"

namespace biped {

namespace {
// A micro-flight predicted (from its take-off speed and the foot's acceleration)
// to last less than this is taken as instantaneous: its apex, v^2 / 2|a|, is
// below 1e-16 m at the robot's accelerations, under the rounding of a foot's
// position; its re-landing impact is applied at once at the same configuration.
constexpr double kInstantFlight_s = 1e-9;
// A touchdown followed by more micro-flights than this ends the walk (status zeno).
constexpr int kMaxMicroFlights = 100;
}  // namespace

namespace {
// The time a foot at height d above its take-off, rising at v with acceleration
// a, takes to come back there (constant a); infinite when a >= 0.
double flight_time_left(double d, double v, double a) {
  if (!(a < 0.0)) return std::numeric_limits<double>::infinity();
  return (v + std::sqrt(std::max(0.0, v * v - 2.0 * a * std::max(d, 0.0)))) / -a;
}
}  // namespace

Vec5 Walker::Impl::to_rear_labels(const Vec5& q) const { return feet == Feet::RearInAir ? relabel_relative(q) : q; }

// The closed loop at t_ds into the phase (plant time ds_t0 + t_ds), writing dx:
// the controller on the rear-labelled state, the true robot with the current feet.
void Walker::Impl::ds_evaluate(double t_ds, const Vec5& q, const Vec5& dq, std::span<const double> x,
                               std::span<double> dx, DsEval& e) {
  const Vec5 qr = to_rear_labels(q), dqr = to_rear_labels(dq);
  dsref.at(t_ds, e.ref);
  const RelativeDynamics nom = relative_dynamics(*s.nominal, qr, dqr);
  const ControlContext ctx{t_ds, &qr, &dqr, &e.ref, &nom};
  s.controller->compute(ctx, x, e.control, dx);
  e.tau_q = double_support_torque(*s.nominal, qr, dqr, nom, e.control.U).tau_q;
  for (int l = 0; l < 4; ++l) e.tau_q[l + 1] = std::clamp(e.tau_q[l + 1], -o.torque_limit[l], o.torque_limit[l]);
  const double t = ds_t0 + t_ds;
  const Vec5 tau_theta = torque_to_absolute(e.tau_q - s.plant->disturbance(t));  // rear labels
  std::optional<Model> varying;
  if (s.plant->law().time_varying()) varying.emplace(s.plant->model_at(t));
  const Model& m = varying ? *varying : true0;
  const Vec5 th = to_absolute(q), dth = to_absolute(dq);
  if (feet == Feet::Both) {
    const DoubleSupportDynamics d = double_support_dynamics(m, th, dth, tau_theta);
    e.ddq = to_relative(d.ddtheta);
    e.rear_force = d.rear_force;
    e.front_force = d.front_force;
    return;
  }
  // One foot pinned (the origin of q), the other in the air: single support on the
  // pinned foot. Generalised forces in absolute angles map by the relabelling R
  // (a symmetric signed permutation: R^-T = R).
  const Vec5 tau_pinned = feet == Feet::RearInAir ? relabel_absolute(tau_theta) : tau_theta;
  const Vec5 ddth = m.forward_dynamics(th, dth, tau_pinned);
  e.ddq = to_relative(ddth);
  const Vec2 pinned = ground_reaction(m.inertial(), m.params().gravity_mps2, Trig::of(th), dth, ddth);
  e.rear_force = feet == Feet::RearInAir ? Vec2::Zero() : pinned;
  e.front_force = feet == Feet::RearInAir ? pinned : Vec2::Zero();
  const Mat25 J = m.jacobian(Point::SwingFoot, th);
  e.flying_height = m.position(Point::SwingFoot, th)[1];
  e.flying_vy = (J * dth)[1];
  e.flying_ay = (J * ddth + m.jacobian_dot_times_velocity(Point::SwingFoot, th, dth))[1];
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
  const Vec5 qr = to_rear_labels(ds_q), dqr = to_rear_labels(ds_dq);
  const Vec5 th = to_absolute(qr);
  const double tau = (s.nominal->position(Point::Hip, th)[0] + 0.5 * s.phase->params().step_length_m) /
                     s.phase->params().step_length_m;
  const Vec2 rear = ds_e.rear_force, front = ds_e.front_force;
  if (feet != Feet::RearInAir) {
    contact_sample(rear, t, tau, weight);
    foot_sample(cur.ds_rear, rear);
  }
  if (feet != Feet::FrontInAir) {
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
  const Vec4 y = qr.tail<4>() - ds_e.ref.q.tail<4>();
  cur.max_abs_y = std::max(cur.max_abs_y, y.cwiseAbs().maxCoeff());
  if (feet != Feet::Both) {  // a micro-flight's short steps are checked, not recorded
    cur.micro_flight_max_height_m = std::max(cur.micro_flight_max_height_m, ds_e.flying_height);
    return;
  }
  if (o.record && n % o.record_every == 0) {
    WalkRow r;
    r.t = t;
    r.step = step;
    r.tau = tau;
    r.q = qr;
    r.dq = dqr;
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
// rear labels (both feet down, or the rear foot leaving the ground) at plant time te.
void Walker::Impl::start_phase(const Vec5& q, const Vec5& dq, double te) {
  cur.double_support = true;
  cur.x_stance_world_m = xs;
  cur.ds_rear.min_normal_force_N = cur.ds_front.min_normal_force_N = 1e300;
  ds_q = q;
  ds_dq = dq;
  std::copy(st.controller_state().begin(), st.controller_state().end(), ds_x.begin());
  if (o.reset_integral_at_impact) s.controller->reset_at_impact(ds_x);
  ds_t0 = te;
  feet = Feet::Both;
  bounces = 0;
}

bool Walker::Impl::two_foot_touchdown_phase(const Model& mt, double te) {
  const Vec5 th = to_absolute(st.q()), dth = to_absolute(st.dq());
  const Vec2 pf = mt.position(Point::SwingFoot, th);
  // Angular momentum about the rear foot (both cases' reference point: the front
  // impulse's moment changes it, the rear's acts there), from link COMs and inertias.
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
  // walk.double_support_pull_tol_Ns > 0: the named approximation (off by default):
  // a rear impulse up to that size is accepted whatever its direction.
  if (o.double_support_pull_tol_Ns > 0.0) {
    const DoubleSupportImpact di = double_support_impact(mt, th, dth, o.mu, o.double_support_pull_tol_Ns);
    if (di.valid()) {
      impact_stats(di.front_impulse, di.rear_impulse, di.dtheta_plus, Vec2::Zero(), di.ke_before_J, di.ke_after_J);
      start_phase(st.q(), to_relative(di.dtheta_plus), te);
      if (!dsref.start(*s.nominal, s.phase->params(), ds_q, ds_dq, why))
        return finish(WalkStatus::Fell, fmt::format("double support at t = {:.6f} s (step {}): {}", te, step, why),
                      &ds_q, &ds_dq),
               true;
      run_double_support(0.0);
      return true;
    }
  }
  const TwoFootTouchdown td = two_foot_touchdown(mt, th, dth, o.mu);
  if (td.outcome == TwoFootOutcome::Invalid) {
    cur.touchdown_problem = td.problem();  // a foot would slip: the single-foot impact decides
    return false;
  }
  const bool both = td.outcome == TwoFootOutcome::BothDown;
  if (both)
    impact_stats(td.both.front_impulse, td.both.rear_impulse, td.both.dtheta_plus, Vec2::Zero(), td.both.ke_before_J,
                 td.both.ke_after_J);
  else  // the rear foot leaves the ground with its post-impact velocity: no impulse there
    impact_stats(td.lifts.impulse, Vec2::Zero(), td.lifts.dtheta_plus, td.lifts.base_velocity_plus,
                 td.lifts.ke_before_J, td.lifts.ke_after_J);
  start_phase(st.q(), to_relative(both ? td.both.dtheta_plus : td.lifts.dtheta_plus), te);
  if (!dsref.start(*s.nominal, s.phase->params(), ds_q, ds_dq, why))
    return finish(WalkStatus::Fell, fmt::format("double support at t = {:.6f} s (step {}): {}", te, step, why), &ds_q,
                  &ds_dq),
           true;
  if (!both) {  // the rear foot's micro-flight, in front labels
    x_pinned = xs + pf[0];
    ds_q = relabel_relative(ds_q);
    ds_dq = relabel_relative(ds_dq);
    feet = Feet::RearInAir;
    bounces = 1;
    cur.micro_flights = 1;
    flight_t0 = 0.0;
  }
  run_double_support(0.0);
  return true;
}

// The foot in the air meets the ground at phase time t_ds: the plastic impact with
// the pinned foot unilateral (the same two cases as the touchdown's). Both down:
// the double support goes on; the pinned foot lifts: a micro-flight of that foot.
void Walker::Impl::land(double t_ds) {
  const double t = ds_t0 + t_ds;
  std::optional<Model> varying;
  if (s.plant->law().time_varying()) varying.emplace(s.plant->model_at(t));
  const Model& m = varying ? *varying : true0;
  const Vec5 th = to_absolute(ds_q), dth = to_absolute(ds_dq);
  const Vec2 p_landing = m.position(Point::SwingFoot, th);  // from the pinned foot
  cur.micro_flight_s += t_ds - flight_t0;
  const TwoFootTouchdown td = two_foot_touchdown(m, th, dth, o.mu);
  const bool rear_lands = feet == Feet::RearInAir;
  const char* which = rear_lands ? "rear" : "front";
  if (td.outcome == TwoFootOutcome::Invalid)
    return finish(WalkStatus::InvalidImpact,
                  fmt::format("{} foot's re-landing at t = {:.6f} s (step {}): {}", which, t, step, td.problem()),
                  &ds_q, &ds_dq);
  // Each impulse of the sequence is added to its foot's (the touchdown's front impulse first).
  const bool both = td.outcome == TwoFootOutcome::BothDown;
  const Vec2 landing = both ? td.both.front_impulse : td.lifts.impulse;
  const Vec2 pinned = both ? td.both.rear_impulse : Vec2::Zero();
  cur.impulse += rear_lands ? pinned : landing;
  cur.rear_impulse += rear_lands ? landing : pinned;
  ds_dq = to_relative(both ? td.both.dtheta_plus : td.lifts.dtheta_plus);
  // The landing foot's world x (it may have moved in the air), then the state in the next feet's labels.
  const double x_landing = (rear_lands ? x_pinned : xs) + p_landing[0];
  if (both) {
    if (rear_lands) {
      xs = x_landing;  // the rear foot, the step's stance foot, is down again where it landed
      ds_q = relabel_relative(ds_q);
      ds_dq = relabel_relative(ds_dq);
    }
    feet = Feet::Both;
    return;
  }
  if (++bounces > kMaxMicroFlights)
    return finish(WalkStatus::Zeno,
                  fmt::format("more than {} micro-flights after the touchdown at t = {:.6f} s (step {}): the feet keep "
                              "lifting each other (a Zeno sequence)",
                              kMaxMicroFlights, ds_t0, step),
                  &ds_q, &ds_dq);
  ++cur.micro_flights;
  flight_t0 = t_ds;
  ds_q = relabel_relative(ds_q);
  ds_dq = relabel_relative(ds_dq);
  if (rear_lands) {  // the front foot lifts: the rear foot is pinned, the origin of rear labels
    xs = x_landing;
    feet = Feet::FrontInAir;
  } else {
    x_pinned = x_landing;
    feet = Feet::RearInAir;
  }
}

// From the touchdown (or a re-landing at t_start) to the lift-off: at the
// reference's end (scheduled) or when the rear foot's normal force reaches zero
// (located by Illinois on the step size, like the touchdown), whichever comes
// first. A foot in the air lands when it returns to its take-off height (Illinois
// on the step size, to walk.event_tol_s).
void Walker::Impl::run_double_support(double t_start) {
  const double h = o.dt_s, T = dsref.duration_s();
  double t = t_start;
  bool force_zero = false;
  double take_off_height = 0.0, flight_dt = h;
  for (;;) {
    ds_evaluate(t, ds_q, ds_dq, ds_x, ds_k1, ds_e);
    if (!ds_e.ddq.allFinite() || !ds_q.allFinite() || !ds_dq.allFinite())
      return finish(WalkStatus::NonFinite, fmt::format("non-finite state at t = {:.6f} s", ds_t0 + t), &ds_q, &ds_dq);
    const bool flying = feet != Feet::Both;
    if (flying && t == flight_t0) {
      take_off_height = ds_e.flying_height;
      flight_dt = std::max(0.125 * flight_time_left(0.0, ds_e.flying_vy, ds_e.flying_ay), kInstantFlight_s);
      if (ds_e.flying_ay < 0.0)  // the constant-acceleration apex, which the steps may not sample
        cur.micro_flight_max_height_m = std::max(
            cur.micro_flight_max_height_m, take_off_height + 0.5 * ds_e.flying_vy * ds_e.flying_vy / -ds_e.flying_ay);
      if (ds_e.flying_ay < 0.0 && 2.0 * ds_e.flying_vy / -ds_e.flying_ay < kInstantFlight_s) {
        land(t);
        if (ended) return;
        continue;
      }
    }
    const bool end = force_zero || t >= T - 1e-12 || (!flying && ds_e.rear_force[1] <= 0.0);
    // In a flight, steps of an eighth of its duration predicted at the take-off
    // (constant acceleration), so that the flight is resolved and its landing bracketed.
    const double hs = std::min({h, T - t, flying ? flight_dt : h});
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
      if (feet == Feet::FrontInAir)
        return finish(WalkStatus::InvalidImpact,
                      fmt::format("the front foot was in the air at the double support's end (t = {:.6f} s, step {})",
                                  ds_t0 + t, step),
                      &ds_q, &ds_dq);
      cur.liftoff_cause = feet == Feet::RearInAir ? "in_flight" : t >= T - 1e-12 ? "scheduled" : "rear_force_zero";
      return lift_off(t);
    }
    ds_step(t, hs);
    ds_evaluate(t + hs, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
    double taken = hs;
    bool landed = false;
    if (flying && ds_e2.flying_height <= take_off_height) {
      // Illinois on sigma -> the foot's height above its take-off (divided by sigma in the
      // flight's first step, where it starts at zero rising): the last bracket end above.
      const bool first = t == flight_t0;
      const double f0 = first ? ds_e.flying_vy : ds_e.flying_height - take_off_height;
      const auto height = [&](double c) {
        ds_step(t, c);
        ds_evaluate(t + c, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
        const double d = ds_e2.flying_height - take_off_height;
        return first ? d / c : d;
      };
      const double fh = first ? (ds_e2.flying_height - take_off_height) / hs : ds_e2.flying_height - take_off_height;
      taken = illinois(0.0, f0, hs, fh, o.event_tol_s, height).b;
      ds_step(t, taken);
      landed = true;
    } else if (!flying && ds_e2.rear_force[1] < 0.0) {
      // Illinois on sigma -> F_y,rear(RK4 step of size sigma): the last bracket end with F_y >= 0.
      const double a = illinois(0.0, ds_e.rear_force[1], hs, ds_e2.rear_force[1], o.event_tol_s, [&](double c) {
                         ds_step(t, c);
                         ds_evaluate(t + c, ds_q1, ds_dq1, ds_x1, ds_k2, ds_e2);
                         return ds_e2.rear_force[1];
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
    if (landed) {
      land(t);
      if (ended) return;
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
  const bool in_air = feet == Feet::RearInAir;
  cur.ds_duration_s = t_ds;
  cur.liftoff_rear_force_N = ds_e.rear_force[1];
  const auto pushes = [&](const Vec2& p) { return p[1] >= 0.0 && std::abs(p[0]) <= o.mu * p[1]; };
  cur.impulses_push = pushes(cur.impulse) && pushes(cur.rear_impulse);
  if (in_air) cur.micro_flight_s += t_ds - flight_t0;
  const double pf = in_air ? 0.0 : point(Point::SwingFoot, ds_q)[0];  // the front foot from the rear
  const double x_front = in_air ? x_pinned : xs + pf;
  const Vec5 qp = in_air ? ds_q : relabel_relative(ds_q), dqp = in_air ? ds_dq : relabel_relative(ds_dq);
  std::copy(ds_x.begin(), ds_x.end(), st.controller_state_mut().begin());
  if (o.reset_integral_at_impact) s.controller->reset_at_impact(st.controller_state_mut());
  cur.index = step;
  cur.t_start_s = t_step;
  cur.duration_s = tl - t_step;
  // (xs - x_stance) is 0 unless the rear foot re-landed elsewhere: then the length is pf to the bit.
  cur.length_m = in_air ? x_pinned - cur.x_stance_world_m : (xs - cur.x_stance_world_m) + pf;
  cur.speed_mps = cur.length_m / cur.duration_s;
  cur.q_plus = qp;
  cur.dq_plus = dqp;
  cur.tracking = step_metrics.result();
  res.steps.push_back(cur);
  xs = x_front;
  ++step;
  t_step = tl;
  feet = Feet::Both;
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
