# Multi-process integration tests: the real service binaries on private DDS domains.
clearance_add_gtest(clearance_launch_test SOURCES launch_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(clearance_launch_test clearance clearance-robot-state clearance-proximity
  clearance-controller clearance-sequencer)
set_tests_properties(${clearance_launch_test_TESTS} PROPERTIES RUN_SERIAL TRUE)
