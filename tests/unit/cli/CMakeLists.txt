# The command-line contract of `clearance model` and `clearance fk`, through the real binary
# ($CLEARANCE_CLI), with Orocos KDL as the oracle for forward kinematics and Jacobians.
find_library(CLEARANCE_KDL_LIBRARY orocos-kdl REQUIRED)
find_library(CLEARANCE_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
clearance_add_gtest(clearance_model_cli_test SOURCES model_cli_test.cpp
  LIBS clearance_model nlohmann_json::nlohmann_json PkgConfig::TINYXML2
  ${CLEARANCE_KDL_PARSER_LIBRARY} ${CLEARANCE_KDL_LIBRARY} urdfdom::urdfdom_model)
clearance_system_includes(clearance_model_cli_test urdfdom::urdfdom_model)
target_include_directories(clearance_model_cli_test SYSTEM PRIVATE /usr/include/eigen3)
# kdl_oracle.hpp, shared with the kinematics tests.
target_include_directories(clearance_model_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../model)
add_dependencies(clearance_model_cli_test clearance)

# The contract of `clearance pairs` and `clearance proximity`, against the library.
clearance_add_gtest(clearance_proximity_cli_test SOURCES proximity_cli_test.cpp
  LIBS clearance_proximity nlohmann_json::nlohmann_json)
add_dependencies(clearance_proximity_cli_test clearance)

# `clearance shm clean`: orphan Fast DDS ports removed, ports in use kept.
clearance_add_gtest(clearance_shm_clean_cli_test SOURCES shm_clean_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(clearance_shm_clean_cli_test clearance)
