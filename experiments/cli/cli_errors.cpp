#include "experiments/cli/cli_errors.hpp"

#include "biped/support/name_suggestion.hpp"

#include <vector>

namespace biped {
namespace {

// The subcommand the words were for: the deepest one the parser entered (`biped gait optimize`).
const CLI::App* parsedCommand(const CLI::App& app) {
  const CLI::App* command = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : command->get_subcommands())
      if (sub->parsed()) command = sub, deeper = true;
  }
  return command;
}

// "biped gait optimize": the root is named as the user knows it, not by the path it was run from.
std::string commandPath(const CLI::App* command) {
  std::string path;
  for (const CLI::App* c = command; c; c = c->get_parent())
    path = (c->get_parent() ? c->get_name() : "biped") + (path.empty() ? "" : " " + path);
  return path;
}

std::vector<std::string> longOptionNames(const CLI::App* command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command->get_options())
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  return names;
}

// " (did you mean '--robot'?)" for each unexpected word that is a near miss of an option.
std::string optionSuggestions(const CLI::App* command) {
  std::string text;
  const std::vector<std::string> names = longOptionNames(command);
  for (const std::string& word : command->remaining()) {
    if (word.rfind("--", 0) != 0) continue;
    const std::string option = word.substr(0, word.find('='));
    if (const std::optional<std::string> nearest = nearestName(option, names))
      text += "; did you mean '" + *nearest + "' for '" + option + "'?";
  }
  return text;
}

}  // namespace

std::string parseErrorText(const CLI::App& app, const CLI::ParseError& error) {
  // A value refused by its check or by the subcommand itself ("--robot: File does not exist",
  // "gait: step_length = ...") says what and where already.
  if (dynamic_cast<const CLI::ValidationError*>(&error)) return error.what();
  const CLI::App* command = parsedCommand(app);
  std::string text = commandPath(command) + ": " + error.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) text += optionSuggestions(command);
  return text + " (" + commandPath(command) + " --help)";
}

std::string unknownSubcommandText(const CLI::App& app, const std::string& word) {
  std::vector<std::string> valid;
  for (const CLI::App* sub : app.get_subcommands({})) valid.push_back(sub->get_name());
  return "unknown subcommand '" + word + "'; valid: " + validNamesText(word, valid) + " (biped --help)";
}

}  // namespace biped
