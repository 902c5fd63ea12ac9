#pragma once
// The controller interface shared by CTC, SMC and the hybrid WNN-SMC.
//
// A controller is immutable (its gains and wavelet centres are fixed when it is
// built); everything that changes during a run (the integral of e, the WNN
// weights, the compensator gain E-hat) is an explicit state vector `x` owned by
// the simulator. `compute` maps (time, plant state, reference, nominal dynamics,
// x) to the torque and to dx/dt, so the simulator can integrate the adaptation
// inside each RK4 stage (continuous mode) or once per sample (sampled mode), and
// a run can be replayed, snapshotted or run in parallel.
//
// All controllers close the unactuated ankle row the same way (paper eq. 14,
// docs/MODEL.md §6): they choose U_1..4, then U_0 makes tau_q,0 = 0 under the
// nominal model, tau_q = H_q U + B_q + G_q, u = tau_q,1..4.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "biped/gait/clock_gait.hpp"
#include "biped/model/relative.hpp"

namespace biped {
namespace schema {
class Visitor;
}

struct ControlContext {
  double t = 0.0;
  const Vec5* q = nullptr;
  const Vec5* dq = nullptr;
  const GaitSample* ref = nullptr;
  const RelativeDynamics* nominal = nullptr;  // H_q, B_q, G_q of the nominal model at (q, dq)
};

struct ControlOutput {
  Vec5 tau_q = Vec5::Zero();        // joint-space torque; tau_q[0] == 0 exactly
  Vec5 U = Vec5::Zero();            // commanded acceleration (nominal model)
  Vec4 s = Vec4::Zero();            // sliding variable (zero for CTC)
  Vec4 upsilon_hat = Vec4::Zero();  // observer estimate of Upsilon_1..4 (zero without WNN)
  Vec4 e_hat = Vec4::Zero();        // compensator gain E-hat (zero without compensator)
  double wnn_weight_norm = 0.0;     // Frobenius norm of all WNN weights
};

// A kind's law in lanes (control/laws.hpp), the capability it declares: the
// engine runs several robots per step (sim/batch.hpp) for a controller whose
// kind names its law here; None runs one robot at a time.
enum class LaneLaw { None, Ctc, Smc, SuperTwisting, AdaptiveSmc };

class Controller {
 public:
  virtual ~Controller() = default;
  // The law this controller's kind is written as for lanes (None: one robot at a time).
  virtual LaneLaw lane_law() const { return LaneLaw::None; }
  virtual std::string name() const = 0;
  // Length of the adaptive state x.
  virtual int state_size() const = 0;
  // Initial x (size state_size()).
  virtual void initial_state(std::span<double> x) const = 0;
  // Deterministic: the same inputs give bit-identical outputs. Never allocates.
  virtual void compute(const ControlContext& ctx, std::span<const double> x, ControlOutput& out,
                       std::span<double> dx) const = 0;
  virtual std::unique_ptr<Controller> clone() const = 0;
  // At a foot impact (walking): the tracked output jumps, so a controller with an
  // integral of the error may clear it (walk.reset_integral_at_impact). Default: nothing.
  virtual void reset_at_impact(std::span<double> x) const { (void)x; }
};

// Paper eq. (14): complete U with U_0 so that the unactuated row carries no
// torque under the nominal model, and map to tau_q = H_q U + B_q + G_q.
// Sets tau_q[0] to exactly 0 (not merely to rounding error).
void close_unactuated_row(const RelativeDynamics& nominal, const Vec4& U_actuated, Vec5& U, Vec5& tau_q);

// The same for a phase-indexed reference (walking): the output y = q_{1..4} -
// h_d(tau(q)) has y_dd = A q_dd - ref.ddq_{1..4} with A = [0 I4] - h_d' grad_tau^T,
// so the commanded output acceleration v (U_actuated = v + ref.ddq) needs
//     [H_q row 0; A] U = [-(B_q + G_q)_0; U_actuated],
// solved for all five accelerations at once (input-output linearisation with the
// nominal model); then tau_q = H_q U + B_q + G_q, tau_q[0] = 0 exactly.
void close_phase_indexed(const RelativeDynamics& nominal, const GaitSample& ref, const Vec4& U_actuated, Vec5& U,
                         Vec5& tau_q);

// What every controller calls once it has U_actuated: close_unactuated_row for
// a clock reference, close_phase_indexed for a phase-indexed one.
inline void close_loop(const RelativeDynamics& nominal, const GaitSample& ref, const Vec4& U_actuated, Vec5& U,
                       Vec5& tau_q) {
  if (ref.phase_indexed)
    close_phase_indexed(nominal, ref, U_actuated, U, tau_q);
  else
    close_unactuated_row(nominal, U_actuated, U, tau_q);
}

// A per-joint gain's range problems, "PREFIXkey[l]: must be >= 0, got v" (or "> 0"
// with `positive`), appended to out: what every parameter struct's problems() says.
void gain_problems(std::vector<std::string>& out, const std::string& prefix, const char* key, const Vec4& v,
                   bool positive);

// The keys of the sliding surface s = de + lambda1 e + lambda2 int(e) (eq. 11),
// shared by every sliding-mode kind: lambda1, lambda2, per joint, >= 0.
void describe_sliding_surface(schema::Visitor& v, Vec4& lambda1, Vec4& lambda2);

// The saturation sat(s / Phi) of the boundary layer.
inline double sat(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }

}  // namespace biped
