// biped.Model: the dynamics, kinematics and energy of `biped model`, in
// absolute angles theta (paper convention) with the relative coordinates beside.
#include <fmt/format.h>

#include <cmath>
#include <map>

#include "bindings.hpp"
#include "biped/model/relative.hpp"
#include "biped/plant/true_plant.hpp"
#include "biped/scenario/scenario_yaml.hpp"

namespace biped::py_bind {
namespace {

Point point_named(const py::handle& arg) {
  const std::string name = to_str(arg, "point");
  static const std::map<std::string, Point> points = {{"stance_foot", Point::StanceFoot},
                                                      {"stance_knee", Point::StanceKnee},
                                                      {"hip", Point::Hip},
                                                      {"torso_top", Point::TorsoTop},
                                                      {"swing_knee", Point::SwingKnee},
                                                      {"swing_foot", Point::SwingFoot},
                                                      {"com", Point::Com}};
  const auto it = points.find(name);
  if (it == points.end())
    throw py::value_error(
        fmt::format("point: must be one of stance_foot, stance_knee, hip, torso_top, swing_knee, "
                    "swing_foot, com, got {}",
                    short_repr(arg)));
  return it->second;
}

// `biped model --model M --plant nominal|true --t T`: the robot M (a preset name or a dict
// like a scenario's `model:`, read by the scenario loader), or the paper's true plant on it at t.
Model make_model(const py::object& plant_arg, const py::object& t_arg, const py::object& model_arg) {
  const std::string plant = to_str(plant_arg, "plant");
  if (plant != "nominal" && plant != "true")
    throw py::value_error(fmt::format("plant: must be 'nominal' or 'true', got {}", short_repr(plant_arg)));
  const double t = to_finite(t_arg, "t");
  if (!py::isinstance<py::str>(model_arg) && !py::isinstance<py::dict>(model_arg))
    throw py::type_error(
        fmt::format("model: must be 'paper', 'rabbit', 'rabbit_book' or a dict like a scenario's "
                    "model: section, got {}",
                    short_repr(model_arg)));
  const std::string source = "biped.Model";
  const YAML::Node node = py::isinstance<py::str>(model_arg) ? YAML::Node(model_arg.cast<std::string>())
                                                             : to_yaml(model_arg, "model", source);
  const ModelParams nominal = io::model_from_yaml(node, {}, source);
  return plant == "true" ? TruePlant(nominal, UncertaintyLaw::paper()).model_at(t) : Model(nominal);
}

py::array_t<double> vec(const Eigen::Ref<const Eigen::MatrixXd>& v) { return to_numpy(v, true); }
py::array_t<double> mat(const Eigen::Ref<const Eigen::MatrixXd>& m) { return to_numpy(m, false); }

}  // namespace

void bind_model(py::module_& m) {
  py::class_<Model>(m, "Model", R"(The planar 5-link biped's rigid-body model (docs/MODEL.md).

Model() is the paper's nominal robot (Table 1); Model(model="rabbit") and
Model(model="rabbit_book") the two RABBITs, and Model(model={...}) a robot written
as a scenario's `model:` section (e.g. {"base": "rabbit_book", "rotor":
{"inertia_kgm2": 3.32e-4, "gear_ratio": 50}}), as `biped model --model M --set ...`.
Model(plant="true", t=...) is the paper's uncertain true plant on that robot at
time t, as `biped model --plant true --t T`. Angles are absolute (theta1..theta5,
rad) unless a function says relative.)")
      .def(py::init(&make_model), py::arg("plant") = "nominal", py::arg("t") = 0.0, py::arg("model") = "paper")
      .def(
          "dynamics",
          [](const Model& md, const py::object& theta, const py::object& dtheta) {
            const Dynamics d = md.dynamics(to_vec5(theta, "theta"), to_vec5(dtheta, "dtheta"));
            return py::make_tuple(mat(d.H), vec(d.B), vec(d.G));
          },
          py::arg("theta"), py::arg("dtheta"),
          "(H, B, G) in absolute angles: H(theta) ddtheta + B(theta, dtheta) + G(theta) = tau_theta; "
          "H is 5x5, B and G have 5 entries (what `biped model` prints as H, B, G).")
      .def(
          "relative",
          [](const Model& md, const py::object& theta, const py::object& dtheta) {
            const Vec5 th = to_vec5(theta, "theta"), dth = to_vec5(dtheta, "dtheta");
            RelativeDynamics r;
            to_relative(md.dynamics(th, dth), r);
            py::dict out;
            out["q"] = vec(to_relative(th));
            out["dq"] = vec(to_relative(dth));
            out["H"] = mat(r.H);
            out["B"] = vec(r.B);
            out["G"] = vec(r.G);
            return out;
          },
          py::arg("theta"), py::arg("dtheta"),
          "The relative coordinates q = T theta and the dynamics in them, {q, dq, H, B, G}, from the absolute "
          "state: `biped model`'s \"relative\" entry.")
      .def(
          "relative_dynamics",
          [](const Model& md, const py::object& q, const py::object& dq) {
            const RelativeDynamics r = relative_dynamics(md, to_vec5(q, "q"), to_vec5(dq, "dq"));
            return py::make_tuple(mat(r.H), vec(r.B), vec(r.G));
          },
          py::arg("q"), py::arg("dq"),
          "(H_q, B_q, G_q) at a relative state (q, dq): what a controller sees of the nominal model.")
      .def(
          "mass_matrix",
          [](const Model& md, const py::object& th) { return mat(md.mass_matrix(to_vec5(th, "theta"))); },
          py::arg("theta"), "H(theta), 5x5.")
      .def(
          "gravity", [](const Model& md, const py::object& th) { return vec(md.gravity(to_vec5(th, "theta"))); },
          py::arg("theta"), "G(theta) = dV/dtheta.")
      .def(
          "forward_dynamics",
          [](const Model& md, const py::object& th, const py::object& dth, const py::object& tau) {
            return vec(md.forward_dynamics(to_vec5(th, "theta"), to_vec5(dth, "dtheta"), to_vec5(tau, "tau")));
          },
          py::arg("theta"), py::arg("dtheta"), py::arg("tau"), "ddtheta = H^-1 (tau - B - G).")
      .def(
          "kinetic_energy",
          [](const Model& md, const py::object& th, const py::object& dth) {
            return md.kinetic_energy(to_vec5(th, "theta"), to_vec5(dth, "dtheta"));
          },
          py::arg("theta"), py::arg("dtheta"), "Kinetic energy (J).")
      .def(
          "potential_energy",
          [](const Model& md, const py::object& th) { return md.potential_energy(to_vec5(th, "theta")); },
          py::arg("theta"), "Potential energy (J), zero at stance-foot height.")
      .def(
          "position",
          [](const Model& md, const py::object& point, const py::object& th) {
            return vec(md.position(point_named(point), to_vec5(th, "theta")));
          },
          py::arg("point"), py::arg("theta"),
          "(x, y) of a point (stance_foot, stance_knee, hip, torso_top, swing_knee, swing_foot, com), m, from the "
          "stance foot.")
      .def(
          "jacobian",
          [](const Model& md, const py::object& point, const py::object& th) {
            return mat(md.jacobian(point_named(point), to_vec5(th, "theta")));
          },
          py::arg("point"), py::arg("theta"), "d(x, y)/dtheta of a point, 2x5.")
      .def(
          "hip",
          [](const Model& md, const py::object& th) { return vec(md.position(Point::Hip, to_vec5(th, "theta"))); },
          py::arg("theta"), "Hip position (m).")
      .def(
          "swing_foot",
          [](const Model& md, const py::object& th) {
            return vec(md.position(Point::SwingFoot, to_vec5(th, "theta")));
          },
          py::arg("theta"), "Swing-foot position (m).")
      .def_property_readonly("total_mass", &Model::total_mass, "Total mass (kg).");

  m.def(
      "to_relative", [](const py::object& th) { return vec(to_relative(to_vec5(th, "theta"))); }, py::arg("theta"),
      "Relative angles q = T theta.");
  m.def(
      "to_absolute", [](const py::object& q) { return vec(to_absolute(to_vec5(q, "q"))); }, py::arg("q"),
      "Absolute angles theta = S q.");
}

}  // namespace biped::py_bind
