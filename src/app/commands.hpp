// The `volray` subcommands. Each adds its subcommand and flags to the CLI11 app and
// returns it with the function that runs it once the flags are parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

namespace volray {

using Command = std::pair<CLI::App*, std::function<void()>>;

Command addRenderCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addTfCommand(CLI::App& app);
Command addReferenceCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addBatchCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);
Command addSliceCommand(CLI::App& app);

}  // namespace volray
