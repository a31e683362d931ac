// Reading results files and merging the results of shards (sweep_results.hpp).
#include "experiments/batch/sweep_results.hpp"
#include "biped/support/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace biped {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using sweep_detail::readJsonFile;

ResultsScan scanResults(const std::string& path,
                        const std::function<void(nlohmann::ordered_json& row, const ResultsLine& where)>& each) {
  ResultsScan scan;
  std::ifstream in(path, std::ios::binary);
  if (!in) return scan;
  std::string text;
  ResultsLine where;
  while (std::getline(in, text)) {
    ++where.line;
    if (in.eof()) {  // no newline after it: a write cut short
      scan.torn_bytes = text.size();
      break;
    }
    where.length = text.size();
    try {
      json row = json::parse(text);
      if (!row.is_object() || !row.contains("id") || !row["id"].is_string() || !row.contains("index") ||
          !row["index"].is_number_unsigned())
        throw std::invalid_argument("no id or index");
      each(row, where);
    } catch (const SweepError&) {
      throw;
    } catch (const std::exception&) {
      throw SweepError(path + ":" + std::to_string(where.line) +
                       ": not a results row (a JSON object with an id and an index)");
    }
    where.offset += text.size() + 1;
    scan.valid_bytes = where.offset;
  }
  if (in.bad()) throw SweepError(path + ": cannot be read");
  return scan;
}

ResultsFile readResults(const std::string& path) {
  ResultsFile out;
  const ResultsScan scan = scanResults(path, [&](json& row, const ResultsLine&) { out.rows.push_back(std::move(row)); });
  out.valid_bytes = scan.valid_bytes;
  out.torn_bytes = scan.torn_bytes;
  return out;
}

nlohmann::ordered_json comparableRow(const nlohmann::ordered_json& row) {
  json r = row;
  r.erase("wall_time");
  return r;
}

namespace {

// Where a run's row is: which directory's results file, at which bytes (length 0: no row yet).
struct RowPlace {
  std::uint32_t source = 0;
  std::uint32_t length = 0;
  std::uint64_t offset = 0;
};

std::string rowText(std::ifstream& file, const RowPlace& place) {
  std::string text(place.length, '\0');
  file.seekg(static_cast<std::streamoff>(place.offset));
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!file) throw std::runtime_error("cannot read back a row of a results file");
  return text;
}

}  // namespace

MergeReport mergeSweepResults(const std::vector<std::string>& dirs, const std::string& out_file) {
  if (dirs.empty()) throw SweepError("sweep merge: give at least one sweep output directory");
  if (dirs.size() > std::numeric_limits<std::uint32_t>::max()) throw SweepError("sweep merge: too many directories");
  MergeReport report;
  std::string fingerprint;
  std::vector<RowPlace> places;
  std::vector<std::ifstream> files;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const fs::path sweep_json = fs::path(dirs[d]) / "sweep.json";
    if (!fs::exists(sweep_json)) throw SweepError(dirs[d] + ": no sweep.json; not an output directory of biped sweep");
    const json meta = readJsonFile(sweep_json);
    if (d == 0) {
      fingerprint = meta.value("fingerprint", "");
      const json total = meta.value("runs_total", json());
      if (!total.is_number_unsigned() || total.get<std::uint64_t>() > kMaxSweepRuns)
        throw SweepError(sweep_json.string() + ": runs_total is not a run count of at most " +
                         std::to_string(kMaxSweepRuns));
      places.resize(total.get<std::size_t>());
    } else if (meta.value("fingerprint", "") != fingerprint) {
      throw SweepError(dirs[d] + ": results of another sweep (fingerprint " + meta.value("fingerprint", "?") + ", not " +
                       fingerprint + " as " + dirs.front() + "); merge only shards of one sweep");
    }
    const std::string results = (fs::path(dirs[d]) / "results.jsonl").string();
    files.emplace_back(results, std::ios::binary);
    const ResultsScan scan = scanResults(results, [&](json& row, const ResultsLine& where) {
      const std::string id = row["id"];
      const std::size_t index = row["index"].get<std::size_t>();
      if (index >= places.size() || id.rfind(sweep_detail::runIndexText(places.size(), index) + "-", 0) != 0)
        throw SweepError(results + ":" + std::to_string(where.line) + ": row id '" + id + "' (index " +
                         std::to_string(index) + ") is not a run of this sweep of " + std::to_string(places.size()) +
                         " runs");
      RowPlace& place = places[index];
      if (place.length == 0) {
        place = {static_cast<std::uint32_t>(d), static_cast<std::uint32_t>(where.length), where.offset};
        return;
      }
      const json first = json::parse(rowText(files[place.source], place));
      (comparableRow(first) == comparableRow(row) ? report.identical_duplicates : report.conflicting_duplicates)
          .push_back(id);
    });
    if (scan.torn_bytes)
      std::cerr << "sweep merge: " << dirs[d] << "/results.jsonl ends with a partial row (" << scan.torn_bytes
                << " bytes), ignored\n";
  }
  report.expected = places.size();
  const fs::path out(out_file);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  AtomicFile merged(out.string());
  for (std::size_t index = 0; index < places.size(); ++index) {
    if (places[index].length == 0) {
      report.missing.push_back(sweep_detail::runIndexText(places.size(), index));
      continue;
    }
    merged.stream() << rowText(files[places[index].source], places[index]) << '\n';
    ++report.merged;
  }
  merged.commit();
  return report;
}

}  // namespace biped
