#include "frame_writers.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLPolyDataWriter.h>

namespace shaker::render {

std::string frame_stem(long index) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "frame_%05ld", index);
  return stem;
}

void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("cannot write " + target.string() + ": " + error.message());
  }
}

std::filesystem::path temporary_beside(const std::filesystem::path& target, const char* suffix) {
  std::string name(".");  // built by appending: g++ 12 misjudges "." + string (-Wrestrict)
  name.append(target.filename().string()).append(".").append(suffix);
  return target.parent_path() / name;
}

void write_window_png(vtkRenderWindow* window, const std::filesystem::path& png) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();  // the image VTK just rendered, whether or not it was blitted
  grab->ShouldRerenderOff();
  grab->Update();
  const auto temporary = temporary_beside(png);
  vtkNew<vtkPNGWriter> writer;
  writer->SetCompressionLevel(1);  // fast: a frame's pixels compress well enough at level 1
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(temporary.c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(temporary))
    throw std::runtime_error("cannot write " + png.string());
  commit_file(temporary, png);
}

void write_spheres_vtp(vtkPolyData* spheres, double time, const std::filesystem::path& vtp) {
  vtkNew<vtkPolyData> copy;
  copy->ShallowCopy(spheres);
  // One vertex cell per sphere: without cells ParaView's default surface view shows nothing
  // (its Point Gaussian representation with radius 0.5 draws them as spheres).
  vtkNew<vtkCellArray> vertices;
  const vtkIdType n = spheres->GetNumberOfPoints();
  vertices->AllocateExact(n, n);
  for (vtkIdType i = 0; i < n; ++i) vertices->InsertNextCell(1, &i);
  copy->SetVerts(vertices);
  vtkNew<vtkDoubleArray> time_value;
  time_value->SetName("TimeValue");
  time_value->InsertNextValue(time);
  vtkNew<vtkFieldData> field;
  field->AddArray(time_value);
  copy->SetFieldData(field);
  const auto temporary = temporary_beside(vtp);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(copy);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  writer->SetFileName(temporary.c_str());
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + vtp.string());
  commit_file(temporary, vtp);
}

void PvdCollection::add(double time, const std::filesystem::path& vtp) {
  entries_.push_back({time, std::filesystem::relative(vtp, pvd_.parent_path()).generic_string()});
}

void PvdCollection::write() const {
  const auto temporary = temporary_beside(pvd_);
  {
    std::ofstream out(temporary);
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "  <Collection>\n";
    char time[64];
    for (const auto& entry : entries_) {
      std::snprintf(time, sizeof time, "%.17g", entry.time);
      out << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << entry.file
          << "\"/>\n";
    }
    out << "  </Collection>\n</VTKFile>\n";
    if (!out) throw std::runtime_error("cannot write " + pvd_.string());
  }
  commit_file(temporary, pvd_);
}

}  // namespace shaker::render
