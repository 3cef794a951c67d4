// Helpers every command family uses: argument counts and numbers with their errors.
#include <cmath>

#include <fmt/format.h>

#include "commands.hpp"

namespace shaker::shell {

std::string format_estimate(double mean, double error) {
  if (!(error > 0) || !std::isfinite(error)) return fmt::format("{:.6g}", mean);
  // Two significant digits of the error, the mean to the same decimal place.
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(error))));
  return fmt::format("{:.{}f} +- {:.{}f}", mean, decimals, error, decimals);
}

void expect_arguments(const std::string& command, const Words& words, std::size_t least, std::size_t most) {
  if (words.size() < least || words.size() > most)
    throw ShellError(fmt::format("{} takes {}", command,
                                 most == 0 ? std::string("no arguments")
                                 : least == most ? fmt::format("{} argument{}", least, least == 1 ? "" : "s")
                                                 : fmt::format("{} to {} arguments", least, most)));
}

}  // namespace shaker::shell
