// BdfIntegrator (sim/adaptive.hpp) on SUNDIALS CVODE: BDF, Newton with the
// dense direct solver on a difference-quotient Jacobian, root finding on the
// OdeSystem's events, a silent error handler that keeps the last message.
#include "biped/sim/adaptive.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <exception>
#include <stdexcept>
#include <utility>
#include <vector>

namespace biped {

struct BdfIntegrator::Impl {
  Impl(std::size_t n_, OdeSystem& s, const AdaptiveOptions& o) : n(n_), sys(s), opt(o) {}
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (dky) N_VDestroy(dky);
    if (ctx) SUNContext_Free(&ctx);
  }
  // The counters of the solution since the last start() (CVodeReInit resets CVODE's).
  IntegratorStats current() const {
    long nst = 0, nfe = 0, nfels = 0, netf = 0, ncfn = 0, nje = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumLinRhsEvals(mem, &nfels);
    CVodeGetNumErrTestFails(mem, &netf);
    CVodeGetNumNonlinSolvConvFails(mem, &ncfn);
    CVodeGetNumJacEvals(mem, &nje);
    IntegratorStats s;
    s.steps = base.steps + static_cast<std::size_t>(nst);
    s.rejected = base.rejected + static_cast<std::size_t>(netf + ncfn);
    s.rhs_evaluations = base.rhs_evaluations + static_cast<std::size_t>(nfe + nfels);
    s.jacobians = base.jacobians + static_cast<std::size_t>(nje);
    return s;
  }

  std::size_t n;
  OdeSystem& sys;
  AdaptiveOptions opt;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, dky = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  std::vector<int> roots;
  IntegratorStats base;           // the solutions before the last start()
  mutable IntegratorStats total;  // what stats() returns
  bool nonfinite = false;         // f was not finite during the last call
  std::exception_ptr thrown;      // what f or g threw (a Python controller's exception), rethrown by the caller
  std::string message;
};

namespace {

using Impl = BdfIntegrator::Impl;

// No exception crosses CVODE's C frames: it is kept, CVODE is stopped (-1) and the caller rethrows it.
int rhs_of(realtype t, N_Vector y, N_Vector dy, void* data) {
  auto* im = static_cast<Impl*>(data);
  const std::span<const double> ys(N_VGetArrayPointer(y), im->n);
  const std::span<double> ds(N_VGetArrayPointer(dy), im->n);
  try {
    if (im->sys.rhs(t, ys, ds)) return 0;
  } catch (...) {
    im->thrown = std::current_exception();
    return -1;
  }
  im->nonfinite = true;
  return 1;  // recoverable: CVODE retries a shorter step
}

int events_of(realtype t, N_Vector y, realtype* g, void* data) {
  auto* im = static_cast<Impl*>(data);
  try {
    im->sys.event_values(t, std::span<const double>(N_VGetArrayPointer(y), im->n),
                         std::span<double>(g, im->roots.size()));
  } catch (...) {
    im->thrown = std::current_exception();
    return -1;
  }
  return 0;
}

// CVODE's messages are kept, not printed (errors only; a warning is not a failure).
void on_error(int code, const char* module, const char* function, char* msg, void* data) {
  if (code < 0) static_cast<Impl*>(data)->message = fmt::format("{} ({}): {}", function, module, msg);
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(fmt::format("cvode_bdf: {} failed ({})", what, flag));
}

}  // namespace

BdfIntegrator::BdfIntegrator(std::size_t n, OdeSystem& sys, const AdaptiveOptions& opt)
    : impl_(std::make_unique<Impl>(n, sys, opt)) {
  Impl& im = *impl_;
  check(SUNContext_Create(nullptr, &im.ctx), "SUNContext_Create");
  const auto len = static_cast<sunindextype>(n);
  im.y = N_VNew_Serial(len, im.ctx);
  im.dky = N_VNew_Serial(len, im.ctx);
  im.mem = CVodeCreate(CV_BDF, im.ctx);
  if (!im.y || !im.dky || !im.mem) throw std::runtime_error("cvode_bdf: out of memory");
  N_VConst(0.0, im.y);
  check(CVodeInit(im.mem, rhs_of, 0.0, im.y), "CVodeInit");
  check(CVodeSetUserData(im.mem, &im), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(im.mem, on_error, &im), "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(im.mem, opt.rtol, opt.atol), "CVodeSStolerances");
  im.A = SUNDenseMatrix(len, len, im.ctx);
  im.ls = SUNLinSol_Dense(im.y, im.A, im.ctx);
  if (!im.A || !im.ls) throw std::runtime_error("cvode_bdf: out of memory");
  check(CVodeSetLinearSolver(im.mem, im.ls, im.A), "CVodeSetLinearSolver");
  check(CVodeSetMinStep(im.mem, opt.min_step), "CVodeSetMinStep");
  // Enough retries for a step to shrink by 4 each from 1e-3 s to min_step at a non-finite f.
  check(CVodeSetMaxConvFails(im.mem, 30), "CVodeSetMaxConvFails");
  const int m = sys.events();
  if (m > 0) {
    im.roots.assign(static_cast<std::size_t>(m), -1);  // a root when g_i decreases through 0
    check(CVodeRootInit(im.mem, m, events_of), "CVodeRootInit");
    check(CVodeSetRootDirection(im.mem, im.roots.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(im.mem), "CVodeSetNoInactiveRootWarn");
  }
}

BdfIntegrator::~BdfIntegrator() = default;

void BdfIntegrator::start(double t0, std::span<const double> y0, double stop_time, double first_step) {
  Impl& im = *impl_;
  im.base = im.current();
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(im.y));
  check(CVodeReInit(im.mem, t0, im.y), "CVodeReInit");
  check(CVodeSetStopTime(im.mem, stop_time), "CVodeSetStopTime");
  check(CVodeSetInitStep(im.mem, first_step), "CVodeSetInitStep");
  root_ = -1;
}

BdfIntegrator::Result BdfIntegrator::finish(int flag, std::span<double> y) {
  Impl& im = *impl_;
  if (im.thrown) std::rethrow_exception(std::exchange(im.thrown, nullptr));
  const double* v = N_VGetArrayPointer(im.y);
  std::copy(v, v + im.n, y.begin());
  switch (flag) {
    case CV_SUCCESS:
    case CV_TSTOP_RETURN: return Result::Reached;
    case CV_ROOT_RETURN: {
      int* found = im.roots.data();  // reused: CVodeGetRootInfo overwrites, the directions were copied at init
      CVodeGetRootInfo(im.mem, found);
      root_ = -1;
      for (std::size_t i = 0; i < im.roots.size() && root_ < 0; ++i)
        if (found[i] != 0) root_ = static_cast<int>(i);
      return Result::Root;
    }
    case CV_TOO_MUCH_WORK: return Result::StepLimit;
    default: return im.nonfinite ? Result::NonFinite : Result::Failed;
  }
}

BdfIntegrator::Result BdfIntegrator::advance(double t_out, std::span<double> y, double& t) {
  Impl& im = *impl_;
  const IntegratorStats now = im.current();
  if (now.steps >= static_cast<std::size_t>(im.opt.max_steps)) {
    t = time();
    dense(t, y);
    return Result::StepLimit;
  }
  CVodeSetMaxNumSteps(im.mem, im.opt.max_steps - static_cast<long>(now.steps));
  im.nonfinite = false;
  const int flag = CVode(im.mem, t_out, im.y, &t, CV_NORMAL);
  return finish(flag, y);
}

BdfIntegrator::Result BdfIntegrator::step(std::span<double> y, double& t) {
  Impl& im = *impl_;
  if (im.current().steps >= static_cast<std::size_t>(im.opt.max_steps)) {
    t = time();
    dense(t, y);
    return Result::StepLimit;
  }
  im.nonfinite = false;
  const int flag = CVode(im.mem, time() + 1.0, im.y, &t, CV_ONE_STEP);  // tout only gives the direction
  return finish(flag, y);
}

void BdfIntegrator::dense(double t, std::span<double> y) const {
  const Impl& im = *impl_;
  if (CVodeGetDky(im.mem, t, 0, im.dky) < 0)
    throw std::out_of_range(
        fmt::format("cvode_bdf: t = {} is outside the last step [{}, {}]", t, step_start(), time()));
  const double* v = N_VGetArrayPointer(im.dky);
  std::copy(v, v + im.n, y.begin());
}

double BdfIntegrator::time() const {
  double t = 0.0;
  CVodeGetCurrentTime(impl_->mem, &t);
  return t;
}

double BdfIntegrator::last_step() const {
  double h = 0.0;
  CVodeGetLastStep(impl_->mem, &h);
  return h;
}

double BdfIntegrator::step_start() const { return time() - last_step(); }

const IntegratorStats& BdfIntegrator::stats() const {
  impl_->total = impl_->current();
  return impl_->total;
}

const std::string& BdfIntegrator::message() const { return impl_->message; }

const char* to_string(BdfIntegrator::Result r) {
  switch (r) {
    case BdfIntegrator::Result::Reached: return "reached";
    case BdfIntegrator::Result::Root: return "root";
    case BdfIntegrator::Result::NonFinite: return "non_finite";
    case BdfIntegrator::Result::StepLimit: return "step_limit";
    case BdfIntegrator::Result::Failed: return "failed";
  }
  return "?";
}

}  // namespace biped
