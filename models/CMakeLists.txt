add_subdirectory(core)
add_subdirectory(sensors)
add_subdirectory(world)
