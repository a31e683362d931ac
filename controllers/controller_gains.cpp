#include "controllers/controller_gains.hpp"

#include "biped/support/toml_keys.hpp"

#include <toml++/toml.h>

#include <set>

#if !defined(BIPED_CONTROLLER_GAINS_PATH) || !defined(BIPED_STANCE_TOE_GAINS_PATH)
#error "BIPED_CONTROLLER_GAINS_PATH and BIPED_STANCE_TOE_GAINS_PATH must be defined by the build"
#endif

namespace biped {

std::string defaultControllerGainsPath() { return BIPED_CONTROLLER_GAINS_PATH; }
std::string defaultStanceToeGainsPath() { return BIPED_STANCE_TOE_GAINS_PATH; }

namespace {

class GainsReader {
 public:
  GainsReader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw GainsFileError(source_ + ": key '" + key + "': " + what);
  }

  void onlyKeys(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (const auto unknown = findUnknownKey(t, allowed)) fail(prefix + unknown->key, unknown->message);
  }

  const toml::table& table(const std::string& name) const {
    const toml::node* n = root_.get(name);
    if (!n) fail(name, "missing table");
    if (!n->is_table()) fail(name, "must be a table");
    return *n->as_table();
  }

  double number(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing");
    if (!n->is_number()) fail(prefix + key, "must be a number");
    return n->value<double>().value();
  }

  Eigen::VectorXd list(const toml::table& t, const std::string& prefix, const std::string& key, int size) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing");
    const toml::array* a = n->as_array();
    if (!a || static_cast<int>(a->size()) != size)
      fail(prefix + key, "must be a list of " + std::to_string(size) + " numbers");
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) {
      if (!(*a)[i].is_number()) fail(prefix + key, "entry " + std::to_string(i + 1) + " is not a number");
      v[i] = (*a)[i].value<double>().value();
    }
    return v;
  }

 private:
  const toml::table& root_;
  std::string source_;
};

toml::table parseGainsFile(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw GainsFileError(path + ": " + std::string(e.description()));
  }
}

}  // namespace

ControllerGainDefaults loadControllerGains(const std::string& path, const std::string& stance_toe_path) {
  const toml::table root = parseGainsFile(path);
  const GainsReader r(root, path);
  r.onlyKeys(root, "", {"ctc", "iabc", "srwnn_init"});
  ControllerGainDefaults g;

  const toml::table& ctc = r.table("ctc");
  r.onlyKeys(ctc, "ctc.", {"Kp", "Kd"});
  g.Kp = r.list(ctc, "ctc.", "Kp", kActuated);
  g.Kd = r.list(ctc, "ctc.", "Kd", kActuated);

  const toml::table& iabc = r.table("iabc");
  r.onlyKeys(iabc, "iabc.", {"K1", "K2", "lambda", "sigma"});
  g.K1 = r.list(iabc, "iabc.", "K1", kActuated);
  g.K2 = r.list(iabc, "iabc.", "K2", kActuated);
  g.lambda = r.list(iabc, "iabc.", "lambda", kActuated);
  g.sigma = r.number(iabc, "iabc.", "sigma");

  const toml::table& init = r.table("srwnn_init");
  r.onlyKeys(init, "srwnn_init.", {"weight_range", "d_max", "theta"});
  const Eigen::VectorXd range = r.list(init, "srwnn_init.", "weight_range", 2);
  g.initialization.weight_min = range[0];
  g.initialization.weight_max = range[1];
  if (!(range[0] <= range[1])) r.fail("srwnn_init.weight_range", "must be [min, max] with min <= max");
  g.initialization.d_max = r.number(init, "srwnn_init.", "d_max");
  if (!(g.initialization.d_max > 0.0)) r.fail("srwnn_init.d_max", "must be > 0");
  g.initialization.theta = r.number(init, "srwnn_init.", "theta");

  const toml::table toe_root = parseGainsFile(stance_toe_path);
  const GainsReader toe(toe_root, stance_toe_path);
  toe.onlyKeys(toe_root, "", {"ctc", "iabc"});
  for (const auto& [name, gains] : {std::pair<std::string, StanceToeGains*>{"ctc", &g.toe_ctc}, {"iabc", &g.toe_iabc}}) {
    const toml::table& t = toe.table(name);
    toe.onlyKeys(t, name + ".", {"kp", "kd"});
    gains->kp = toe.number(t, name + ".", "kp");
    gains->kd = toe.number(t, name + ".", "kd");
    if (!(gains->kp >= 0.0)) toe.fail(name + ".kp", "must be >= 0");
    if (!(gains->kd >= 0.0)) toe.fail(name + ".kd", "must be >= 0");
  }
  return g;
}

}  // namespace biped
