// The helpers the sweep files share (sweep_common.hpp).
#include "experiments/batch/sweep_common.hpp"

#include <fstream>

namespace biped::sweep_detail {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

json readJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw SweepError(path.string() + ": cannot read");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw SweepError(path.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace biped::sweep_detail
