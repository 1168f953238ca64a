# Scenarios (conditions and actions) and the assembly of a deployment's robot, proximity and
# controller; the in-process loop of `clearance sim`.
file(GLOB CLEARANCE_SEQUENCER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_sequencer ${CLEARANCE_SEQUENCER_SOURCES})
add_library(clearance::sequencer ALIAS clearance_sequencer)
target_include_directories(clearance_sequencer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_sequencer PUBLIC clearance_control clearance_proximity clearance_config
  clearance_model Eigen3::Eigen yaml-cpp PRIVATE nlohmann_json::nlohmann_json clearance_warnings)
