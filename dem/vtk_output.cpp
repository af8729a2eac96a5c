// VTK XML PolyData snapshots and the .pvd collection.
#include "dem/vtk_output.h"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace pavetwin::dem {
namespace {

vtkNew<vtkDoubleArray> vector_array(const char* name, const std::vector<Vec3>& v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetTuple(static_cast<vtkIdType>(i), v[i].data());
  return a;
}

// The snapshot of `p`; with `contacts`, the pairs `each_pair(f)` gives (f(a, b) with slots a, b) that
// overlap become lines. A member's clump is written as its body's stable id: `bodies` maps p.clump's
// indices to ids (a System's, which renumbers its bodies), or p.clump holds ids (a gathered bed).
template <class EachPair>
void write_vtp(const std::filesystem::path& file, const Particles& p, const Clumps* bodies, bool contacts, EachPair each_pair) {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(p.size()));
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < p.size(); ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), p.x[i].data());
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  poly->SetPoints(points);
  poly->SetVerts(verts);
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("radius_m");
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  vtkNew<vtkLongLongArray> ids;
  ids->SetName("id");
  for (std::size_t i = 0; i < p.size(); ++i) {
    radius->InsertNextValue(p.radius[i]);
    material->InsertNextValue(p.material[i]);
    ids->InsertNextValue(p.id[i]);
  }
  if (p.has_clumps()) {
    vtkNew<vtkIntArray> clump;
    clump->SetName("clump");
    for (const auto c : p.clump) clump->InsertNextValue(bodies != nullptr ? static_cast<int>(bodies->id_of(c)) : c);
    poly->GetPointData()->AddArray(clump);
  }
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(material);
  poly->GetPointData()->AddArray(ids);
  poly->GetPointData()->AddArray(vector_array("velocity_m_s", p.v));
  poly->GetPointData()->AddArray(vector_array("angular_velocity_rad_s", p.omega));
  poly->GetPointData()->AddArray(vector_array("force_N", p.force));
  if (contacts) {
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkDoubleArray> gap;
    gap->SetName("overlap_m");
    each_pair([&](std::uint32_t a, std::uint32_t b) {
      const double overlap = p.radius[a] + p.radius[b] - (p.x[a] - p.x[b]).norm();
      if (overlap <= 0.0) return;
      const vtkIdType ends[2] = {a, b};
      lines->InsertNextCell(2, ends);
      gap->InsertNextValue(overlap);
    });
    poly->SetLines(lines);
    // Cell data covers verts then lines; give the verts a zero overlap.
    vtkNew<vtkDoubleArray> cell_overlap;
    cell_overlap->SetName("overlap_m");
    for (std::size_t i = 0; i < p.size(); ++i) cell_overlap->InsertNextValue(0.0);
    for (vtkIdType k = 0; k < gap->GetNumberOfTuples(); ++k) cell_overlap->InsertNextValue(gap->GetValue(k));
    poly->GetCellData()->AddArray(cell_overlap);
  }
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path tmp = file.string() + ".tmp.vtp";
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (writer->Write() != 1) throw InputError(fmt::format("cannot write '{}'; check the output folder", file.string()));
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw InputError(fmt::format("cannot write '{}': {}", file.string(), ec.message()));
}

}  // namespace

void write_particles_vtp(const std::filesystem::path& file, const System& s, bool contacts) {
  const NeighborList& nl = s.neighbors();
  write_vtp(file, s.particles(), &s.clumps(), contacts, [&](auto&& f) {
    for (std::size_t k = 0; k < nl.pair_count(); ++k) f(nl.first()[k], nl.second()[k]);
  });
}

void write_particles_vtp(const std::filesystem::path& file, const Particles& p, const std::vector<std::array<std::uint32_t, 2>>* pairs) {
  write_vtp(file, p, nullptr, pairs != nullptr, [&](auto&& f) {
    for (const auto& ab : *pairs) f(ab[0], ab[1]);
  });
}


Particles read_particles_vtp(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::exists(file)) throw InputError(fmt::format("{}: no such snapshot", name));
  vtkNew<vtkXMLPolyDataReader> r;
  if (!r->CanReadFile(name.c_str())) throw InputError(fmt::format("{}: not a VTK XML PolyData file (.vtp)", name));
  r->SetFileName(name.c_str());
  r->Update();
  vtkPolyData* poly = r->GetOutput();
  vtkDataArray* radius = poly ? poly->GetPointData()->GetArray("radius_m") : nullptr;
  if (!poly || !poly->GetPoints() || !radius || radius->GetNumberOfComponents() != 1 || radius->GetNumberOfTuples() != poly->GetNumberOfPoints()) {
    throw InputError(fmt::format("{}: no point array 'radius_m' with one value per point (a particles snapshot of `pavetwin simulate`)", name));
  }
  Particles p;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double c[3];
    poly->GetPoint(i, c);
    const double rad = radius->GetTuple1(i);
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]) || !(rad > 0.0) || !std::isfinite(rad)) {
      throw InputError(fmt::format("{}: point {} has centre ({}, {}, {}) and radius {}: centres must be finite and radii positive", name, i, c[0],
                                   c[1], c[2], rad));
    }
    p.add(Vec3(c[0], c[1], c[2]), rad, 1.0, 0);
  }
  return p;
}

void PvdSeries::add(double time_s, const std::filesystem::path& snapshot) {
  entries_.emplace_back(time_s, snapshot.filename().string());
  if (entries_.size() % kWriteEvery == 0) write();
}

void PvdSeries::flush() const { write(); }

void PvdSeries::truncate_after(double time_s) {
  std::erase_if(entries_, [time_s](const auto& e) { return e.first > time_s; });
  write();
}

void PvdSeries::load() {
  entries_.clear();
  std::ifstream in(file_);
  if (!in) return;
  const std::regex entry(R"re(timestep="([^"]+)"[^>]*file="([^"]+)")re");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, entry)) entries_.emplace_back(std::stod(m[1].str()), m[2].str());
  }
}

void PvdSeries::write() const {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : entries_) out += fmt::format("    <DataSet timestep=\"{:.17g}\" part=\"0\" file=\"{}\"/>\n", t, f);
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(file_, out);
}

}  // namespace pavetwin::dem
