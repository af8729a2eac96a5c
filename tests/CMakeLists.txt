# Catch2 tests. Every TEST_CASE becomes one CTest test; those tagged [slow] get the label `slow`,
# all others the label `fast` (the default suite: ctest -L fast).
find_package(Catch2 REQUIRED)
include(Catch)

add_executable(pavetwin_tests
  main.cpp
  test_units.cpp
  test_config.cpp
  test_csv_table.cpp
  test_paper_tables.cpp
  test_progress.cpp
  test_cli.cpp
  test_dem_hertz.cpp
  test_dem_laws.cpp
  test_dem_conservation.cpp
  test_dem_threads.cpp
  test_dem_fines.cpp
  test_dem_packing.cpp
  test_dem_scene.cpp
  test_dem_step_before_bonds.cpp
  test_domain_grid.cpp
  test_dem_scene_inputs.cpp
  test_dem_clumps.cpp
  test_dem_clump_scene.cpp
  test_dem_walls.cpp
  test_docs.cpp
  test_burgers.cpp
  test_bond.cpp
  test_burgers_fit.cpp
  test_dem_extremes.cpp
  test_sample_sizes.cpp
  test_mixture.cpp
  test_sample_grains.cpp
  test_reconstruct_grid.cpp
  test_evcm_plate.cpp
  test_cooling.cpp
  test_compaction.cpp
  test_imaging.cpp
  test_compare.cpp
  test_ladder_fit.cpp
  test_reconstruct.cpp
  test_stability.cpp
  test_verification.cpp
)
pavetwin_target(pavetwin_tests)
target_link_libraries(pavetwin_tests PRIVATE twin_common twin_dem twin_imaging twin_reconstruct twin_compare Catch2::Catch2)
target_compile_definitions(pavetwin_tests PRIVATE
  PAVETWIN_TEST_DATA_DIR="${PAVETWIN_DATA_DIR}"
  PAVETWIN_TEST_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  PAVETWIN_EXE="$<TARGET_FILE:pavetwin>")
add_dependencies(pavetwin_tests pavetwin)
if(PAVETWIN_MPI)
  target_compile_definitions(pavetwin_tests PRIVATE PAVETWIN_EXE_HAS_MPI)
endif()

# ctest -j runs several multi-threaded tests on the same cores: OpenMP threads that spin while
# they wait at a barrier then take the cores from each other (two thread tests side by side, with a
# background run on the second core, took 380–410 s each); waiting threads sleep instead.
catch_discover_tests(pavetwin_tests TEST_SPEC "~[slow]" PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
catch_discover_tests(pavetwin_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

# The domain decomposition's tests (PAVETWIN_MPI): the same binary under mpirun on 1, 2 and 4 ranks
# (oversubscribed on a small machine), label `mpi`.
if(PAVETWIN_MPI)
  add_executable(pavetwin_mpi_tests mpi_main.cpp test_dem_domain.cpp test_domain_clumps.cpp test_domain_allocations.cpp test_mpi_runs.cpp)
  pavetwin_target(pavetwin_mpi_tests)
  target_link_libraries(pavetwin_mpi_tests PRIVATE twin_dem_mpi twin_common Catch2::Catch2)
  target_compile_definitions(pavetwin_mpi_tests PRIVATE PAVETWIN_TEST_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
  set(mpi_env "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  foreach(ranks 1 2 4)
    add_test(NAME mpi_domain_${ranks}_ranks
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --bind-to none
                     $<TARGET_FILE:pavetwin_mpi_tests> "~[slow]")
    set_tests_properties(mpi_domain_${ranks}_ranks PROPERTIES LABELS mpi TIMEOUT 900 ENVIRONMENT "${mpi_env}")
  endforeach()
  add_test(NAME mpi_simulate_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_simulate.sh $<TARGET_FILE:pavetwin> ${MPIEXEC_EXECUTABLE} ${PAVETWIN_DATA_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
  set_tests_properties(mpi_simulate_cli PROPERTIES LABELS mpi TIMEOUT 900 ENVIRONMENT "${mpi_env}")
  # The bundled small scenes on 2 and 4 ranks against one process and the spread over seeds (minutes;
  # ranks that wait yield their core, which an oversubscribed machine needs).
  foreach(ranks 2 4)
    add_test(NAME mpi_outcomes_${ranks}_ranks
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --bind-to none
                     $<TARGET_FILE:pavetwin_mpi_tests> "[slow]")
    set_tests_properties(mpi_outcomes_${ranks}_ranks PROPERTIES LABELS slow TIMEOUT 3600
      ENVIRONMENT "${mpi_env};OMPI_MCA_mpi_yield_when_idle=1")
  endforeach()
endif()
