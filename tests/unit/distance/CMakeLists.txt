# Distance tests: shapes, GJK/EPA, against FCL (test-only oracle, libccd GJK) on separated cases.
# FCL is a test-only oracle that deploy/install-deps.sh installs: required, so that its tests
# are never dropped silently.
find_package(fcl REQUIRED)

clearance_add_gtest(test_distance
  SOURCES test_shapes.cpp test_distance_analytic.cpp test_distance_penetration.cpp
  LIBS clearance_geometry)

clearance_add_gtest(test_distance_curvature
  SOURCES test_distance_curvature.cpp test_distance_fine_hulls.cpp
  LIBS clearance_geometry)

clearance_add_gtest(test_distance_alloc
  SOURCES test_distance_alloc.cpp
  LIBS clearance_geometry ALLOC_COUNTER)

# The CLI verb, run as a subprocess (CLEARANCE_CLI is set by clearance_add_gtest).
clearance_add_gtest(test_distance_cli
  SOURCES test_distance_cli.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_distance_cli clearance)

clearance_add_gtest(test_distance_fcl
  SOURCES test_distance_fcl.cpp test_distance_robustness.cpp test_distance_stpbv.cpp
  test_distance_stpbv_robustness.cpp
  LIBS clearance_geometry fcl)
clearance_system_includes(test_distance_fcl fcl)
