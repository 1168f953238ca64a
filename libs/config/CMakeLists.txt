# The deployment file (YAML) and its sections, for every library and service; the YAML reader
# that names file, line and key in its errors (scenarios use it too).
file(GLOB CLEARANCE_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_config ${CLEARANCE_CONFIG_SOURCES})
add_library(clearance::config ALIAS clearance_config)
target_include_directories(clearance_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_config PUBLIC Eigen3::Eigen yaml-cpp PRIVATE clearance_warnings)
# ${CLEARANCE_SHARED} in deployment files falls back to ../shared beside the checkout.
target_compile_definitions(clearance_config PRIVATE CLEARANCE_DEFAULT_SHARED="${CLEARANCE_DEFAULT_SHARED}"
  CLEARANCE_DEFAULT_QOS_PROFILES="${CLEARANCE_DEFAULT_QOS_PROFILES}")
