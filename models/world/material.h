// Optical materials of scene surfaces, at the near-infrared wavelength of indoor LRFs
// (785–905 nm). The built-in catalogue holds the surfaces of the thesis' scenes (painted walls,
// furniture, the glass windows of Ming-Da 2F, §3.1.2 / Fig. 3.2); a scene file may add more.
// Values are typical published reflectances; each entry says where its numbers come from.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/sensors/ray_tracer.h"

namespace omnilrf::world {

struct Material {
  // Referenced by elements; lower-case with dashes ("glass", "dark-fabric").
  std::string name;
  // Where the numbers come from (why these values).
  std::string description;
  sensors::SurfaceOptics optics;
};

// The built-in catalogue: matte, white, gray, dark, wood, fabric, screen, metal, painted-metal,
// wood-light, paper-tan, poster, cork, foliage, lamp, glass. (The omnidirectional renderer's
// colours of them: camera::SurfaceColours; "lamp" is its light source.)
const std::vector<Material>& BuiltinMaterials();
bool IsBuiltinMaterial(std::string_view name);

// A broken rule of a material: the offending field ("diffuse_reflectance", ...) and what is wrong.
struct FieldIssue {
  std::string field;
  std::string problem;
};
// The first broken rule (empty name, reflectance outside [0, 1], ρ_d + ρ_s + τ > 1, a specular
// part without a lobe width), or nullopt.
std::optional<FieldIssue> FindMaterialIssue(const Material& material);

}  // namespace omnilrf::world
