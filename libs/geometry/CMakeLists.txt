# Pure geometry: convex hulls, STP-BV, support functions, GJK distance, file formats.
# Knows nothing of robots.
file(GLOB CLEARANCE_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_geometry ${CLEARANCE_GEOMETRY_SOURCES})
add_library(clearance::geometry ALIAS clearance_geometry)
target_include_directories(clearance_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_geometry PUBLIC Eigen3::Eigen PRIVATE Qhull::qhull_r clearance_warnings)
clearance_system_includes(clearance_geometry Qhull::qhull_r)
