// The helpers the sweep files share (sweep_common.hpp).
#include "experiments/batch/sweep_common.hpp"

#include <fstream>

namespace biped::sweep_detail {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

void writeFileAtomically(const fs::path& path, const std::string& content) {
  const fs::path temp = path.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!(out << content) || !out.flush()) throw std::runtime_error(temp.string() + ": cannot write");
  }
  fs::rename(temp, path);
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
