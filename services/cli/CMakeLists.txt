# `clearance <verb>`: each verb lives in its own cmd_*.cpp and registers itself (cli.hpp).
file(GLOB CLEARANCE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(clearance ${CLEARANCE_CLI_SOURCES})
target_link_libraries(clearance PRIVATE clearance_transport clearance_sequencer clearance_proximity clearance_model clearance_geometry
  nlohmann_json::nlohmann_json clearance_warnings)
install(TARGETS clearance RUNTIME DESTINATION bin)
