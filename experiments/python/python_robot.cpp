// The Python module's Robot (python_module.hpp): a robot file's structure and numbers, and its
// nominal and actual dynamics at a state, over one constant model.
#include "experiments/python/python_module.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_export.hpp"
#include "biped/model/robot_import.hpp"
#include "biped/support/atomic_file.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/numeric_check.hpp"


namespace biped::python {

std::string robotPath(const std::string& robot) {
  return robot.empty() ? defaultRobotPath() : resolveDataFile(DataFileKind::Robot, robot);
}

namespace {

// A robot: its constant model, built once; each evaluation is a cheap view of a stance and level.
struct PyRobot {
  std::shared_ptr<const RobotModel> model;
  const RobotDescription& robot() const { return model->description(); }

  BipedDynamics dynamics(const std::string& stance, double alpha, double beta) const {
    return BipedDynamics(model, stanceFromString(stance),
                         {requireFinite(alpha, "", "alpha", 0.0, 1e3), requireFinite(beta, "", "beta", 0.0, 1e3)});
  }
  int dof() const { return model->dof(); }
};

PyRobot makeRobot(const py::object& robot, const std::optional<std::string>& mass_policy, const std::optional<double>& mass_floor,
                  const std::optional<bool>& mass_rate_term) {
  RobotDescription description = loadRobotDescription(robotPath(robot.is_none() ? std::string() : pathText(robot)));
  if (mass_policy) description.mass_policy = massPolicyFromString(*mass_policy);
  if (mass_floor) description.mass_floor_kg = requireFinite(*mass_floor, "", "mass_floor", 0.0, 1e5, LowerBound::Exclusive);
  if (mass_rate_term) description.mass_rate_term = *mass_rate_term;
  return {RobotModel::make(std::move(description))};
}

std::vector<std::string> treeLinkNames(const PyRobot& r, const BipedDynamics& dyn) {
  std::vector<std::string> names;
  for (int p = 0; p < r.dof(); ++p) names.push_back(r.robot().links[dyn.chain().physical_link[p]].name);
  return names;
}

py::array_t<double> pointsArray(const std::array<Point2, kMaxDof>& points, int n) {
  py::array_t<double> a({n, 2});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < n; ++i) {
    w(i, 0) = points[i].x();
    w(i, 1) = points[i].y();
  }
  return a;
}

void defineRobotProperties(py::class_<PyRobot>& robot) {
  robot.def(py::init(&makeRobot), "robot"_a = "nine_link", py::kw_only(), "mass_policy"_a = py::none(),
           "mass_floor"_a = py::none(), "mass_rate_term"_a = py::none())
      .def_property_readonly("name", [](const PyRobot& r) { return r.robot().name; })
      .def_property_readonly("source", [](const PyRobot& r) { return r.robot().source; }, "the robot file")
      .def_property_readonly("dof", &PyRobot::dof, "number of joints = coordinates n")
      .def_property_readonly("joint_names", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& j : r.robot().joints) v.push_back(j.name);
        return v;
      }, "coordinate names q0..q(n-1), in the robot file's reference stance")
      .def_property_readonly("actuated", [](const PyRobot& r) {
        py::array_t<bool> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().joints[i].actuated;
        return a;
      }, "bool per joint")
      .def_property_readonly("actuated_joints", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& j : r.robot().joints)
          if (j.actuated) v.push_back(j.name);
        return v;
      })
      .def_property_readonly("link_names", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& l : r.robot().links) v.push_back(l.name);
        return v;
      }, "link i is the child of joint i (reference stance)")
      .def_property_readonly("gravity", [](const PyRobot& r) { return r.robot().gravity_mps2; }, "m/s^2")
      .def_property_readonly("nominal_masses", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().links[i].mass_nominal_kg;
        return a;
      }, "kg, per link (link order)")
      .def_property_readonly("actual_mass_expressions", [](const PyRobot& r) {
        std::vector<std::string> v;
        for (const auto& l : r.robot().links) v.push_back(l.mass_actual_kg.text());
        return v;
      }, "the actual masses as written in the file (functions of t), per link")
      .def_property_readonly("link_lengths", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().links[i].length_m;
        return a;
      }, "m, per link")
      .def_property_readonly("inertias", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().links[i].inertia_kgm2;
        return a;
      }, "kg m^2 about the centre of mass, per link")
      .def_property_readonly("torque_limits", [](const PyRobot& r) {
        py::array_t<double> a(r.dof());
        for (int i = 0; i < r.dof(); ++i) a.mutable_at(i) = r.robot().joints[i].torque_limit_Nm;
        return a;
      }, "N m per joint (inf: none)")
      .def_property_readonly("joint_limits", [](const PyRobot& r) {
        py::array_t<double> a({r.dof(), 2});
        for (int i = 0; i < r.dof(); ++i) {
          a.mutable_at(i, 0) = r.robot().joints[i].lower_rad;
          a.mutable_at(i, 1) = r.robot().joints[i].upper_rad;
        }
        return a;
      }, "rad, (n, 2): lower, upper per joint (+-inf: none)")
      .def_property_readonly("standing_posture", [](const PyRobot& r) -> py::object {
        if (r.robot().standing_posture_rad.empty()) return py::none();
        return py::array_t<double>(static_cast<py::ssize_t>(r.robot().standing_posture_rad.size()), r.robot().standing_posture_rad.data());
      }, "q at rest standing (the hold gait's default), or None")
      .def_property_readonly("reference_stance", [](const PyRobot& r) { return toString(r.robot().reference_stance); })
      .def_property_readonly("mass_policy", [](const PyRobot& r) { return toString(r.robot().mass_policy); })
      .def_property_readonly("mass_floor", [](const PyRobot& r) { return r.robot().mass_floor_kg; }, "kg")
      .def_property_readonly("mass_rate_term", [](const PyRobot& r) { return r.robot().mass_rate_term; });
}

void defineRobotDynamics(py::class_<PyRobot>& robot) {
  robot.def("tree_link_names", [](const PyRobot& r, const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        return treeLinkNames(r, dyn);
      }, "stance"_a = "right", "the links in tree order from the stance contact (the order of masses and points)")
      .def("nominal", [](const PyRobot& r, const py::object& q, const py::object& qdot, const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        const VectorN qv = jointVector(q, r.dof(), "q", -100, 100);
        const VectorN qd = jointVectorOrZero(qdot, r.dof(), "qdot", -1e4, 1e4);
        DynamicsTerms t(r.dof());
        dyn.nominal(qv, qd, t);
        return termsDict(t);
      }, "q"_a, "qdot"_a = py::none(), "stance"_a = "right",
           "The nominal model at (q, qdot): dict M (n x n), C (the vector C(q, qdot) = Coriolis and centrifugal "
           "terms, i.e. 'C qdot'), G, F (friction), all numpy arrays, M qdd + C + G + F = tau.")
      .def("actual", [](const PyRobot& r, const py::object& q, const py::object& qdot, double t, double alpha, double beta,
                        const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, alpha, beta);
        const VectorN qv = jointVector(q, r.dof(), "q", -100, 100);
        const VectorN qd = jointVectorOrZero(qdot, r.dof(), "qdot", -1e4, 1e4);
        requireFinite(t, "", "t", 0.0, 1e6);
        const ActualMasses masses = dyn.actualMasses(t);  // throws per the mass policy
        DynamicsTerms terms(r.dof());
        dyn.actual(t, qv, qd, terms);
        py::dict d = termsDict(terms);
        d["masses"] = vectorArray(masses.kg);
        d["disturbance"] = vectorArray(dyn.disturbance(t));
        std::vector<std::string> clamped;
        for (int p = 0; p < r.dof(); ++p)
          if (masses.clamped_mask & (1u << p)) clamped.push_back(r.robot().links[dyn.chain().physical_link[p]].name);
        d["clamped_links"] = clamped;
        return d;
      }, "q"_a, "qdot"_a = py::none(), "t"_a = 0.0, "alpha"_a = 1.0, "beta"_a = 1.0, "stance"_a = "right",
           "The actual plant at time t and uncertainty level alpha (model deviation) and beta (disturbance): "
           "dict M, C, G, F (the barred terms; C includes the mass-rate term when mass_rate_term), masses "
           "(kg, tree order), disturbance (tau_d, N m), clamped_links. Raises UnphysicalModelError per the "
           "mass policy.")
      .def("uncertainty", [](const PyRobot& r, const py::object& q, const py::object& qdot, const py::object& tau, double t,
                             double alpha, double beta, const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, alpha, beta);
        const VectorN qv = jointVector(q, r.dof(), "q", -100, 100);
        const VectorN qd = jointVectorOrZero(qdot, r.dof(), "qdot", -1e4, 1e4);
        const VectorN tv = jointVectorOrZero(tau, r.dof(), "tau", -1e9, 1e9);
        requireFinite(t, "", "t", 0.0, 1e6);
        UncertaintyTerms u;
        dyn.uncertainty(t, qv, qd, tv, u);
        py::dict d;
        d["Pi"] = vectorArray(u.Pi);
        d["Gamma"] = vectorArray(u.Gamma);
        d["qdd_actual"] = vectorArray(u.qdd_actual);
        return d;
      }, "q"_a, "qdot"_a = py::none(), "tau"_a = py::none(), "t"_a = 0.0, "alpha"_a = 1.0, "beta"_a = 1.0,
           "stance"_a = "right",
           "The lumped uncertainty of eq. (1) for torque tau at time t: Pi, Gamma = -M^-1 Pi and the actual "
           "acceleration qdd_actual.")
      .def("posture", [](const PyRobot& r, const py::object& q, const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        const Posture p = dyn.posture(jointVector(q, r.dof(), "q", -100, 100));
        py::dict d;
        d["joints"] = pointsArray(p.joint, p.n);
        d["ends"] = pointsArray(p.end, p.n);
        d["com"] = pointsArray(p.com, p.n);
        d["swing_contact"] = pointArray(p.swing_contact);
        d["links"] = treeLinkNames(r, dyn);
        return d;
      }, "q"_a, "stance"_a = "right",
           "Forward kinematics, pivot at the origin: joints (proximal points), ends (distal points), com "
           "(centres of mass), each (n, 2) in tree order (links), and the swing contact point.")
      .def("kinetic_energy", [](const PyRobot& r, const py::object& q, const py::object& qdot, const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        return dyn.kineticEnergy(jointVector(q, r.dof(), "q", -100, 100), jointVector(qdot, r.dof(), "qdot", -1e4, 1e4));
      }, "q"_a, "qdot"_a, "stance"_a = "right", "J, nominal masses")
      .def("potential_energy", [](const PyRobot& r, const py::object& q, const std::string& stance) {
        const BipedDynamics dyn = r.dynamics(stance, 0.0, 0.0);
        return dyn.potentialEnergy(jointVector(q, r.dof(), "q", -100, 100));
      }, "q"_a, "stance"_a = "right", "J, nominal masses, zero at y = 0")
      .def("export", [](const PyRobot& r, const std::string& format, const std::string& stance) {
        return exportRobot(r.robot(), stanceFromString(stance), exportFormatFromString(format));
      }, "format"_a, "stance"_a = "right",
           "The nominal single-support tree as the text of a URDF ('urdf') or MJCF ('mjcf', MuJoCo) model, as "
           "biped export writes it: its joint angles are the robot's coordinates q, so the same q gives the same "
           "inertia matrix (docs/robot-file.md, \"Exporting a robot\").")
      .def("__repr__", [](const PyRobot& r) {
        return "biped.Robot('" + r.robot().name + "', dof=" + std::to_string(r.dof()) + ", source='" + r.robot().source + "')";
      });
}

}  // namespace

std::shared_ptr<const RobotModel> robotArgument(const py::object& robot) {
  if (robot.is_none()) return RobotModel::make(loadRobotDescription(defaultRobotPath()));
  if (py::isinstance<PyRobot>(robot)) return robot.cast<const PyRobot&>().model;
  return RobotModel::make(loadRobotDescription(robotPath(pathText(robot))));
}

namespace {

std::string importRobot(const py::object& path, const py::object& out, const std::string& contact,
                        const py::object& contact_point, const py::object& mirror, const std::string& name) {
  ImportOptions options;
  options.contact = contact;
  if (!contact_point.is_none()) {
    if (py::isinstance<py::str>(contact_point)) {
      options.contact_point = contact_point.cast<std::string>();
    } else {
      const VectorN p = jointVector(contact_point, 3, "contact_point", -100, 100);
      options.contact_point = shortestText(p[0]) + "," + shortestText(p[1]) + "," + shortestText(p[2]);
    }
  }
  if (!mirror.is_none()) {
    if (!py::isinstance<py::dict>(mirror)) throw py::type_error("mirror: expected a dict {stance_link: swing_link}");
    for (const auto& [a, b] : mirror.cast<py::dict>()) options.mirror.emplace_back(py::str(a), py::str(b));
  }
  options.name = name;
  const std::string file = pathText(path);
  const std::string text = importRobotFile(file, options);
  if (!out.is_none()) {
    const std::string target = pathText(out);
    writeFileAtomically(target, text);
  }
  return text;
}

}  // namespace

void defineRobot(py::module_& m) {
  m.def("import_robot", &importRobot, "path"_a, "out"_a = py::none(), py::kw_only(), "contact"_a = "",
        "contact_point"_a = py::none(), "mirror"_a = py::none(), "name"_a = "",
        "A planar robot from URDF (.urdf) or MJCF (.xml) as a robot file, as biped import: returns its TOML text\n"
        "and writes it to `out` if given. contact: the stance foot's body (for a floating base), contact_point:\n"
        "a site's name or (x, y, z) in that body's frame, mirror: {stance_link: swing_link} (default: inferred),\n"
        "name: the robot's. Robot('model.urdf') and simulate(robot='model.xml') load a pinned model directly.");
  py::class_<PyRobot> robot(m, "Robot",
                      "A robot file: its structure and numbers, and its nominal and actual dynamics at a state.\n\n"
                      "Robot(robot='nine_link', *, mass_policy=None, mass_floor=None, mass_rate_term=None)\n"
                      "robot: 'nine_link' (Table 1 of the paper), 'rabbit', or the path of a robot TOML file.\n"
                      "mass_policy ('error' | 'clamp' | 'allow'), mass_floor (kg), mass_rate_term (bool): override\n"
                      "the file's actual_model settings (as biped model --mass-policy/--mass-floor).");
  defineRobotProperties(robot);
  defineRobotDynamics(robot);
}

}  // namespace biped::python
