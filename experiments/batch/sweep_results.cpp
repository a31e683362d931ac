// Reading results files and merging the results of shards (sweep_results.hpp).
#include "experiments/batch/sweep_results.hpp"
#include "biped/support/atomic_file.hpp"
#include "biped/support/text_file.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>

namespace biped {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using sweep_detail::readJsonFile;

ResultsFile readResults(const std::string& path) {
  ResultsFile out;
  const std::optional<std::string> file = readTextFile(path);
  if (!file) return out;
  const std::string& text = *file;
  std::size_t begin = 0, line = 1;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      out.torn_bytes = text.size() - begin;
      break;
    }
    try {
      json row = json::parse(text.begin() + static_cast<long>(begin), text.begin() + static_cast<long>(end));
      if (!row.is_object() || !row.contains("id") || !row["id"].is_string()) throw std::invalid_argument("no id");
      out.rows.push_back(std::move(row));
    } catch (const std::exception&) {
      throw SweepError(path + ":" + std::to_string(line) + ": not a results row (a JSON object with an id)");
    }
    begin = end + 1;
    out.valid_bytes = begin;
    ++line;
  }
  return out;
}

nlohmann::ordered_json comparableRow(const nlohmann::ordered_json& row) {
  json r = row;
  r.erase("wall_time");
  return r;
}

MergeReport mergeSweepResults(const std::vector<std::string>& dirs, const std::string& out_file) {
  if (dirs.empty()) throw SweepError("sweep merge: give at least one sweep output directory");
  MergeReport report;
  std::string fingerprint;
  std::map<std::string, std::size_t> expected;  // id -> index
  std::map<std::string, json> rows;
  for (const auto& d : dirs) {
    const fs::path sweep_json = fs::path(d) / "sweep.json";
    if (!fs::exists(sweep_json)) throw SweepError(d + ": no sweep.json; not an output directory of biped sweep");
    const json meta = readJsonFile(sweep_json);
    if (fingerprint.empty()) {
      fingerprint = meta.value("fingerprint", "");
      for (const auto& r : meta["runs"]) expected[r["id"].get<std::string>()] = r["index"].get<std::size_t>();
      for (const auto& [id, index] : expected)
        if (index >= expected.size()) throw SweepError(sweep_json.string() + ": run index " + std::to_string(index) + " out of range");
    } else if (meta.value("fingerprint", "") != fingerprint) {
      throw SweepError(d + ": results of another sweep (fingerprint " + meta.value("fingerprint", "?") + ", not " +
                       fingerprint + " as " + dirs.front() + "); merge only shards of one sweep");
    }
    const ResultsFile results = readResults((fs::path(d) / "results.jsonl").string());
    if (results.torn_bytes)
      std::cerr << "sweep merge: " << d << "/results.jsonl ends with a partial row (" << results.torn_bytes
                << " bytes), ignored\n";
    for (const auto& row : results.rows) {
      const std::string id = row["id"];
      if (!expected.count(id)) throw SweepError(d + "/results.jsonl: row id '" + id + "' is not a run of this sweep");
      const auto [it, inserted] = rows.emplace(id, row);
      if (inserted) continue;
      if (comparableRow(it->second) == comparableRow(row))
        report.identical_duplicates.push_back(id);
      else
        report.conflicting_duplicates.push_back(id);
    }
  }
  report.expected = expected.size();
  std::vector<const json*> ordered(expected.size(), nullptr);
  for (const auto& [id, index] : expected) {
    const auto it = rows.find(id);
    if (it == rows.end())
      report.missing.push_back(id);
    else
      ordered[index] = &it->second;
  }
  std::sort(report.missing.begin(), report.missing.end());
  std::string text;
  for (const json* row : ordered)
    if (row) {
      text += row->dump() + "\n";
      ++report.merged;
    }
  const fs::path out(out_file);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  writeFileAtomically(out, text);
  return report;
}

}  // namespace biped
