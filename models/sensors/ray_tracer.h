// The interface between an LRF model and a world: cast one ray in a horizontal plane and list
// every surface it crosses, nearest first, with the optical properties the LRF needs (thesis
// §3.1.2, Fig. 3.2a: an incident beam splits into diffuse reflection, specular reflection and
// refraction/transmission). sensors does not depend on world; world::Scene implements this.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace omnilrf::sensors {

// How a surface treats an infrared beam (values at the LRF wavelength, ~ 785–905 nm).
struct SurfaceOptics {
  // Lambertian albedo: fraction of light scattered diffusely (returned ∝ cos θ).
  double diffuse_reflectance = 0.5;
  // Mirror-like fraction (Fresnel reflection of glass ≈ 0.04–0.08, polished metal ≫).
  double specular_reflectance = 0.0;
  // Angular half-width (1σ) of the specular lobe around normal incidence: the specular part
  // only returns to the sensor when the beam is within a few widths of the surface normal.
  double specular_lobe_width_radians = 0.0;
  // Fraction of light passing through (one way); > 0 for glass, 0 for opaque surfaces.
  double transmittance = 0.0;

  // Reflectance towards the sensor at incidence angle `incidence_radians` (0 = along the
  // normal), relative to a white Lambertian surface seen head-on. The specular part is a
  // Gaussian lobe of width 2w in the reflected direction (a mirror deviates the beam by 2θ),
  // whose peak radiance is ρ_s / (2 (2w)²) of a Lambertian's.
  double EffectiveReflectance(double incidence_radians) const;
};

struct SurfaceHit {
  // Distance from the ray origin, along the ray.
  double distance_meters = 0.0;
  // Angle between the ray and the surface normal, in [0, π/2].
  double incidence_radians = 0.0;
  // Identifies the flat or curved piece of surface hit (one wall segment, one box face, one
  // pillar), so that a sensor can tell one oblique surface spread over its footprint from an
  // edge in front of a background. Unique within one RayTracer.
  int surface_id = 0;
  SurfaceOptics optics;
};

// Thread-safety contract: TraceRay is const and must be safe to call concurrently.
class RayTracer {
 public:
  virtual ~RayTracer() = default;

  // Fills *hits (cleared first) with every surface the ray origin + t·direction crosses for
  // t in [0, max_range_meters], sorted by distance, counting only surfaces that span
  // `height_meters` above the floor. `direction` must be a unit vector.
  virtual void TraceRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                        double height_meters, double max_range_meters,
                        std::vector<SurfaceHit>* hits) const = 0;
};

}  // namespace omnilrf::sensors
