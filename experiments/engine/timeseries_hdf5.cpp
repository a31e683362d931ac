#include "experiments/engine/timeseries_hdf5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>

namespace biped {

namespace {

constexpr hsize_t kChunkRows = 8192;
constexpr unsigned kDeflateLevel = 4;
constexpr std::size_t kStanceBytes = 5;  // "right", "left" (NUL-padded)
const char* const kFormat = "biped timeseries 1";

// An HDF5 handle closed by its own close function when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id < 0) throw std::runtime_error(what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what);
}

void stringAttribute(hid_t object, const char* name, const std::string& value, const std::string& where) {
  const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, where + ": attribute type");
  check(H5Tset_size(type, std::max<std::size_t>(1, value.size())), where + ": attribute size");
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, where + ": attribute space");
  const Handle attribute(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                         where + ": cannot create attribute " + name);
  check(H5Awrite(attribute, type, value.empty() ? " " : value.c_str()), where + ": cannot write attribute " + name);
}

// The column's values; per kind a buffer of the type it is stored in.
void writeColumn(hid_t file, const SimulationResult& r, const TimeseriesColumn& c, const std::string& path) {
  const hsize_t rows = r.records.size();
  const std::string where = path + ": dataset " + c.name;
  const Handle space(H5Screate_simple(1, &rows, nullptr), H5Sclose, where + ": dataspace");
  const Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, where + ": properties");
  const hsize_t chunk = std::max<hsize_t>(1, std::min(rows, kChunkRows));
  check(H5Pset_chunk(properties, 1, &chunk), where + ": chunk");
  check(H5Pset_shuffle(properties), where + ": shuffle");
  check(H5Pset_deflate(properties, kDeflateLevel), where + ": deflate");
  const TimeseriesField& f = *c.field;
  if (f.kind == TimeseriesField::Kind::Stance) {
    const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, where + ": string type");
    check(H5Tset_size(type, kStanceBytes), where + ": string size");
    check(H5Tset_strpad(type, H5T_STR_NULLPAD), where + ": string padding");
    std::vector<char> text(rows * kStanceBytes, '\0');
    for (hsize_t i = 0; i < rows; ++i) {
      const std::string s = toString(r.records.row(i).stance());
      std::memcpy(&text[i * kStanceBytes], s.data(), std::min(s.size(), kStanceBytes));
    }
    const Handle set(H5Dcreate2(file, c.name.c_str(), type, space, H5P_DEFAULT, properties, H5P_DEFAULT), H5Dclose,
                     where + ": cannot create");
    check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), where + ": cannot write");
    stringAttribute(set, "unit", c.unit, where);
    stringAttribute(set, "description", c.description, where);
    return;
  }
  const bool integer = f.kind == TimeseriesField::Kind::Integer;
  std::vector<double> values(rows);
  std::vector<long long> integers(integer ? rows : 0);
  for (hsize_t i = 0; i < rows; ++i) {
    const double v = c.has_values ? f.get(r.records.row(i), c.joint) : std::numeric_limits<double>::quiet_NaN();
    if (integer)
      integers[i] = static_cast<long long>(v);
    else
      values[i] = v;
  }
  const hid_t type = integer ? H5T_NATIVE_LLONG : H5T_NATIVE_DOUBLE;
  const hid_t stored = integer ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  const Handle set(H5Dcreate2(file, c.name.c_str(), stored, space, H5P_DEFAULT, properties, H5P_DEFAULT), H5Dclose,
                   where + ": cannot create");
  check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, integer ? static_cast<const void*>(integers.data()) : values.data()),
        where + ": cannot write");
  stringAttribute(set, "unit", c.unit, where);
  stringAttribute(set, "description", c.description, where);
}

// HDF5 prints its error stack to stderr by default; the messages here say what failed instead.
void quietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

}  // namespace

void writeTimeseriesHdf5(const SimulationResult& result, const std::vector<TimeseriesColumn>& columns,
                         std::ostream& out, const std::string& path) {
  quietHdf5();
  // The file is built in memory (HDF5's core driver, no backing store) and written as one image by
  // the caller (an AtomicFile): a failing write is then this project's error, checked and named,
  // and never leaves HDF5 holding a half-written file open.
  std::vector<char> image;
  {
    const Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, path + ": HDF5 file access properties");
    check(H5Pset_fapl_core(access, 1 << 22, 0), path + ": HDF5 in-memory driver");
    const Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), H5Fclose,
                      path + ": cannot create the HDF5 image");
    stringAttribute(file, "format", kFormat, path);
    std::string names;
    for (const TimeseriesColumn& c : columns) names += (names.empty() ? "" : ",") + c.name;
    stringAttribute(file, "columns", names, path);
    stringAttribute(file, "rows", std::to_string(result.records.size()), path);
    for (const TimeseriesColumn& c : columns) writeColumn(file, result, c, path);
    check(H5Fflush(file, H5F_SCOPE_GLOBAL), path + ": cannot complete the HDF5 image");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size <= 0) throw std::runtime_error(path + ": cannot complete the HDF5 image");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file, image.data(), image.size()) != size)
      throw std::runtime_error(path + ": cannot copy the HDF5 image");
  }
  out.write(image.data(), static_cast<std::streamsize>(image.size()));
}

Timeseries readTimeseriesHdf5(const std::string& path) {
  quietHdf5();
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path + ": cannot open as HDF5");
  const auto exists = [&](const std::string& name) { return H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0; };
  int dof = 0;
  while (dof < kMaxDof + 1 && exists("q" + std::to_string(dof))) ++dof;
  if (dof == 0 || dof > kMaxDof)
    throw std::runtime_error(path + ": no datasets q0, q1, ... (not a timeseries.h5 of biped simulate)");
  std::vector<SampleRecord> records;
  for (const TimeseriesField& f : timeseriesFields()) {
    if (!f.set) continue;
    for (int j = 0; j < (f.per_joint ? dof : 1); ++j) {
      const std::string name = f.per_joint ? f.name + std::to_string(j) : f.name;
      const std::string where = path + ": dataset " + name;
      if (!exists(name)) throw std::runtime_error(where + " is missing");
      const Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, where + ": cannot open");
      const Handle space(H5Dget_space(set), H5Sclose, where + ": no dataspace");
      hsize_t rows = 0;
      if (H5Sget_simple_extent_ndims(space) != 1 || H5Sget_simple_extent_dims(space, &rows, nullptr) < 0)
        throw std::runtime_error(where + ": not one-dimensional");
      if (records.empty()) {
        if (rows == 0) throw std::runtime_error(path + ": no samples");
        records.resize(rows);
        for (SampleRecord& s : records) {
          s.q.resize(dof);
          s.q_d.resize(dof);
        }
      } else if (rows != records.size()) {
        throw std::runtime_error(where + ": " + std::to_string(rows) + " rows, the others have " +
                                 std::to_string(records.size()));
      }
      if (f.kind == TimeseriesField::Kind::Stance) {
        const Handle type(H5Tcopy(H5T_C_S1), H5Tclose, where + ": string type");
        check(H5Tset_size(type, kStanceBytes), where + ": string size");
        check(H5Tset_strpad(type, H5T_STR_NULLPAD), where + ": string padding");
        std::vector<char> text(rows * kStanceBytes);
        check(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()), where + ": cannot read");
        for (hsize_t i = 0; i < rows; ++i) {
          const std::string s(&text[i * kStanceBytes], strnlen(&text[i * kStanceBytes], kStanceBytes));
          if (s != "right" && s != "left")
            throw std::runtime_error(where + ": row " + std::to_string(i) + " is '" + s + "', not right or left");
          f.set(records[i], j, s == "right" ? 0.0 : 1.0);
        }
        continue;
      }
      std::vector<double> values(rows);
      check(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), where + ": cannot read as numbers");
      for (hsize_t i = 0; i < rows; ++i) {
        if (!std::isfinite(values[i]))
          throw std::runtime_error(where + ": row " + std::to_string(i) + " is " + std::to_string(values[i]) +
                                   ", not a finite number");
        if (f.kind == TimeseriesField::Kind::Integer && (values[i] != std::floor(values[i]) || std::abs(values[i]) > 1e9))
          throw std::runtime_error(where + ": row " + std::to_string(i) + " is " + std::to_string(values[i]) +
                                   ", not a step number (an integer up to 1e9)");
        f.set(records[i], j, values[i]);
      }
    }
  }
  Timeseries series;
  series.reserve(records.size());
  for (const SampleRecord& r : records) series.push_back(r);
  return series;
}

}  // namespace biped
