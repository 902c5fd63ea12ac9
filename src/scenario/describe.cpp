// The keys of every scenario section, once: the reader, the resolved dump, the
// docs' key tables and the campaign's set-by-path all come from here.
#include "biped/scenario/describe.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

namespace biped::schema {

namespace limits = io::yaml::limits;
using io::yaml::above;
using io::yaml::at_least;
using io::yaml::between_open;
using io::yaml::finite;

void describe(Visitor& v, LinkParams& l) {
  v.number({"mass_kg", "kg", "link mass"}, l.mass_kg, limits::mass());
  v.number({"inertia_kgm2", "kg m^2", "inertia about the COM"}, l.inertia_kgm2, limits::inertia());
  v.number({"length_m", "m", "link length"}, l.length_m, limits::length());
  v.number({"com_m", "m", "COM distance from the link's lower joint (the paper's d_i), in [0, length_m]"}, l.com_m,
           finite());
  if (v.reading() && std::isfinite(l.com_m) && (l.com_m < 0.0 || l.com_m > l.length_m))
    v.problem("com_m",
              fmt::format("must lie in [0, length_m = {}], got {}", l.length_m, v.as_written("com_m", l.com_m)));
}

void describe(Visitor& v, ModelParams& m) {
  std::string base = "paper";
  static const std::string kBaseDoc = "the robot the other keys modify: " + model_preset_list(true) +
                                      " (docs/MODEL.md §1); `model: rabbit` is short for {base: rabbit}";
  v.choice({"base", "", kBaseDoc.c_str(), false}, base, ModelParams::preset_names());
  if (v.reading() && v.given("base")) m = ModelParams::preset(base);
  v.number({"gravity_mps2", "m/s^2", "gravity"}, m.gravity_mps2, limits::gravity());
  Rows links;
  links.names = {"stance_shank", "stance_thigh", "torso", "swing_thigh", "swing_shank"};
  links.row_doc = "links";
  v.rows({"links", "", "the nominal links: a list of 5 in chain order or a map by link name (any subset)"}, links,
         [&](Visitor& r, int i) { describe(r, m.link[static_cast<std::size_t>(i)]); });
  // Written out only when set, so the resolved dump of a rigid-link robot is what it always was.
  const bool rotor_set = !(m.rotor == RotorParams{});
  v.section({"rotor", "",
             "the motors of the four actuated joints: J N^2 adds to each relative joint's inertia (docs/MODEL.md §2; "
             "FROST's RABBIT: inertia_kgm2 3.32e-4, gear_ratio 50)",
             rotor_set},
            [&](Visitor& r) { describe(r, m.rotor); });
}

void describe(Visitor& v, RotorParams& r) {
  v.number({"inertia_kgm2", "kg m^2", "rotor inertia J about its axis (0 = no rotors: the rigid-link model)"},
           r.inertia_kgm2, at_least(0.0, 1.0));
  v.number({"gear_ratio", "", "gear ratio N (motor turns per joint turn); the joint sees J N^2"}, r.gear_ratio,
           above(0.0, 1000.0));
}

void describe(Visitor& v, Sinusoid& s) {
  v.number({"amplitude_Nm", "N m", "amplitude A_i of tau_d,i = A_i sin(omega_i t + phase_i)"}, s.amplitude, finite());
  v.number({"omega_radps", "rad/s", "angular frequency omega_i"}, s.omega_radps, finite());
  v.number({"phase_rad", "rad", "phase (pi/2 for a cosine)"}, s.phase_rad, finite());
}

void describe(Visitor& v, UncertaintyLaw& u) {
  std::string base = "paper";
  v.choice({"base", "", "the law the other keys modify; `uncertainty: none` is short for {base: none}", false}, base,
           {"paper", "none"});
  if (v.reading() && v.given("base"))
    u = base == "none" ? UncertaintyLaw::none() : UncertaintyLaw::paper(u.torso_mass_period_s);
  v.numbers({"mass_factor", "", "true mass / nominal mass per link (one number: all five)"}, u.mass_factor.data(), 5,
            true, limits::mass_factor());
  v.numbers({"length_factor", "", "true length / nominal length per link (the COM scales with it)"},
            u.length_factor.data(), 5, true, limits::length_factor());
  v.number({"torso_mass_amplitude", "", "torso mass m3 (1 + a sin(2 pi t / P)): a"}, u.torso_mass_amplitude,
           limits::torso_mass_amplitude());
  v.number({"torso_mass_period_s", "s", "P (default: gait.period_s)"}, u.torso_mass_period_s, above(0.0));
  Rows rows;
  rows.none_word = "none";
  rows.none = [&] { u.disturbance = {}; };
  rows.row_doc = "rows {amplitude_Nm, omega_radps, phase_rad} (q0..q4)";
  v.rows({"disturbance", "", "external torque on each row q0..q4, one sinusoid each, or `none`"}, rows,
         [&](Visitor& r, int i) { describe(r, u.disturbance[static_cast<std::size_t>(i)]); });
}

void describe(Visitor& v, GaitParams& g) {
  Range torso = between_open(-std::numbers::pi / 2, std::numbers::pi / 2);
  torso.text = "must lie in (-pi/2, pi/2)";
  v.number({"step_length_m", "m", "stance foot to landing point"}, g.step_length_m, limits::length());
  v.number({"period_s", "s", "duration of the step"}, g.period_s, above(0.0, kMaxPeriodS));
  v.number({"hip_height_m", "m", "hip height, constant"}, g.hip_height_m, limits::length());
  v.number({"clearance_m", "m", "peak swing-foot height"}, g.clearance_m, at_least(0.0, 10.0));
  v.number({"torso_angle_rad", "rad", "torso angle from the upward vertical"}, g.torso_angle_rad, torso);
  v.number({"pendulum_length_m", "m", "the hip profile's w = sqrt(g / pendulum_length_m)"}, g.pendulum_length_m,
           above(0.0, 100.0));
}

void describe(Visitor& v, PhaseGaitParams& g) {
  v.number({"step_length_m", "m", "stance foot to landing point"}, g.step_length_m, limits::length());
  v.number({"hip_height_m", "m", "hip height y_h"}, g.hip_height_m, limits::length());
  v.number({"clearance_m", "m", "peak of the swing-foot parabola"}, g.clearance_m, at_least(0.0, 10.0));
  v.number({"torso_angle_rad", "rad", "torso angle from the upward vertical"}, g.torso_angle_rad,
           between_open(-1.2, 1.2));
  v.number({"hip_bob_m", "m", "the hip rises by this at mid-step (y_h + b sin(pi tau)), |b| < hip_height_m / 2"},
           g.hip_bob_m, finite());
  v.number({"double_support_fraction", "",
            "share of each step's hip travel walked with both feet down (docs/WALKING.md, \"Double support\"); 0 = "
            "single support joined by impacts"},
           g.double_support_fraction, [] {
             Range r = at_least(0.0, 0.5);
             r.hi_open = true;
             return r;
           }());
  v.number({"double_support_hip_speed_mps", "m/s",
            "double support: the hip's horizontal speed at the lift-off (0 = the touchdown's: no regulation)"},
           g.double_support_hip_speed_mps, at_least(0.0, 10.0));
  if (v.reading() && std::isfinite(g.hip_bob_m) && !(std::abs(g.hip_bob_m) < 0.5 * g.hip_height_m))
    v.problem(v.given("hip_bob_m") ? "hip_bob_m" : "hip_height_m",
              fmt::format("need |hip_bob_m| < hip_height_m / 2, got hip_bob_m = {}, hip_height_m = {}", g.hip_bob_m,
                          g.hip_height_m));
}

void describe(Visitor& v, BezierGaitParams& g) {
  v.section({"phase", "",
             "the phase variable theta = c . q over the relative q0..q4, s = (theta - theta_plus) / "
             "(theta_minus - theta_plus)"},
            [&](Visitor& p) {
              p.numbers({"c", "", "c0..c4 (c0 != 0: q1..q4 and theta fix the ankle q0)"}, g.phase_c.data(), 5, false,
                        at_least(-100.0, 100.0));
              p.number({"theta_plus_rad", "rad", "theta at the start of the step (s = 0)"}, g.theta_plus_rad,
                       at_least(-10.0, 10.0));
              p.number({"theta_minus_rad", "rad", "theta at touchdown (s = 1), != theta_plus_rad"}, g.theta_minus_rad,
                       at_least(-10.0, 10.0));
              if (p.reading() && std::isfinite(g.phase_c[0]) && !(std::abs(g.phase_c[0]) > 1e-9))
                p.problem("c", fmt::format("c[0] (the ankle q0's weight) must be nonzero, got {}", g.phase_c[0]));
              if (p.reading() && !(std::abs(g.theta_minus_rad - g.theta_plus_rad) > 1e-6))
                p.problem(p.given("theta_minus_rad") ? "theta_minus_rad" : "theta_plus_rad",
                          fmt::format("need |theta_minus_rad - theta_plus_rad| > 1e-6, got theta_plus_rad = {}, "
                                      "theta_minus_rad = {}",
                                      g.theta_plus_rad, g.theta_minus_rad));
            });
  v.section({"coefficients", "", "the Bezier coefficients alpha_0..alpha_M of each actuated joint's output h_d(s)"},
            [&](Visitor& c) {
              static const char* names[4] = {"q1", "q2", "q3", "q4"};
              static const char* docs[4] = {"stance knee, M + 1 = 2..21 values", "stance hip, as many as q1",
                                            "swing hip, as many as q1", "swing knee, as many as q1"};
              for (int j = 0; j < 4; ++j)
                c.number_list({names[j], "rad", docs[j]}, g.coefficients[j], 21, at_least(-10.0, 10.0));
              if (!c.reading()) return;
              for (int j = 0; j < 4; ++j) {
                const std::size_t n = g.coefficients[j].size();
                if (n < 2)
                  c.problem(names[j], fmt::format("needs 2..21 coefficients (degree 1..20), got {}", n));
                else if (j > 0 && g.coefficients[0].size() >= 2 && n != g.coefficients[0].size())
                  c.problem(names[j],
                            fmt::format("needs as many coefficients as q1 ({}), got {}", g.coefficients[0].size(), n));
              }
            });
}

namespace {
// A limit that may be absent: > 0, or .inf for none (torque and rate limits).
Range positive_or_none() {
  Range r = above(0.0);
  r.allow_inf = true;
  r.note = " (use .inf for none)";
  return r;
}
}  // namespace

void describe(Visitor& v, SimOptions& s) {
  enumeration(v, {"mode", "", "continuous: the controller inside every RK4 stage; sampled: once per dt_s, held"},
              s.mode, {"continuous", "sampled"});
  enumeration(v,
              {"integrator", "",
               "the scheme of the plant (and, continuous, of the controller's state): rk4, fixed step dt_s; "
               "cvode_bdf, SUNDIALS CVODE's error-controlled BDF, its own steps, sampled every dt_s"},
              s.integrator, {to_string(Integrator::Rk4), to_string(Integrator::CvodeBdf)});
  v.number({"dt_s", "s", "RK4 step (continuous) or sample time (sampled); cvode_bdf: the output grid"}, s.dt_s,
           above(0.0));
  // The adaptive integrator's keys are in the resolved dump only when it runs (an RK4 run's dump is unchanged).
  const bool adaptive = s.integrator != Integrator::Rk4;
  v.number({"rtol", "", "cvode_bdf: relative tolerance of the local error (rk4: unused)", adaptive}, s.rtol,
           at_least(kMinRtol, kMaxRtol));
  v.number(
      {"atol", "state units",
       "cvode_bdf: absolute tolerance of the local error, in rad, rad/s and the controller state's units", adaptive},
      s.atol, above(0.0, kMaxAtol));
  v.integer(
      {"max_steps", "", "cvode_bdf: accepted integrator steps per run at most (then status step_limit)", adaptive},
      s.max_steps, 1, kMaxAdaptiveSteps);
  v.number({"duration_s", "s", "simulated time, <= gait.period_s (default: gait.period_s)"}, s.duration_s, above(0.0));
  v.integer({"substeps", "", "plant RK4 steps per sample (sampled mode; 1 with cvode_bdf)"}, s.substeps, 1,
            kMaxSubsteps);
  if (v.reading() && s.integrator != Integrator::Rk4 && s.substeps != 1)
    v.problem("substeps", fmt::format("must be 1 with integrator {} (it chooses its own steps), got {}",
                                      to_string(s.integrator), s.substeps));
  v.integer({"record_every", "", "record every n-th step"}, s.record_every, 1, std::numeric_limits<int>::max());
  v.number({"min_hip_height_m", "m", "the run ends when the hip is lower"}, s.min_hip_height_m, finite());
  v.section({"joint_limits", "", "the run ends outside these (rad, q0..q4)"}, [&](Visitor& j) {
    Range any = finite();
    any.allow_inf = true;  // -.inf / .inf: no limit
    j.numbers({"lower", "rad", "lower limits q0..q4"}, s.limits.lower.data(), 5, false, any);
    j.numbers({"upper", "rad", "upper limits q0..q4, each > lower"}, s.limits.upper.data(), 5, false, any);
  });
  const Range torque = positive_or_none();
  v.numbers({"torque_limit", "N m", "actuator limits |u_l|, q1..q4; the applied torque is saturated"},
            s.torque_limit.data(), 4, true, torque);
  v.section({"contact", "", "the pinned stance foot"}, [&](Visitor& c) {
    c.number({"mu", "", "friction coefficient: valid while |F_x| <= mu F_y"}, s.contact.mu, above(0.0));
    c.number(
        {"swing_foot_tolerance_m", "m", "the swing foot may dip this far below the ground before a run reports it"},
        s.contact.swing_foot_tolerance_m, at_least(0.0, 1.0));
  });
  v.flag({"stop_on_contact_violation", "", "end the run (status contact_lost) when the contact limits break"},
         s.stop_on_contact_violation);
}

void describe(Visitor& v, SensingOptions& s, std::uint64_t& seed) {
  v.numbers({"counts_per_rev", "1/rev",
             "encoder counts per revolution, q0..q4: q_m = delta round(q / delta), delta = "
             "2 pi / counts (0 = exact)"},
            s.counts_per_rev.data(), 5, true, at_least(0.0, 1e12));
  v.numbers(
      {"q_noise_std_rad", "rad", "standard deviation of the white noise on each measured q (one draw per sample)"},
      s.q_noise_std_rad.data(), 5, true, at_least(0.0, 10.0));
  v.numbers({"dq_noise_std_radps", "rad/s", "standard deviation of the white noise on each measured dq"},
            s.dq_noise_std_radps.data(), 5, true, at_least(0.0, 1000.0));
  enumeration(v,
              {"dq_source", "",
               "measured: dq from a velocity sensor (delayed, noisy); difference: the backward difference of the "
               "measured q through a first-order low-pass (dq_cutoff_hz)"},
              s.dq_source, {to_string(VelocitySource::Measured), to_string(VelocitySource::Difference)});
  Range cutoff = above(0.0);
  cutoff.allow_inf = true;
  cutoff.note = " (.inf: the raw difference)";
  v.number({"dq_cutoff_hz", "Hz", "difference: cut-off f_c of y_k = y_k-1 + (1 - exp(-2 pi f_c h)) (dq_raw - y_k-1)"},
           s.dq_cutoff_hz, cutoff);
  v.number({"delay_s", "s",
            "pure delay of every measured signal, a whole multiple of the sample time (sim.dt_s, walk.dt_s; "
            "the sensors report the initial state before it)"},
           s.delay_s, at_least(0.0, 1.0));
  v.u64({"seed", "",
         "seed of every noise stream (sensing and actuation; a campaign sample derives its own from it, "
         "the campaign seed and the sample's index)"},
        seed);
}

void describe(Visitor& v, ActuationOptions& a) {
  const Range rate = positive_or_none();
  v.numbers({"rate_limit_Nmps", "N m/s", "torque rate limit per joint q1..q4: |u_k - u_k-1| <= r dt_s"},
            a.rate_limit_Nmps.data(), 4, true, rate);
  v.numbers({"time_constant_s", "s",
             "first-order motor T dtau/dt = u - tau per joint, solved exactly over the "
             "sample (0 = ideal; cut-off 1 / (2 pi T))"},
            a.time_constant_s.data(), 4, true, at_least(0.0, 10.0));
  v.numbers({"coulomb_Nm", "N m", "Coulomb joint friction -F_c sign(dq) on q1..q4 (the plant's, any mode)"},
            a.coulomb_Nm.data(), 4, true, at_least(0.0, 1000.0));
  v.numbers({"viscous_Nms", "N m s/rad", "viscous joint friction -b dq on q1..q4 (the plant's, any mode)"},
            a.viscous_Nms.data(), 4, true, at_least(0.0, 1000.0));
  v.numbers({"torque_noise_std_Nm", "N m",
             "standard deviation of the white noise added to each command (one draw "
             "per sample)"},
            a.torque_noise_std_Nm.data(), 4, true, at_least(0.0, 1000.0));
}

namespace {

void describe(Visitor& v, Push& p, bool walking) {
  v.number({"magnitude_N", "N",
            "|F| of the force pulse at the true torso's centre of mass (the controllers do not "
            "know it)"},
           p.magnitude_N, at_least(0.0, 1e5));
  v.number({"angle_rad", "rad", "its direction F = |F| (cos a, sin a): 0 forward (+x), pi/2 up, pi backward"},
           p.angle_rad, finite());
  v.number({"start_s", "s", walking ? "start: plant time, or with step the time into that step" : "start (plant time)"},
           p.start_s, at_least(0.0, 1e4));
  v.number({"duration_s", "s",
            "length of the pulse, > 0 (acts on the RK4 steps whose midpoint it covers: on the "
            "grid it delivers exactly |F| duration_s)"},
           p.duration_s, above(0.0, 10.0));
  v.number({"impulse_Ns", "N s",
            "> 0: an impulse P instead of the pulse (magnitude_N 0): the true rates jump by "
            "H^-1 J^T P at the sample nearest start_s"},
           p.impulse_Ns, at_least(0.0, 1e4));
  if (!walking) return;
  v.integer({"step", "", "the step it happens in (0 = the first; -1: start_s is plant time)"}, p.step, -1,
            kMaxWalkStepCount);
  Range phase = at_least(0.0, 1.5);
  phase.note = " (default -1: start_s)";
  v.number({"phase", "", "with step: starts at the sample after the step's phase (tau) reaches this"}, p.phase, phase);
}

}  // namespace

void describe(Visitor& v, std::vector<Push>& pushes, bool walking) {
  Rows rows;
  rows.max = kMaxPushes;
  rows.count = static_cast<int>(pushes.size());
  rows.resize = [&](int n) { pushes.assign(static_cast<std::size_t>(n), Push{}); };
  rows.row_doc = "pushes {magnitude_N, angle_rad, start_s, duration_s} or {impulse_Ns, angle_rad, start_s}";
  v.rows({"pushes", "", "force pulses on the torso (docs/MODEL.md §7, Environment)"}, rows, [&](Visitor& r, int i) {
    Push def;
    describe(r, i < 0 ? def : pushes[static_cast<std::size_t>(i)], walking);
  });
}

void describe(Visitor& v, EnvironmentOptions& e) {
  describe(v, e.pushes, true);
  v.number({"slope_rad", "rad",
            "ground slope, positive uphill (+x): touchdown on the inclined line, contact checked "
            "in its normal and tangent"},
           e.slope_rad, at_least(-0.3, 0.3));
  v.section({"step", "", "a step up or down of the ground"}, [&](Visitor& s) {
    s.number({"at_m", "m", "world x of its edge from the first stance foot (> 0 with a height)"}, e.step_at_m,
             at_least(0.0, 1e4));
    s.number({"height_m", "m", "its height, up positive (0 = none)"}, e.step_height_m, at_least(-0.2, 0.2));
  });
  v.section({"terrain", "", "random height of every foothold"}, [&](Visitor& t) {
    t.number({"height_std_m", "m", "standard deviation of each landing spot's height (0 = flat)"},
             e.terrain_height_std_m, at_least(0.0, 0.1));
    t.u64({"seed", "",
           "seed of the heights' stream (a campaign sample derives its own from it, the campaign seed "
           "and the sample's index)"},
          e.terrain_seed);
  });
}

void describe(Visitor& v, WalkOptions& o) {
  v.integer({"steps", "", "number of steps"}, o.max_steps, 1, kMaxWalkStepCount);
  // Written out only when sampled, so the resolved dump of a continuous walk is what it always was.
  const bool sampled = o.sim.mode == SimMode::Sampled;
  enumeration(v,
              {"mode", "",
               "continuous: the controller inside every RK4 stage; sampled: once per dt_s, held, on one clock "
               "across the touchdowns",
               sampled},
              o.sim.mode, {"continuous", "sampled"});
  v.integer({"substeps", "", "plant RK4 steps per sample (sampled mode)", sampled}, o.sim.substeps, 1, kMaxSubsteps);
  v.number({"max_time_s", "s", "the walk ends (status time_limit) at this time"}, o.max_time_s, above(0.0));
  enumeration(v, {"integrator", "", "the fixed-step scheme of the walk"}, o.sim.integrator,
              {to_string(Integrator::Rk4)});
  v.number({"dt_s", "s", "RK4 step (continuous) or sample time (sampled)"}, o.sim.dt_s,
           at_least(kMinWalkDt, kMaxWalkDt));
  v.number({"mu", "", "friction coefficient of the impacts and of the stance contact"}, o.mu, above(0.0));
  v.number({"min_hip_height_m", "m", "fall below this"}, o.min_hip_height_m, finite());
  v.number({"knee_min_rad", "rad", "q1, q4 below this: knee hyperextended (fall)"}, o.knee_min_rad, finite());
  v.number({"scuff_report_m", "m", "swing foot below -this before mid-step: a scuff is reported"}, o.scuff_report_m,
           at_least(0.0));
  v.number({"scuff_fall_m", "m", "below -this: a fall (>= scuff_report_m)"}, o.scuff_fall_m, at_least(0.0));
  if (v.reading() && o.scuff_fall_m < o.scuff_report_m)
    v.problem(v.given("scuff_fall_m") ? "scuff_fall_m" : "scuff_report_m",
              fmt::format("need scuff_fall_m >= scuff_report_m, got scuff_fall_m = {}, scuff_report_m = {}",
                          o.scuff_fall_m, o.scuff_report_m));
  v.number({"max_step_time_s", "s", "a step longer than this: stalled"}, o.max_step_time_s, above(0.0));
  v.number({"event_tol_s", "s", "touchdown located to this"}, o.event_tol_s, above(0.0));
  v.flag({"reset_integral_at_impact", "", "controllers clear their integral of e at each impact"},
         o.reset_integral_at_impact);
  v.flag({"stop_on_invalid_impact", "", "end the walk at an invalid impact"}, o.stop_on_invalid_impact);
  v.flag({"stop_on_contact_violation", "", "end the walk when the stance contact limits break"},
         o.stop_on_contact_violation);
  v.integer({"record_every", "", "record every n-th RK4 step"}, o.record_every, 1, std::numeric_limits<int>::max());
  Range blend = at_least(0.0, 1.0);
  blend.text = "must be in [0, 1]";
  blend.note = " (0 = off)";
  v.number({"post_impact_blend_tau", "",
            "blend the reference from the post-impact state back to the gait over this "
            "much phase (0 = off)"},
           o.post_impact_blend_tau, blend);
  v.number({"double_support_pull_tol_Ns", "N s",
            "double support: the named approximation, a rear-foot touchdown impulse up to this accepted "
            "whatever its sign, no micro-impacts (0 = exact contact)"},
           o.double_support_pull_tol_Ns, at_least(0.0));
  v.integer({"max_contact_changes", "",
             "double support, exact contact: more changes of the feet's contact modes after one touchdown "
             "end the walk (status zeno)"},
            o.max_contact_changes, 1, 1000000);
  const Range torque = positive_or_none();
  v.numbers({"torque_limit", "N m",
             "actuator limits |u_l|, q1..q4, in single and double support; the applied torque "
             "is saturated"},
            o.sim.torque_limit.data(), 4, true, torque);
}

void describe(Visitor& v, Scenario& sc) {
  v.name({"name", "", "names the run and its default output folder out/<name> (default: the file's stem)"}, sc.name);
  v.text({"description", "", "free text"}, sc.description);
  // The gait first: its period is the default of the torso-mass period and of the duration.
  const std::size_t before_gait = v.problem_count();
  v.section({"gait", "", "the clock-driven reference of one step"}, [&](Visitor& g) {
    std::string kind = "clock";  // a phase gait is walking's (a `walk:` section): docs/WALKING.md
    g.choice({"kind", "", "clock: indexed by time (a phase-indexed gait walks: docs/WALKING.md)"}, kind, {"clock"});
    describe(g, sc.gait);
  });
  if (v.reading()) {
    const double period = v.problem_count() == before_gait ? sc.gait.period_s : 0.6;
    sc.uncertainty = UncertaintyLaw::paper(period);
    sc.sim.duration_s = period;
  }
  static const std::string kModelDoc =
      "the nominal robot (what the controllers know): " + model_preset_list(false) + " or a map";
  v.section(
      {"model", "", kModelDoc.c_str()}, [&](Visitor& m) { describe(m, sc.model); }, "base");
  v.section(
      {"uncertainty", "", "how the true robot differs (`none`, `paper` or a map)"},
      [&](Visitor& u) { describe(u, sc.uncertainty); }, "base");
  v.section({"initial", "", "offsets of the initial state from the reference's start"}, [&](Visitor& i) {
    i.numbers({"q_offset", "rad", "q(0) = q_d(0) + q_offset, q0..q4"}, sc.initial_q_offset.data(), 5, false, finite());
    i.numbers({"dq_offset", "rad/s", "dq(0) = dq_d(0) + dq_offset"}, sc.initial_dq_offset.data(), 5, false, finite());
  });
  v.section({"sim", "", "integration, duration, limits, contact"}, [&](Visitor& s) { describe(s, sc.sim); });
  // Written out only when set, so the resolved dump of an exact-sensing run is what it always was.
  v.section({"sensing", "",
             "what the controller sees: encoders, noise, velocity estimate, delay (sampled mode; docs/MODEL.md §7)",
             sc.sim.sensing.active() || sc.sim.noise_seed != SimOptions{}.noise_seed},
            [&](Visitor& s) { describe(s, sc.sim.sensing, sc.sim.noise_seed); });
  v.section({"actuation", "",
             "what the motors deliver: rate limit, bandwidth, joint friction, torque noise (docs/MODEL.md §7)",
             sc.sim.actuation.active()},
            [&](Visitor& a) { describe(a, sc.sim.actuation); });
  v.section({"environment", "", "what the world does: pushes on the torso (docs/MODEL.md §7, Environment)",
             !sc.sim.pushes.empty()},
            [&](Visitor& e) { describe(e, sc.sim.pushes, false); });
  v.integer({"trials", "", "repetitions of the step, each controller keeping its adaptive state"}, sc.trials, 1,
            kMaxTrials);
  v.controllers({"controllers", "", "the controllers, each run on the same plant (default: the paper's three)"},
                sc.controllers);
}

}  // namespace biped::schema
