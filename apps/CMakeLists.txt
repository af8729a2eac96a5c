# The `pavetwin` command.
configure_file(version.h.in "${CMAKE_CURRENT_BINARY_DIR}/apps/version.h" @ONLY)
add_executable(pavetwin
  compare_commands.cpp
  fit_burgers_command.cpp
  generate_command.cpp
  imaging_commands.cpp
  main.cpp
  reconstruct_command.cpp
  run_command.cpp
  simulate_command.cpp
  tables_command.cpp
  tradeoff_command.cpp
  voids_command.cpp
)
pavetwin_target(pavetwin)
target_include_directories(pavetwin PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(pavetwin PRIVATE twin_common twin_dem twin_imaging twin_reconstruct twin_compare CLI11::CLI11 spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json)
if(PAVETWIN_MPI)
  # `mpirun -np N pavetwin simulate` runs the scene decomposed over the ranks (dem/domain_engine.h).
  target_link_libraries(pavetwin PRIVATE twin_dem_mpi)
  target_compile_definitions(pavetwin PRIVATE PAVETWIN_MPI)
endif()
