#pragma once
// The error-controlled integrator of sim.integrator: cvode_bdf, SUNDIALS CVODE's
// variable-order (1..5) BDF with Newton iterations on a dense difference-quotient
// Jacobian, its dense output (the Nordsieck interpolant of the last step) and its
// root finding. Chosen by measurement against Boost.Odeint's dopri5 and ARKODE's
// explicit RK (docs/PERFORMANCE.md, "The adaptive integrator"): the boundary
// layer's gain k/Phi makes the thin-layer SMC stiff, which bounds every explicit
// method's step whatever its tolerance.
//
// Library-neutral interface (SUNDIALS stays in src/sim/adaptive.cpp): an ODE
// y' = f(t, y) with event functions g_i(t, y), a root being g_i falling through
// zero. Everything is allocated by the constructor; start(), advance(), step()
// and dense() do not allocate (tests/test_no_alloc.cpp).
#include <cstddef>
#include <memory>
#include <span>
#include <string>

namespace biped {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  // dy = f(t, y); false when it is not finite (the integrator retries a shorter step).
  // An exception thrown here or in event_values() leaves advance() / step() unchanged.
  virtual bool rhs(double t, std::span<const double> y, std::span<double> dy) = 0;
  // The event functions' values at (t, y), one per event (events() of them).
  virtual int events() const { return 0; }
  virtual void event_values(double t, std::span<const double> y, std::span<double> g) { (void)t, (void)y, (void)g; }
};

struct AdaptiveOptions {
  double rtol = 1e-10;       // relative tolerance of the local error
  double atol = 1e-12;       // absolute tolerance, in each component's unit
  long max_steps = 1000000;  // accepted steps at most, over every start() (then StepLimit)
  // The smallest step: a non-finite f is located to this (each retry shortens by 4).
  double min_step = 2.5e-13;
};

// What the integrator did, summed over every start() since construction.
struct IntegratorStats {
  std::size_t steps = 0;            // accepted steps
  std::size_t rejected = 0;         // failed error tests and Newton convergence failures
  std::size_t rhs_evaluations = 0;  // including the Jacobian's difference quotients
  std::size_t jacobians = 0;        // Jacobian evaluations
};

class BdfIntegrator {
 public:
  enum class Result { Reached, Root, NonFinite, StepLimit, Failed };

  // For an ODE of n components. Throws std::runtime_error if SUNDIALS cannot set up.
  BdfIntegrator(std::size_t n, OdeSystem& sys, const AdaptiveOptions& opt);
  ~BdfIntegrator();
  BdfIntegrator(const BdfIntegrator&) = delete;
  BdfIntegrator& operator=(const BdfIntegrator&) = delete;

  // A new solution from (t0, y0), never stepping past stop_time; first_step > 0
  // is the first step to try (0: CVODE's estimate). Keeps the stats.
  void start(double t0, std::span<const double> y0, double stop_time, double first_step = 0.0);
  // Steps until t_out is covered (past it, up to stop_time) and interpolates y(t_out)
  // into y, t = t_out; or stops at the first root before, y(t_root) into y, t = t_root
  // (located by CVODE to ~1e-14 s). On NonFinite, StepLimit and Failed, y is the
  // solution at t, the last time reached.
  Result advance(double t_out, std::span<double> y, double& t);
  // One internal step (or up to a root): y and t at its end.
  Result step(std::span<double> y, double& t);
  // The dense output: y(t) for t in the last step [step_start(), time()].
  void dense(double t, std::span<double> y) const;

  double time() const;                      // where the integrator is (the end of its last step)
  double step_start() const;                // the start of its last step
  double last_step() const;                 // the size of its last step (0 before the first)
  int root_event() const { return root_; }  // the event of the last Root
  const IntegratorStats& stats() const;
  const std::string& message() const;  // CVODE's last error message

  struct Impl;  // SUNDIALS's objects (src/sim/adaptive.cpp)

 private:
  Result finish(int flag, std::span<double> y);
  std::unique_ptr<Impl> impl_;
  int root_ = -1;
};

const char* to_string(BdfIntegrator::Result r);

}  // namespace biped
