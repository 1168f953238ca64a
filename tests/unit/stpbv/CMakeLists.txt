# STP-BV: convex hulls, the ball-hull builder, the support walk, file formats, meshes.
clearance_add_gtest(clearance_stpbv_tests
  SOURCES test_convex_hull.cpp test_stpbv_builder.cpp test_stpbv_reference.cpp test_sch_io.cpp
          test_stpbv_mesh.cpp test_stpbv_binary.cpp test_stpbv_simplify.cpp
  LIBS clearance_geometry)
clearance_add_gtest(clearance_stpbv_alloc_tests
  SOURCES test_stpbv_alloc.cpp
  LIBS clearance_geometry
  ALLOC_COUNTER)
clearance_add_gtest(clearance_stpbv_cli_tests
  SOURCES test_cli_stpbv.cpp
  LIBS clearance_geometry nlohmann_json::nlohmann_json)

# The property sweep of issue 8 (test_stpbv_sweep.cpp): a budgeted subset in the default suite,
# the long sweep (10^4 seeded cases) under `ctest -L long` only (tests/run.sh excludes it).
clearance_add_gtest(clearance_stpbv_sweep_tests
  SOURCES test_stpbv_sweep.cpp
  LIBS clearance_geometry)
add_test(NAME StpBvSweep.LongRun
  COMMAND clearance_stpbv_sweep_tests --gtest_filter=StpBvSweep.DISABLED_Long
          --gtest_also_run_disabled_tests)
set_tests_properties(StpBvSweep.LongRun PROPERTIES LABELS long TIMEOUT 36000)
