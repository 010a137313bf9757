#include "models/camera/image_ops.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::camera {

double SampleBilinear(const cv::Mat& image, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= image.cols || y0 + 1 >= image.rows) return 0.0;
  const double fx = x - x0, fy = y - y0;
  const float* r0 = image.ptr<float>(y0);
  const float* r1 = image.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) +
         fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}
namespace {

[[noreturn]] void Fail(const char* type, const std::string& field, double value, const char* rule) {
  throw core::InvalidOptions(std::string(type) + "::" + field + " = " + std::to_string(value) +
                             "; " + rule);
}

cv::Mat ToGray8(const cv::Mat& image) {
  if (image.empty()) throw core::InvalidInput("image is empty");
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 1) {
    gray = image;
  } else {
    throw core::InvalidInput("expected a 1- or 3-channel image, got " +
                             std::to_string(image.channels()) + " channels");
  }
  if (gray.depth() != CV_8U) gray.convertTo(gray, CV_8U);
  return gray;
}

}  // namespace

std::vector<double> EqualizationTransfer(const cv::Mat& gray8) {
  if (gray8.empty() || gray8.type() != CV_8UC1) {
    throw core::InvalidInput("EqualizationTransfer: expected a non-empty 8-bit gray image");
  }
  std::vector<double> histogram(256, 0.0);
  for (int r = 0; r < gray8.rows; ++r) {
    const auto* row = gray8.ptr<std::uint8_t>(r);
    for (int c = 0; c < gray8.cols; ++c) histogram[row[c]] += 1.0;
  }
  const double total = static_cast<double>(gray8.total());
  std::vector<double> transfer(256);
  double cumulative = 0.0;
  for (int k = 0; k < 256; ++k) {
    cumulative += histogram[k] / total;  // p_r(r_k) of Eq. 4.3
    transfer[k] = cumulative;
  }
  return transfer;
}

cv::Mat EqualizeHistogram(const cv::Mat& image) {
  if (image.empty()) throw core::InvalidInput("EqualizeHistogram: image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw core::InvalidInput("EqualizeHistogram: expected an 8-bit gray or BGR image");
  }
  auto equalize_gray = [](const cv::Mat& gray) {
    const std::vector<double> transfer = EqualizationTransfer(gray);
    cv::Mat lut(1, 256, CV_8U);
    for (int k = 0; k < 256; ++k) {
      lut.at<std::uint8_t>(k) = cv::saturate_cast<std::uint8_t>(std::lround(255.0 * transfer[k]));
    }
    cv::Mat out;
    cv::LUT(gray, lut, out);
    return out;
  };
  if (image.channels() == 1) return equalize_gray(image);
  cv::Mat ycrcb;
  cv::cvtColor(image, ycrcb, cv::COLOR_BGR2YCrCb);
  std::vector<cv::Mat> planes;
  cv::split(ycrcb, planes);
  planes[0] = equalize_gray(planes[0]);
  cv::merge(planes, ycrcb);
  cv::Mat out;
  cv::cvtColor(ycrcb, out, cv::COLOR_YCrCb2BGR);
  return out;
}

void PanoramaOptions::Validate() const {
  if (!centre_px.allFinite()) Fail("PanoramaOptions", "centre_px", centre_px.x(), "must be finite");
  if (!(min_radius_px >= 0.0))
    Fail("PanoramaOptions", "min_radius_px", min_radius_px, "must be >= 0");
  if (!(max_radius_px > min_radius_px)) {
    Fail("PanoramaOptions", "max_radius_px", max_radius_px, "must be > min_radius_px");
  }
  if (width_px < 2) Fail("PanoramaOptions", "width_px", width_px, "must be >= 2");
  if (height_px < 2) Fail("PanoramaOptions", "height_px", height_px, "must be >= 2");
  if (!std::isfinite(start_azimuth_degrees)) {
    Fail("PanoramaOptions", "start_azimuth_degrees", start_azimuth_degrees, "must be finite");
  }
}

double PanoramaColumnAzimuthDegrees(double column, const PanoramaOptions& options) {
  return options.start_azimuth_degrees + column * 360.0 / (options.width_px - 1);
}

double PanoramaRowRadiusPx(double row, const PanoramaOptions& options) {
  return options.max_radius_px -
         row * (options.max_radius_px - options.min_radius_px) / (options.height_px - 1);
}

cv::Mat UnwrapPanorama(const cv::Mat& image, const PanoramaOptions& options) {
  return UnwrapPanoramaRegion(image, options, cv::Rect(0, 0, options.width_px, options.height_px));
}

cv::Mat UnwrapPanoramaRegion(const cv::Mat& image, const PanoramaOptions& options,
                             const cv::Rect& region) {
  options.Validate();
  if (image.empty()) throw core::InvalidInput("UnwrapPanorama: image is empty");
  if (region.width <= 0 || region.height <= 0) {
    throw core::InvalidInput("UnwrapPanoramaRegion: empty region");
  }
  cv::Mat map_x(region.height, region.width, CV_32F);
  cv::Mat map_y(region.height, region.width, CV_32F);
  for (int j = 0; j < region.width; ++j) {
    const double phi = core::DegreesToRadians(PanoramaColumnAzimuthDegrees(region.x + j, options));
    const double c = std::cos(phi), s = std::sin(phi);
    for (int i = 0; i < region.height; ++i) {
      const double r = PanoramaRowRadiusPx(region.y + i, options);
      map_x.at<float>(i, j) = static_cast<float>(options.centre_px.x() + r * c);
      map_y.at<float>(i, j) = static_cast<float>(options.centre_px.y() + r * s);
    }
  }
  cv::Mat out;
  cv::remap(image, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

void VerticalLineOptions::Validate() const {
  if (!(gradient_threshold > 0.0)) {
    Fail("VerticalLineOptions", "gradient_threshold", gradient_threshold, "must be > 0");
  }
  if (min_area_px < 1) Fail("VerticalLineOptions", "min_area_px", min_area_px, "must be >= 1");
  if (!(min_length_fraction > 0.0 && min_length_fraction <= 1.0)) {
    Fail("VerticalLineOptions", "min_length_fraction", min_length_fraction, "must be in (0, 1]");
  }
  if (merge_columns_px < 0) {
    Fail("VerticalLineOptions", "merge_columns_px", merge_columns_px, "must be >= 0");
  }
}

VerticalLineResult DetectVerticalLines(const cv::Mat& panorama,
                                       const PanoramaOptions& panorama_options,
                                       const VerticalLineOptions& options) {
  options.Validate();
  panorama_options.Validate();
  cv::Mat gray = ToGray8(panorama);
  if (options.equalize) gray = EqualizeHistogram(gray);
  cv::Mat gx;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3);                      // the mask of Fig. 4.11
  cv::Mat edges = cv::abs(gx) > options.gradient_threshold;  // 0/255
  // Area filter (Fig. 4.13): drop connected regions below min_area_px.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(edges, labels, stats, centroids, 8, CV_32S);
  for (int r = 0; r < edges.rows; ++r) {
    auto* e = edges.ptr<std::uint8_t>(r);
    const auto* l = labels.ptr<int>(r);
    for (int c = 0; c < edges.cols; ++c) {
      if (e[c] && stats.at<int>(l[c], cv::CC_STAT_AREA) < options.min_area_px) e[c] = 0;
    }
  }
  (void)count;
  VerticalLineResult result;
  result.column_counts.assign(edges.cols, 0);
  for (int r = 0; r < edges.rows; ++r) {
    const auto* e = edges.ptr<std::uint8_t>(r);
    for (int c = 0; c < edges.cols; ++c) result.column_counts[c] += e[c] ? 1 : 0;
  }
  const int min_length =
      std::max(1, static_cast<int>(std::ceil(options.min_length_fraction * edges.rows)));
  // Group consecutive columns above the length threshold (with gaps <= merge_columns_px).
  int c = 0;
  const int width = edges.cols;
  while (c < width) {
    if (result.column_counts[c] < min_length) {
      ++c;
      continue;
    }
    int end = c, gap = 0;
    double weighted = 0.0, weight = 0.0;
    int peak = 0;
    for (int k = c; k < width; ++k) {
      if (result.column_counts[k] >= min_length) {
        end = k;
        gap = 0;
        weighted += k * static_cast<double>(result.column_counts[k]);
        weight += result.column_counts[k];
        peak = std::max(peak, result.column_counts[k]);
      } else if (++gap > options.merge_columns_px) {
        break;
      }
    }
    const double column = weighted / weight;
    result.lines.push_back(
        {.column_px = column,
         .azimuth_degrees = PanoramaColumnAzimuthDegrees(column, panorama_options),
         .length_px = peak});
    c = end + 1;
  }
  result.edges = edges;
  return result;
}

}  // namespace omnilrf::camera
