// biped._mc: one shard of a Monte Carlo campaign, run by the library's thread
// pool with the GIL released, as the text of its samples.csv (the CLI's format,
// %.17g: every double reads back exactly). biped.mc (python/biped/_mc.py)
// parses it, and merges shards run on dask workers, as `biped mc-merge` does.
#include <fmt/format.h>

#include <atomic>

#include "bindings.hpp"
#include "biped/campaign/campaign.hpp"
#include "py_scenario.hpp"

namespace biped::py_bind {
namespace {

std::string mc_shard(const PyScenario& ps, std::uint64_t runs, unsigned threads, const py::object& seed,
                     std::uint64_t shard_i, std::uint64_t shard_n, bool header) {
  if (ps.kind() != ScenarioKind::Campaign)
    throw py::value_error(fmt::format("{}: not a Monte Carlo campaign: it needs a campaign: {{runs: N, seed: S}} section "
                                      "(docs/MONTE_CARLO.md)",
                                      ps.source()));
  campaign::Campaign c = ps.campaign();
  if (!seed.is_none()) c.seed = seed.cast<std::uint64_t>();
  if (runs > campaign::kMaxRuns)
    throw py::value_error(fmt::format("runs: must be an integer in 1..{}, got {}", campaign::kMaxRuns, runs));
  if (threads < 1 || threads > 256) throw py::value_error(fmt::format("threads: must be in 1..256, got {}", threads));
  if (shard_n < 1 || shard_i >= shard_n)
    throw py::value_error(fmt::format("shard: must be i/N with 0 <= i < N, got {}/{}", shard_i, shard_n));
  campaign::RunOptions ro;
  ro.runs = runs == 0 ? c.runs : runs;
  ro.threads = threads;
  ro.shard = {shard_i, shard_n};
  std::string text = header ? campaign::samples_csv_header(campaign::value_paths(c), c.controllers, c.metrics()) : "";
  ro.on_row = [&](const campaign::SampleRow& r) { text += campaign::samples_csv_row(r); };  // one thread at a time
  // Ctrl-C: the coordinating thread (this one) looks at Python's signals about every
  // 0.2 s; a KeyboardInterrupt stops the campaign at a sample boundary and is raised.
  std::atomic<bool> stop{false};
  bool interrupted = false;
  ro.stop = &stop;
  ro.progress = [&](std::uint64_t, std::uint64_t, double) {
    py::gil_scoped_acquire gil;
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop = true;
    }
  };
  {
    py::gil_scoped_release nogil;
    campaign::run_campaign(c, ro);
  }
  if (interrupted) throw py::error_already_set();
  return text;
}

}  // namespace

void bind_mc(py::module_& m) {
  m.def("_mc_shard", &mc_shard, py::arg("scenario"), py::arg("runs") = 0, py::arg("threads") = 1,
        py::arg("seed") = py::none(), py::arg("shard_i") = 0, py::arg("shard_n") = 1, py::arg("header") = true,
        "samples.csv of shard shard_i/shard_n (runs 0: the campaign's; seed None: the campaign's).");
  m.def(
      "_campaign_runs", [](const PyScenario& ps) { return ps.campaign().runs; }, py::arg("scenario"),
      "campaign.runs of a campaign scenario.");
}

}  // namespace biped::py_bind
