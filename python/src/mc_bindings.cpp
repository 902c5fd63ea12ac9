// biped._mc: one shard of a Monte Carlo campaign, run by the library's thread
// pool with the GIL released, as samples.csv's columns (each row appended to one
// buffer per column as it arrives: 8 bytes per number, where the file's text and
// its parse took 10-13 KB per sample) or as the text of samples.csv itself (the
// CLI's format, %.17g). biped.mc (python/biped/_mc.py) makes the table, and
// merges shards run on dask workers in index order, as `biped mc-merge` does.
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "bindings.hpp"
#include "biped/campaign/campaign.hpp"
#include "py_scenario.hpp"

namespace biped::py_bind {
namespace {

inline constexpr unsigned kMaxThreads = 256;  // as `biped mc --threads`

// A shard's rows as samples.csv's columns: index, the sampled values, then per
// controller status, the metrics, contact_valid and reason. Each value is what
// parsing the file's text gives (biped._result.table): a number %.17g reads back
// exactly, a NaN as the plain NaN of its sign, a text with its line breaks as
// spaces (the file's csv_field does that).
class Columns {
 public:
  Columns(const campaign::Campaign& c, std::uint64_t expected) {
    names_.push_back("index");
    const auto paths = campaign::value_paths(c);
    for (const auto& p : paths) add_column(p, false);
    for (const auto& name : c.controllers) {
      add_column(name + ".status", true);
      for (const auto& m : c.metrics().names) add_column(name + "." + m, false);
      add_column(name + ".contact_valid", false);
      add_column(name + ".reason", true);
    }
    // Reserved for up to 65 536 rows, doubling beyond (a billion-run campaign reserves nothing huge).
    const auto rows = static_cast<std::size_t>(std::min<std::uint64_t>(expected, 1u << 16));
    index_.reserve(rows);
    for (auto& v : numbers_) v.reserve(rows);
    for (auto& v : texts_) v.reserve(rows);
  }

  void add(const campaign::SampleRow& r) {  // one thread at a time (RunOptions::on_row)
    index_.push_back(static_cast<std::int64_t>(r.index));
    std::size_t n = 0, t = 0;
    for (double v : r.values) numbers_.at(n++).push_back(as_parsed(v));
    for (const auto& cr : r.controllers) {
      texts_.at(t++).push_back(one_line(cr.status));
      for (double m : cr.metrics) numbers_.at(n++).push_back(as_parsed(m));
      numbers_.at(n++).push_back(cr.contact_valid ? 1.0 : 0.0);
      texts_.at(t++).push_back(one_line(cr.reason));
    }
  }

  // (names, columns): int64 and float64 numpy arrays owning the buffers (no copy),
  // lists of str for the texts (one str object per distinct text). Empties this.
  py::tuple to_python() {
    py::list cols;
    cols.append(owned(std::move(index_)));
    std::unordered_map<std::string, py::object> seen;  // a default py::object is null
    std::size_t n = 0, t = 0;
    for (const bool text : is_text_) {
      if (!text) {
        cols.append(owned(std::move(numbers_[n++])));
        continue;
      }
      std::vector<std::string> col = std::move(texts_[t++]);
      py::list l(col.size());
      for (std::size_t k = 0; k < col.size(); ++k) {
        auto it = seen.try_emplace(col[k]).first;
        if (!it->second) it->second = py::str(it->first);
        l[k] = it->second;
      }
      cols.append(l);
    }
    return py::make_tuple(names_, cols);
  }

 private:
  void add_column(const std::string& name, bool text) {
    names_.push_back(one_line(name));
    is_text_.push_back(text);
    if (text)
      texts_.emplace_back();
    else
      numbers_.emplace_back();
  }
  static std::string one_line(std::string s) {
    for (auto& ch : s)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return s;
  }
  static double as_parsed(double v) {  // float("nan") / float("-nan"): the payload is not written
    return std::isnan(v) ? std::copysign(std::numeric_limits<double>::quiet_NaN(), v) : v;
  }
  template <typename T>
  static py::array owned(std::vector<T>&& v) {
    auto* p = new std::vector<T>(std::move(v));
    py::capsule base(p, [](void* q) { delete static_cast<std::vector<T>*>(q); });
    return py::array_t<T>(static_cast<py::ssize_t>(p->size()), p->data(), base);
  }

  std::vector<std::string> names_;
  std::vector<bool> is_text_;  // of the columns after index
  std::vector<std::int64_t> index_;
  std::vector<std::vector<double>> numbers_;
  std::vector<std::vector<std::string>> texts_;
};

// Shard shard_i/shard_n as the text of samples.csv (columns false) or as
// Columns::to_python (columns true). The arguments were checked by biped.mc;
// the checks here keep the extension safe on its own.
py::object mc_shard(const PyScenario& ps, std::uint64_t runs, unsigned threads, const py::object& seed,
                    std::uint64_t shard_i, std::uint64_t shard_n, bool header, bool columns, const py::object& poll) {
  if (ps.kind() != ScenarioKind::Campaign)
    throw py::value_error(
        fmt::format("{}: not a Monte Carlo campaign: it needs a campaign: {{runs: N, seed: S}} section "
                    "(docs/MONTE_CARLO.md)",
                    ps.source()));
  campaign::Campaign c = ps.campaign();
  if (!seed.is_none()) c.seed = seed.cast<std::uint64_t>();
  if (runs > campaign::kMaxRuns)
    throw py::value_error(fmt::format("runs: must be an integer in 1..{}, got {}", campaign::kMaxRuns, runs));
  if (threads < 1 || threads > kMaxThreads)
    throw py::value_error(fmt::format("threads: must be in 1..{}, got {}", kMaxThreads, threads));
  if (shard_n < 1 || shard_i >= shard_n)
    throw py::value_error(fmt::format("shard: must be i/N with 0 <= i < N, got {}/{}", shard_i, shard_n));
  campaign::RunOptions ro;
  ro.runs = runs == 0 ? c.runs : runs;
  ro.threads = threads;
  ro.shard = {shard_i, shard_n};
  std::string text;
  std::optional<Columns> cols;
  if (columns) {
    cols.emplace(c, ro.shard.size(ro.runs));
    ro.on_row = [&](const campaign::SampleRow& r) { cols->add(r); };  // one thread at a time
  } else {
    if (header) text = campaign::samples_csv_header(campaign::value_paths(c), c.controllers, c.metrics());
    ro.on_row = [&](const campaign::SampleRow& r) { text += campaign::samples_csv_row(r); };
  }
  // Ctrl-C: the coordinating thread (this one) looks at Python's signals about every
  // 0.2 s; a KeyboardInterrupt stops the campaign at a sample boundary and is raised.
  // `poll` (a dask worker's shard): true when the client gave the shard up; it stops
  // the same way and returns None. Nothing may be thrown from here (workers are running).
  std::atomic<bool> stop{false};
  bool interrupted = false, abandoned = false;
  ro.stop = &stop;
  ro.progress = [&](std::uint64_t, std::uint64_t, double) {
    py::gil_scoped_acquire gil;
    if (interrupted || abandoned) return;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
    } else if (!poll.is_none()) {
      try {
        abandoned = poll().cast<bool>();
      } catch (py::error_already_set&) {  // a scheduler out of reach: the shard goes on
      } catch (const py::cast_error&) {
      }
    }
    if (interrupted || abandoned) stop = true;
  };
  {
    py::gil_scoped_release nogil;
    campaign::run_campaign(c, ro);
  }
  if (interrupted) throw py::error_already_set();
  if (abandoned) return py::none();
  if (columns) return cols->to_python();
  return py::str(text);
}

}  // namespace

void bind_mc(py::module_& m) {
  m.def("_mc_shard", &mc_shard, py::arg("scenario"), py::arg("runs") = 0, py::arg("threads") = 1,
        py::arg("seed") = py::none(), py::arg("shard_i") = 0, py::arg("shard_n") = 1, py::arg("header") = true,
        py::arg("columns") = false, py::arg("poll") = py::none(),
        "Shard shard_i/shard_n (runs 0: the campaign's; seed None: the campaign's): samples.csv's text, or "
        "with columns=True (names, columns) of its columns (numpy arrays; lists of str for the texts).");
  m.def(
      "_campaign_runs", [](const PyScenario& ps) { return ps.campaign().runs; }, py::arg("scenario"),
      "campaign.runs of a campaign scenario.");
  m.attr("_MAX_RUNS") = campaign::kMaxRuns;
  m.attr("_MAX_THREADS") = kMaxThreads;
}

}  // namespace biped::py_bind
