# Multi-process tests over real DDS: each on its own domain (tests/common/test_domain.hpp).

# The peer of transport_echo_test: echoes robot_state to joint_command.
add_executable(clearance_transport_echo transport_echo.cpp)
target_link_libraries(clearance_transport_echo PRIVATE clearance_transport clearance_warnings)

# RUN_SERIAL: two processes and discovery; kept away from the load of a parallel run.
clearance_add_gtest(clearance_transport_echo_test SOURCES transport_echo_test.cpp
  LIBS clearance_transport ALLOC_COUNTER PROPERTIES RUN_SERIAL TRUE)
target_compile_definitions(clearance_transport_echo_test PRIVATE
  CLEARANCE_TRANSPORT_ECHO="$<TARGET_FILE:clearance_transport_echo>")
add_dependencies(clearance_transport_echo_test clearance_transport_echo)
