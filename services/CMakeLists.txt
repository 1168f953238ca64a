# One folder per process: the four services of DESIGN.md and the `clearance` CLI. Every program
# of the build lands in build/bin/ (set at the top level).
add_subdirectory(cli)
foreach(_service robot_state proximity controller sequencer)
  string(REPLACE "_" "-" _exe "clearance-${_service}")
  add_executable(${_exe} ${CMAKE_CURRENT_SOURCE_DIR}/${_service}/main.cpp)
  target_link_libraries(${_exe} PRIVATE clearance_transport clearance_sequencer clearance_warnings)
  install(TARGETS ${_exe} RUNTIME DESTINATION bin)
endforeach()
