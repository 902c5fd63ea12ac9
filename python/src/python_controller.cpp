#include "python_controller.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "biped/io/yaml_read.hpp"

namespace biped::py_bind {
namespace {

// What compute() receives as `ref`: the reference sample at this instant (a copy).
struct PyReference {
  GaitSample s;
  RelativeDynamics nominal;  // H_q, B_q, G_q of the nominal model at the plant's state
};

py::array_t<double> vec5(const Vec5& v) {
  py::array_t<double> a(5);
  std::copy(v.data(), v.data() + 5, a.mutable_data());
  return a;
}

class PythonController final : public Controller {
 public:
  PythonController(std::shared_ptr<PyObjectHandle> h, std::string name) : h_(std::move(h)), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  int state_size() const override { return 0; }
  // The start of a run: the object's reset(), when it has one.
  void initial_state(std::span<double>) const override {
    py::gil_scoped_acquire gil;
    call(
        [&] {
          if (py::hasattr(h_->obj, "reset")) h_->obj.attr("reset")();
        },
        "reset()");
  }
  void compute(const ControlContext& ctx, std::span<const double>, ControlOutput& out,
               std::span<double>) const override {
    Vec4 u;
    {
      py::gil_scoped_acquire gil;
      call(
          [&] {
            const py::object r =
                h_->obj.attr("compute")(ctx.t, vec5(*ctx.q), vec5(*ctx.dq), PyReference{*ctx.ref, *ctx.nominal});
            if (const NumbersProblem p = read_numbers(r, 4, u.data()))
              throw std::invalid_argument(fmt::format("must return 4 torques (u1..u4, N m), got {}{}", short_repr(r),
                                                      p.shape ? "" : fmt::format(": [{}] is not a number", p.index)));
          },
          "compute()");
    }
    out = ControlOutput{};
    out.tau_q.tail<4>() = u;  // no ankle torque
    // The commanded acceleration under the nominal model (what the observer metrics compare with).
    const RelativeDynamics& n = *ctx.nominal;
    out.U = n.H.ldlt().solve(out.tau_q - n.B - n.G);
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<PythonController>(h_, name_); }

 private:
  // A Python exception, or a bad return value, as a C++ exception naming the controller
  // (the run stops; biped.run raises it as RuntimeError with this message). KeyboardInterrupt,
  // SystemExit (what is not an Exception) pass unchanged: they are not the controller's failure.
  template <typename F>
  void call(F&& f, const char* what) const {
    try {
      f();
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_Exception)) throw;
      throw std::runtime_error(fmt::format("controller {}: {} raised {}", io::yaml::quoted(name_), what, e.what()));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("controller {}: {} {}", io::yaml::quoted(name_), what, e.what()));
    }
  }
  std::shared_ptr<PyObjectHandle> h_;
  std::string name_;
};

void describe_python(schema::Visitor&, PythonControllerParams&) {}  // no keys: the object is the controller

std::unique_ptr<Controller> build_python(const PythonControllerParams& p, const std::string& name) {
  if (!p.handle)
    throw std::invalid_argument(fmt::format(
        "controller '{}': kind python runs a Python object: pass it as biped.run(scenario, controllers={{'{}': obj}})",
        name, name));
  return std::make_unique<PythonController>(p.handle, name);
}

}  // namespace

PyObjectHandle::~PyObjectHandle() {
  if (!Py_IsInitialized()) {
    obj.release();  // the interpreter is gone: nothing to release into
    return;
  }
  py::gil_scoped_acquire gil;
  obj = py::object();
}

void register_python_controller_kind() {
  if (find_controller_type(kPythonKind)) return;
  ControllerType t;
  t.kind = kPythonKind;
  t.display_name = "Python";
  t.params_key = "python";
  t.doc = "a controller written in Python (biped.Controller; docs/PYTHON.md); only from the Python package";
  t.style = {{"#009E73", "#56B4E9", "#CC79A7", "#F0E442"}, "dt 1", 2.0};
  register_controller_type(
      make_controller_type<PythonControllerParams>(t, PythonControllerParams{}, describe_python, build_python));
}

ControllerSpec python_controller_spec(const std::string& name, py::object obj) {
  if (!py::hasattr(obj, "compute"))
    throw py::type_error(
        fmt::format("controllers[{}]: must be a controller kind name, a (kind, params) pair or an "
                    "object with compute(t, q, dq, ref), got {}",
                    io::yaml::quoted(name), short_repr(obj)));
  return ControllerSpec::make(name, kPythonKind,
                              PythonControllerParams{std::make_shared<PyObjectHandle>(std::move(obj))});
}

void bind_python_reference(py::module_& m) {
  py::class_<PyReference>(m, "Reference", "The reference at the instant a controller is called (relative angles).")
      .def_property_readonly(
          "q", [](const PyReference& r) { return vec5(r.s.q); }, "q_d (rad)")
      .def_property_readonly(
          "dq", [](const PyReference& r) { return vec5(r.s.dq); }, "dq_d (rad/s)")
      .def_property_readonly(
          "ddq", [](const PyReference& r) { return vec5(r.s.ddq); }, "ddq_d (rad/s^2)")
      .def_property_readonly(
          "phase", [](const PyReference& r) { return r.s.phase; },
          "progress through the step, 0 at its start, 1 at touchdown")
      .def_property_readonly(
          "phase_indexed", [](const PyReference& r) { return r.s.phase_indexed; }, "True for walking's phase reference")
      .def_property_readonly(
          "nominal",
          [](const PyReference& r) {
            return py::make_tuple(to_numpy(r.nominal.H, false), to_numpy(r.nominal.B, true),
                                  to_numpy(r.nominal.G, true));
          },
          "(H_q, B_q, G_q): the nominal model's dynamics at the plant's state, relative coordinates")
      .def(
          "torques_for",
          [](const PyReference& r, const py::object& U_actuated) {
            Vec4 Ua;
            if (const NumbersProblem p = read_numbers(U_actuated, 4, Ua.data()))
              throw py::value_error(numbers_message(p, U_actuated, 4, "U_actuated") +
                                    " (the commanded accelerations of joints 1..4)");
            Vec5 U, tau_q;
            close_loop(r.nominal, r.s, Ua, U, tau_q);
            return to_numpy(tau_q.tail<4>(), true);
          },
          py::arg("U_actuated"),
          "The torques u1..u4 that give joints 1..4 the accelerations U_actuated (of the outputs, walking) under "
          "the nominal model with no ankle torque: what every built-in controller does with its U (paper eq. 14).");
}

}  // namespace biped::py_bind
