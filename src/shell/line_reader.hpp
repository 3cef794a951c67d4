#pragma once
// Where the shell's lines come from: a terminal with line editing and history (libedit), or any
// stream (a file, a pipe).
#include <atomic>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace shaker::shell {

class LineReader {
 public:
  virtual ~LineReader() = default;
  // The next line; nullopt at the end of input (Ctrl-D). Ctrl-C at the prompt gives "".
  virtual std::optional<std::string> read() = 0;
};

std::unique_ptr<LineReader> make_stream_reader(std::istream& in);

// Line editing, history kept in `history_file` (when not empty), tab completion of `words`.
// `interrupt` is the flag SIGINT sets; the prompt clears it. nullptr when libedit is missing.
std::unique_ptr<LineReader> make_terminal_reader(const std::string& prompt, const std::string& history_file,
                                                 std::vector<std::string> words, std::atomic<bool>* interrupt);

}  // namespace shaker::shell
