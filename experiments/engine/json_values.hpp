// Vectors, matrices and points as JSON arrays, for summaries, records and the `biped model` output.
#pragma once

#include "biped/model/types.hpp"

#include <nlohmann/json.hpp>

namespace biped {

nlohmann::ordered_json toJson(const VectorN& v);
nlohmann::ordered_json toJson(const MatrixN& m);  // list of rows
nlohmann::ordered_json toJson(const Point2& p);

}  // namespace biped
