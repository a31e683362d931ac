// Access to the independent symbolic reference: one fixture per shipped robot,
// tests/fixtures/symbolic_dynamics_<robot>.json, made by tests/symbolic/derive_dynamics.py from
// the robot file (biped/robots/<robot>.toml), never from the C++ code.
#pragma once

#include "biped/model/types.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped::test {

struct SymbolicCase {
  std::string label;
  Stance stance;
  bool actual;
  double t;
  VectorN masses_physical;  // by link of the description
  VectorN masses_chain;     // by position of this stance's tree
  VectorN armature_chain;   // the joints' reflected rotor inertias, by position of this stance's tree
  VectorN q, qdot;
  MatrixN M;
  VectorN C, G;
  // As in Posture: proximal point, distal point and centre of mass of each tree link, and the
  // other leg's contact point.
  std::vector<Point2> joint, end, com;
  Point2 swing_contact;
  double kinetic_energy, potential_energy;
};

struct SymbolicFixture {
  std::string path;        // the fixture file
  std::string robot;       // the robot's name
  std::string robot_file;  // the robot file it was derived from, absolute
  std::string robot_file_relative;  // as recorded: relative to the source tree
  int dof = 0;
  std::vector<std::string> links;        // description order
  std::vector<std::string> coordinates;  // joint names, coordinate order
  std::vector<int> mirror;
  std::vector<SymbolicCase> cases;
};

inline VectorN vecN(const nlohmann::json& j) {
  VectorN v(static_cast<int>(j.size()));
  for (int i = 0; i < v.size(); ++i) v[i] = j.at(i).get<double>();
  return v;
}

inline MatrixN matN(const nlohmann::json& j) {
  const int rows = static_cast<int>(j.size());
  MatrixN m(rows, rows == 0 ? 0 : static_cast<int>(j.at(0).size()));
  for (int i = 0; i < rows; ++i) m.row(i) = vecN(j.at(i)).transpose();
  return m;
}

inline Point2 point2(const nlohmann::json& j) { return Point2(j.at(0).get<double>(), j.at(1).get<double>()); }

inline std::vector<Point2> points(const nlohmann::json& j) {
  std::vector<Point2> out;
  for (const auto& p : j) out.push_back(point2(p));
  return out;
}

// The fixture of a shipped robot by name ("nine_link", "rabbit"), or of a fixture file by path
// (anything containing '/' or ending in ".json").
inline std::string symbolicFixturePath(const std::string& robot_or_path) {
  const bool is_path = robot_or_path.find('/') != std::string::npos ||
                       (robot_or_path.size() > 5 && robot_or_path.substr(robot_or_path.size() - 5) == ".json");
  return is_path ? robot_or_path
                 : std::string(BIPED_SOURCE_DIR) + "/tests/fixtures/symbolic_dynamics_" + robot_or_path + ".json";
}

inline SymbolicFixture loadSymbolicFixture(const std::string& robot_or_path) {
  SymbolicFixture f;
  f.path = symbolicFixturePath(robot_or_path);
  std::ifstream in(f.path);
  if (!in)
    throw std::runtime_error(f.path + ": cannot open the symbolic fixture; regenerate it with "
                             "/usr/bin/python3 tests/symbolic/derive_dynamics.py");
  const nlohmann::json doc = nlohmann::json::parse(in);
  f.robot = doc.at("robot").get<std::string>();
  f.robot_file_relative = doc.at("robot_file").get<std::string>();
  f.robot_file = std::string(BIPED_SOURCE_DIR) + "/" + f.robot_file_relative;
  f.dof = doc.at("dof").get<int>();
  f.links = doc.at("links").get<std::vector<std::string>>();
  f.coordinates = doc.at("coordinates").get<std::vector<std::string>>();
  f.mirror = doc.at("mirror").get<std::vector<int>>();
  for (const auto& c : doc.at("cases")) {
    SymbolicCase s;
    s.label = c.at("label").get<std::string>();
    s.stance = stanceFromString(c.at("stance").get<std::string>());
    s.actual = c.at("masses_kind").get<std::string>() == "actual";
    s.t = c.at("t").get<double>();
    s.masses_physical = vecN(c.at("masses_by_physical_link"));
    s.masses_chain = vecN(c.at("masses_by_chain_position"));
    s.armature_chain = vecN(c.at("armature_by_chain_position"));
    s.q = vecN(c.at("q"));
    s.qdot = vecN(c.at("qdot"));
    s.M = matN(c.at("M"));
    s.C = vecN(c.at("C"));
    s.G = vecN(c.at("G"));
    s.joint = points(c.at("joints"));
    s.end = points(c.at("ends"));
    s.com = points(c.at("coms"));
    s.swing_contact = point2(c.at("swing_contact"));
    s.kinetic_energy = c.at("kinetic_energy").get<double>();
    s.potential_energy = c.at("potential_energy").get<double>();
    f.cases.push_back(std::move(s));
  }
  return f;
}

// The cases of one robot's fixture (default: the nine-link robot of the paper).
inline std::vector<SymbolicCase> loadSymbolicCases(const std::string& robot_or_path = "nine_link") {
  return loadSymbolicFixture(robot_or_path).cases;
}

// Largest entry-wise difference relative to the largest entry of the reference.
template <class A, class B>
double relativeError(const A& value, const B& reference) {
  const double scale = std::max(reference.cwiseAbs().maxCoeff(), 1e-300);
  return (value - reference).cwiseAbs().maxCoeff() / scale;
}

// The paper's initial vector (the nine-link robot's upright stance).
inline VectorN paperInitialQ() {
  VectorN q(9);
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  return q;
}

}  // namespace biped::test
