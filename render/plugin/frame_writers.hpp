#pragma once
// What a frame leaves on disk: the picture (PNG), the spheres as VTK XML PolyData (.vtp) and
// the .pvd collection that lets ParaView play the .vtp files in time. Every file is written to a
// temporary name and renamed, so an interrupted run never leaves a half-written one.
#include <filesystem>
#include <string>
#include <vector>

class vtkPolyData;
class vtkRenderWindow;

namespace shaker::render {

// "frame_00042" for index 42.
std::string frame_stem(long index);

// Reads the window's last rendered image and writes it as a PNG. Throws std::runtime_error.
void write_window_png(vtkRenderWindow* window, const std::filesystem::path& png);

// The spheres with their arrays, plus the time as field data. Throws std::runtime_error.
void write_spheres_vtp(vtkPolyData* spheres, double time, const std::filesystem::path& vtp);

// Keeps the list of .vtp files and rewrites the collection on request.
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path pvd) : pvd_(std::move(pvd)) {}
  void add(double time, const std::filesystem::path& vtp);
  void write() const;  // throws std::runtime_error
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    double time;
    std::string file;  // relative to the .pvd's folder
  };
  std::filesystem::path pvd_;
  std::vector<Entry> entries_;
};

// A hidden name beside `target` for writing it first: ".NAME.SUFFIX" in the same folder.
std::filesystem::path temporary_beside(const std::filesystem::path& target, const char* suffix = "tmp");

// Replaces `target` by `temporary` (same folder), or throws.
void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target);

}  // namespace shaker::render
