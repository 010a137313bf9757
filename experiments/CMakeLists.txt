add_subdirectory(io)
add_subdirectory(metrics)
add_subdirectory(tables)
add_subdirectory(cli)
