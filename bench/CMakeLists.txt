# bench/'s own programs: the pair pass's layouts on a shared bed (pair_layouts.cpp), the MPI domain
# decomposition's throughput driver (PAVETWIN_MPI builds only); the rest of bench/ runs the pavetwin
# command and LIGGGHTS from scripts.
add_executable(pavetwin_pair_layouts pair_layouts.cpp)
pavetwin_target(pavetwin_pair_layouts)
target_link_libraries(pavetwin_pair_layouts PRIVATE twin_dem)
if(PAVETWIN_MPI)
  add_executable(pavetwin_domain_bench domain_bed.cpp)
  pavetwin_target(pavetwin_domain_bench)
  target_link_libraries(pavetwin_domain_bench PRIVATE twin_dem_mpi twin_common)
endif()
