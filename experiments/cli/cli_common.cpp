#include "experiments/cli/cli_common.hpp"

namespace biped {

CLI::Option* addJointVectorOption(CLI::App& app, const std::string& name, std::vector<double>& target,
                                  const std::string& description) {
  return app.add_option(name, target, description + " (comma-separated, one number per joint 0..n-1)")
      ->delimiter(',')
      ->expected(1, kMaxDof)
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

VectorN toJointVector(const std::vector<double>& v, int dof, const std::string& option) {
  if (v.size() != static_cast<std::size_t>(dof))
    throw CLI::ValidationError(option + ": expected " + std::to_string(dof) + " values (joints 0.." +
                               std::to_string(dof - 1) + " of the robot), got " + std::to_string(v.size()));
  VectorN out(dof);
  for (int i = 0; i < dof; ++i) out[i] = v[i];
  return out;
}

}  // namespace biped
