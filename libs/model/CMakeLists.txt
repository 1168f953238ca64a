# Robot models: URDF + meshes -> kinematic model; forward kinematics, Jacobians, CoM.
# Knows nothing of collisions.
file(GLOB CLEARANCE_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_model ${CLEARANCE_MODEL_SOURCES})
add_library(clearance::model ALIAS clearance_model)
target_include_directories(clearance_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_model PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model assimp::assimp PkgConfig::TINYXML2 clearance_warnings)
clearance_system_includes(clearance_model urdfdom::urdfdom_model assimp::assimp)
