# The contract of `clearance sim`, through the real binary.
clearance_add_gtest(clearance_sim_cli_test SOURCES sim_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(clearance_sim_cli_test clearance)

# 200 reaching targets per robot through `clearance sim`, with and without avoidance.
clearance_add_gtest(clearance_stress_test SOURCES stress_test.cpp
  LIBS clearance_sequencer nlohmann_json::nlohmann_json)
add_dependencies(clearance_stress_test clearance)

# The figures' axes (sequencer::svgPlot).
clearance_add_gtest(clearance_figures_test SOURCES figures_test.cpp LIBS clearance_sequencer)
