cmake_minimum_required(VERSION 3.22)
project(clearance VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the proximity and control cycles are judged on speed.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# DESIGN.md: every program of the build is in build/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CLEARANCE_BUILD_TESTS "Build the unit and integration tests" ON)
option(CLEARANCE_BUILD_BENCHMARKS "Build the benchmark programs (Google Benchmark)" ON)
option(CLEARANCE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Where tests and configs look for ../shared (models, reference data) when CLEARANCE_SHARED is
# not set in the environment.
set(CLEARANCE_DEFAULT_SHARED "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Default shared data folder")
# The Fast DDS QoS profile file of a deployment that names none (its dds.qos_profiles).
set(CLEARANCE_DEFAULT_QOS_PROFILES "${CMAKE_SOURCE_DIR}/config/qos/clearance.xml" CACHE FILEPATH
  "Default QoS profile file")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

# Warnings are errors for our own targets only; third-party headers come in as SYSTEM.
add_library(clearance_warnings INTERFACE)
target_compile_options(clearance_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Werror)
if(CLEARANCE_SANITIZE)
  target_compile_options(clearance_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(clearance_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Bring a third-party target's include folders in as SYSTEM (some Debian config files do not).
function(clearance_system_includes target)
  foreach(dep IN LISTS ARGN)
    get_target_property(_inc ${dep} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      target_include_directories(${target} SYSTEM PRIVATE ${_inc})
    endif()
  endforeach()
endfunction()

# The DDS types (generated C++) come first: libs/transport links them.
add_subdirectory(idl)
add_subdirectory(libs)
add_subdirectory(services)

if(CLEARANCE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
