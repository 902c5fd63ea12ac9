// The closed loop of up to eight robots per step, one per lane (sim/batch.hpp).
// Every function below is the lane form of the one-robot code it names, the
// same IEEE operations in the same order, so each lane rounds as simulate()
// does. This file is compiled with -ffp-contract=off (no fused multiply-add in
// its x86-64-v3 build) and -fno-trapping-math (selects as blends); with GCC on
// x86-64 the run is built for x86-64-v3 and for the baseline, chosen by
// active_vector_path() as the other vector kernels (numerics/fast_math.hpp).
// Everything the run calls on lanes is inline (BIPED_KERNEL): a vector
// argument never crosses a call between the two builds.
#include "biped/sim/batch.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include "biped/control/adaptive_smc.hpp"
#include "biped/control/ctc.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/control/laws.hpp"
#include "biped/control/super_twisting.hpp"
#include "biped/model/dynamics_kernel.hpp"
#include "biped/numerics/fast_math.hpp"
#include "biped/numerics/lanes.hpp"
#include "biped/numerics/spd_solve.hpp"
#include "biped/sim/contact.hpp"
#include "biped/sim/stepper.hpp"

namespace biped {

BatchRunResult batch_result_of(const RunResult& r) {
  BatchRunResult b;
  b.status = r.status;
  b.reason = r.reason;
  b.end_time_s = r.end_time_s;
  b.steps = r.steps;
  b.metrics = r.metrics;
  return b;
}

bool batch_supports(const Controller& controller, const SimOptions& opt) {
  // The lanes take RK4's fixed steps, in continuous and sampled mode: an
  // adaptive integrator's run is simulate()'s, one robot at a time.
  if (opt.stop_on_contact_violation || opt.integrator != Integrator::Rk4) return false;
  // Sensors, motors and joint friction (sim/sensing.hpp) are the one-robot path's.
  if (opt.sensing.active() || opt.actuation.active()) return false;
  // So are pushes (sim/environment.hpp): the lanes' plant has no external force.
  if (!opt.pushes.empty()) return false;
  return controller.lane_law() != LaneLaw::None;  // the kind's declared capability (control/laws.hpp)
}

bool batch_enabled() {
  static const bool on = [] {
    const char* env = std::getenv("BIPED_BATCH");
    if (env && std::strcmp(env, "off") == 0) return false;
#if BIPED_HAVE_V3_PATH
    return uses_v3_kernels(active_vector_path());
#else
    return true;
#endif
  }();
  return on;
}

namespace {

// The engine at each width (sim/batch_lanes.inc): four lanes (the x86-64-v3
// build, AVX2, and the baseline one) and eight (the x86-64-v4 build, AVX-512).
namespace w4 {
using D = lanes::Lane4;
using Bits = fast_math::Block4Bits;
constexpr int kL = 4;
// GCC aligns a 32-byte vector type to 32 bytes in the x86-64-v3 build but to 16
// in the baseline one, so lane data that the baseline code allocates asks for
// 32 explicitly: the AVX2 build loads it with aligned moves.
constexpr std::size_t kLaneAlign = 32;
#include "batch_lanes.inc"
}  // namespace w4
namespace w8 {
using D = lanes::Lane8;
using Bits = fast_math::Block8Bits;
constexpr int kL = 8;
constexpr std::size_t kLaneAlign = 64;
#include "batch_lanes.inc"
}  // namespace w8

void run_batch_base(const w4::Batch& b, const InitialState& x0, BatchRunResult* out) { w4::run_batch_body(b, x0, out); }
#if BIPED_HAVE_V3_PATH
BIPED_TARGET_V3 void run_batch_v3(const w4::Batch& b, const InitialState& x0, BatchRunResult* out) {
  w4::run_batch_body(b, x0, out);
}
BIPED_TARGET_V4 void run_batch_v4(const w8::Batch& b, const InitialState& x0, BatchRunResult* out) {
  w8::run_batch_body(b, x0, out);
}
#endif

}  // namespace

int batch_width() { return active_vector_path() == VectorPath::X86_64_V4 ? 8 : 4; }

void simulate_batch(const Model& nominal, const ReferenceTable& table, const Controller& controller,
                    std::span<const TruePlant* const> plants, const InitialState& x0, const SimOptions& opt,
                    std::span<BatchRunResult> out) {
  if (!batch_supports(controller, opt)) throw std::invalid_argument("simulate_batch: not a batch run");
  if (plants.empty() || plants.size() > static_cast<std::size_t>(batch_width()) || out.size() < plants.size())
    throw std::invalid_argument(
        fmt::format("simulate_batch: 1 to {} plants (the lanes), a result for each", batch_width()));
  const auto pr = opt.problems("sim.");
  if (!pr.empty()) throw std::invalid_argument("invalid simulation options: " + pr.front());
  const auto n_steps = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
  if (!table.serves(opt.dt_s, n_steps, opt.mode == SimMode::Continuous))
    throw std::invalid_argument("simulate_batch: the table does not serve the run");
#if BIPED_HAVE_V3_PATH
  if (active_vector_path() == VectorPath::X86_64_V4) {
    w8::Batch b;
    w8::fill_batch(b, nominal, table, controller, plants, opt);
    return run_batch_v4(b, x0, out.data());
  }
#endif
  w4::Batch b;
  w4::fill_batch(b, nominal, table, controller, plants, opt);
#if BIPED_HAVE_V3_PATH
  if (active_vector_path() == VectorPath::X86_64_V3) return run_batch_v3(b, x0, out.data());
#endif
  run_batch_base(b, x0, out.data());
}

}  // namespace biped
