#include "biped/tune/evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"
#include "biped/sim/batch.hpp"

namespace biped::tune {

namespace {

double worst_or_joint(const Vec4& v, int joint) { return joint < 0 ? v.maxCoeff() : v[joint]; }

// A robot's run (one robot's or its lane's: the same bits), its constraints
// checked in the order a reader would look.
RobotRun robot_run(const BatchRunResult& run, const Constraints& c, std::uint64_t k) {
  RobotRun r;
  r.metrics = run.metrics;
  r.completed = run.ok();
  const RunMetrics& m = run.metrics;
  if (!r.completed)
    r.why = fmt::format("robot {}: {} at t = {:.4g} s ({})", k, to_string(run.status), run.end_time_s, run.reason);
  else if (c.contact_valid && !m.contact_valid)
    r.why = fmt::format("robot {}: stance contact violated first at t = {:.4g} s", k, m.first_contact_violation_t);
  else if (!(m.max_abs_torque.maxCoeff() <= c.max_torque_Nm))
    r.why = fmt::format("robot {}: peak torque {:.4g} N m above max_torque_Nm {:.4g}", k, m.max_abs_torque.maxCoeff(),
                        c.max_torque_Nm);
  return r;
}

}  // namespace

double metric_value(const RunMetrics& m, const std::string& metric, int joint) {
  if (metric == "max_abs_error") return worst_or_joint(m.max_abs_error, joint);
  if (metric == "rms_error") return worst_or_joint(m.rms_error, joint);
  if (metric == "final_abs_error") return worst_or_joint(m.final_abs_error, joint);
  if (metric == "max_abs_torque") return worst_or_joint(m.max_abs_torque, joint);
  if (metric == "chattering") return worst_or_joint(m.chattering, joint);
  if (metric == "ise") return m.ise;
  if (metric == "itae") return m.itae;
  if (metric == "energy_J") return m.energy_J;
  if (metric == "ankle_drift") return m.ankle_drift;
  if (metric == "max_friction_ratio") return m.max_friction_ratio;
  throw std::invalid_argument("tune: unknown metric '" + metric + "'");
}

double reduce(Statistic s, std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  switch (s) {
    case Statistic::Mean: {
      double sum = 0.0;
      for (const double x : v) sum += x;  // in robot order sorted: the same sum for any thread count
      return sum / static_cast<double>(v.size());
    }
    case Statistic::P50: return campaign::percentile(v, 0.50);
    case Statistic::P95: return campaign::percentile(v, 0.95);
    case Statistic::Max: return v.back();
  }
  return std::nan("");
}

Evaluator::Evaluator(const TuneProblem& p, unsigned threads) : p_(p), threads_(std::max(1u, threads)) {}

campaign::Campaign Evaluator::with(const std::vector<double>& x) const {
  const TuneSpec& s = p_.spec;
  if (x.size() != s.parameters.size())
    throw std::invalid_argument(fmt::format("tune: {} values for {} parameters", x.size(), s.parameters.size()));
  campaign::Campaign c = p_.campaign;
  const auto body = [&](schema::Visitor& v) { schema::describe(v, c.base); };
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::string problem = schema::set_number(body, "controllers[0]." + s.parameters[i].key, x[i]);
    if (!problem.empty()) throw std::invalid_argument("tune: " + problem);
  }
  return c;
}

Scenario Evaluator::robot_scenario(const std::vector<double>& x, std::uint64_t k) const {
  return campaign::sample_scenario(with(x), k);
}

Evaluation Evaluator::evaluate(const std::vector<double>& x, std::vector<RobotRun>* out) const {
  const TuneSpec& s = p_.spec;
  const campaign::Campaign c = with(x);
  const std::uint64_t n = s.robots;
  std::vector<RobotRun> runs(n);
  // Robots taken from an atomic counter; each result lands at its own index,
  // so nothing below depends on the thread count.
  std::atomic<std::uint64_t> next{0};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  // The robots of a campaign that runs in lanes (sim/batch.hpp) are taken
  // batch_width() at a time; a robot that cannot (its scenario is not valid)
  // and every robot of any other campaign is run alone, which gives the same bits.
  const bool in_lanes = campaign::runs_in_lanes(c);
  const std::uint64_t group = in_lanes ? static_cast<std::uint64_t>(batch_width()) : 1;
  auto work = [&] {
    ReferenceCache cache;
    campaign::LaneShared shared;
    campaign::LaneSample lane[kMaxBatchWidth];
    std::uint64_t index[kMaxBatchWidth];
    const auto one_robot = [&](std::uint64_t k) {
      Scenario sc = campaign::sample_scenario(c, k);
      sc.sim.record = false;
      const ScenarioResult res = run_scenario(sc, &cache);
      runs[k] = robot_run(batch_result_of(res.runs.front().result), s.constraints, k);
    };
    try {
      for (std::uint64_t k; !failed.load() && (k = next.fetch_add(group)) < n;) {
        if (!in_lanes) {
          one_robot(k);
          continue;
        }
        const auto m = static_cast<std::size_t>(std::min(group, n - k));
        for (std::size_t i = 0; i < m; ++i) index[i] = k + i;
        campaign::run_samples_in_lanes(c, std::span<const std::uint64_t>(index, m), cache, shared,
                                       std::span<campaign::LaneSample>(lane, m));
        for (std::size_t i = 0; i < m; ++i) {
          if (lane[i].in_lanes)
            runs[k + i] = robot_run(lane[i].runs.front(), s.constraints, k + i);
          else
            one_robot(k + i);
        }
      }
    } catch (...) {
      if (!failed.exchange(true)) error = std::current_exception();
    }
  };
  const unsigned nt = static_cast<unsigned>(std::min<std::uint64_t>(threads_, n));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < nt; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  Evaluation e;
  e.x = x;
  for (const RobotRun& r : runs)
    if (!r.why.empty()) {
      if (e.violating == 0) e.why = r.why;
      ++e.violating;
    }
  e.feasible = e.violating == 0;
  if (e.feasible) {
    for (const Objective& o : s.objectives) {
      std::vector<double> v;
      v.reserve(n);
      for (const RobotRun& r : runs) v.push_back(metric_value(r.metrics, o.metric, o.joint));
      e.objectives.push_back(reduce(o.statistic, std::move(v)));
    }
    // A metric that is not finite on a completed run (no sample with F_y > 0 for the friction ratio) is no cost.
    if (!std::all_of(e.objectives.begin(), e.objectives.end(), [](double v) { return std::isfinite(v); })) {
      e.feasible = false;
      e.violating = n;
      e.why = "an objective is not finite";
    }
  }
  if (!e.feasible)
    e.objectives.assign(s.objectives.size(),
                        kPenalty * (1.0 + static_cast<double>(e.violating) / static_cast<double>(n)));
  if (out) *out = std::move(runs);
  return e;
}

}  // namespace biped::tune
