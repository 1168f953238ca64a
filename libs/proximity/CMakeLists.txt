# Collision bodies of a robot, pair sets, per-cycle distances and gradients.
file(GLOB CLEARANCE_PROXIMITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_proximity ${CLEARANCE_PROXIMITY_SOURCES})
add_library(clearance::proximity ALIAS clearance_proximity)
target_include_directories(clearance_proximity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_proximity PUBLIC clearance_model clearance_geometry Eigen3::Eigen
  clearance_config PRIVATE PkgConfig::TINYXML2 clearance_warnings)
