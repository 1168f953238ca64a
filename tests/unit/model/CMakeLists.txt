clearance_add_gtest(clearance_mesh_loader_test SOURCES mesh_loader_test.cpp LIBS clearance_model)

# Kinematics against Orocos KDL (test-only oracle, through kdl_parser on urdfdom).
find_library(CLEARANCE_KDL_LIBRARY orocos-kdl REQUIRED)
find_library(CLEARANCE_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
clearance_add_gtest(clearance_kinematics_test SOURCES kinematics_test.cpp
  LIBS clearance_model ${CLEARANCE_KDL_PARSER_LIBRARY} ${CLEARANCE_KDL_LIBRARY} urdfdom::urdfdom_model)
clearance_system_includes(clearance_kinematics_test urdfdom::urdfdom_model)
target_include_directories(clearance_kinematics_test SYSTEM PRIVATE /usr/include/eigen3)

# The default humanoid's URDF, read with urdfdom directly (independent of our loader).
clearance_add_gtest(clearance_humanoid_urdf_test SOURCES humanoid_urdf_test.cpp
  LIBS urdfdom::urdfdom_model Eigen3::Eigen)
clearance_system_includes(clearance_humanoid_urdf_test urdfdom::urdfdom_model)

clearance_add_gtest(clearance_urdf_loader_test SOURCES urdf_loader_test.cpp
  LIBS clearance_model ${CLEARANCE_KDL_PARSER_LIBRARY} ${CLEARANCE_KDL_LIBRARY} urdfdom::urdfdom_model)
clearance_system_includes(clearance_urdf_loader_test urdfdom::urdfdom_model)
target_include_directories(clearance_urdf_loader_test SYSTEM PRIVATE /usr/include/eigen3)

clearance_add_gtest(clearance_kinematics_alloc_test SOURCES kinematics_alloc_test.cpp
  LIBS clearance_model ALLOC_COUNTER)
