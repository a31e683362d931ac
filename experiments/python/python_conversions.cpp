// Numpy arrays and Python values to and from the project's types (python_module.hpp).
#include "experiments/python/python_module.hpp"

#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/parameters.hpp"

namespace biped::python {

py::array_t<double> vectorArray(const VectorN& v) {
  py::array_t<double> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return a;
}

py::array_t<double> matrixArray(const MatrixN& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return a;
}

py::dict termsDict(const DynamicsTerms& t) {
  py::dict d;
  d["M"] = matrixArray(t.M);
  d["C"] = vectorArray(t.C);
  d["G"] = vectorArray(t.G);
  d["F"] = vectorArray(t.F);
  return d;
}

py::array_t<double> pointArray(const Point2& p) {
  py::array_t<double> a(2);
  a.mutable_at(0) = p.x();
  a.mutable_at(1) = p.y();
  return a;
}

// A joint vector from Python (list, tuple, numpy array): one finite value per joint, in the same
// range as the command line's option (`biped model --q`: [-100, 100], --qdot: [-1e4, 1e4]).
VectorN jointVector(const py::handle& obj, int dof, const std::string& name, double lo, double hi) {
  // Real numbers only: a cast to double would drop a complex value's imaginary part.
  const py::array raw = py::array::ensure(obj);
  const char kind = raw ? raw.dtype().kind() : 'O';
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(name + ": expected " + std::to_string(dof) + " real numbers, got a " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))) +
                         (raw ? " of dtype " + std::string(py::str(raw.dtype())) : std::string()));
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (a.ndim() != 1 || a.shape(0) != dof)
    throw std::invalid_argument(name + ": expected " + std::to_string(dof) + " values (joints 0.." + std::to_string(dof - 1) +
                                " of the robot), got shape (" +
                                [&] {
                                  std::string s;
                                  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
                                  return s + (a.ndim() == 1 ? "," : "");
                                }() + ")");
  VectorN v(dof);
  for (int i = 0; i < dof; ++i) v[i] = requireFinite(a.at(i), "", name + "[" + std::to_string(i) + "]", lo, hi);
  return v;
}

VectorN jointVectorOrZero(const py::object& obj, int dof, const std::string& name, double lo, double hi) {
  return obj.is_none() ? VectorN(VectorN::Zero(dof)) : jointVector(obj, dof, name, lo, hi);
}

py::object toPython(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(toPython(e));
      return std::move(l);
    }
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = toPython(v);
      return std::move(d);
    }
    default: return py::none();
  }
}

// A value from Python as the text the command line would take after `key=` (--set key=value):
// text as given, true/false, integers in decimal, floats in the shortest text that reads back as
// the same double, lists and arrays comma-separated ("700,300,...", like --set controller.K1=...).
std::string settingText(const py::handle& v, const std::string& key) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::array>(v) && py::cast<py::array>(v).ndim() == 0) return settingText(v.attr("item")(), key);
  // One value or one list per key: a matrix would be flattened into a list of the wrong meaning.
  if (py::isinstance<py::array>(v) && py::cast<py::array>(v).ndim() > 1)
    throw py::type_error(key + ": a " + std::to_string(py::cast<py::array>(v).ndim()) +
                         "-dimensional array; give one value or a list (1-D) of values");
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance<py::array>(v)) {
    std::string out;
    for (const py::handle e : py::iter(v)) out += (out.empty() ? "" : ",") + settingText(e, key);
    return out;
  }
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, py::module_::import("numpy").attr("bool_")))
    return py::cast<bool>(v) ? "true" : "false";
  if (!py::isinstance<py::float_>(v) && PyIndex_Check(v.ptr())) {
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
    if (!index) throw py::error_already_set();
    return py::str(index).cast<std::string>();
  }
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) return shortestText(py::cast<double>(v));
  throw std::invalid_argument(key + ": a " + py::str(py::type::of(v).attr("__name__")).cast<std::string>() +
                              " is not a valid value; give a string, number, boolean or list of numbers");
}

// Overrides as ordered (key, value) text pairs: a dict {key: value} (in its order), or a list of
// "key=value" strings exactly as given to --set.
std::vector<std::pair<std::string, std::string>> settings(const py::object& overrides) {
  std::vector<std::pair<std::string, std::string>> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [k, v] : overrides.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw std::invalid_argument("overrides: keys must be strings, got " + std::string(py::repr(k)));
      const std::string key = k.cast<std::string>();
      out.emplace_back(key, settingText(v, key));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides))
    throw std::invalid_argument("overrides: give a dict {key: value} or a list of 'key=value' strings, not one string");
  for (const py::handle e : py::iter(overrides)) {
    if (!py::isinstance<py::str>(e)) throw std::invalid_argument("overrides: a list must hold 'key=value' strings, got " + std::string(py::repr(e)));
    out.push_back(parseAssignment(e.cast<std::string>()));
  }
  return out;
}

std::map<std::string, std::string> parameterMap(const py::object& parameters) {
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : settings(parameters))
    if (!out.emplace(k, v).second) throw ParameterError("--set " + k + " is given twice");
  return out;
}

std::vector<std::string> stringList(const py::object& obj, const std::string& name) {
  std::vector<std::string> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) return {py::str(obj).cast<std::string>()};
  for (const py::handle e : py::iter(obj)) {
    if (!py::isinstance<py::str>(e) && !py::hasattr(e, "__fspath__"))
      throw std::invalid_argument(name + ": expected paths, got " + std::string(py::repr(e)));
    out.push_back(py::str(e).cast<std::string>());
  }
  return out;
}

std::string pathText(const py::object& obj) {
  return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
}

}  // namespace biped::python
