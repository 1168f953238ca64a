# STP-BV: convex hulls, the ball-hull builder, the support walk, file formats, meshes.
clearance_add_gtest(clearance_stpbv_tests
  SOURCES test_convex_hull.cpp test_stpbv_builder.cpp test_stpbv_reference.cpp test_sch_io.cpp
          test_stpbv_mesh.cpp
  LIBS clearance_geometry)
clearance_add_gtest(clearance_stpbv_alloc_tests
  SOURCES test_stpbv_alloc.cpp
  LIBS clearance_geometry
  ALLOC_COUNTER)
clearance_add_gtest(clearance_stpbv_cli_tests
  SOURCES test_cli_stpbv.cpp
  LIBS clearance_geometry nlohmann_json::nlohmann_json)
