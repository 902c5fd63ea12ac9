// Walking on the engine against a plain twin written here: textbook RK4 on
// (q, dq, x) with the controller in every stage, the phase reference (and the
// post-impact blend) computed from each stage's state, the true robot's
// acceleration solved with Eigen's LLT of its relative mass matrix, touchdown
// located by bisection on the size of a plain RK4 step, then the impact map.
// The twin shares only what is verified on its own elsewhere: phase_reference
// and PostImpactBlend (tests/test_walking.cpp), TruePlant::relative_dynamics
// (tests/test_plant.cpp), the impact map (tests/test_impact.cpp) and the
// controller objects. Two steps, so the second runs with the plant's clock
// offset (time-varying torso mass, disturbance) and the reference's restarted.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "biped/scenario/walk_scenario.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;

struct TwinState {
  Vec5 q, dq;
  std::vector<double> x;
};

struct TwinEval {
  Vec5 tau_q, ddq;
  std::vector<double> dx;
};

struct TwinRow {
  double t;
  Vec5 q, dq;
  Vec4 u;
};

class WalkTwin {
 public:
  WalkTwin(const WalkRig& rig, const WalkOptions& o) : rig_(rig), o_(o) {}

  // The closed loop at step time ts (plant time t0_ + ts).
  TwinEval evaluate(double ts, const TwinState& s) const {
    OutputReference r = phase_reference(rig_.nominal, *rig_.phase, s.q, s.dq);
    blend_.apply(r);
    const GaitSample ref = phase_indexed_sample(r);
    const RelativeDynamics nom = relative_dynamics(rig_.nominal, s.q, s.dq);
    ControlOutput out;
    TwinEval e;
    e.dx.assign(s.x.size(), 0.0);
    rig_.controller->compute({ts, &s.q, &s.dq, &ref, &nom}, s.x, out, e.dx);
    e.tau_q = out.tau_q;
    const double t = t0_ + ts;
    RelativeDynamics tr;
    rig_.plant.relative_dynamics(Trig::of(to_absolute(s.q)), s.dq, t, tr);
    e.ddq = tr.H.llt().solve(e.tau_q - rig_.plant.disturbance(t) - tr.B - tr.G);
    return e;
  }

  // Classical RK4 of size h from s at step time ts.
  TwinState rk4(double ts, double h, const TwinState& s) const {
    auto add = [](const TwinState& a, double w, const Vec5& kq, const TwinEval& k) {
      TwinState o{a.q + w * kq, a.dq + w * k.ddq, a.x};
      for (std::size_t i = 0; i < o.x.size(); ++i) o.x[i] += w * k.dx[i];
      return o;
    };
    const TwinEval e1 = evaluate(ts, s);
    const TwinState s2 = add(s, 0.5 * h, s.dq, e1);
    const TwinEval e2 = evaluate(ts + 0.5 * h, s2);
    const TwinState s3 = add(s, 0.5 * h, s2.dq, e2);
    const TwinEval e3 = evaluate(ts + 0.5 * h, s3);
    const TwinState s4 = add(s, h, s3.dq, e3);
    const TwinEval e4 = evaluate(ts + h, s4);
    TwinState o = s;
    o.q += (h / 6.0) * (s.dq + 2.0 * s2.dq + 2.0 * s3.dq + s4.dq);
    o.dq += (h / 6.0) * (e1.ddq + 2.0 * e2.ddq + 2.0 * e3.ddq + e4.ddq);
    for (std::size_t i = 0; i < o.x.size(); ++i)
      o.x[i] += (h / 6.0) * (e1.dx[i] + 2.0 * e2.dx[i] + 2.0 * e3.dx[i] + e4.dx[i]);
    return o;
  }

  double foot_height(const Vec5& q) const {
    return rig_.plant.model_at_zero().position(Point::SwingFoot, to_absolute(q))[1];
  }
  double hip_x(const Vec5& q) const { return rig_.plant.model_at_zero().position(Point::Hip, to_absolute(q))[0]; }

  // One step from s (recording every sample and the touchdown), then the impact:
  // the post-impact state, its duration in `duration`.
  TwinState step(TwinState s, std::vector<TwinRow>& rows, double& duration) {
    const double h = o_.sim.dt_s;
    blend_ = PostImpactBlend{};
    if (o_.post_impact_blend_tau > 0.0)
      blend_ = PostImpactBlend::start(phase_reference(rig_.nominal, *rig_.phase, s.q, s.dq), s.q, s.dq,
                                      o_.post_impact_blend_tau);
    double ts = 0.0;
    for (int n = 0;; ++n) {
      ts = n * h;
      rows.push_back(row(ts, s));
      const TwinState next = rk4(ts, h, s);
      if (hip_x(next.q) > 0.0 && foot_height(next.q) <= 0.0) {
        double a = 0.0, b = h;  // foot above ground after a, at or below after b
        while (b - a > 1e-14) {
          const double c = 0.5 * (a + b);
          (foot_height(rk4(ts, c, s).q) > 0.0 ? a : b) = c;
        }
        s = rk4(ts, b, s);
        ts += b;
        break;
      }
      s = next;
      if (n > 5000) {
        ADD_FAILURE() << "the twin's step never ended";
        break;
      }
    }
    rows.push_back(row(ts, s));
    duration = ts;
    const double te = t0_ + ts;
    const ImpactTransition tr = impact_and_relabel(rig_.plant.model_at(te), s.q, s.dq, o_.mu);
    if (o_.reset_integral_at_impact) rig_.controller->reset_at_impact(s.x);
    t0_ = te;
    return {tr.q_plus, tr.dq_plus, s.x};
  }

 private:
  TwinRow row(double ts, const TwinState& s) const { return {t0_ + ts, s.q, s.dq, evaluate(ts, s).tau_q.tail<4>()}; }

  const WalkRig& rig_;
  WalkOptions o_;
  double t0_ = 0.0;  // plant time at the step's start
  PostImpactBlend blend_;
};

template <typename V>
double max_abs_diff(const V& a, const V& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Largest differences observed (reported beside each check), relative to the
// run's own scale: rows q 2.0e-13, dq 3.5e-12, u 1.3e-11 (walk_uncertain);
// step durations 3.5e-14 s; post-impact state 9.6e-14. The tolerances sit
// 7-100x above. Checked by breaking src/walk/walk.cpp once each: the stepper
// restarted at plant time 0 instead of the touchdown time, and the blend not
// restarted at the post-impact state, both fail (the second step's length
// changes: 969 or 988 rows instead of 989).
TEST(EngineWalkTwin, TwoStepsMatchAPlainRk4OnThePhaseReference) {
  for (const char* file :
       {"/scenarios/walk.yaml", "/scenarios/walk_uncertain.yaml", "/scenarios/walk_uncertain_blend.yaml"}) {
    SCOPED_TRACE(file);
    WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + file);
    sc.walk.max_steps = 2;
    sc.walk.record = true;
    sc.walk.record_every = 1;
    const WalkRig rig(sc);
    const WalkSetup setup = rig.setup();
    ASSERT_EQ(setup.reference, ReferenceKind::Phase);
    Vec5 q0, dq0;
    initial_state_for_walk(setup, sc.initial_phase_rate_per_s, q0, dq0);
    const WalkResult fast = simulate_walk(setup, q0, dq0, sc.walk);
    ASSERT_EQ(fast.steps.size(), 2u) << fast.reason;

    WalkTwin twin(rig, sc.walk);
    TwinState s{q0, dq0, std::vector<double>(static_cast<std::size_t>(rig.controller->state_size()), 0.0)};
    rig.controller->initial_state(s.x);
    std::vector<TwinRow> rows;
    double d_duration = 0.0, d_plus = 0.0, plus_scale = 0.0;
    for (int k = 0; k < 2; ++k) {
      double duration = 0.0;
      s = twin.step(s, rows, duration);
      const StepStats& st = fast.steps[static_cast<std::size_t>(k)];
      d_duration = std::max(d_duration, std::abs(st.duration_s - duration));
      d_plus = std::max({d_plus, max_abs_diff(st.q_plus, s.q), max_abs_diff(st.dq_plus, s.dq)});
      plus_scale = std::max({plus_scale, s.q.cwiseAbs().maxCoeff(), s.dq.cwiseAbs().maxCoeff()});
    }
    // The engine's rows: both steps' samples and touchdowns, then the final sample after the last impact.
    ASSERT_EQ(fast.rows.size(), rows.size() + 1);
    double dq_ = 0.0, ddq = 0.0, du = 0.0, dt = 0.0, q_scale = 0.0, dq_scale = 0.0, u_scale = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const WalkRow& a = fast.rows[i];
      const TwinRow& b = rows[i];
      dt = std::max(dt, std::abs(a.t - b.t));
      dq_ = std::max(dq_, max_abs_diff(a.q, b.q));
      ddq = std::max(ddq, max_abs_diff(a.dq, b.dq));
      du = std::max(du, max_abs_diff(a.u, b.u));
      q_scale = std::max(q_scale, b.q.cwiseAbs().maxCoeff());
      dq_scale = std::max(dq_scale, b.dq.cwiseAbs().maxCoeff());
      u_scale = std::max(u_scale, b.u.cwiseAbs().maxCoeff());
    }
    report(std::string(file) + ": max |q - q_plain| / max |q|", dq_ / q_scale);
    report(std::string(file) + ": max |dq - dq_plain| / max |dq|", ddq / dq_scale);
    report(std::string(file) + ": max |u - u_plain| / max |u|", du / u_scale);
    report(std::string(file) + ": max |t - t_plain| (s)", dt);
    report(std::string(file) + ": max |step duration - plain| (s)", d_duration);
    report(std::string(file) + ": post-impact state, max diff / max", d_plus / plus_scale);
    EXPECT_LT(dq_ / q_scale, 1e-10);
    EXPECT_LT(ddq / dq_scale, 1e-10);
    EXPECT_LT(du / u_scale, 1e-10);
    EXPECT_LT(dt, 1e-11);
    EXPECT_LT(d_duration, 1e-11);
    EXPECT_LT(d_plus / plus_scale, 1e-10);
  }
}

}  // namespace
}  // namespace biped
