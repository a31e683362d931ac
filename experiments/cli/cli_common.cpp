#include "experiments/cli/cli_common.hpp"

namespace biped {

CLI::Option* addVector9Option(CLI::App& app, const std::string& name, std::vector<double>& target,
                              const std::string& description) {
  return app.add_option(name, target, description + " (9 comma-separated numbers, joints 0..8)")
      ->delimiter(',')
      ->expected(1, kDof)
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            try {
              std::size_t used = 0;
              (void)std::stod(value, &used);
              if (used != value.size()) return "'" + value + "' is not a number";
            } catch (const std::exception&) {
              return "'" + value + "' is not a number";
            }
            return "";
          },
          "NUMBER"));
}

Vector9 toVector9(const std::vector<double>& v) {
  if (v.size() != static_cast<std::size_t>(kDof))
    throw CLI::ValidationError("expected 9 values (joints 0..8), got " + std::to_string(v.size()));
  Vector9 out;
  for (int i = 0; i < kDof; ++i) out[i] = v[i];
  return out;
}

}  // namespace biped
