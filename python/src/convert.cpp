#include <fmt/format.h>

#include <cmath>

#include "bindings.hpp"
#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"

namespace biped::py_bind {

std::string short_repr(const py::handle& v) {
  py::str r;
  try {
    r = py::repr(v);
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_Exception)) throw;  // KeyboardInterrupt, SystemExit: not ours to swallow
    return fmt::format("<{} object: repr() raised {}>", Py_TYPE(v.ptr())->tp_name,
                       e.type().attr("__name__").cast<std::string>());
  }
  const Py_ssize_t n = PyUnicode_GetLength(r.ptr());
  const py::object head = n > kReprChars ? py::object(r[py::slice(0, kReprChars, 1)]) : py::object(r);
  // backslashreplace: a repr may hold lone surrogates, which UTF-8 cannot encode.
  const py::bytes b =
      py::reinterpret_steal<py::bytes>(PyUnicode_AsEncodedString(head.ptr(), "utf-8", "backslashreplace"));
  if (!b) throw py::error_already_set();
  std::string out = b.cast<std::string>();
  if (n > kReprChars) out += fmt::format("... ({} characters)", n);
  return out;
}

NumbersProblem read_numbers(const py::handle& v, std::size_t n, double* out) {
  using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const NumbersProblem shape{true, 0, py::object()};
  py::object seq;
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    seq = py::reinterpret_borrow<py::object>(v);
  } else {
    const py::array a = py::array::ensure(v);  // numpy's own dtype (null when it cannot make an array)
    if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n) return shape;
    const char kind = a.dtype().kind();
    if (kind == 'f' || kind == 'i' || kind == 'u' || kind == 'b') {
      const Arr d = Arr::ensure(a);
      std::copy(d.data(), d.data() + n, out);
      return {};
    }
    seq = a;  // objects, strings, complex...: each entry checked below
    if (kind != 'O' && n > 0) return {false, 0, seq[py::int_(0)]};
  }
  if (py::len(seq) != n) return shape;
  std::size_t i = 0;
  for (const py::handle item : seq) {
    // None, strings and what float() refuses are not numbers (numpy's cast made None NaN and parsed "1").
    const auto bad = [&] { return NumbersProblem{false, i, py::reinterpret_borrow<py::object>(item)}; };
    if (item.is_none() || PyUnicode_Check(item.ptr()) || PyBytes_Check(item.ptr())) return bad();
    const py::object f = py::reinterpret_steal<py::object>(PyNumber_Float(item.ptr()));
    if (!f) {
      if (!PyErr_ExceptionMatches(PyExc_Exception)) throw py::error_already_set();
      PyErr_Clear();
      return bad();
    }
    out[i++] = PyFloat_AS_DOUBLE(f.ptr());
  }
  return {};
}

std::string numbers_message(const NumbersProblem& p, const py::handle& v, std::size_t n, const std::string& what) {
  if (p.shape) return fmt::format("{}: expected {} numbers, got {}", what, n, short_repr(v));
  return fmt::format("{}[{}]: must be a number, got {}", what, p.index, short_repr(p.item));
}

Vec5 to_vec5(const py::handle& v, const char* what) {
  Vec5 x;
  if (const NumbersProblem p = read_numbers(v, 5, x.data())) throw py::value_error(numbers_message(p, v, 5, what));
  return x;
}

double to_finite(const py::handle& v, const char* what) {
  const bool number = !v.is_none() && !PyBool_Check(v.ptr()) && !PyUnicode_Check(v.ptr()) && !PyBytes_Check(v.ptr());
  py::object f;
  if (number) {
    f = py::reinterpret_steal<py::object>(PyNumber_Float(v.ptr()));
    if (!f) PyErr_Clear();
  }
  if (!f || !std::isfinite(PyFloat_AS_DOUBLE(f.ptr())))
    throw py::value_error(fmt::format("{}: must be a finite number, got {}", what, short_repr(v)));
  return PyFloat_AS_DOUBLE(f.ptr());
}

std::string to_str(const py::handle& v, const char* what) {
  if (!py::isinstance<py::str>(v))
    throw py::type_error(fmt::format("{}: must be a string, got {}", what, short_repr(v)));
  return v.cast<std::string>();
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

namespace {

// A Python value as a YAML tree under the bounds of an input file (io::kMaxYamlDepth
// levels, io::kMaxYamlNodes nodes counted as io::yaml_bound_problem counts them: every
// key and value), so no input recurses without bound or takes quadratic time. The path
// of the value being converted is kept as a stack and written only into a message.
class YamlBuilder {
 public:
  YamlBuilder(std::string root_path, std::string source) : root_(std::move(root_path)), source_(std::move(source)) {}

  YAML::Node build(const py::handle& v, int depth) {
    if (++nodes_ > io::kMaxYamlNodes) fail(io::yaml_nodes_problem(), false);
    if (v.is_none()) return YAML::Node(YAML::NodeType::Null);
    if (PyBool_Check(v.ptr()) || is_numpy_bool(v)) return YAML::Node(PyObject_IsTrue(v.ptr()) ? "true" : "false");
    if (PyFloat_Check(v.ptr())) return YAML::Node(float_text(PyFloat_AS_DOUBLE(v.ptr())));
    if (PyLong_Check(v.ptr()) || (PyIndex_Check(v.ptr()) && !py::isinstance<py::array>(v)))  // numpy integers too
      return YAML::Node(py::str(py::reinterpret_steal<py::object>(check(PyNumber_Index(v.ptr())))).cast<std::string>());
    if (py::isinstance<py::str>(v)) {
      YAML::Node n(v.cast<std::string>());
      n.SetTag("!");  // a string as written in quotes: "1" stays a string, not a number
      return n;
    }
    const bool map = py::isinstance<py::dict>(v);
    if (map || py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v)) {
      if (depth >= io::kMaxYamlDepth) fail(io::yaml_depth_problem(), true);
      for (std::size_t k = 0; k < open_.size(); ++k)
        if (open_[k].container == v.ptr())
          throw py::type_error(fmt::format("{}: contains itself (it is the {} at {}): a scenario is a tree", path(),
                                           Py_TYPE(v.ptr())->tp_name, path(k)));
      open_.push_back({v.ptr(), {}, 0});
      YAML::Node n = map ? map_node(v, depth) : sequence_node(v, depth);
      open_.pop_back();
      return n;
    }
    if (py::hasattr(v, "__float__"))  // a numpy float scalar, 0-d array...: as the Python float it equals
      return YAML::Node(
          float_text(PyFloat_AS_DOUBLE(py::reinterpret_steal<py::object>(check(PyNumber_Float(v.ptr()))).ptr())));
    throw py::type_error(fmt::format("{}: cannot be written in a scenario: {}", path(), short_repr(v)));
  }

 private:
  YAML::Node map_node(const py::handle& v, int depth) {
    YAML::Node n(YAML::NodeType::Map);
    for (const auto& [k, item] : py::reinterpret_borrow<py::dict>(v)) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(fmt::format("{}: keys must be strings, got {}", path(), short_repr(k)));
      open_.back().key = k.cast<std::string>();
      if (++nodes_ > io::kMaxYamlNodes) fail(io::yaml_nodes_problem(), false);  // the key's node
      // Dict keys are unique: force_insert appends, where operator[] searches every key (quadratic).
      n.force_insert(open_.back().key, build(item, depth + 1));
    }
    return n;
  }
  YAML::Node sequence_node(const py::handle& v, int depth) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (const py::handle item : v) {
      n.push_back(build(item, depth + 1));
      ++open_.back().index;
    }
    return n;
  }
  static bool is_numpy_bool(const py::handle& v) {
    const std::string_view t = Py_TYPE(v.ptr())->tp_name;
    return t == "numpy.bool_" || t == "numpy.bool";
  }
  static PyObject* check(PyObject* p) {
    if (!p) throw py::error_already_set();
    return p;
  }
  // repr(float): the shortest text that reads back to the same double.
  static std::string float_text(double d) {
    char* s = PyOS_double_to_string(d, 'r', 0, Py_DTSF_ADD_DOT_0, nullptr);
    if (!s) throw py::error_already_set();
    std::string out(s);
    PyMem_Free(s);
    return out;
  }
  // The path of the value being converted (the first `levels` containers' keys),
  // its keys made printable and a deep path shortened to its ends.
  std::string path(std::size_t levels = std::string::npos) const {
    const std::size_t n = std::min(levels, open_.size());
    std::vector<std::string> seg;
    for (std::size_t i = 0; i < n; ++i) {
      const Open& o = open_[i];
      seg.push_back(PyDict_Check(o.container) ? "." + io::yaml::printable(o.key) : fmt::format("[{}]", o.index));
    }
    auto join = [&](std::size_t from, std::size_t to) {
      std::string s;
      for (std::size_t i = from; i < to; ++i) s += seg[i];
      return s;
    };
    std::string s = root_ + (seg.size() <= 8 ? join(0, seg.size())
                                             : join(0, 4) + "..." + join(seg.size() - 3, seg.size()) +
                                                   fmt::format(" ({} levels)", seg.size()));
    if (!s.empty() && s[0] == '.') s.erase(0, 1);
    return s.empty() ? "<root>" : s;
  }
  // The problem under the source, after the path of the deepest value (at_path) or of
  // the value converted (a `set` path; the whole tree's counts name no path).
  [[noreturn]] void fail(const std::string& problem, bool at_path) const {
    const std::string where = at_path ? path() : root_;
    throw io::ScenarioError(source_, {source_ + ": " + (where.empty() ? "" : where + ": ") + problem});
  }

  struct Open {
    PyObject* container;
    std::string key;        // a dict's key being converted
    std::size_t index = 0;  // a sequence's
  };
  std::string root_, source_;
  std::vector<Open> open_;
  std::size_t nodes_ = 0;
};

}  // namespace

YAML::Node to_yaml(const py::handle& v, const std::string& path, const std::string& source) {
  return YamlBuilder(path, source).build(v, 0);
}

std::string override_text(const py::handle& v, const std::string& path, const std::string& source) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << to_yaml(v, path, source);
  return e.c_str();
}

}  // namespace biped::py_bind
