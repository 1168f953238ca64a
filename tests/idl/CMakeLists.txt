# The IDL must stay portable (DESIGN.md, "DDS interface"): Cyclone DDS's idlc compiles every file
# too. The script looks for idlc when the test runs, so installing it later needs no reconfigure.
add_test(NAME IdlCompilesWithCycloneIdlc
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_SOURCE_DIR}/idl
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/idlc_check.cmake)
set_tests_properties(IdlCompilesWithCycloneIdlc PROPERTIES
  SKIP_REGULAR_EXPRESSION "SKIPPED: idlc not found")
