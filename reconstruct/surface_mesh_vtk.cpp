// Grain surfaces by VTK (flying edges, windowed-sinc smoothing) and the ParaView files of surfaces and clusters.
#include <utility>

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include "common/errors.h"
#include "reconstruct/surface_mesh.h"

namespace pavetwin::reconstruct {
namespace {

void write_polydata(vtkPolyData* pd, const std::filesystem::path& file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(file.string().c_str());
  w->SetInputData(pd);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  if (w->Write() != 1) throw InputError(fmt::format("{}: cannot be written", file.string()));
}

}  // namespace

TriangleMesh mesh_of_grain(const VoxelGrain& g, int smoothing_iterations) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(g.nx, g.ny, g.nz);
  img->SetSpacing(g.voxel_m, g.voxel_m, g.voxel_m);
  img->SetOrigin(g.origin_m[0], g.origin_m[1], g.origin_m[2]);
  vtkNew<vtkUnsignedCharArray> a;
  a->SetNumberOfTuples(static_cast<vtkIdType>(g.mask.size()));
  for (std::size_t i = 0; i < g.mask.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), g.mask[i] ? 1 : 0);
  img->GetPointData()->SetScalars(a);
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(img);
  fe->SetValue(0, 0.5);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(fe->GetOutputPort());
  smooth->SetNumberOfIterations(smoothing_iterations);
  smooth->SetPassBand(0.1);
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->NormalizeCoordinatesOn();
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(smoothing_iterations > 0 ? smooth->GetOutputPort() : fe->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(tri->GetOutputPort());
  clean->Update();
  vtkPolyData* pd = clean->GetOutput();
  TriangleMesh m;
  m.source = g.source + " (flying edges)";
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double p[3];
    pd->GetPoint(i, p);
    m.vertices_m.push_back({p[0], p[1], p[2]});
  }
  vtkCellArray* polys = pd->GetPolys();
  vtkNew<vtkIdList> ids;
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3) continue;
    m.triangles.push_back({static_cast<std::uint32_t>(ids->GetId(0)), static_cast<std::uint32_t>(ids->GetId(1)), static_cast<std::uint32_t>(ids->GetId(2))});
  }
  if (m.triangles.empty()) throw InputError(fmt::format("{}: no surface could be made of the grain", g.source));
  // Flying edges orients its triangles along the scalar's gradient; make them face outward.
  if (signed_volume_m3(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

void write_mesh_vtp(const TriangleMesh& m, const std::filesystem::path& file) {
  vtkNew<vtkPoints> pts;
  for (const auto& v : m.vertices_m) pts->InsertNextPoint(v[0], v[1], v[2]);
  vtkNew<vtkCellArray> polys;
  for (const auto& t : m.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  write_polydata(pd, file);
}

void write_spheres_vtp(const std::vector<Vec3d>& centres_m, const std::vector<double>& radii_m, const std::filesystem::path& file) {
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("radius");
  for (std::size_t i = 0; i < centres_m.size(); ++i) {
    const vtkIdType id = pts->InsertNextPoint(centres_m[i][0], centres_m[i][1], centres_m[i][2]);
    verts->InsertNextCell(1, &id);
    radius->InsertNextValue(radii_m[i]);
  }
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(pts);
  pd->SetVerts(verts);
  pd->GetPointData()->AddArray(radius);
  pd->GetPointData()->SetActiveScalars("radius");
  write_polydata(pd, file);
}

}  // namespace pavetwin::reconstruct
