// The helpers the sweep files share (sweep_common.hpp).
#include "experiments/batch/sweep_common.hpp"

#include <algorithm>
#include <fstream>

namespace biped::sweep_detail {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::string runIndexText(std::size_t run_count, std::size_t index) {
  const std::size_t digits = std::max<std::size_t>(5, std::to_string(std::max<std::size_t>(run_count, 1) - 1).size());
  const std::string number = std::to_string(index);
  return std::string(digits - std::min(digits, number.size()), '0') + number;
}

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
