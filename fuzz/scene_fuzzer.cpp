// libFuzzer target: any bytes as a scene file, with or without overrides. A scene either
// parses or is refused with a SceneError; anything else (another exception, a crash, a
// sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "shaker/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    shaker::parse_scene(text, "fuzz.toml");
  } catch (const shaker::SceneError&) {
  }
  // The same bytes as a --set override must be refused or accepted just as cleanly.
  try {
    shaker::parse_scene("[system]\nN = 10\n", "fuzz.toml", {text});
  } catch (const shaker::SceneError&) {
  }
  return 0;
}
