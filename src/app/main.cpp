// volray: a volume ray caster for CT and MRI. Errors from every layer arrive here as
// exceptions and become one line on stderr and exit status 1; so do command-line errors.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace {

// One line whatever it holds: a file name with a newline in it is shown as "\n".
std::string oneLine(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += '?';
    } else {
      out += c;
    }
  }
  return out;
}

int fail(const std::string& message) {
  std::string line = oneLine(message);
  // A name thousands of characters long is shortened in the middle; what is wrong is at
  // the end and stays.
  if (line.size() > 560) line = line.substr(0, 240) + " ... " + line.substr(line.size() - 300);
  std::cerr << "volray: " << line << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"volray: a volume ray caster for CT and MRI"};
  app.require_subcommand(1);
  std::vector<volray::Command> commands = {
      volray::addRenderCommand(app),    volray::addInfoCommand(app),
      volray::addCompareCommand(app),   volray::addTfCommand(app),
      volray::addReferenceCommand(app), volray::addBenchCommand(app),
      volray::addBatchCommand(app),     volray::addViewCommand(app),
      volray::addSliceCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line, as every other error: what CLI11 says, and where the options are listed.
    std::string where = "volray", names;
    bool known = false;
    for (CLI::App* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      if (argc > 1 && sub->get_name() == argv[1]) where += " " + sub->get_name(), known = true;
    }
    if (argc > 1 && !known && argv[1][0] != '-')
      return fail("\"" + std::string(argv[1]) + "\" is not a command (" + names + ")");
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    return fail(what + " (" + where + " --help lists the options)");
  }
  try {
    for (auto& [subcommand, run] : commands)
      if (subcommand->parsed()) run();
    // What was printed must have reached its file or pipe (a full disk, a closed pipe).
    if (std::fflush(stdout) != 0 || std::ferror(stdout))
      throw std::runtime_error("could not write to standard output");
  } catch (const std::filesystem::filesystem_error& e) {
    // Its what() reads "filesystem error: status: Too many levels of symbolic links [a.vti]".
    return fail(e.path1().string() + ": " + e.code().message());
  } catch (const std::bad_alloc&) {
    return fail("not enough memory for what was asked");
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}
