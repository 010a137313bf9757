omnilrf_add_library(world
  PUBLIC_DEPS omnilrf::core omnilrf::sensors
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# The built-in scenes: data/scenes/*.json compiled into the library (models/world/scene_io.h).
include(${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake)
file(GLOB omnilrf_scene_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/scenes/*.json)
omnilrf_embed_files(omnilrf_world
  OUTPUT embedded_scenes.cc
  HEADER models/world/embedded_files.h
  FUNCTION omnilrf::world::internal::EmbeddedSceneFiles
  FILES ${omnilrf_scene_files})
