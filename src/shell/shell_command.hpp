#pragma once
// `shaker shell [SCENE]` and `shaker view SCENE`: the command-line doors to the shell and the
// live view.
#include <atomic>

namespace CLI {
class App;
}

namespace shaker {
// Register the subcommands; their options live in shell_command.cpp and view_command.cpp.
CLI::App* add_shell_command(CLI::App& app);
CLI::App* add_view_command(CLI::App& app);
// Run them after a successful parse. `stop` is the flag SIGINT sets (main's handler).
int run_shell_command(std::atomic<bool>& stop);
int run_view_command(const std::atomic<bool>& stop);  // 130 when `stop` closed the window
}  // namespace shaker
