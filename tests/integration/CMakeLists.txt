# Multi-process tests over real DDS: each on its own domain (tests/common/test_domain.hpp).
# RUN_SERIAL: several processes and discovery; kept away from the load of a parallel run.

# The peer of transport_echo_test: echoes robot_state to joint_command.
add_executable(clearance_transport_echo transport_echo.cpp)
target_link_libraries(clearance_transport_echo PRIVATE clearance_transport clearance_warnings)

clearance_add_gtest(clearance_transport_echo_test SOURCES transport_echo_test.cpp
  LIBS clearance_transport ALLOC_COUNTER PROPERTIES RUN_SERIAL TRUE)
target_compile_definitions(clearance_transport_echo_test PRIVATE
  CLEARANCE_TRANSPORT_ECHO="$<TARGET_FILE:clearance_transport_echo>")
add_dependencies(clearance_transport_echo_test clearance_transport_echo)

# The four services through `clearance launch`.
clearance_add_gtest(clearance_launch_test SOURCES launch_test.cpp LIBS nlohmann_json::nlohmann_json
  PROPERTIES RUN_SERIAL TRUE)
add_dependencies(clearance_launch_test clearance clearance-robot-state clearance-proximity
  clearance-controller clearance-sequencer)

# The services as child processes of the test (service_harness.hpp): task commands, the
# obstacle world, faults (kill -9).
foreach(_t task_command obstacle_world fault)
  clearance_add_gtest(clearance_${_t}_test SOURCES ${_t}_test.cpp LIBS nlohmann_json::nlohmann_json
    PROPERTIES RUN_SERIAL TRUE)
  target_compile_definitions(clearance_${_t}_test PRIVATE CLEARANCE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(clearance_${_t}_test clearance clearance-robot-state clearance-proximity
    clearance-controller clearance-sequencer)
endforeach()
