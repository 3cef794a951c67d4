#pragma once
// `shaker render RUN_DIR`: pictures from a stored trajectory (run.h5), without simulating again.
namespace CLI {
class App;
}

namespace shaker {
// Registers the subcommand; its options live in render_command.cpp.
CLI::App* add_render_command(CLI::App& app);
// Runs it after a successful parse; throws std::runtime_error with a clear message on bad input.
int run_render_command();
}  // namespace shaker
