#include "png_pipeline.hpp"

#include <stdexcept>

#include <vtkImageData.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>

#include "frame_writers.hpp"

namespace shaker::render {

PngPipeline::PngPipeline(vtkRenderWindow* window) {
  grab_->SetInput(window);
  grab_->SetInputBufferTypeToRGB();
  grab_->ReadFrontBufferOff();  // the image VTK just rendered, whether or not it was blitted
  grab_->ShouldRerenderOff();
  worker_ = std::thread([this] { work(); });
}

PngPipeline::~PngPipeline() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void PngPipeline::rethrow_failure() {
  if (failure_) {
    auto failure = failure_;
    failure_ = nullptr;
    std::rethrow_exception(failure);
  }
}

void PngPipeline::write(const std::filesystem::path& png) {
  grab_->Modified();
  grab_->Update();
  auto pixels = vtkSmartPointer<vtkImageData>::New();
  pixels->DeepCopy(grab_->GetOutput());
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < max_queued; });
  rethrow_failure();
  queue_.push_back({pixels, png});
  changed_.notify_all();
}

void PngPipeline::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return queue_.empty() && !busy_; });
  rethrow_failure();
}

void PngPipeline::work() {
  vtkNew<vtkPNGWriter> encoder;
  encoder->SetCompressionLevel(1);  // fast: frames compress well enough at level 1
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and nothing left to write
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    std::exception_ptr failed;
    try {
      const auto temporary = temporary_beside(job.png);
      encoder->SetInputData(job.pixels);
      encoder->SetFileName(temporary.c_str());
      encoder->Write();
      if (encoder->GetErrorCode() != 0 || !std::filesystem::exists(temporary))
        throw std::runtime_error("cannot write " + job.png.string());
      commit_file(temporary, job.png);
    } catch (...) {
      failed = std::current_exception();
    }
    encoder->SetInputData(nullptr);
    lock.lock();
    busy_ = false;
    if (failed && !failure_) failure_ = failed;
    changed_.notify_all();
  }
}

}  // namespace shaker::render
