#include "line_reader.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#ifdef SHAKER_HAVE_LIBEDIT
#include <histedit.h>
#endif

namespace shaker::shell {
namespace {

class StreamReader final : public LineReader {
 public:
  explicit StreamReader(std::istream& in) : in_(in) {}
  std::optional<std::string> read() override {
    std::string line;
    if (!std::getline(in_, line)) return std::nullopt;
    return line;
  }

 private:
  std::istream& in_;
};

#ifdef SHAKER_HAVE_LIBEDIT

class EditLineReader final : public LineReader {
 public:
  EditLineReader(const std::string& prompt, const std::string& history_file, std::vector<std::string> words,
                 std::atomic<bool>* interrupt)
      : prompt_(prompt), history_file_(history_file), words_(std::move(words)), interrupt_(interrupt) {
    editor_ = el_init("shaker", stdin, stdout, stderr);
    history_ = history_init();
    HistEvent event;
    history(history_, &event, H_SETSIZE, 1000);
    history(history_, &event, H_SETUNIQUE, 1);
    if (!history_file_.empty()) history(history_, &event, H_LOAD, history_file_.c_str());
    el_set(editor_, EL_CLIENTDATA, this);
    el_set(editor_, EL_PROMPT, &EditLineReader::prompt_text);
    el_set(editor_, EL_EDITOR, "emacs");
    el_set(editor_, EL_HIST, history, history_);
    el_set(editor_, EL_ADDFN, "shaker-complete", "complete a command name", &EditLineReader::complete);
    el_set(editor_, EL_BIND, "^I", "shaker-complete", nullptr);
    el_source(editor_, nullptr);  // the user's ~/.editrc, as other libedit programs read it
  }
  ~EditLineReader() override {
    HistEvent event;
    if (!history_file_.empty()) history(history_, &event, H_SAVE, history_file_.c_str());
    history_end(history_);
    el_end(editor_);
  }

  std::optional<std::string> read() override {
    for (;;) {
      if (interrupt_) *interrupt_ = false;
      int count = 0;
      errno = 0;
      const char* line = el_gets(editor_, &count);
      if (!line) {
        // Ctrl-C at the prompt interrupts the read: a fresh prompt, not the end of the session.
        if (count < 0 && (errno == EINTR || (interrupt_ && interrupt_->load()))) {
          std::fputs("^C\n", stdout);
          el_reset(editor_);
          continue;
        }
        return std::nullopt;
      }
      std::string text(line, static_cast<std::size_t>(count));
      while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
      if (text.find_first_not_of(" \t") != std::string::npos) {
        HistEvent event;
        history(history_, &event, H_ENTER, text.c_str());
        if (!history_file_.empty()) history(history_, &event, H_SAVE, history_file_.c_str());
      }
      return text;
    }
  }

 private:
  static const char* prompt_text(EditLine* editor) {
    void* self = nullptr;
    el_get(editor, EL_CLIENTDATA, &self);
    return static_cast<EditLineReader*>(self)->prompt_.c_str();
  }
  // Completes the word under the cursor from the command names (or lists the candidates).
  static unsigned char complete(EditLine* editor, int) {
    void* self = nullptr;
    el_get(editor, EL_CLIENTDATA, &self);
    const auto& words = static_cast<EditLineReader*>(self)->words_;
    const LineInfo* info = el_line(editor);
    const char* start = info->cursor;
    while (start > info->buffer && start[-1] != ' ' && start[-1] != ';') --start;
    const std::string stem(start, info->cursor);
    std::vector<std::string> matches;
    for (const auto& w : words)
      if (w.rfind(stem, 0) == 0) matches.push_back(w);
    if (matches.empty()) return CC_ERROR;
    if (matches.size() == 1) {
      el_insertstr(editor, (matches[0].substr(stem.size()) + " ").c_str());
      return CC_REDISPLAY;
    }
    std::fputs("\n", stdout);
    for (const auto& m : matches) std::fprintf(stdout, "%s  ", m.c_str());
    std::fputs("\n", stdout);
    return CC_REDISPLAY;
  }

  std::string prompt_, history_file_;
  std::vector<std::string> words_;
  std::atomic<bool>* interrupt_;
  EditLine* editor_ = nullptr;
  History* history_ = nullptr;
};

#endif

}  // namespace

std::unique_ptr<LineReader> make_stream_reader(std::istream& in) { return std::make_unique<StreamReader>(in); }

std::unique_ptr<LineReader> make_terminal_reader(const std::string& prompt, const std::string& history_file,
                                                 std::vector<std::string> words, std::atomic<bool>* interrupt) {
#ifdef SHAKER_HAVE_LIBEDIT
  return std::make_unique<EditLineReader>(prompt, history_file, std::move(words), interrupt);
#else
  (void)prompt, (void)history_file, (void)words, (void)interrupt;
  return nullptr;
#endif
}

}  // namespace shaker::shell
