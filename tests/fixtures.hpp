// Access to the independent symbolic reference (tests/fixtures/symbolic_dynamics.json, made by
// tests/symbolic/derive_dynamics.py from conventions.md, never from the C++ code).
#pragma once

#include "biped/model/types.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

namespace biped::test {

struct SymbolicCase {
  std::string label;
  Stance stance;
  bool actual;
  double t;
  Vector9 masses_chain;
  Vector9 q, qdot;
  Matrix9 M;
  Vector9 C, G;
  std::vector<Point2> points, com;
  double kinetic_energy, potential_energy;
};

inline Vector9 vec9(const nlohmann::json& j) {
  Vector9 v;
  for (int i = 0; i < kDof; ++i) v[i] = j.at(i).get<double>();
  return v;
}

inline std::vector<SymbolicCase> loadSymbolicCases() {
  std::ifstream in(std::string(BIPED_SOURCE_DIR) + "/tests/fixtures/symbolic_dynamics.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  std::vector<SymbolicCase> out;
  for (const auto& c : doc.at("cases")) {
    SymbolicCase s;
    s.label = c.at("label").get<std::string>();
    s.stance = stanceFromString(c.at("stance").get<std::string>());
    s.actual = c.at("masses_kind").get<std::string>() == "actual";
    s.t = c.at("t").get<double>();
    s.masses_chain = vec9(c.at("masses_by_chain_position"));
    s.q = vec9(c.at("q"));
    s.qdot = vec9(c.at("qdot"));
    for (int i = 0; i < kDof; ++i) s.M.row(i) = vec9(c.at("M").at(i)).transpose();
    s.C = vec9(c.at("C"));
    s.G = vec9(c.at("G"));
    for (const auto& p : c.at("points")) s.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    for (const auto& p : c.at("com")) s.com.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    s.kinetic_energy = c.at("kinetic_energy").get<double>();
    s.potential_energy = c.at("potential_energy").get<double>();
    out.push_back(std::move(s));
  }
  return out;
}

// Largest entry-wise difference relative to the largest entry of the reference.
template <class A, class B>
double relativeError(const A& value, const B& reference) {
  const double scale = std::max(reference.cwiseAbs().maxCoeff(), 1e-300);
  return (value - reference).cwiseAbs().maxCoeff() / scale;
}

inline Vector9 paperInitialQ() {
  Vector9 q;
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  return q;
}

}  // namespace biped::test
