// The feet's contact modes decided again in the double support of a walk
// (docs/WALKING.md, "Exact contact"): at a landing, a collision or an event of a
// foot's force or slide, the friction LCP of model/contact_lcp.hpp picks the modes,
// and the micro-flights' and slides' bookkeeping follows.
#include "walker_impl.hpp"

namespace biped {

void Walker::Impl::zeno() {
  finish(WalkStatus::Zeno,
         fmt::format("more than {} contact changes after the touchdown at t = {:.6f} s (step {}): the feet keep "
                     "lifting, landing or slipping (a Zeno sequence)",
                     o.max_contact_changes, ds_t0, step),
         &ds_q, &ds_dq);
}

// The feet's modes decided again at phase time t_ds. landing >= 0: that foot meets
// the ground (the plastic impact of the friction LCP first, the feet on the ground
// then those it leaves at rest on it). The continuous LCP then picks each foot's
// mode at the state; a foot that comes to stick is brought to rest by the plastic
// projection (its speed is below the event's resolution). `was` holds the modes
// the bookkeeping (flights, slides and their time) compares with.
bool Walker::Impl::resolve(double t_ds, int landing, const FootMode (&was)[2], bool forced, int event_foot) {
  const double t = ds_t0 + t_ds;
  std::optional<Model> varying;
  if (s.plant->law().time_varying()) varying.emplace(true_model_at(t));
  const Model& m = varying ? *varying : true0;
  FloatingState fx{to_absolute(ds_q), to_absolute(ds_dq), Vec2(ds_x[nc + 2], ds_x[nc + 3])};
  LcpFeet feet;
  for (int k = 0; k < 2; ++k) feet.on_ground[k] = modes[k] != FootMode::Air || k == landing;
  if (event_foot >= 0 && modes[event_foot] != FootMode::Air) {  // its mode broke its bound there
    feet.exclude[event_foot] = true;
    feet.excluded[event_foot] = modes[event_foot];
  }
  // A foot on the ground moving into it (a slide's or a stuck foot's residual, or the
  // other foot's impulse) collides: the impact comes first, as at a landing.
  const Mat25 Jf = m.jacobian(Point::SwingFoot, fx.theta);
  const double vy[2] = {fx.rear_velocity[1], fx.rear_velocity[1] + (Jf * fx.dtheta)[1]};
  const bool collides =
      landing < 0 && ((feet.on_ground[0] && vy[0] < -kRestTol_mps) || (feet.on_ground[1] && vy[1] < -kRestTol_mps));
  if (landing >= 0 || collides) {
    if (forced) feet.may_lift[landing] = false;
    const ContactLcp li = contact_impact_lcp(m, fx, o.mu, feet);
    if (li.consistent_modes == 0)
      return finish(WalkStatus::InvalidImpact,
                    fmt::format("{} at t = {:.6f} s (step {}): no contact mode is consistent ({})",
                                landing >= 0 ? fmt::format("the {} foot's landing", foot_name(landing))
                                             : std::string("a foot moving into the ground"),
                                t, step, li.problems),
                    &ds_q, &ds_dq),
             false;
    const ContactSolution& c = li.chosen;
    cur.impulse += c.front.force;
    cur.rear_impulse += c.rear.force;
    fx.dtheta = c.solution.head<5>();
    fx.rear_velocity = c.solution.tail<2>();
    feet.on_ground[0] = c.rear.mode != FootMode::Air;
    feet.on_ground[1] = c.front.mode != FootMode::Air;
    feet.may_lift[0] = feet.may_lift[1] = true;
  }
  DsEval& e = ds_e2;
  const Vec5 tau = ds_torque(t_ds, ds_q, to_relative(fx.dtheta), ds_x, ds_k2, e) + push_torque(m, fx.theta);
  ContactLcp lc = contact_dynamics_lcp(m, fx, tau, o.mu, feet, kRestTol_mps, ds_push);
  if (lc.consistent_modes == 0 && (feet.exclude[0] || feet.exclude[1])) {
    // No other mode holds (Coulomb friction's Painleve cases): the event's own mode, to
    // the checks' tolerance, carries on; the iteration guard of run_double_support ends
    // a phase that no longer advances.
    feet.exclude[0] = feet.exclude[1] = false;
    lc = contact_dynamics_lcp(m, fx, tau, o.mu, feet, kRestTol_mps, ds_push);
  }
  if (lc.consistent_modes == 0)
    return finish(WalkStatus::InvalidImpact,
                  fmt::format("contact at t = {:.6f} s (step {}): no mode of the feet is consistent ({})", t, step,
                              lc.problems),
                  &ds_q, &ds_dq),
           false;
  const FootMode next[2] = {lc.chosen.rear.mode, lc.chosen.front.mode};
  bool project = false;
  for (int k = 0; k < 2; ++k) project = project || (next[k] == FootMode::Stick && was[k] != FootMode::Stick);
  if (project) {
    const ContactSolution pj = contact_impact(m, fx, next[0], next[1], o.mu);
    fx.dtheta = pj.solution.head<5>();
    fx.rear_velocity = pj.solution.tail<2>();
  }
  if (next[0] == FootMode::Stick && next[1] == FootMode::Stick) fx.rear_velocity.setZero();
  // Bookkeeping: the feet's positions (from the rear foot's touchdown place) now.
  const Vec2 pb(ds_x[nc], ds_x[nc + 1]);
  const double px[2] = {pb[0], pb[0] + m.position(Point::SwingFoot, fx.theta)[0]};
  const double py[2] = {pb[1], pb[1] + m.position(Point::SwingFoot, fx.theta)[1] - front_ground_y};
  int changes = 0;
  for (int k = 0; k < 2; ++k) {
    if (next[k] == was[k] && landing != k) continue;
    ++changes;
    if (was[k] == FootMode::Air) cur.micro_flight_s += t_ds - mode_t0[k];
    if (is_slide(was[k])) {
      cur.micro_slide_s += t_ds - mode_t0[k];
      cur.micro_slide_dist_m += std::abs(px[k] - mode_ref[k]);
    }
    mode_t0[k] = t_ds;
    if (next[k] == FootMode::Air) {
      ++cur.micro_flights;
      mode_ref[k] = py[k];
    } else if (is_slide(next[k])) {
      ++cur.micro_slides;
      mode_ref[k] = px[k];
      const Vec2 v =
          k == 0 ? fx.rear_velocity : Vec2(fx.rear_velocity + m.jacobian(Point::SwingFoot, fx.theta) * fx.dtheta);
      from_rest[k] = std::abs(v[0]) <= kRestTol_mps;
    }
  }
  ds_dq = to_relative(fx.dtheta);
  ds_x[nc + 2] = fx.rear_velocity[0];
  ds_x[nc + 3] = fx.rear_velocity[1];
  modes[0] = next[0];
  modes[1] = next[1];
  if (both_stuck()) {  // the rear foot stands where it is: its place becomes the step's (x)
    xs += ds_x[nc];
    ds_x[nc] = 0.0;
  }
  if ((transitions += changes) > o.max_contact_changes) return zeno(), false;
  return true;
}

}  // namespace biped
