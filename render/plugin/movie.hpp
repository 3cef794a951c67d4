#pragma once
// movie.mp4 from the PNG frames, by ffmpeg (H.264, yuv420p so that every player opens it).
#include <filesystem>

namespace shaker::render {

// Encodes frames_dir/frame_%05d.png from `first_index` on into `mp4` at `fps`.
// Throws std::runtime_error with ffmpeg's complaint if it fails or is missing.
void encode_movie(const std::filesystem::path& frames_dir, long first_index, double fps,
                  const std::filesystem::path& mp4);

}  // namespace shaker::render
