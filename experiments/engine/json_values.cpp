#include "experiments/engine/json_values.hpp"

namespace biped {

nlohmann::ordered_json toJson(const Vector9& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int i = 0; i < kDof; ++i) j.push_back(v[i]);
  return j;
}

nlohmann::ordered_json toJson(const Matrix9& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int i = 0; i < kDof; ++i) j.push_back(toJson(Vector9(m.row(i).transpose())));
  return j;
}

nlohmann::ordered_json toJson(const Point2& p) { return nlohmann::ordered_json::array({p.x(), p.y()}); }

}  // namespace biped
