#include "experiments/engine/json_values.hpp"

namespace biped {

nlohmann::ordered_json toJson(const VectorN& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

nlohmann::ordered_json toJson(const MatrixN& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int i = 0; i < m.rows(); ++i) j.push_back(toJson(VectorN(m.row(i).transpose())));
  return j;
}

nlohmann::ordered_json toJson(const Point2& p) { return nlohmann::ordered_json::array({p.x(), p.y()}); }

}  // namespace biped
