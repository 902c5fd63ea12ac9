#pragma once
// The closed loop one RK4 step at a time: what simulate() runs, exposed for
// benchmarks, tests and callers that drive the loop themselves.
//
// All buffers are allocated by the constructor; reset(), evaluate(), advance()
// and sample() never allocate (tests/test_no_alloc.cpp). Failure reasons are
// formatted only when a run fails.
//
// Time-dependent terms that do not depend on the state are evaluated once per
// distinct time: the clock reference comes from a ReferenceTable (the setup's,
// or one the stepper samples at construction), the disturbance torque and the
// true torso mass from a small cache keyed by the exact time, reused by the
// RK4 stages that share it (stages 2 and 3 at t + h/2, stage 4 at
// t_{n+1} = (n + 1) h and the next step's stage 1).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "biped/sim/closed_loop.hpp"

namespace biped {

// Everything evaluated at one (t, q, dq, x): the closed-loop right-hand side.
struct StepEvaluation {
  double t = 0.0;
  const GaitSample* ref = nullptr;  // the reference at t (in the stepper's table)
  Trig trig;
  RelativeDynamics nominal;  // the controller's model, in q (what ControlContext carries)
  Dynamics truth;            // the true robot, in absolute angles (solved there: no S^T H S)
  ControlOutput control;
  Vec5 ddq = Vec5::Zero();  // true acceleration
  unsigned saturated = 0;   // bit l: u_{l+1} was clipped
  Model::Inertial inertial{};  // the true robot's constants at t (set by evaluate(), not by the RK4 stages)
};

class ClosedLoopStepper {
 public:
  // Throws std::invalid_argument for an incomplete setup or invalid options.
  ClosedLoopStepper(const ClosedLoopSetup& setup, const SimOptions& opt);
  ClosedLoopStepper(const ClosedLoopStepper&) = delete;
  ClosedLoopStepper& operator=(const ClosedLoopStepper&) = delete;

  // Back to t = 0 at x0 with the controller state of the setup (warm start) or
  // the controller's initial_state(). Returns Completed, or why x0 is invalid.
  // Throws std::invalid_argument when the warm start has the wrong size.
  RunStatus reset(const InitialState& x0, std::string& why);

  // Closed loop at the current state (RK4 stage 1); read by sample(),
  // ground_reaction() and the next advance().
  void evaluate();
  // One step from the current state (evaluate() must have been called there).
  // Throws std::out_of_range past total_steps() (the reference ends there).
  // On success the state moves to t + h. On failure the plant state and time
  // stay (as simulate() keeps the last valid state) and the controller state
  // has advanced, as simulate()'s final_controller_state reports it.
  RunStatus advance(std::string& why);
  // evaluate() then advance().
  RunStatus step(std::string& why) {
    evaluate();
    return advance(why);
  }

  double time() const { return static_cast<double>(n_) * opt_.dt_s; }
  std::size_t step_index() const { return n_; }
  std::size_t total_steps() const { return n_steps_; }  // steps of duration_s
  const Vec5& q() const { return q_; }
  const Vec5& dq() const { return dq_; }
  std::span<const double> controller_state() const { return x_; }
  const StepEvaluation& evaluation() const { return ev_; }

  // Ground reaction of the true robot at the current evaluation (linear momentum balance).
  Vec2 ground_reaction() const;
  // The recorded row of the current evaluation.
  Sample sample() const;
  // True (with the reason) when the contact force f violates the contact model.
  bool contact_violated(const Vec2& f, std::string& why) const;

 private:
  struct PlantTerms {
    Vec5 disturbance;
    Model::Inertial inertial;
  };
  template <typename V>
  struct TimeCache {
    double t[3];
    V v[3];
    int next = 0;
  };
  const PlantTerms& plant_at(double t);
  // Plant dynamics at (q, dq, trig) with the true robot's terms pt of the
  // evaluation's time: nominal (if wanted, in q) and true (absolute) dynamics.
  void dynamics(const PlantTerms& pt, const Vec5& dq, StepEvaluation& ev, bool with_nominal);
  void evaluate_at(double t, const GaitSample& ref, const Vec5& q, const Vec5& dq, std::span<const double> x, StepEvaluation& ev,
                   std::span<double> dx);
  RunStatus check(double t, const Vec5& q, const Vec5& dq, std::span<const double> x, Trig& trig,
                  std::string& why) const;

  ClosedLoopSetup s_;
  SimOptions opt_;
  int nx_ = 0;
  std::size_t n_steps_ = 0;
  Vec5 hip_coef_, foot_coef_;  // true robot kinematics (lengths do not vary in time)
  std::unique_ptr<ReferenceTable> own_table_;  // when the setup brings none that serves
  const ReferenceTable* table_ = nullptr;
  TimeCache<PlantTerms> plant_cache_;
  std::size_t n_ = 0;
  Vec5 q_ = Vec5::Zero(), dq_ = Vec5::Zero();
  Trig trig_;  // of the current q
  std::vector<double> x_, xt_, k1_, k2_, k3_, k4_;
  StepEvaluation ev_, ev2_;
};

}  // namespace biped
