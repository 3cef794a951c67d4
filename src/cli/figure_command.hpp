#pragma once
// `shaker figure N|all`: runs (or reuses) the scenes a figure of the paper needs and draws it.
#include <atomic>

namespace CLI {
class App;
}

namespace shaker {
// Registers the subcommand; its options live in figure_command.cpp.
CLI::App* add_figure_command(CLI::App& app);
// Runs it after a successful parse; throws std::runtime_error with a clear message on bad input.
int run_figure_command(const std::atomic<bool>& stop);
}  // namespace shaker
