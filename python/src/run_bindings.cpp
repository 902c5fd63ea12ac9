// biped.run: a scenario's controllers (the file's and those passed in) run by
// the library with the GIL released; each controller's recorded samples are
// numpy views on the C++ result (no copy), kept alive by the arrays themselves.
#include <fmt/format.h>

#include <atomic>
#include <memory>

#include "bindings.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_output.hpp"
#include "interrupt.hpp"
#include "py_scenario.hpp"
#include "python_controller.hpp"
#include "view_bindings.hpp"

namespace biped::py_bind {
namespace {

using Owner = std::shared_ptr<const void>;

// A read-only view of `rows` records `stride` bytes apart, each `cols` doubles
// from `first` (cols 0: one double per record, a 1-d array).
py::array view(const Owner& owner, const double* first, std::size_t rows, std::size_t cols, std::size_t stride) {
  py::capsule base(new Owner(owner), [](void* p) { delete static_cast<Owner*>(p); });
  const auto n = static_cast<py::ssize_t>(rows);
  const auto s = static_cast<py::ssize_t>(stride);
  py::array a = cols == 0 ? py::array(py::dtype::of<double>(), {n}, {s}, first, base)
                          : py::array(py::dtype::of<double>(), {n, static_cast<py::ssize_t>(cols)},
                                      {s, static_cast<py::ssize_t>(sizeof(double))}, first, base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// One controller's run: arrays (views where the record holds them), metrics, status.
struct ControllerResult {
  std::string name, kind, status, reason;
  bool walking = false;
  // None where a kind of run has no such record (walking: s; a single step: step, tau_phase).
  py::object t = py::none(), q = py::none(), dq = py::none(), q_ref = py::none(), e = py::none(), tau = py::none(),
             s = py::none(), grf = py::none(), hip = py::none(), swing_foot = py::none(), step = py::none(),
             tau_phase = py::none();
  py::object metrics = py::none();  // the controller's entry of summary.json (walking: the walk's summary.json)
  std::string steps_csv;            // walking: steps.csv, parsed by the Python side into `steps`
};

ControllerResult single_step_result(const std::shared_ptr<const ScenarioResult>& all, std::size_t i) {
  const ControllerRun& run = all->runs[i];
  const auto& smp = run.result.trajectory.samples;
  ControllerResult r;
  r.name = run.spec.name;
  r.kind = run.spec.kind;
  r.status = to_string(run.result.status);
  r.reason = run.result.reason;
  r.metrics = to_python(io::metrics_json(run));
  static const Sample empty{};
  const Sample& s0 = smp.empty() ? empty : smp.front();
  const std::size_t n = smp.size();
  auto col = [&](const double* p, std::size_t cols) { return view(all, p, n, cols, sizeof(Sample)); };
  r.t = col(&s0.t, 0);
  r.q = col(s0.q.data(), 5);
  r.dq = col(s0.dq.data(), 5);
  r.q_ref = col(s0.qd.data(), 5);
  r.tau = col(s0.tau_q.data() + 1, 4);
  r.s = col(s0.s.data(), 4);
  r.grf = col(s0.grf.data(), 2);
  r.hip = col(s0.hip.data(), 2);
  r.swing_foot = col(s0.swing_foot.data(), 2);
  py::array_t<double> e({static_cast<py::ssize_t>(n), py::ssize_t{4}});
  auto ev = e.mutable_unchecked<2>();
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 4; ++j) ev(static_cast<py::ssize_t>(k), j) = smp[k].q[j + 1] - smp[k].qd[j + 1];
  r.e = e;
  return r;
}

ControllerResult walk_result(const WalkScenario& one, const std::shared_ptr<const WalkRun>& run) {
  const WalkResult& w = run->result;
  ControllerResult r;
  r.walking = true;
  r.name = one.controllers.front().name;
  r.kind = one.controllers.front().kind;
  r.status = to_string(w.status);
  r.reason = w.reason;
  r.metrics = to_python(walk_summary_json(one, w));
  r.steps_csv = walk_steps_csv(w);
  static const WalkRow empty{};
  const WalkRow& r0 = w.rows.empty() ? empty : w.rows.front();
  const std::size_t n = w.rows.size();
  auto col = [&](const double* p, std::size_t cols) { return view(run, p, n, cols, sizeof(WalkRow)); };
  r.t = col(&r0.t, 0);
  r.tau_phase = col(&r0.tau, 0);
  r.q = col(r0.q.data(), 5);
  r.dq = col(r0.dq.data(), 5);
  r.tau = col(r0.u.data(), 4);
  r.e = col(r0.y.data(), 4);
  r.grf = col(r0.grf.data(), 2);
  r.hip = col(r0.hip.data(), 2);
  r.swing_foot = col(r0.swing_foot.data(), 2);
  py::array_t<double> ref({static_cast<py::ssize_t>(n), py::ssize_t{4}});
  py::array_t<int> step(static_cast<py::ssize_t>(n));
  auto rv = ref.mutable_unchecked<2>();
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < 4; ++j) rv(static_cast<py::ssize_t>(k), j) = w.rows[k].q[j + 1] - w.rows[k].y[j];
    step.mutable_at(static_cast<py::ssize_t>(k)) = w.rows[k].step;
  }
  r.q_ref = ref;
  r.step = step;
  return r;
}

// One entry of `controllers=`: a kind name, (kind, params), a file's entry as a
// dict, or a Python controller object; `index` is the place it takes in the list.
ControllerSpec controller_entry(const std::string& name, const py::handle& v, std::size_t index,
                                const std::string& source) {
  YAML::Node node;
  if (py::isinstance<py::str>(v)) {
    node = YAML::Node(YAML::NodeType::Map);
    node["kind"] = v.cast<std::string>();
  } else if (py::isinstance<py::tuple>(v) && py::len(v) == 2 && py::isinstance<py::str>(v[py::int_(0)])) {
    const std::string kind = v[py::int_(0)].cast<std::string>();
    const ControllerType* t = find_controller_type(kind);
    node = YAML::Node(YAML::NodeType::Map);
    node["kind"] = kind;
    const std::string key = t ? t->params_key : kind;
    node[key] = to_yaml(v[py::int_(1)], fmt::format("controllers[{}].{}", index, key), source);
  } else if (py::isinstance<py::dict>(v)) {
    node = to_yaml(v, fmt::format("controllers[{}]", index), source);
  } else {
    return python_controller_spec(name, py::reinterpret_borrow<py::object>(v));
  }
  if (!node["name"]) node["name"] = name;
  io::yaml::Problems p;
  auto spec = io::read_one_controller(p, node, fmt::format("controllers[{}]", index));
  p.throw_if_any(source);
  if (spec && spec->name != name)
    throw py::value_error(
        fmt::format("controllers[{}]: its entry names it {}", io::yaml::quoted(name), io::yaml::quoted(spec->name)));
  return *spec;
}

std::vector<ControllerSpec> extra_controllers(const py::object& controllers, std::size_t first_index,
                                              const std::string& source) {
  std::vector<ControllerSpec> out;
  if (controllers.is_none()) return out;
  if (!py::isinstance<py::dict>(controllers))
    throw py::type_error("controllers: must be a dict {name: controller}, got " + short_repr(controllers));
  for (const auto& [k, v] : controllers.cast<py::dict>()) {
    if (!py::isinstance<py::str>(k)) throw py::type_error("controllers: names must be strings, got " + short_repr(k));
    out.push_back(controller_entry(k.cast<std::string>(), v, first_index + out.size(), source));
  }
  return out;
}

template <typename Specs>
bool any_python(const Specs& controllers) {
  for (const auto& c : controllers)
    if (c.kind == kPythonKind) return true;
  return false;
}

py::dict run(const PyScenario& ps, const py::object& controllers) {
  py::dict out;
  py::dict results;
  if (ps.kind() == ScenarioKind::Campaign)
    throw py::value_error(
        fmt::format("{}: a Monte Carlo campaign (it has a campaign: section): run it with biped.mc", ps.source()));
  if (ps.kind() == ScenarioKind::SingleStep) {
    Scenario sc = ps.single_step();
    for (auto& c : extra_controllers(controllers, sc.controllers.size(), ps.source()))
      sc.controllers.push_back(std::move(c));
    std::atomic<bool> stop{false};
    sc.sim.stop = &stop;  // Ctrl-C (interrupt.hpp)
    const auto all = run_interruptible(stop, any_python(sc.controllers),
                                       [&] { return std::make_shared<ScenarioResult>(run_scenario(sc)); });
    for (std::size_t i = 0; i < all->runs.size(); ++i)
      results[py::str(all->runs[i].spec.name)] = single_step_result(all, i);
    out["summary"] = to_python(io::summary_json(*all));
    out["wall_time_s"] = all->wall_time_s;
    out["name"] = sc.name;
    out["write"] = single_step_writer(all, sc);
  } else {
    WalkScenario sc = ps.walking();
    for (auto& c : extra_controllers(controllers, sc.controllers.size(), ps.source()))
      sc.controllers.push_back(std::move(c));
    if (const auto pr = sc.problems(); !pr.empty()) throw io::ScenarioError(ps.source(), pr);
    std::vector<WalkPart> walks;
    for (std::size_t i = 0; i < sc.controllers.size(); ++i) {
      WalkScenario one = sc.only(i);
      std::atomic<bool> stop{false};
      one.walk.stop = &stop;  // Ctrl-C (interrupt.hpp)
      const auto w = run_interruptible(stop, any_python(one.controllers),
                                       [&] { return std::make_shared<WalkRun>(run_walk(one)); });
      results[py::str(one.controllers.front().name)] = walk_result(one, w);
      walks.emplace_back(one, w);
    }
    out["name"] = sc.name;
    out["write"] = walk_writer(std::move(walks));
  }
  out["controllers"] = results;
  out["walking"] = ps.kind() == ScenarioKind::Walking;
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<ControllerResult>(m, "ControllerResult", R"(One controller's run (biped.run(...).controllers[name]).

Arrays, one row per recorded sample (relative angles, SI units):
  t (N,), q (N,5), dq (N,5), q_ref (N,5), e = q - q_ref of joints 1..4 (N,4),
  tau = u1..u4 (N,4), s (N,4) sliding variable, grf (N,2), hip (N,2), swing_foot (N,2).
Walking: q_ref and e are the output reference and error of joints 1..4 (N,4), step (N,)
and tau_phase (N,) the step index and phase, and `steps` the per-step table (steps.csv).
t, q, dq, tau, s, grf, hip, swing_foot (and q_ref in a single step; e in a walk) are
read-only views on the C++ result; the others are computed copies.
metrics: the controller's entry of summary.json (walking: the walk's summary.json).)")
      .def_readonly("name", &ControllerResult::name)
      .def_readonly("kind", &ControllerResult::kind)
      .def_readonly("status", &ControllerResult::status)
      .def_readonly("reason", &ControllerResult::reason)
      .def_readonly("walking", &ControllerResult::walking)
      .def_readonly("t", &ControllerResult::t)
      .def_readonly("q", &ControllerResult::q)
      .def_readonly("dq", &ControllerResult::dq)
      .def_readonly("q_ref", &ControllerResult::q_ref)
      .def_readonly("e", &ControllerResult::e)
      .def_readonly("tau", &ControllerResult::tau)
      .def_readonly("s", &ControllerResult::s)
      .def_readonly("grf", &ControllerResult::grf)
      .def_readonly("hip", &ControllerResult::hip)
      .def_readonly("swing_foot", &ControllerResult::swing_foot)
      .def_readonly("step", &ControllerResult::step)
      .def_readonly("tau_phase", &ControllerResult::tau_phase)
      .def_readonly("metrics", &ControllerResult::metrics)
      .def_readonly("steps_csv", &ControllerResult::steps_csv)
      .def("__repr__", [](const ControllerResult& r) {
        return fmt::format("<biped.ControllerResult {} ({}): {}, {} samples>", r.name, r.kind, r.status, py::len(r.t));
      });
  m.def("_run", &run, py::arg("scenario"), py::arg("controllers") = py::none(),
        "Runs every controller of the scenario and of `controllers`; see biped.run.");
}

}  // namespace biped::py_bind
