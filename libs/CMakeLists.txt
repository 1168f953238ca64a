add_subdirectory(geometry)
add_subdirectory(model)
add_subdirectory(proximity)
