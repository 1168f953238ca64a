# DDS participants, typed writers and readers over the generated types (clearance_msgs), QoS
# profiles: the only library that includes Fast DDS headers. Its public headers name the message
# types and forward-declare one Fast DDS class; everything else stays in src/.
file(GLOB CLEARANCE_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_transport ${CLEARANCE_TRANSPORT_SOURCES})
add_library(clearance::transport ALIAS clearance_transport)
target_include_directories(clearance_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# tinyxml2 (Fast DDS's own XML parser) checks a profile file before Fast DDS loads it.
target_link_libraries(clearance_transport PUBLIC clearance_msgs clearance_config clearance_sequencer
  yaml-cpp
  PRIVATE PkgConfig::TINYXML2 clearance_warnings)
