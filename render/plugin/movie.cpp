#include "movie.hpp"

#include <fcntl.h>
#include <cerrno>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "frame_writers.hpp"

namespace shaker::render {

void encode_movie(const std::filesystem::path& frames_dir, long first_index, double fps,
                  const std::filesystem::path& mp4) {
  const auto temporary = temporary_beside(mp4, "tmp.mp4");  // ffmpeg picks the format by the name
  const auto log = temporary_beside(mp4, "ffmpeg.log");
  const std::string rate = std::to_string(fps);
  const std::vector<std::string> arguments = {
      "ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", rate,
      "-start_number", std::to_string(first_index), "-i", (frames_dir / "frame_%05d.png").string(),
      // x264 with yuv420p needs even sizes; pad by one pixel when a side is odd
      "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
      "-r", rate, temporary.string()};
  std::vector<char*> argv;
  for (const auto& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);

  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("cannot start ffmpeg: fork failed");
  if (child == 0) {
    const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log_fd >= 0) {
      dup2(log_fd, STDERR_FILENO);
      dup2(log_fd, STDOUT_FILENO);
    }
    execvp("ffmpeg", argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::ostringstream complaint;
  complaint << std::ifstream(log).rdbuf();
  std::error_code ignored;
  std::filesystem::remove(log, ignored);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(temporary, ignored);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw std::runtime_error("cannot run ffmpeg (is it installed?) to make " + mp4.string());
    throw std::runtime_error("ffmpeg failed to make " + mp4.string() + ": " + complaint.str());
  }
  commit_file(temporary, mp4);
}

}  // namespace shaker::render
