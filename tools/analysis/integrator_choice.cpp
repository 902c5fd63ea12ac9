// integrator_choice: the measurement behind sim.integrator's adaptive method
// (docs/PERFORMANCE.md, "The adaptive integrator: CVODE's BDF, chosen by
// measurement"). The same closed loop (ClosedLoopStepper::derivative: q, dq and
// the controller's adaptive state, the controller inside every evaluation)
// integrated by each candidate, sampled on the 1 ms grid from its dense output,
// against a tight reference (Odeint dopri5 at rtol 1e-13, atol 1e-15):
//   - Boost.Odeint runge_kutta_dopri5 with make_dense_output (controlled, FSAL);
//   - SUNDIALS CVODE, BDF (dense Newton, difference-quotient Jacobian) and Adams
//     (fixed-point iteration);
//   - SUNDIALS ARKODE ERKStep, the Dormand-Prince 5(4) table.
// Prints, per problem and tolerance: steps, right-hand-side evaluations, wall
// time, max |q - q_ref| over the grid and max |e| per joint.
//
//   integrator_choice [phi ...]       (default: 0.1 1e-4)
// Environment: ONLY=rk4,odeint,bdf,adams,arkode,refcheck (a subset), RTOLS=1e-8,1e-10
// (the tolerances), ATOLF=1e-2 (atol = ATOLF * rtol).
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "biped/sim/scenario.hpp"
#include "biped/sim/stepper.hpp"

using namespace biped;

namespace {

// One closed loop: the paper's plant and reference, classical SMC at phi.
struct Problem {
  explicit Problem(double phi)
      : sc(Scenario::paper()), nominal(sc.model), plant(sc.model, sc.uncertainty), gait(sc.gait, sc.model) {
    SmcParams p = SmcParams::classical();
    p.phi = phi;
    controller = ControllerSpec::make("smc", "smc", p).build();
    setup = ClosedLoopSetup{&nominal, &plant, &gait, controller.get()};
    st = std::make_unique<ClosedLoopStepper>(setup, sc.sim);
    std::string why;
    x0 = initial_state_on_reference(gait);
    st->reset(x0, why);
    nx = controller->state_size();
    n = 10 + nx;
    y0.assign(n, 0.0);
    for (int i = 0; i < 5; ++i) y0[i] = x0.q[i], y0[5 + i] = x0.dq[i];
    const auto xs = st->controller_state();
    for (int i = 0; i < nx; ++i) y0[10 + i] = xs[i];
  }
  void rhs(double t, const double* y, double* dy) {
    ++evals;
    Vec5 q, dq;
    for (int i = 0; i < 5; ++i) q[i] = y[i], dq[i] = y[5 + i];
    const Vec5 a = st->derivative(t, q, dq, std::span<const double>(y + 10, nx), std::span<double>(dy + 10, nx));
    for (int i = 0; i < 5; ++i) dy[i] = dq[i], dy[5 + i] = a[i];
  }
  Scenario sc;
  Model nominal;
  TruePlant plant;
  ClockGait gait;
  std::unique_ptr<Controller> controller;
  ClosedLoopSetup setup;
  std::unique_ptr<ClosedLoopStepper> st;
  InitialState x0;
  int nx = 0, n = 0;
  std::vector<double> y0;
  long evals = 0;
};

constexpr double kDt = 1e-3;
constexpr int kGrid = 600;

struct Outcome {
  std::string method;
  double tol = 0;
  long steps = 0, evals = 0, rejected = 0, jac = 0;
  double wall = 0;
  std::vector<Vec5> q;  // at t_k, k = 0..kGrid
  Vec4 max_e = Vec4::Zero();
  bool ok = true;
};

void finish_errors(Problem& pr, Outcome& o) {
  for (int k = 0; k <= kGrid && k < static_cast<int>(o.q.size()); ++k) {
    const GaitSample g = pr.gait.at(k * kDt);
    for (int l = 0; l < 4; ++l) o.max_e[l] = std::max(o.max_e[l], std::abs(o.q[k][l + 1] - g.q[l + 1]));
  }
}

Vec5 q_of(const double* y) {
  Vec5 q;
  for (int i = 0; i < 5; ++i) q[i] = y[i];
  return q;
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

Outcome run_rk4(double phi, double h) {
  Problem pr(phi);
  Outcome o;
  o.method = "rk4";
  o.tol = h;
  SimOptions opt = pr.sc.sim;
  opt.dt_s = h;
  opt.record_every = static_cast<int>(std::llround(kDt / h));
  const double t0 = now();
  const RunResult r = simulate(pr.setup, pr.x0, opt);
  o.wall = now() - t0;
  o.steps = static_cast<long>(r.steps);
  o.evals = 4 * o.steps;
  for (const Sample& s : r.trajectory.samples) o.q.push_back(s.q);
  o.ok = r.ok();
  finish_errors(pr, o);
  return o;
}

Outcome run_odeint(double phi, double rtol, double atol) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  Problem pr(phi);
  Outcome o;
  o.method = "odeint dopri5";
  o.tol = rtol;
  const double t0 = now();
  auto ds = odeint::make_dense_output(atol, rtol, odeint::runge_kutta_dopri5<State>());
  auto sys = [&pr](const State& y, State& dy, double t) { pr.rhs(t, y.data(), dy.data()); };
  State y = pr.y0;
  ds.initialize(y, 0.0, 1e-5);
  o.q.push_back(q_of(y.data()));
  for (int k = 1; k <= kGrid; ++k) {
    const double tk = k * kDt;
    while (ds.current_time() < tk) {
      ds.do_step(sys);
      ++o.steps;
    }
    ds.calc_state(tk, y);
    o.q.push_back(q_of(y.data()));
  }
  o.wall = now() - t0;
  o.evals = pr.evals;
  o.rejected = (pr.evals - 1 - 6 * o.steps) / 6;
  finish_errors(pr, o);
  return o;
}

int cv_rhs(double t, N_Vector y, N_Vector dy, void* user) {
  static_cast<Problem*>(user)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy));
  return 0;
}

Outcome run_cvode(double phi, double rtol, double atol, bool bdf) {
  Problem pr(phi);
  Outcome o;
  o.method = bdf ? "cvode bdf" : "cvode adams";
  o.tol = rtol;
  const double t0 = now();
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(pr.n, ctx);
  std::copy(pr.y0.begin(), pr.y0.end(), N_VGetArrayPointer(y));
  void* mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
  CVodeInit(mem, cv_rhs, 0.0, y);
  CVodeSStolerances(mem, rtol, atol);
  CVodeSetUserData(mem, &pr);
  CVodeSetMaxNumSteps(mem, 20000000);
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  if (bdf) {
    A = SUNDenseMatrix(pr.n, pr.n, ctx);
    LS = SUNLinSol_Dense(y, A, ctx);
    CVodeSetLinearSolver(mem, LS, A);
  } else {
    NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
    CVodeSetNonlinearSolver(mem, NLS);
  }
  o.q.push_back(q_of(N_VGetArrayPointer(y)));
  for (int k = 1; k <= kGrid; ++k) {
    double tret = 0;
    const int flag = CVode(mem, k * kDt, y, &tret, CV_NORMAL);
    if (flag < 0) {
      o.ok = false;
      break;
    }
    o.q.push_back(q_of(N_VGetArrayPointer(y)));
  }
  o.wall = now() - t0;
  long nfe = 0, nfeLS = 0, netf = 0, nje = 0;
  CVodeGetNumSteps(mem, &o.steps);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumErrTestFails(mem, &netf);
  if (bdf) {
    CVodeGetNumLinRhsEvals(mem, &nfeLS);
    CVodeGetNumJacEvals(mem, &nje);
  }
  o.evals = pr.evals;
  o.rejected = netf;
  o.jac = nje;
  CVodeFree(&mem);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (NLS) SUNNonlinSolFree(NLS);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  finish_errors(pr, o);
  return o;
}

Outcome run_arkode(double phi, double rtol, double atol) {
  Problem pr(phi);
  Outcome o;
  o.method = "arkode erk dp5";
  o.tol = rtol;
  const double t0 = now();
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(pr.n, ctx);
  std::copy(pr.y0.begin(), pr.y0.end(), N_VGetArrayPointer(y));
  void* mem = ERKStepCreate(cv_rhs, 0.0, y, ctx);
  ERKStepSStolerances(mem, rtol, atol);
  ERKStepSetUserData(mem, &pr);
  ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5);
  ERKStepSetMaxNumSteps(mem, 20000000);
  o.q.push_back(q_of(N_VGetArrayPointer(y)));
  for (int k = 1; k <= kGrid; ++k) {
    double tret = 0;
    if (ERKStepEvolve(mem, k * kDt, y, &tret, ARK_NORMAL) < 0) {
      o.ok = false;
      break;
    }
    o.q.push_back(q_of(N_VGetArrayPointer(y)));
  }
  o.wall = now() - t0;
  long netf = 0;
  ERKStepGetNumSteps(mem, &o.steps);
  ERKStepGetNumErrTestFails(mem, &netf);
  o.evals = pr.evals;
  o.rejected = netf;
  ERKStepFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  finish_errors(pr, o);
  return o;
}

// max_k |q_i(t_k) - q_ref,i(t_k)| per joint q0..q4 (infinite for a run that stopped short).
Vec5 deviation(const Outcome& o, const Outcome& ref) {
  Vec5 d = Vec5::Zero();
  const std::size_t n = std::min(o.q.size(), ref.q.size());
  for (std::size_t k = 0; k < n; ++k) d = d.cwiseMax((o.q[k] - ref.q[k]).cwiseAbs());
  return o.q.size() == ref.q.size() ? d : Vec5::Constant(INFINITY);
}

void print(const Outcome& o, const Outcome& ref) {
  const Vec5 d = deviation(o, ref);
  std::printf("| %s | %.0e | %ld | %ld | %ld | %ld | %.3f | %.1e | %.1e | %.3e %.3e %.3e %.3e |%s\n", o.method.c_str(),
              o.tol, o.steps, o.rejected, o.evals, o.jac, o.wall, d[0], d.tail<4>().maxCoeff(), o.max_e[0], o.max_e[1],
              o.max_e[2], o.max_e[3], o.ok ? "" : " FAILED");
  std::fflush(stdout);
}

// The fastest of three runs for runs under a second (the others once): wall times of a few ms are noisy.
template <typename F>
Outcome timed(F f) {
  Outcome o = f();
  for (int k = 0; k < 2 && o.wall < 1.0; ++k) {
    const Outcome again = f();
    o.wall = std::min(o.wall, again.wall);
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> phis = {0.1, 1e-4};
  if (argc > 1) {
    phis.clear();
    for (int i = 1; i < argc; ++i) phis.push_back(std::atof(argv[i]));
  }
  const char* only = std::getenv("ONLY");
  auto want = [&](const char* m) { return !only || std::string(only).find(m) != std::string::npos; };
  for (const double phi : phis) {
    std::printf("\n### classical SMC, Phi = %g (paper plant, 0.6 s, grid 1 ms)\n\n", phi);
    const Outcome ref = run_odeint(phi, 1e-13, 1e-15);
    std::printf("reference: odeint dopri5 rtol 1e-13 atol 1e-15: %ld steps, %.2f s\n\n", ref.steps, ref.wall);
    std::printf(
        "| method | rtol or h | steps | rejected | rhs evals | jacobians | wall s | max dev q0 | max dev q1..q4 | max "
        "e1..e4 |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    if (want("refcheck")) {
      print(run_odeint(phi, 1e-12, 1e-14), ref);
      print(run_cvode(phi, 1e-12, 1e-14, true), ref);
    }
    if (want("rk4"))
      for (const double h : {1e-3, 1e-4, 1e-5, 1e-6}) print(timed([&] { return run_rk4(phi, h); }), ref);
    const char* sweep = std::getenv("RTOLS");
    std::vector<double> rtols = {1e-6, 1e-8, 1e-10};
    if (sweep) {
      rtols.clear();
      for (const char* p = sweep; *p;) {
        char* end = nullptr;
        rtols.push_back(std::strtod(p, &end));
        p = *end ? end + 1 : end;
      }
    }
    const double atol_factor = std::getenv("ATOLF") ? std::atof(std::getenv("ATOLF")) : 1e-2;
    for (const double rtol : rtols) {
      const double atol = rtol * atol_factor;
      if (want("odeint")) print(timed([&] { return run_odeint(phi, rtol, atol); }), ref);
      if (want("bdf")) print(timed([&] { return run_cvode(phi, rtol, atol, true); }), ref);
      if (want("adams")) print(timed([&] { return run_cvode(phi, rtol, atol, false); }), ref);
      if (want("arkode")) print(timed([&] { return run_arkode(phi, rtol, atol); }), ref);
    }
  }
}
