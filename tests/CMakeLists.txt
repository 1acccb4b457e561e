find_package(GTest REQUIRED)
include(GoogleTest)

# Fast tests: every CI run. Verification tests (label "verify"): the long suite.
function(ksph_test name)
  add_executable(${name} ${name}.cpp test_main.cpp)
  target_link_libraries(${name} PRIVATE ksph_core GTest::gtest)
  gtest_discover_tests(${name} PROPERTIES LABELS "fast" ENVIRONMENT "OMP_PROC_BIND=false" DISCOVERY_TIMEOUT 60)
endfunction()

ksph_test(test_neighbors)
ksph_test(test_cell_list)

add_executable(neighbor_sum_digest neighbor_sum_digest.cpp)
target_link_libraries(neighbor_sum_digest PRIVATE ksph_core)
kokkos_check(DEVICES OPENMP RETURN_VALUE _ksph_has_openmp)
if(_ksph_has_openmp)
  add_test(NAME neighbor_sum_bitwise_1_vs_2_threads
           COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:neighbor_sum_digest>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_digests.cmake)
  set_tests_properties(neighbor_sum_bitwise_1_vs_2_threads PROPERTIES LABELS "fast")
endif()

ksph_test(test_kernels)
ksph_test(test_riemann)
ksph_test(test_density)
