#include "command_line.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "shaker/shell.hpp"

namespace shaker::shell {

std::vector<std::string> split_commands(const std::string& line) {
  std::vector<std::string> commands;
  std::string current;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (!quoted && c == '#') break;
    if (!quoted && (c == ';' || c == '\n')) {
      commands.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  commands.push_back(current);
  // Blank commands ("a;;b", a trailing ';') are no commands.
  std::erase_if(commands, [](const std::string& c) {
    return std::all_of(c.begin(), c.end(), [](unsigned char ch) { return std::isspace(ch); });
  });
  return commands;
}

std::vector<std::string> split_words(const std::string& command) {
  std::vector<std::string> words;
  std::string current;
  bool quoted = false, have_word = false;
  for (char c : command) {
    if (c == '"') {
      quoted = !quoted;
      have_word = true;
    } else if (!quoted && std::isspace(static_cast<unsigned char>(c))) {
      if (have_word) words.push_back(current);
      current.clear();
      have_word = false;
    } else {
      current += c;
      have_word = true;
    }
  }
  if (quoted) throw ShellError("a \" is not closed");
  if (have_word) words.push_back(current);
  return words;
}

double parse_number(const std::string& word, const std::string& what) {
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(value))
    throw ShellError(fmt::format("'{}' is not a number ({})", word, what));
  return value;
}

std::uint64_t parse_count(const std::string& word, const std::string& what) {
  const double value = parse_number(word, what);
  if (value < 0 || value != std::floor(value) || value > 1e18)
    throw ShellError(fmt::format("'{}' is not a whole number >= 0 ({})", word, what));
  return static_cast<std::uint64_t>(value);
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = 3;  // more edits than this is another word
  for (const auto& name : names) {
    const std::size_t d = edit_distance(word, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

}  // namespace shaker::shell
