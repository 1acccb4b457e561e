find_package(GTest REQUIRED)
include(GoogleTest)

# Fast tests: every CI run. Verification tests (label "verify"): the long suite.
function(ksph_test name)
  add_executable(${name} ${name}.cpp test_main.cpp)
  target_link_libraries(${name} PRIVATE ksph_core GTest::gtest)
  # discovered when ctest runs, so a build for a GPU that is not here still links
  gtest_discover_tests(${name} PROPERTIES LABELS "fast" ENVIRONMENT "OMP_PROC_BIND=false" DISCOVERY_TIMEOUT 60
                       DISCOVERY_MODE PRE_TEST)
endfunction()

ksph_test(test_neighbors)
ksph_test(test_loop_shapes)
ksph_test(test_force_shapes)
ksph_test(test_cell_list)
ksph_test(test_domain_map)
ksph_test(test_particle_records)
ksph_test(test_particle_set)

# Bitwise reproducibility: the same digest with 1 and 2 OpenMP threads.
kokkos_check(DEVICES OPENMP RETURN_VALUE _ksph_has_openmp)
foreach(prog neighbor_sum_digest hydro_digest)
  add_executable(${prog} ${prog}.cpp)
  target_link_libraries(${prog} PRIVATE ksph_core)
  if(_ksph_has_openmp)
    add_test(NAME ${prog}_bitwise_1_vs_2_threads
             COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:${prog}>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_digests.cmake)
    set_tests_properties(${prog}_bitwise_1_vs_2_threads PROPERTIES LABELS "fast" ENVIRONMENT "OMP_PROC_BIND=false")
  endif()
endforeach()

ksph_test(test_kernels)
ksph_test(test_riemann)
ksph_test(test_density)
ksph_test(test_shock_tube)
ksph_test(test_conservation)
ksph_test(test_iad)
ksph_test(test_scene_doc)
ksph_test(test_extreme)
ksph_test(test_time_bins)
# The state check's NaN tests must hold under flags that assume no NaN exists.
ksph_test(test_state_check)
target_compile_options(test_state_check PRIVATE -ffast-math)

# End-to-end tests of the ksph program (Debian's python3 with h5py and numpy).
find_program(KSPH_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(t test_check_every_shipped_scene test_bad_input_is_one_clear_line_and_no_output test_snapshot_layout
          test_restart_is_bitwise test_individual_steps_are_bitwise
          test_unstable_run_stops_with_the_last_good_state test_every_shipped_scene_runs test_paraview_and_yt_open_the_output)
  add_test(NAME cli.${t} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:ksph>
                                 ${CMAKE_SOURCE_DIR}/inputs ${t})
  set_tests_properties(cli.${t} PROPERTIES LABELS "fast" TIMEOUT 900)
endforeach()

# Output under a full disk: injected ENOSPC at each kind of write, and a real tmpfs when root.
foreach(t test_first_snapshot_fails test_later_snapshot_fails_and_restart_goes_on test_xdmf_fails
          test_summary_fails test_diagnostics_fails test_real_full_disk)
  add_test(NAME output.${t} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_output_failures.py
                                    $<TARGET_FILE:ksph> ${CMAKE_SOURCE_DIR}/inputs ${t})
  set_tests_properties(output.${t} PROPERTIES LABELS "fast" TIMEOUT 600)
endforeach()

# What single precision costs (ksph against ksph_float on Sod and Sedov).
if(TARGET ksph_float)
  add_test(NAME precision.float_against_double COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_precision.py
                                                    $<TARGET_FILE:ksph> $<TARGET_FILE:ksph_float> ${CMAKE_SOURCE_DIR}/inputs)
  set_tests_properties(precision.float_against_double PROPERTIES LABELS "fast" TIMEOUT 900 ENVIRONMENT "OMP_PROC_BIND=false")
endif()

# Pass/fail tables: the quick subset every CI run ("fast"), the whole table in "verify".
function(ksph_table script quick_name verify_name)
  add_test(NAME ${quick_name} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:ksph>
                                      ${CMAKE_SOURCE_DIR}/inputs --quick)
  set_tests_properties(${quick_name} PROPERTIES LABELS "fast" TIMEOUT 1200 ENVIRONMENT "OMP_PROC_BIND=false")
  add_test(NAME ${verify_name} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:ksph>
                                       ${CMAKE_SOURCE_DIR}/inputs)
  set_tests_properties(${verify_name} PROPERTIES LABELS "verify" TIMEOUT 3600 ENVIRONMENT "OMP_PROC_BIND=false")
endfunction()
ksph_table(verify_stiff.py stiff.quick verify.stiff)            # stiff and extreme cases
ksph_table(verify_time_steps.py time_steps.quick verify.time_steps)  # individual against global steps

# Verification suite (label "verify"; `bash scripts/test.sh verify`).
if(TARGET shock_tube_ladder)
  add_test(NAME verify.sod_ladder COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/verify_ladder.py
                                        $<TARGET_FILE:shock_tube_ladder>)
  set_tests_properties(verify.sod_ladder PROPERTIES LABELS "verify" TIMEOUT 1800 ENVIRONMENT "OMP_PROC_BIND=false")
endif()

# Your own initial conditions: round trips, SWIFT-style files, the bad-file corpus; 10^7 particles in verify.
foreach(t test_every_scene_round_trips test_swift_style_ics test_bad_files)
  add_test(NAME ics.${t} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_initial_files.py
                                 $<TARGET_FILE:ksph> ${CMAKE_SOURCE_DIR}/inputs ${t})
  set_tests_properties(ics.${t} PROPERTIES LABELS "fast" TIMEOUT 900 ENVIRONMENT "OMP_PROC_BIND=false")
endforeach()
add_test(NAME verify.ics_ten_million COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_initial_files.py
                                           $<TARGET_FILE:ksph> ${CMAKE_SOURCE_DIR}/inputs test_ten_million_particles)
set_tests_properties(verify.ics_ten_million PROPERTIES LABELS "verify" TIMEOUT 1800)

# What each switch does (Cullen-Dehnen against Morris-Monaghan, the SPHENIX conductivity) on Sod.
add_test(NAME switches.what_each_switch_does COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/verify_switches.py
                                                   $<TARGET_FILE:ksph> ${CMAKE_SOURCE_DIR}/inputs)
set_tests_properties(switches.what_each_switch_does PROPERTIES LABELS "fast" TIMEOUT 600 ENVIRONMENT "OMP_PROC_BIND=false")

# Distributed runs (KSPH_ENABLE_MPI): the same particles on 1, 2 and 3 ranks,
# neighbour counts across rank boundaries against brute force.
if(KSPH_ENABLE_MPI)
  add_executable(mpi_check mpi_check.cpp)
  target_link_libraries(mpi_check PRIVATE ksph_core)
  foreach(case neighbours neighbours_walls neighbours_slab pair_census front_ghosts sod1d sod1d_steps shear2d iad2d blast2d_iad_steps sedov3d sedov3d_steps
           sedov3d_offcentre_steps flow1d clump1d contact1d)
    add_test(NAME mpi.${case} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.py
                                      $<TARGET_FILE:mpi_check> ${MPIEXEC_EXECUTABLE} ${case})
    set_tests_properties(mpi.${case} PROPERTIES LABELS "fast" TIMEOUT 600 ENVIRONMENT "OMP_PROC_BIND=false")
  endforeach()
endif()
if(KSPH_ENABLE_MPI)
  foreach(t test_every_shipped_scene_matches_one_rank test_three_ranks_and_restart_on_other_rank_counts
            test_a_bad_state_stops_every_rank test_a_failed_write_stops_every_rank
            test_individual_steps_restart_on_other_rank_counts)
    add_test(NAME mpi.cli.${t} COMMAND ${KSPH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_cli.py $<TARGET_FILE:ksph>
                                       ${CMAKE_SOURCE_DIR}/inputs ${MPIEXEC_EXECUTABLE} ${t})
    set_tests_properties(mpi.cli.${t} PROPERTIES LABELS "fast" TIMEOUT 900
                         ENVIRONMENT "KSPH_TEST_PARALLEL_HDF5=${KSPH_HAS_PARALLEL_HDF5}")
  endforeach()
endif()

# The one-rank collectives of a build without MPI, compiled in every build.
add_executable(test_comm_serial test_comm_serial.cpp ${CMAKE_SOURCE_DIR}/src/parallel/comm_serial.cpp
                                ${CMAKE_SOURCE_DIR}/src/parallel/hdf5_ranks_none.cpp)
target_include_directories(test_comm_serial PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(test_comm_serial PRIVATE ksph_hdf5)
add_test(NAME comm.one_rank_collectives COMMAND test_comm_serial)
set_tests_properties(comm.one_rank_collectives PROPERTIES LABELS "fast")
