# The DDS types: fastddsgen turns every idl/*.idl into C++ at build time, in
# build/generated/clearance/msg/ (nothing generated is committed), and clearance_msgs compiles it.
# Code includes the generated headers as "clearance/msg/<name>.h" (types) and
# "clearance/msg/<name>PubSubTypes.h" (Fast DDS type support).
find_program(CLEARANCE_FASTDDSGEN fastddsgen)
if(NOT CLEARANCE_FASTDDSGEN)
  message(FATAL_ERROR "fastddsgen not found: deploy/install-deps.sh installs it (Debian package fastddsgen)")
endif()
# Debian's libfastcdr-dev and libfastrtps-dev ship the CMake configs fastcdr and fastrtps, whose
# imported targets are also named fastcdr and fastrtps.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)

set(CLEARANCE_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
set(_msg_dir ${CLEARANCE_GENERATED_DIR}/clearance/msg)
file(GLOB _idl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)

set(_generated_sources)
foreach(_idl IN LISTS _idl_files)
  get_filename_component(_name ${_idl} NAME_WE)
  set(_outputs ${_msg_dir}/${_name}.h ${_msg_dir}/${_name}.cxx ${_msg_dir}/${_name}PubSubTypes.h
               ${_msg_dir}/${_name}PubSubTypes.cxx)
  # One temporary folder per file: two fastddsgen runs of a parallel build must not share one.
  set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-tmp/${_name})
  add_custom_command(
    OUTPUT ${_outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_msg_dir} ${_tmp}
    COMMAND ${CLEARANCE_FASTDDSGEN} -replace -d ${_msg_dir} -t ${_tmp} ${_idl}
    DEPENDS ${_idl}
    COMMENT "fastddsgen ${_name}.idl"
    VERBATIM)
  list(APPEND _generated_sources ${_msg_dir}/${_name}.cxx ${_msg_dir}/${_name}PubSubTypes.cxx)
endforeach()

# Generated code is third-party style: no clearance_warnings, and SYSTEM so that its headers do
# not trip our warnings in the code that includes them.
add_library(clearance_msgs STATIC ${_generated_sources})
add_library(clearance::msgs ALIAS clearance_msgs)
target_include_directories(clearance_msgs SYSTEM PUBLIC ${CLEARANCE_GENERATED_DIR})
target_link_libraries(clearance_msgs PUBLIC fastrtps fastcdr)
