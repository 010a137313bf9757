// Files embedded into a library at build time by cmake/embed_files.cmake (internal).
#pragma once

#include <span>
#include <string_view>

namespace omnilrf::world::internal {

struct EmbeddedFile {
  std::string_view name;      // file name without directory, e.g. "ncslab.json"
  std::string_view contents;  // the file's bytes
};

// data/scenes/*.json, sorted by name; defined in the generated embedded_scenes.cc.
std::span<const EmbeddedFile> EmbeddedSceneFiles();

}  // namespace omnilrf::world::internal
