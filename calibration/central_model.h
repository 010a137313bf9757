// Central omnidirectional camera models behind one interface: a model maps a point in the camera
// frame to a pixel (Project) and a pixel to a ray (Unproject), for a parameter vector it names
// (ParameterNames, units in the names). The models, one file each:
//
//   "scaramuzza"     Scaramuzza, Martinelli & Siegwart 2006 (OCamCalib): a polynomial
//                    f(ρ) = a0 + a2 ρ² + a3 ρ³ + a4 ρ⁴ of the distance ρ from the centre, and an
//                    affine map [c d; e 1] of the image plane (scaramuzza_model.cc)
//   "unified"        Mei & Rives 2007: the unit sphere, ξ, a pinhole with radial-tangential
//                    distortion k1, k2, p1, p2 (the model of cv::omnidir and Kalibr's omni-radtan;
//                    mei_model.cc)
//   "eucm"           Khomutenko, Garcia & Martinet 2016, the extended unified model: α, β
//                    (eucm_model.cc)
//   "double-sphere"  Usenko, Demmel & Cremers 2018: two unit spheres ξ apart, α
//                    (double_sphere_model.cc)
//
// Frames: x right and y down in the image, z along the mirror axis towards the scene the centre of
// the image shows. Pixels are 0-based (OpenCV's convention: the centre of the first pixel is 0, 0).
// Jacobians are exact (automatic differentiation) and row-major: d_params is 2 × NumParameters(),
// d_point is 2 × 3. Thread-safe: a model holds no state beyond its name and parameter list.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace omnilrf::calibration {

class CentralModel {
 public:
  virtual ~CentralModel() = default;

  // The name `--model` takes ("scaramuzza", "unified", "eucm", "double-sphere").
  virtual std::string_view Name() const = 0;
  // One name per parameter, its unit as a suffix ("fx_px", "xi", "a2_per_px"), in vector order.
  virtual std::span<const std::string_view> ParameterNames() const = 0;
  size_t NumParameters() const { return ParameterNames().size(); }
  // The indices of the principal point's u and v (the projection centre) in the vector.
  virtual std::array<int, 2> PrincipalPointIndices() const = 0;

  // The pixel of `point` (camera frame, any non-zero length); false when the model cannot image
  // it (behind its field of view). d_params / d_point may be null.
  virtual bool Project(std::span<const double> params, const Eigen::Vector3d& point,
                       Eigen::Vector2d* pixel, double* d_params = nullptr,
                       double* d_point = nullptr) const = 0;
  // The unit ray of `pixel`; false outside the model's image domain.
  virtual bool Unproject(std::span<const double> params, const Eigen::Vector2d& pixel,
                         Eigen::Vector3d* ray) const = 0;

  // The parameters of a parabolic-mirror camera (ξ = 1, no distortion) with its centre at
  // `centre_px` and the horizon (rays at 90° to the axis) on the circle of radius
  // `horizon_radius_px`: the starting point of a calibration, which then sweeps the radius.
  virtual std::vector<double> ParabolicParameters(const Eigen::Vector2d& centre_px,
                                                  double horizon_radius_px) const = 0;

  // Groups of terms the model adds to its geometry (e.g. the unified model's radial distortion
  // k1, k2), each switched off by holding its parameters at 0: a calibration keeps a group only
  // where the corners need it (CentralCalibrationOptions::term_significance).
  struct TermGroup {
    std::string_view name;
    std::vector<std::string_view> parameters;
  };
  virtual std::vector<TermGroup> OptionalTerms() const { return {}; }
};

// Every model name, in the order above.
std::vector<std::string> CentralModelNames();
// The model called `name`; throws core::InvalidOptions listing the known names.
std::unique_ptr<CentralModel> MakeCentralModel(std::string_view name);

}  // namespace omnilrf::calibration
