#include "calibration/unified_model.h"

#include <algorithm>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core/utility.hpp>

#include "models/core/error.h"

namespace omnilrf::calibration {

UnifiedView MakeUnifiedView(std::string name, std::span<const double> board_x,
                            std::span<const double> board_y, std::span<const double> board_z,
                            std::span<const double> u_px, std::span<const double> v_px) {
  UnifiedView v{.name = std::move(name)};
  for (size_t k = 0; k < std::min({board_x.size(), board_y.size(), board_z.size()}); ++k) {
    v.object.emplace_back(static_cast<float>(board_x[k]), static_cast<float>(board_y[k]),
                          static_cast<float>(board_z[k]));
  }
  for (size_t k = 0; k < std::min(u_px.size(), v_px.size()); ++k) {
    v.image_px.emplace_back(static_cast<float>(u_px[k]), static_cast<float>(v_px[k]));
  }
  return v;
}

void UnifiedModelOptions::Validate() const {
  core::RequireOption(max_iterations >= 1, "UnifiedModelOptions", "max_iterations", max_iterations,
                      ">= 1");
  core::RequireOption(epsilon > 0.0, "UnifiedModelOptions", "epsilon", epsilon, "> 0");
  core::RequireOption(min_views >= 1, "UnifiedModelOptions", "min_views", min_views, ">= 1");
}

UnifiedModelResult CalibrateUnifiedModel(const std::vector<UnifiedView>& views,
                                         const cv::Size& image_size,
                                         const UnifiedModelOptions& options) {
  options.Validate();
  if (static_cast<int>(views.size()) < options.min_views) {
    throw core::DataError("unified model", 0,
                          std::to_string(views.size()) + " views given (need " +
                              std::to_string(options.min_views) + ")");
  }
  std::vector<cv::Mat> object, image;
  for (const UnifiedView& v : views) {
    if (v.object.size() != v.image_px.size() || v.object.size() < 4) {
      throw core::InvalidInput("unified model: view '" + v.name + "' has " +
                               std::to_string(v.object.size()) + " board points and " +
                               std::to_string(v.image_px.size()) +
                               " image points (need equal counts, >= 4)");
    }
    // cv::omnidir wants 1×N three- and two-channel double matrices.
    cv::Mat o(1, static_cast<int>(v.object.size()), CV_64FC3);
    cv::Mat i(1, static_cast<int>(v.image_px.size()), CV_64FC2);
    for (size_t k = 0; k < v.object.size(); ++k) {
      o.at<cv::Vec3d>(0, static_cast<int>(k)) = {v.object[k].x, v.object[k].y, v.object[k].z};
      i.at<cv::Vec2d>(0, static_cast<int>(k)) = {v.image_px[k].x, v.image_px[k].y};
    }
    object.push_back(o);
    image.push_back(i);
  }
  UnifiedModelResult r;
  r.image_size = image_size;
  r.given_views = static_cast<int>(views.size());
  cv::Mat K, D, xi, used;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = options.fix_skew ? cv::omnidir::CALIB_FIX_SKEW : 0;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                  options.max_iterations, options.epsilon);
  try {
    r.rms_px = cv::omnidir::calibrate(object, image, image_size, K, xi, D, rvecs, tvecs, flags,
                                      criteria, used);
  } catch (const cv::Exception& e) {
    throw core::DataError("unified model", 0,
                          "cv::omnidir::calibrate failed (OpenCV 4.6 drops every view whose "
                          "initial error is >= 100 px; " +
                              std::to_string(views.size()) + " views given): " + e.err + " in " +
                              e.func);
  }
  for (int k = 0; k < static_cast<int>(used.total()); ++k) {
    r.used_views.push_back(views.at(static_cast<size_t>(used.at<int>(k))).name);
  }
  if (static_cast<int>(r.used_views.size()) < options.min_views) {
    throw core::DataError("unified model", 0,
                          "OpenCV kept " + std::to_string(r.used_views.size()) + " of " +
                              std::to_string(views.size()) + " views (need " +
                              std::to_string(options.min_views) + ")");
  }
  r.fx_px = K.at<double>(0, 0);
  r.fy_px = K.at<double>(1, 1);
  r.skew = K.at<double>(0, 1);
  r.cx_px = K.at<double>(0, 2);
  r.cy_px = K.at<double>(1, 2);
  r.xi = xi.at<double>(0);
  for (int k = 0; k < 4; ++k) r.distortion[static_cast<size_t>(k)] = D.at<double>(k);
  return r;
}

}  // namespace omnilrf::calibration
