find_package(GTest REQUIRED)

# Test support: where ../shared is, and an operator-new counter for the no-allocation tests.
add_library(clearance_test_support STATIC common/shared_data.cpp)
target_include_directories(clearance_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(clearance_test_support PRIVATE
  CLEARANCE_DEFAULT_SHARED="${CLEARANCE_DEFAULT_SHARED}"
  CLEARANCE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(clearance_test_support PUBLIC GTest::gtest clearance_warnings)

# The counter interposes malloc, so it is linked only into the binaries that
# check allocations.
add_library(clearance_alloc_counter STATIC common/alloc_counter.cpp)
target_include_directories(clearance_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(clearance_alloc_counter PRIVATE clearance_warnings)

# The synthetic 30-link humanoid with STL meshes (issue 8), for a proximity test and benchmark.
add_library(clearance_synthetic_humanoid STATIC common/synthetic_humanoid.cpp)
target_include_directories(clearance_synthetic_humanoid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(clearance_synthetic_humanoid PUBLIC Eigen3::Eigen PRIVATE clearance_warnings)

# clearance_add_gtest(NAME SOURCES a.cpp b.cpp LIBS lib... [ALLOC_COUNTER]
#                     [PROPERTIES prop value...])   (PROPERTIES: CTest properties of every case)
function(clearance_add_gtest name)
  cmake_parse_arguments(T "ALLOC_COUNTER" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} clearance_test_support GTest::gtest_main
    clearance_warnings)
  if(T_ALLOC_COUNTER)
    target_link_libraries(${name} PRIVATE clearance_alloc_counter)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CLEARANCE_CLI=${CMAKE_BINARY_DIR}/bin/clearance"
    ${T_PROPERTIES})
endfunction()

include(GoogleTest)
foreach(dir idl unit/config unit/model unit/stpbv unit/distance unit/proximity unit/cli unit/control
    unit/sim unit/transport integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(CLEARANCE_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
