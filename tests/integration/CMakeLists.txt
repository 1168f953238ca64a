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

# Another DDS app of the launch test: malformed task commands and a non-unit quaternion.
add_executable(clearance_bad_commands bad_commands.cpp)
target_link_libraries(clearance_bad_commands PRIVATE clearance_transport clearance_warnings)

# The four services through `clearance launch`.
clearance_add_gtest(clearance_launch_test SOURCES launch_test.cpp LIBS nlohmann_json::nlohmann_json
  PROPERTIES RUN_SERIAL TRUE)
target_compile_definitions(clearance_launch_test PRIVATE
  CLEARANCE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  CLEARANCE_BAD_COMMANDS="$<TARGET_FILE:clearance_bad_commands>")
add_dependencies(clearance_launch_test clearance clearance-robot-state clearance-proximity
  clearance-controller clearance-sequencer clearance_bad_commands)

# The services as child processes of the test (service_harness.hpp): task commands, the
# obstacle world, faults (kill -9).
foreach(_t task_command obstacle_world fault)
  clearance_add_gtest(clearance_${_t}_test SOURCES ${_t}_test.cpp LIBS nlohmann_json::nlohmann_json
    PROPERTIES RUN_SERIAL TRUE)
  target_compile_definitions(clearance_${_t}_test PRIVATE CLEARANCE_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(clearance_${_t}_test clearance clearance-robot-state clearance-proximity
    clearance-controller clearance-sequencer)
endforeach()

# A client written with Cyclone DDS (C, types from `idlc -l c`) against the Fast DDS services:
# obstacle and task commands in, controller_status replies out (cyclone_client_test.cpp).
find_package(CycloneDDS QUIET)
find_program(CLEARANCE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CLEARANCE_IDLC)
  message(STATUS "clearance_cyclone_client_test skipped: CycloneDDS (CMake package) or idlc not "
                 "found (Debian packages cyclonedds-dev, cyclonedds-tools)")
else()
  enable_language(C)
  # idlc -l c on every idl/*.idl at build time, into the build dir (nothing generated committed).
  set(_cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone-generated)
  set(_cyc_sources)
  file(GLOB _cyc_idls CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
  foreach(_idl IN LISTS _cyc_idls)
    get_filename_component(_name ${_idl} NAME_WE)
    add_custom_command(
      OUTPUT ${_cyc_dir}/${_name}.c ${_cyc_dir}/${_name}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_cyc_dir}
      COMMAND ${CLEARANCE_IDLC} -l c -o ${_cyc_dir} ${_idl}
      DEPENDS ${_idl}
      COMMENT "idlc -l c ${_name}.idl"
      VERBATIM)
    list(APPEND _cyc_sources ${_cyc_dir}/${_name}.c)
  endforeach()
  add_executable(clearance_cyclone_client cyclone_client.c ${_cyc_sources})
  target_include_directories(clearance_cyclone_client PRIVATE ${_cyc_dir})
  target_link_libraries(clearance_cyclone_client PRIVATE CycloneDDS::ddsc m)
  set_target_properties(clearance_cyclone_client PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)

  clearance_add_gtest(clearance_cyclone_client_test SOURCES cyclone_client_test.cpp
    LIBS nlohmann_json::nlohmann_json PROPERTIES RUN_SERIAL TRUE TIMEOUT 60)
  target_compile_definitions(clearance_cyclone_client_test PRIVATE
    CLEARANCE_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    CLEARANCE_CYCLONE_CLIENT="$<TARGET_FILE:clearance_cyclone_client>")
  add_dependencies(clearance_cyclone_client_test clearance_cyclone_client clearance
    clearance-robot-state clearance-proximity clearance-controller clearance-sequencer)
endif()
