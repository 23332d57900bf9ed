// The command-line conventions every host program shares, on top of CLI11: options in any
// order, --help on the program and on every verb, and one exit status for a usage error.
//   0  done (or the platform acked)
//   1  it ran and failed, or the platform refused (a nack, a timeout, a failed run)
//   2  a usage error: the line could not be understood; nothing was done
#pragma once

#include <cstdio>

#include <CLI/CLI.hpp>

namespace stewart::apps {

inline constexpr int kExitUsage = 2;

// Every verb (and every verb's verb) takes its parents' options too, so that a program's
// own options may come after the verb as well as before it (`stewart_model lqr --profile
// paper`). Set here, once the verbs exist, so that no program can forget it.
inline void let_options_fall_through(CLI::App& app) {
  for (CLI::App* verb : app.get_subcommands([](CLI::App*) { return true; })) {
    verb->fallthrough();
    let_options_fall_through(*verb);
  }
}

// Parses; -1 to go on, else the exit status (0 after --help, kExitUsage after an error,
// which is said on stderr with where to find the help).
inline int parse_command_line(CLI::App& app, int argc, char** argv, const char* program) {
  let_options_fall_through(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", program, e.what(), program);
    return kExitUsage;
  }
  return -1;
}

}  // namespace stewart::apps
