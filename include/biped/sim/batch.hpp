#pragma once
// Several robots per step: one controller run on up to eight robots at once,
// one robot per lane of a 4- or 8-wide vector (numerics/lanes.hpp, batch_width()), the robots
// differing only in their true plant (a Monte Carlo campaign whose samples
// randomise the uncertainty alone: src/campaign/lanes.cpp). Each lane computes
// exactly what simulate() computes for its robot, operation for operation
// (tests/test_batch.cpp compares every lane with simulate(), bit for bit), and
// ends when its robot fails, with simulate()'s status and reason, while the
// other lanes go on.
//
// What a batch runs: continuous and sampled mode on the clock reference's
// table with RK4, every controller kind whose lane_law() is not None; every
// metric. Anything else (the adaptive integrator, walking, a reference source,
// a warm start, stop_on_contact_violation, sensors, motors and joint friction:
// sim/sensing.hpp) is simulate()'s: batch_supports() says which.
#include <span>
#include <string>

#include "biped/sim/closed_loop.hpp"

namespace biped {

// What a run in lanes gives: simulate()'s status, reason, last sample's time
// and step, and every metric (RunMetrics: the accumulator of
// sim/metrics_core.hpp, written once for both paths).
struct BatchRunResult {
  RunStatus status = RunStatus::Completed;
  std::string reason;
  double end_time_s = 0.0;
  std::size_t steps = 0;
  RunMetrics metrics;
  bool ok() const { return status == RunStatus::Completed; }
};

// The same members of a simulate() result (what the scalar path reports).
BatchRunResult batch_result_of(const RunResult& r);

// True when simulate_batch() runs this controller under these options.
bool batch_supports(const Controller& controller, const SimOptions& opt);

// Whether campaigns take their samples four at a time: on unless the
// environment says BIPED_BATCH=off (the one-robot path, for comparisons), and
// on GCC x86-64 builds only when the CPU has the x86-64-v3 (AVX2) build of the
// lane kernels (the SSE2 lowering of 4-wide vectors is slower than one robot at
// a time). A campaign's summary.json records the path that ran ("engine").
bool batch_enabled();

// The lanes of a batch: 8 on the x86-64-v4 path (AVX-512), else 4
// (numerics/fast_math.hpp, VectorPath; every width gives the same bits).
int batch_width();
inline constexpr int kMaxBatchWidth = 8;

// Runs the controller on plants.size() (1..batch_width()) robots: the same nominal model,
// reference table (of `gait` at opt.dt_s, with midpoints), initial state and
// options, robot i on *plants[i], its result into out[i]. Throws
// std::invalid_argument when !batch_supports(controller, opt), for a table
// that does not serve the run, or for 0 or more than batch_width() plants.
void simulate_batch(const Model& nominal, const ReferenceTable& table, const Controller& controller,
                    std::span<const TruePlant* const> plants, const InitialState& x0, const SimOptions& opt,
                    std::span<BatchRunResult> out);

}  // namespace biped
