# twin_dem: the DEM engine (particles, contact laws, walls, neighbour lists, integration).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(twin_dem
  checkpoint.cpp
  burgers_fit.cpp
  clumps.cpp
  cooling.cpp
  domain_grid.cpp
  gyratory.cpp
  contact_model.cpp
  insertion.cpp
  laws/restitution.cpp
  material.cpp
  mixture.cpp
  mortar_temperature.cpp
  neighbor_list.cpp
  packing_voids.cpp
  sample_sizes.cpp
  scene.cpp
  scene_particles.cpp
  speedup.cpp
  simulation.cpp
  particles.cpp
  portable_state.cpp
  roller.cpp
  system.cpp
  system_bonds.cpp
  system_domain.cpp
  system_engine.cpp
  system_forces.cpp
  system_rebuild.cpp
  system_state.cpp
  time_function.cpp
  time_step.cpp
  vtk_output.cpp
  walls.cpp
)
pavetwin_target(twin_dem)
target_link_libraries(twin_dem PUBLIC twin_common Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE yaml-cpp spdlog::spdlog)
find_package(ZLIB REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
target_link_libraries(twin_dem PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json ${VTK_LIBRARIES})

if(PAVETWIN_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(twin_dem_mpi domain.cpp domain_engine.cpp mpi_collectives.cpp)
  pavetwin_target(twin_dem_mpi)
  target_link_libraries(twin_dem_mpi PUBLIC twin_dem MPI::MPI_CXX PRIVATE fmt::fmt)
endif()
