// How the command line refuses what it cannot run: one line "biped: error: ..." on stderr and an
// exit status from one table (README.md, "The command line"), whether the argument parser, a file
// reader or a run found the problem.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace biped {

enum ExitStatus : int {
  kExitOk = 0,
  kExitInputError = 2,        // an option, a file, a key or a value refused (nothing ran)
  kExitUnphysicalModel = 3,   // the actual model became unphysical (mass_policy = "error")
};

// The parser's refusal as the rest of the program words its errors: which subcommand, what was
// wrong, a "did you mean" for a mistyped option, and where the valid ones are listed.
std::string parseErrorText(const CLI::App& app, const CLI::ParseError& error);

// A first word that is no subcommand (CLI11 would call it a stray argument), with the valid ones.
std::string unknownSubcommandText(const CLI::App& app, const std::string& word);

}  // namespace biped
