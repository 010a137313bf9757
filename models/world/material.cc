#include "models/world/material.h"

#include <cmath>
#include <sstream>

#include "models/core/angles.h"

namespace omnilrf::world {
namespace {

Material Make(std::string name, double diffuse, double specular, double lobe_degrees,
              double transmittance, std::string description) {
  Material m;
  m.name = std::move(name);
  m.description = std::move(description);
  m.optics.diffuse_reflectance = diffuse;
  m.optics.specular_reflectance = specular;
  m.optics.specular_lobe_width_radians = core::DegreesToRadians(lobe_degrees);
  m.optics.transmittance = transmittance;
  return m;
}

std::string Describe(double value, const char* rule) {
  std::ostringstream out;
  out << value << "; " << rule;
  return out.str();
}

}  // namespace

const std::vector<Material>& BuiltinMaterials() {
  static const std::vector<Material> kMaterials = {
      Make("matte", 0.60, 0.0, 0.0, 0.0,
           "painted plaster or concrete wall; emulsion paint reflects ~50-70 % at 900 nm"),
      Make("white", 0.90, 0.0, 0.0, 0.0,
           "white paper or white board; the datasheets' 90 % reference target"),
      Make("gray", 0.30, 0.0, 0.0, 0.0,
           "gray floor board, unpainted concrete, gray partition; ~30 %"),
      Make("dark", 0.05, 0.0, 0.0, 0.0,
           "black matte plastic, rubber or black fabric; ~3-6 %, below the 10 % LMS reference"),
      Make("wood", 0.45, 0.02, 5.0, 0.0,
           "varnished wooden desk top, door or cupboard; ~40-50 % with a weak gloss"),
      Make("fabric", 0.12, 0.0, 0.0, 0.0,
           "dark-blue or gray office-chair fabric and cushions; ~10-15 %"),
      Make("screen", 0.03, 0.05, 2.0, 0.0,
           "glossy black monitor front or black-glass panel: dark diffuse, Fresnel gloss"),
      Make("metal", 0.25, 0.50, 5.0, 0.0,
           "bare or brushed steel and aluminium (legs, frames, bins): moderate diffuse, strong "
           "gloss"),
      Make("painted-metal", 0.50, 0.10, 5.0, 0.0,
           "light-gray powder-coated steel cabinet or locker: ~50 % diffuse, some gloss"),
      Make("wood-light", 0.55, 0.02, 5.0, 0.0,
           "pale varnished oak or beech door and door frame; lighter than 'wood', ~50-60 %"),
      Make("paper-tan", 0.75, 0.0, 0.0, 0.0,
           "beige or tan printed poster or notice paper; paper reflects ~70-80 % at 900 nm"),
      Make("poster", 0.65, 0.0, 0.0, 0.0,
           "a colourful printed poster (inks absorb a little in the NIR); ~60-70 %"),
      Make("cork", 0.35, 0.0, 0.0, 0.0, "cork notice board; ~30-40 %"),
      Make("foliage", 0.45, 0.0, 0.0, 0.0,
           "leaves of an indoor plant: green in colour, bright in the NIR (red edge) ~40-50 %"),
      Make("lamp", 0.80, 0.0, 0.0, 0.0,
           "opal diffuser of a ceiling lamp panel; the renderer draws it as the light source"),
      Make("glass", 0.002, 0.08, 1.5, 0.90,
           "clean float-glass window: 2 x 4 % Fresnel reflection in a narrow lobe, ~90 % "
           "transmitted, almost no diffuse scattering (thesis Fig. 3.2a)"),
  };
  return kMaterials;
}

bool IsBuiltinMaterial(std::string_view name) {
  for (const Material& m : BuiltinMaterials()) {
    if (m.name == name) return true;
  }
  return false;
}

std::optional<FieldIssue> FindMaterialIssue(const Material& material) {
  const sensors::SurfaceOptics& o = material.optics;
  if (material.name.empty()) return FieldIssue{"name", "is empty"};
  const auto unit = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
  if (!unit(o.diffuse_reflectance)) {
    return FieldIssue{"diffuse_reflectance", Describe(o.diffuse_reflectance, "must be in [0, 1]")};
  }
  if (!unit(o.specular_reflectance)) {
    return FieldIssue{"specular_reflectance",
                      Describe(o.specular_reflectance, "must be in [0, 1]")};
  }
  if (!unit(o.transmittance)) {
    return FieldIssue{"transmittance", Describe(o.transmittance, "must be in [0, 1]")};
  }
  if (!std::isfinite(o.specular_lobe_width_radians) || o.specular_lobe_width_radians < 0.0 ||
      o.specular_lobe_width_radians > core::kPi / 2) {
    return FieldIssue{
        "specular_lobe_width_degrees",
        Describe(core::RadiansToDegrees(o.specular_lobe_width_radians), "must be in [0, 90]")};
  }
  if (o.specular_reflectance > 0.0 && o.specular_lobe_width_radians <= 0.0) {
    return FieldIssue{"specular_lobe_width_degrees",
                      "0; must be > 0 when specular_reflectance > 0"};
  }
  const double total = o.diffuse_reflectance + o.specular_reflectance + o.transmittance;
  if (total > 1.0 + 1e-9) {
    return FieldIssue{"transmittance",
                      Describe(total, "is diffuse + specular + transmittance; must be <= 1")};
  }
  return std::nullopt;
}

}  // namespace omnilrf::world
