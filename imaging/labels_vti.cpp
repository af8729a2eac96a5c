// Grain labels as a VTK XML image (.vti) for ParaView.
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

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

}  // namespace pavetwin::imaging
