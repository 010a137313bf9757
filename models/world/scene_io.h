// The scene file format (JSON, metres; documented in data/scenes/README.md) and the built-in
// scenes, which are the files data/scenes/*.json embedded into the library at build time (so the
// program works from any directory and after installation).
//
// Parsing is strict, like Cartographer's configuration reader: an unknown key, a wrong type, a
// duplicated key, a missing required field, a negative height / range / radius or an unknown
// material is an error. Every error is a core::DataError "<source>:<line>: <what>", with the line
// of the offending key (or of the syntax error).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "models/world/scene.h"

namespace omnilrf::world {

// `source_name` names the text in messages (a path, or "data/scenes/<name>.json" for built-ins).
Scene ParseScene(std::string_view json_text, const std::string& source_name);
// Throws core::DataError(path, 0, ...) when the file cannot be read.
Scene LoadSceneFile(const std::string& path);

// Names of the embedded scenes ("corridor-4f", "corridor-5f", "ming-da-2f", "ncslab"), sorted.
std::vector<std::string> BuiltinSceneNames();
// The JSON text of a built-in scene; throws core::InvalidInput for an unknown name.
std::string_view BuiltinSceneText(std::string_view name);
// A path when a file of that name exists, the text contains '/' or ends in ".json"; otherwise a
// built-in name. Throws core::InvalidInput for an unknown name, listing the built-in ones.
Scene LoadScene(const std::string& name_or_path);

// Pretty-printed JSON that ParseScene reads back to an equal scene (only the scene's own
// materials are written; built-ins are implied).
std::string SceneToJson(const Scene& scene);

}  // namespace omnilrf::world
