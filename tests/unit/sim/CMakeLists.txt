# The contract of `clearance sim`, through the real binary.
clearance_add_gtest(clearance_sim_cli_test SOURCES sim_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(clearance_sim_cli_test clearance)
