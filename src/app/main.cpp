// volray: a volume ray caster for CT and MRI. Errors from every layer arrive here as
// exceptions and become one line on stderr and exit status 1; so do command-line errors.
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"volray: a volume ray caster for CT and MRI"};
  app.require_subcommand(1);
  std::vector<volray::Command> commands = {
      volray::addRenderCommand(app),    volray::addInfoCommand(app),
      volray::addCompareCommand(app),   volray::addTfCommand(app),
      volray::addReferenceCommand(app), volray::addBenchCommand(app),
      volray::addBatchCommand(app),     volray::addViewCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line, as every other error: what CLI11 says, and where the options are listed.
    std::string where = "volray";
    for (CLI::App* sub : app.get_subcommands({}))
      if (argc > 1 && sub->get_name() == argv[1]) where += " " + sub->get_name();
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    std::cerr << "volray: " << what << " (" << where << " --help lists the options)\n";
    return 1;
  }
  try {
    for (auto& [subcommand, run] : commands)
      if (subcommand->parsed()) run();
    // What was printed must have reached its file or pipe (a full disk, a closed pipe).
    if (std::fflush(stdout) != 0 || std::ferror(stdout))
      throw std::runtime_error("could not write to standard output");
  } catch (const std::exception& e) {
    std::cerr << "volray: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
