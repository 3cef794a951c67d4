#pragma once
// Frame PNGs without stalling the run: the pixels are read back at once (the window is about to
// draw the next frame), and encoded and written by a worker thread, a few frames behind.
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

class vtkImageData;
class vtkRenderWindow;
class vtkWindowToImageFilter;

namespace shaker::render {

class PngPipeline {
 public:
  explicit PngPipeline(vtkRenderWindow* window);
  ~PngPipeline();  // waits for the frames still queued
  // Reads the window's last rendered image now; writes `png` later. Throws std::runtime_error
  // if an earlier frame could not be written.
  void write(const std::filesystem::path& png);
  // Waits until every queued frame is on disk; throws the first failure.
  void finish();

 private:
  struct Job {
    vtkSmartPointer<vtkImageData> pixels;
    std::filesystem::path png;
  };
  void work();
  void rethrow_failure();

  static constexpr std::size_t max_queued = 3;  // frames of pixels held at most
  vtkNew<vtkWindowToImageFilter> grab_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr failure_;
  std::thread worker_;
};

}  // namespace shaker::render
