// Internal to calibration/: the one implementation of CentralModel::Project's Jacobians. A model
// writes its projection once, as a template over the scalar type
//
//   template <typename T> static bool ProjectT(const T* params, const T* point, T* pixel);
//
// and derives from AutodiffCentralModel<Model, kNumParameters>, which evaluates it with doubles
// or, when Jacobians are asked for, with ceres::Jet (forward-mode automatic differentiation). Only
// the model .cc files include this header; Ceres types stay out of the public ones.
#pragma once

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "calibration/central_model.h"

namespace omnilrf::calibration::internal {

// The value part of a scalar (for the iterative steps a model runs in doubles).
inline double Value(double x) { return x; }
template <int N>
double Value(const ceres::Jet<double, N>& x) {
  return x.a;
}

// The z of the extended unified model's lifted point (Khomutenko et al. 2016, Eq. 17) for the
// normalised pixel (mx, my) = ((u − cx) / fx, (v − cy) / fy): the inverse of EUCM and, with
// β = 1, the inner step of the double sphere's inverse (Usenko et al. 2018, Eq. 47). False
// outside the image domain.
inline bool ExtendedUnifiedLift(double mx, double my, double alpha, double beta, double* mz) {
  const double r2 = mx * mx + my * my;
  const double root = 1.0 - (2.0 * alpha - 1.0) * beta * r2;
  if (!(root >= 0.0)) return false;
  *mz = (1.0 - beta * alpha * alpha * r2) / (alpha * std::sqrt(root) + 1.0 - alpha);
  return std::isfinite(*mz);
}

template <class Model, int kNumParameters>
class AutodiffCentralModel : public CentralModel {
 public:
  // The model's name, its parameters' names and where its principal point is among them.
  AutodiffCentralModel(std::string_view name, const std::string_view (&names)[kNumParameters],
                       std::array<int, 2> principal_point = {2, 3})
      : name_(name), names_(names), principal_point_(principal_point) {}

  std::string_view Name() const override { return name_; }
  std::span<const std::string_view> ParameterNames() const override { return names_; }
  std::array<int, 2> PrincipalPointIndices() const override { return principal_point_; }

  bool Project(std::span<const double> params, const Eigen::Vector3d& point, Eigen::Vector2d* pixel,
               double* d_params, double* d_point) const override {
    if (params.size() != kNumParameters) return false;
    if (d_params == nullptr && d_point == nullptr) {
      double out[2];
      if (!Model::ProjectT(params.data(), point.data(), out)) return false;
      *pixel = {out[0], out[1]};
      return true;
    }
    using J = ceres::Jet<double, kNumParameters + 3>;
    std::array<J, kNumParameters> p;
    std::array<J, 3> x;
    std::array<J, 2> out;
    for (int i = 0; i < kNumParameters; ++i) p[i] = J(params[i], i);
    for (int k = 0; k < 3; ++k) x[k] = J(point[k], kNumParameters + k);
    if (!Model::ProjectT(p.data(), x.data(), out.data())) return false;
    *pixel = {out[0].a, out[1].a};
    for (int r = 0; r < 2; ++r) {
      if (d_params != nullptr) {
        for (int i = 0; i < kNumParameters; ++i) d_params[r * kNumParameters + i] = out[r].v[i];
      }
      if (d_point != nullptr) {
        for (int k = 0; k < 3; ++k) d_point[r * 3 + k] = out[r].v[kNumParameters + k];
      }
    }
    return true;
  }

 private:
  std::string_view name_;
  std::span<const std::string_view> names_;
  std::array<int, 2> principal_point_;
};

// The models' factories (one per model file), listed by central_model.cc.
std::unique_ptr<CentralModel> MakeScaramuzzaModel();
std::unique_ptr<CentralModel> MakeMeiModel();
std::unique_ptr<CentralModel> MakeEucmModel();
std::unique_ptr<CentralModel> MakeDoubleSphereModel();

}  // namespace omnilrf::calibration::internal
