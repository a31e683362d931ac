// The Python module's sweep readers (python_module.hpp): a sweep's rows as dicts, as columns of
// numpy arrays, and its sweep.json and base configuration.
#include "experiments/python/python_module.hpp"

#include "biped/support/text_file.hpp"
#include "experiments/batch/sweep_common.hpp"
#include "experiments/batch/sweep_results.hpp"

#include <algorithm>
#include <filesystem>

namespace biped::python {

namespace {

std::filesystem::path resultsFile(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (fs::is_directory(p)) {
    if (!fs::exists(p / "results.jsonl"))
      throw SweepError(path + ": no results.jsonl; not an output directory of biped sweep (or no run has finished)");
    return p / "results.jsonl";
  }
  if (!fs::exists(p)) throw SweepError(path + ": no such sweep directory or results file");
  return p;
}

std::vector<json> sweepRows(const std::string& path) {
  const std::filesystem::path file = resultsFile(path);
  ResultsFile results = readResults(file.string());
  if (results.torn_bytes) {
    const std::string message = file.string() + " ends with a partial row (" + std::to_string(results.torn_bytes) +
                                " bytes, a write cut short), ignored";
    PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1);
  }
  // Run order: rows are appended in completion order (--jobs N, resumed sweeps).
  std::stable_sort(results.rows.begin(), results.rows.end(), [](const json& a, const json& b) {
    const bool ha = a.contains("index") && a["index"].is_number(), hb = b.contains("index") && b["index"].is_number();
    if (ha != hb) return ha;
    return ha && a["index"].get<double>() < b["index"].get<double>();
  });
  return std::move(results.rows);
}

py::list rowsList(const std::vector<json>& rows) {
  py::list l;
  for (const json& row : rows) l.append(toPython(row));
  return l;
}

// Rows flattened with dotted keys ("metrics.rms_error"); a null where other rows have an object
// (metrics of an errored run) is a missing value of each of that object's keys.
void flatten(const json& j, const std::string& prefix, std::vector<std::string>& order, std::map<std::string, const json*>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) {
      flatten(v, key, order, out);
      continue;
    }
    if (!out.count(key) && std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
    out[key] = &v;
  }
}

py::dict sweepTable(const std::vector<json>& rows) {
  std::vector<std::string> order;
  std::vector<std::map<std::string, const json*>> flat(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) flatten(rows[i], "", order, flat[i]);
  // Drop a key that is an object's name in other rows (its null stands for the missing object).
  std::vector<std::string> keys;
  for (const std::string& k : order) {
    const bool parent = std::any_of(order.begin(), order.end(), [&](const std::string& o) { return o.rfind(k + ".", 0) == 0; });
    if (!parent) keys.push_back(k);
  }
  py::module_ np = py::module_::import("numpy");
  py::dict table;
  const std::size_t m = rows.size();
  for (const std::string& key : keys) {
    std::vector<const json*> v(m, nullptr);
    for (std::size_t i = 0; i < m; ++i)
      if (auto it = flat[i].find(key); it != flat[i].end() && !it->second->is_null()) v[i] = it->second;
    const bool any = std::any_of(v.begin(), v.end(), [](const json* e) { return e != nullptr; });
    const bool all = std::all_of(v.begin(), v.end(), [](const json* e) { return e != nullptr; });
    auto every = [&](auto pred) { return any && std::all_of(v.begin(), v.end(), [&](const json* e) { return !e || pred(*e); }); };
    py::object column;
    if (all && every([](const json& e) { return e.is_number_integer(); })) {
      py::array_t<long long> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = v[i]->get<long long>();
      column = a;
    } else if (every([](const json& e) { return e.is_number(); })) {
      py::array_t<double> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = v[i] ? v[i]->get<double>() : kNaN;
      column = a;
    } else if (all && every([](const json& e) { return e.is_boolean(); })) {
      py::array_t<bool> a(static_cast<py::ssize_t>(m));
      for (std::size_t i = 0; i < m; ++i) a.mutable_at(i) = v[i]->get<bool>();
      column = a;
    } else if (all && every([](const json& e) { return e.is_string(); })) {
      py::list l;
      for (const json* e : v) l.append(e->get<std::string>());
      column = np.attr("array")(l, "dtype"_a = "str");
    } else {
      // Lists of numbers of one length: a (rows x length) array, NaN for a missing row or null.
      std::size_t length = 0;
      const bool numeric_lists = every([&](const json& e) {
        if (!e.is_array() || e.empty()) return false;
        if (length == 0) length = e.size();
        return e.size() == length && std::all_of(e.begin(), e.end(), [](const json& x) { return x.is_number() || x.is_null(); });
      });
      if (numeric_lists) {
        py::array_t<double> a({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(length)});
        auto w = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < m; ++i)
          for (std::size_t j = 0; j < length; ++j)
            w(i, j) = v[i] && !(*v[i])[j].is_null() ? (*v[i])[j].get<double>() : kNaN;
        column = a;
      } else {
        py::array a = np.attr("empty")(m, "dtype"_a = "object");
        for (std::size_t i = 0; i < m; ++i) a[py::int_(i)] = v[i] ? toPython(*v[i]) : py::object(py::none());
        column = a;
      }
    }
    table[py::str(key)] = column;
  }
  return table;
}

json readJsonFile(const std::filesystem::path& path) {
  const std::optional<std::string> text = readTextFile(path.string());
  if (!text) throw SweepError(path.string() + ": cannot read");
  try {
    return json::parse(*text);
  } catch (const json::exception& e) {
    throw SweepError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace

void defineSweeps(py::module_& m) {
  m.def("read_sweep", [](const py::object& path) { return rowsList(sweepRows(pathText(path))); }, "path"_a,
        "The rows of a sweep (DIR or DIR/results.jsonl, as biped sweep writes them) as a list of dicts, in run order "
        "(index). A partial last line (a write cut short) is dropped with a RuntimeWarning.");
  m.def("sweep_table", [](const py::object& rows_or_path) {
        if (py::isinstance<py::list>(rows_or_path) || py::isinstance<py::tuple>(rows_or_path)) {
          std::vector<json> rows;
          py::module_ js = py::module_::import("json");
          for (const py::handle row : rows_or_path) rows.push_back(json::parse(js.attr("dumps")(row).cast<std::string>()));
          return sweepTable(rows);
        }
        return sweepTable(sweepRows(pathText(rows_or_path)));
      }, "rows_or_path"_a,
        "A sweep's rows as columns: {dotted key: numpy array}, one entry per row ('parameters.alpha', 'status', "
        "'metrics.worst_rms_error', 'metrics.rms_error' as (rows, joints), ...); NaN where a row has no number.");
  m.def("read_sweep_info", [](const py::object& directory) {
        namespace fs = std::filesystem;
        const fs::path dir(pathText(directory));
        if (!fs::is_directory(dir)) throw SweepError(dir.string() + ": not a directory");
        py::dict d;
        d["sweep"] = fs::exists(dir / "sweep.json") ? toPython(readJsonFile(dir / "sweep.json")) : py::object(py::none());
        d["base_configuration"] = fs::exists(dir / "base_configuration.json")
                                      ? toPython(readJsonFile(dir / "base_configuration.json"))
                                      : py::object(py::none());
        return d;
      }, "directory"_a, "sweep.json (run count, axes, fingerprint, sweep file) and base_configuration.json of a sweep directory.");
}

}  // namespace biped::python
