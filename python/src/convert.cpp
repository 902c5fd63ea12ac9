#include <fmt/format.h>

#include "bindings.hpp"
#include "biped/io/output.hpp"

namespace biped::py_bind {

Vec5 to_vec5(const py::handle& v, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 5)
    throw py::value_error(fmt::format("{}: expected 5 numbers, got {}", what, py::str(py::repr(v)).cast<std::string>()));
  return Eigen::Map<const Vec5>(a.data());
}

py::array_t<double> to_numpy(const Eigen::Ref<const Eigen::MatrixXd>& m, bool vector) {
  if (vector) {
    py::array_t<double> out(static_cast<py::ssize_t>(m.size()));
    for (Eigen::Index i = 0; i < m.size(); ++i) out.mutable_at(i) = m(i / m.cols(), i % m.cols());
    return out;
  }
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.mutable_at(r, c) = m(r, c);
  return out;
}

py::object to_python(const nlohmann::ordered_json& j) {
  // Through Python's json module: the text has every double's shortest exact form.
  return py::module_::import("json").attr("loads")(io::json_text(j, -1));
}

YAML::Node to_yaml(const py::handle& v, const std::string& path) {
  if (v.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(v)) return YAML::Node(v.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v))
    return YAML::Node(py::str(py::repr(v)).cast<std::string>());
  if (py::isinstance<py::str>(v)) {
    YAML::Node n(v.cast<std::string>());
    n.SetTag("!");  // a string as written in quotes: "1" stays a string, not a number
    return n;
  }
  if (py::isinstance<py::dict>(v)) {
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& [k, item] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(fmt::format("{}: keys must be strings, got {}", path.empty() ? "<root>" : path,
                                         py::str(py::repr(k)).cast<std::string>()));
      const std::string key = k.cast<std::string>();
      n[key] = to_yaml(item, path.empty() ? key : path + "." + key);
    }
    return n;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v)) {
    YAML::Node n(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& item : v) n.push_back(to_yaml(item, fmt::format("{}[{}]", path, i++)));
    return n;
  }
  if (py::hasattr(v, "__float__")) {  // a numpy scalar: as the Python float it equals
    const py::object f = py::module_::import("builtins").attr("float")(v);
    return YAML::Node(py::str(py::repr(f)).cast<std::string>());
  }
  throw py::type_error(fmt::format("{}: cannot be written in a scenario: {}", path.empty() ? "<root>" : path,
                                   py::str(py::repr(v)).cast<std::string>()));
}

std::string override_text(const py::handle& v, const std::string& path) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << to_yaml(v, path);
  return e.c_str();
}

}  // namespace biped::py_bind
