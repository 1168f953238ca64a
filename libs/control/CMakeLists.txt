# The stack of tasks: tasks, the hierarchical solver, transitions, safety (METHOD.md §2-4).
# Links clearance_model only: proximity results come in through control::ProximityInput.
file(GLOB CLEARANCE_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_control ${CLEARANCE_CONTROL_SOURCES})
add_library(clearance::control ALIAS clearance_control)
target_include_directories(clearance_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_control PUBLIC clearance_model Eigen3::Eigen PRIVATE clearance_warnings)
# DESIGN.md: control consumes proximity results through its own value type, never the engine.
get_target_property(_control_links clearance_control LINK_LIBRARIES)
if(_control_links MATCHES "clearance_proximity|clearance_geometry")
  message(FATAL_ERROR "clearance_control must link clearance_model only, not ${_control_links}")
endif()
