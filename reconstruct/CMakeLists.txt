# twin_reconstruct: grains to sphere clusters (clump templates) with a measured shape error.
# CGAL, VTK and Eigen are private. CGAL is in two translation units only (medial_axis.cpp,
# surface_mesh_cgal.cpp): it compiles slowly on two cores.
find_package(CGAL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore IOXML)
add_library(twin_reconstruct
  ball_cover.cpp
  cluster_quality.cpp
  grain_library.cpp
  medial_axis.cpp
  mesh_mass_properties.cpp
  row_overlap.cpp
  shapes.cpp
  sphere_cluster.cpp
  surface_mesh_cgal.cpp
  surface_mesh_vtk.cpp
  template_file.cpp
  voxel_grain.cpp
)
pavetwin_target(twin_reconstruct)
target_link_libraries(twin_reconstruct PUBLIC twin_common twin_imaging PRIVATE OpenMP::OpenMP_CXX CGAL::CGAL Eigen3::Eigen ${VTK_LIBRARIES} fmt::fmt nlohmann_json::nlohmann_json)
