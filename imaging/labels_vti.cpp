// Grain labels as a VTK XML image (.vti) for ParaView, and read back for the reconstruction.
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <cmath>

#include <fmt/format.h>

#include "common/errors.h"
#include "imaging/grains.h"

namespace pavetwin::imaging {

void write_labels_vti(const GrainLabels& g, double voxel_m, const std::filesystem::path& file) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(g.nx, g.ny, g.nz);
  const double h = voxel_m > 0 ? voxel_m : 1.0;
  img->SetSpacing(h, h, h);
  img->SetOrigin(0.5 * h, 0.5 * h, (g.first_slice + 0.5) * h);
  vtkNew<vtkIntArray> labels;
  labels->SetName("grain");
  labels->SetNumberOfTuples(static_cast<vtkIdType>(g.labels.size()));
  for (std::size_t i = 0; i < g.labels.size(); ++i) labels->SetValue(static_cast<vtkIdType>(i), g.labels[i]);
  img->GetPointData()->SetScalars(labels);
  std::filesystem::create_directories(file.parent_path());
  vtkNew<vtkXMLImageDataWriter> w;
  w->SetFileName(file.string().c_str());
  w->SetInputData(img);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  if (w->Write() != 1) throw InputError(fmt::format("{}: cannot be written", file.string()));
}

LabelImage read_labels_vti(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::exists(file)) throw InputError(fmt::format("{}: no such label image", name));
  vtkNew<vtkXMLImageDataReader> r;
  if (!r->CanReadFile(name.c_str())) throw InputError(fmt::format("{}: not a VTK XML image (.vti)", name));
  r->SetFileName(name.c_str());
  r->Update();
  vtkImageData* img = r->GetOutput();
  vtkDataArray* a = img ? img->GetPointData()->GetArray("grain") : nullptr;
  if (!a) a = img ? img->GetPointData()->GetScalars() : nullptr;
  if (!a || a->GetNumberOfComponents() != 1) {
    throw InputError(fmt::format("{}: no one-component point array 'grain' (write it with `pavetwin grains`)", name));
  }
  int dims[3];
  img->GetDimensions(dims);
  double spacing[3], origin[3];
  img->GetSpacing(spacing);
  img->GetOrigin(origin);
  if (spacing[0] != spacing[1] || spacing[0] != spacing[2]) {
    throw InputError(fmt::format("{}: anisotropic spacing {} x {} x {}: resample the labels to cubic voxels first", name, spacing[0], spacing[1], spacing[2]));
  }
  LabelImage out;
  out.nx = dims[0];
  out.ny = dims[1];
  out.nz = dims[2];
  out.voxel_m = spacing[0];
  out.origin_m = {origin[0], origin[1], origin[2]};
  const vtkIdType n = a->GetNumberOfTuples();
  if (n != static_cast<vtkIdType>(out.nx) * out.ny * out.nz) throw InputError(fmt::format("{}: {} labels for {} x {} x {} points", name, n, out.nx, out.ny, out.nz));
  out.labels.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    const double v = a->GetTuple1(i);
    if (!(v >= 0) || v != std::floor(v)) throw InputError(fmt::format("{}: label {} at point {} is not a non-negative integer", name, v, i));
    out.labels[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(v);
  }
  return out;
}

}  // namespace pavetwin::imaging
