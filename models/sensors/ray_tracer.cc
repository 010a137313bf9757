#include "models/sensors/ray_tracer.h"

#include <algorithm>
#include <cmath>

namespace omnilrf::sensors {

double SurfaceOptics::EffectiveReflectance(double incidence_radians) const {
  const double cosine = std::max(0.0, std::cos(incidence_radians));
  double reflectance = diffuse_reflectance * cosine;
  if (specular_reflectance > 0.0 && specular_lobe_width_radians > 0.0) {
    const double w = specular_lobe_width_radians;
    const double z = incidence_radians / w;
    reflectance += specular_reflectance / (8.0 * w * w) * std::exp(-0.5 * z * z);
  }
  return reflectance;
}

}  // namespace omnilrf::sensors
