#pragma once
// The command-line conventions every program of the project shares (jointd, jointsim, jointctl,
// jointd-simdrive): `--version` prints app/version.hpp's line; --help prints the help; both exit
// 0. A usage error (unknown option, missing or bad value, ...) prints one line,
// "<program>: <what is wrong> (see <program> --help)", and exits 2 — not CLI11's own exit codes
// (105–109), which say nothing to a shell script. Start-up only.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "app/version.hpp"

namespace jointd {

inline constexpr int kExitUsage = 2;

/// Adds --version to `app` (call before parsing).
inline void add_version_flag(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", version_line(program), "print the version and the git commit it was built from");
}

/// What to do after CLI11 threw `e` while parsing: the exit code, with the message printed.
inline int command_line_exit(const CLI::App& app, const CLI::ParseError& e, const std::string& program,
                             std::ostream& out, std::ostream& err) {
  if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help (of the subcommand given) or --version
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  err << program << ": " << what << " (see " << program << " --help)\n";
  return kExitUsage;
}

}  // namespace jointd
