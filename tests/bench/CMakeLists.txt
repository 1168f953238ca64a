find_package(benchmark REQUIRED)

# --- clearance_kinematics_bench: forward kinematics and Jacobians, ours vs Orocos KDL, on JVRC-1
# (the default humanoid when ../shared is absent). Not a ctest test: run it by hand (Release).
find_library(CLEARANCE_KDL_LIBRARY orocos-kdl REQUIRED)
find_library(CLEARANCE_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
add_executable(clearance_kinematics_bench kinematics_bench.cpp)
target_link_libraries(clearance_kinematics_bench PRIVATE clearance_model clearance_test_support
  benchmark::benchmark ${CLEARANCE_KDL_PARSER_LIBRARY} ${CLEARANCE_KDL_LIBRARY}
  urdfdom::urdfdom_model clearance_warnings)
clearance_system_includes(clearance_kinematics_bench urdfdom::urdfdom_model)
target_include_directories(clearance_kinematics_bench SYSTEM PRIVATE /usr/include/eigen3)
# kdl_oracle.hpp (the joint mapping onto KDL), shared with the kinematics tests.
target_include_directories(clearance_kinematics_bench PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../unit/model)
# --- end clearance_kinematics_bench

# --- clearance_proximity_bench: one JVRC-1 pair (trajectory and random poses) against FCL's
# libccd GJK on the same hulls, and whole JVRC-1 cycles with gradients. Not a ctest test.
find_package(fcl REQUIRED)
add_executable(clearance_proximity_bench proximity_bench.cpp)
target_link_libraries(clearance_proximity_bench PRIVATE clearance_proximity clearance_test_support
  benchmark::benchmark fcl clearance_warnings)
clearance_system_includes(clearance_proximity_bench fcl)
# --- end clearance_proximity_bench

# --- clearance_figures: the gradient-continuity figure (the paper's Fig. 4 idea) as CSV + SVG.
add_executable(clearance_figures figure_continuity.cpp)
target_link_libraries(clearance_figures PRIVATE clearance_geometry clearance_warnings)
# --- end clearance_figures

# --- clearance_control_bench: solver time per cycle on JVRC-1 (6 levels) against a naive
# JacobiSVD reference in the same run. Not a ctest test.
add_executable(clearance_control_bench control_bench.cpp)
target_link_libraries(clearance_control_bench PRIVATE clearance_sequencer clearance_test_support
  clearance_warnings)
# --- end clearance_control_bench

# --- clearance_dds_round_trip: the raw two-process round trip of robot_state -> joint_command
# against clearance_transport_echo, and the sender's period jitter (deploy/measure_latency.sh).
add_executable(clearance_dds_round_trip dds_round_trip.cpp)
target_link_libraries(clearance_dds_round_trip PRIVATE clearance_transport clearance_warnings)
# --- end clearance_dds_round_trip

# --- clearance_stpbv_cache_bench: the body cache's binary read against the text layout's.
add_executable(clearance_stpbv_cache_bench stpbv_cache_bench.cpp)
target_link_libraries(clearance_stpbv_cache_bench PRIVATE clearance_geometry clearance_warnings)
# --- end clearance_stpbv_cache_bench

# --- clearance_tails_bench: query-time tails by status on 500-5000-vertex STP-BVs along a smooth
# path that dwells separated, overlapping and deep, beside FCL on the hulls (issue 8).
add_executable(clearance_tails_bench tails_bench.cpp)
target_link_libraries(clearance_tails_bench PRIVATE clearance_proximity clearance_synthetic_humanoid
  clearance_test_support fcl clearance_warnings)
clearance_system_includes(clearance_tails_bench fcl)
# --- end clearance_tails_bench
