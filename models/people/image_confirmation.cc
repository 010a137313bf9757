#include "models/people/image_confirmation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "models/camera/omni_renderer.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::people {
namespace {

constexpr const char* kOwner = "ImageConfirmationOptions";
// Hough circles examined per candidate, strongest first (they come sorted by votes).
constexpr int kMaxCircles = 400;

// Degrees in [0, 360).
double Wrap360(double degrees) {
  double d = std::fmod(degrees, 360.0);
  if (d < 0.0) d += 360.0;
  return d;
}

struct Polar {
  double radius_px = 0.0;
  double azimuth_degrees = 0.0;
};

// Where the LRF-frame point (range, bearing, height) appears in the omnidirectional image.
std::optional<Polar> ImagePolar(const ConfirmationRig& rig, double range, double bearing,
                                double height) {
  const camera::OmniRig omni{.viewpoint_height_meters = rig.viewpoint_height_meters,
                             .rotation_offset_degrees = rig.rotation_offset_degrees};
  const auto pixel = omni.ProjectWorldPoint(
      rig.camera, Eigen::Vector3d(range * std::cos(bearing), range * std::sin(bearing), height));
  if (!pixel) return std::nullopt;
  const Eigen::Vector2d d = *pixel - rig.camera.centre_px;
  return Polar{d.norm(), core::RadiansToDegrees(std::atan2(d.y(), d.x()))};
}

// Height above the floor seen at image radius `radius_px` at horizontal distance `distance`.
double HeightAtRadius(const ConfirmationRig& rig, double radius_px, double distance) {
  const auto direction =
      rig.camera.BackProject(rig.camera.centre_px + Eigen::Vector2d(radius_px, 0.0));
  if (!direction) return std::numeric_limits<double>::quiet_NaN();
  const double horizontal = std::hypot(direction->x(), direction->y());
  return rig.viewpoint_height_meters + distance * direction->z() / horizontal;
}

// The local panorama of a box: one row per pixel of radius, one column per 1/r_head radian.
camera::PanoramaOptions LocalPanorama(const ConfirmationRig& rig, const PanoramaBox& box,
                                      double head_radius_px) {
  camera::PanoramaOptions local;
  local.centre_px = rig.camera.centre_px;
  local.max_radius_px = std::ceil(box.radius_top_px);
  local.min_radius_px = std::max(0.0, std::floor(box.radius_bottom_px));
  local.height_px = static_cast<int>(local.max_radius_px - local.min_radius_px) + 1;
  local.width_px = static_cast<int>(std::lround(2.0 * std::numbers::pi * head_radius_px)) + 1;
  local.start_azimuth_degrees = box.azimuth_start_degrees;
  return local;
}

// 1 where a pixel of `crop` is skin-coloured (after brightness normalisation, if asked), else 0.
cv::Mat SkinMask(const cv::Mat& crop, bool normalise, const SkinOptions& skin) {
  cv::Mat mask(crop.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < crop.rows; ++y) {
    const auto* row = crop.ptr<cv::Vec3b>(y);
    auto* out = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < crop.cols; ++x) {
      double b = row[x][0], g = row[x][1], red = row[x][2];
      if (normalise) {
        const double m = std::max({b, g, red});
        if (m < 8.0) continue;  // black: no colour to speak of
        b *= 255.0 / m;
        g *= 255.0 / m;
        red *= 255.0 / m;
      }
      const auto q = [](double v) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
      };
      out[x] = IsSkin(ToYCbCr(q(red), q(g), q(b)), skin) ? 1 : 0;
    }
  }
  return mask;
}

// The fraction of `skin_mask` set between radii inner·r and outer·r of the circle.
double SkinFractionInRing(const cv::Mat& skin_mask, const HeadCircle& c, double inner,
                          double outer) {
  int total = 0, hits = 0;
  const double r_in = inner * c.radius_px, r_out = outer * c.radius_px;
  const int r = static_cast<int>(std::ceil(r_out));
  const int cx = static_cast<int>(std::lround(c.column)), cy = static_cast<int>(std::lround(c.row));
  for (int dy = -r; dy <= r; ++dy) {
    const int y = cy + dy;
    if (y < 0 || y >= skin_mask.rows) continue;
    const auto* row = skin_mask.ptr<std::uint8_t>(y);
    for (int dx = -r; dx <= r; ++dx) {
      const int x = cx + dx;
      const double d2 = dx * dx + dy * dy;
      if (x < 0 || x >= skin_mask.cols || d2 > r_out * r_out || d2 < r_in * r_in) continue;
      ++total;
      hits += row[x];
    }
  }
  return total > 0 ? static_cast<double>(hits) / total : 0.0;
}

}  // namespace

void ImageConfirmationOptions::Validate() const {
  core::RequireOption(box_margin_meters >= 0.0, kOwner, "box_margin_meters", box_margin_meters,
                      ">= 0");
  core::RequireOption(max_person_height_meters > head_zone_min_meters, kOwner,
                      "max_person_height_meters", max_person_height_meters,
                      "> head_zone_min_meters");
  core::RequireOption(head_zone_min_meters > 0.0, kOwner, "head_zone_min_meters",
                      head_zone_min_meters, "> 0");
  core::RequireOption(head_diameter_min_meters > 0.0, kOwner, "head_diameter_min_meters",
                      head_diameter_min_meters, "> 0");
  core::RequireOption(head_diameter_max_meters > head_diameter_min_meters, kOwner,
                      "head_diameter_max_meters", head_diameter_max_meters,
                      "> head_diameter_min_meters");
  core::RequireOption(head_body_ratio_min > 0.0, kOwner, "head_body_ratio_min", head_body_ratio_min,
                      "> 0");
  core::RequireOption(head_body_ratio_max > head_body_ratio_min, kOwner, "head_body_ratio_max",
                      head_body_ratio_max, "> head_body_ratio_min");
  core::RequireOption(min_skin_fraction >= 0.0 && min_skin_fraction <= 1.0, kOwner,
                      "min_skin_fraction", min_skin_fraction, "in [0, 1]");
  core::RequireOption(max_surround_skin_fraction >= 0.0 && max_surround_skin_fraction <= 1.0,
                      kOwner, "max_surround_skin_fraction", max_surround_skin_fraction,
                      "in [0, 1]");
  core::RequireOption(head_max_offset_meters > 0.0, kOwner, "head_max_offset_meters",
                      head_max_offset_meters, "> 0");
  core::RequireOption(canny_high_threshold > 0.0, kOwner, "canny_high_threshold",
                      canny_high_threshold, "> 0");
  core::RequireOption(accumulator_threshold > 0.0, kOwner, "accumulator_threshold",
                      accumulator_threshold, "> 0");
  core::RequireOption(max_range_meters > 0.0, kOwner, "max_range_meters", max_range_meters, "> 0");
  skin.Validate();
}

ImageConfirmationOptions ImageConfirmationOptions::Thesis() {
  ImageConfirmationOptions o;
  o.skin = SkinOptions{};
  o.normalise_brightness = false;
  o.max_surround_skin_fraction = 1.0;  // no surround test
  return o;
}

const char* ConfirmationReasonName(ConfirmationReason reason) {
  switch (reason) {
    case ConfirmationReason::kConfirmed:
      return "confirmed";
    case ConfirmationReason::kOutOfRange:
      return "beyond the range gate";
    case ConfirmationReason::kOutsideImage:
      return "box outside the mirror image";
    case ConfirmationReason::kNoHead:
      return "no head-sized circle";
    case ConfirmationReason::kHeadBodyRatio:
      return "head/body ratio outside range";
    case ConfirmationReason::kNoSkin:
      return "too little skin in the head circle";
  }
  return "unknown";
}

bool PanoramaBox::Contains(const Eigen::Vector2d& pixel, const Eigen::Vector2d& center_px) const {
  const Eigen::Vector2d d = pixel - center_px;
  const double r = d.norm();
  if (r < radius_bottom_px || r > radius_top_px) return false;
  const double a =
      Wrap360(core::RadiansToDegrees(std::atan2(d.y(), d.x())) - azimuth_start_degrees);
  return a <= azimuth_span_degrees;
}

ImageConfirmer::ImageConfirmer(const ConfirmationRig& rig, const ImageConfirmationOptions& options)
    : rig_(rig), options_(options) {
  rig_.camera.Validate();
  rig_.panorama.Validate();
  options_.Validate();
}

PanoramaBox ImageConfirmer::Box(const PersonCandidate& candidate) const {
  PanoramaBox box;
  const double range = std::max(candidate.range_meters, 0.3);
  const double margin = options_.box_margin_meters / range;
  const double b0 = candidate.bearing_min_radians - margin;
  const double b1 = candidate.bearing_max_radians + margin;
  const auto p0 = ImagePolar(rig_, range, b0, 0.0);
  const auto p1 = ImagePolar(rig_, range, b1, 0.0);
  const auto top = ImagePolar(rig_, range, 0.5 * (b0 + b1), options_.max_person_height_meters);
  if (!p0 || !p1) return box;
  // The image azimuth may run either way with the LRF bearing; the box spans the short arc.
  double start = p0->azimuth_degrees;
  double span = Wrap360(p1->azimuth_degrees - p0->azimuth_degrees);
  if (span > 180.0) {
    start = p1->azimuth_degrees;
    span = 360.0 - span;
  }
  box.azimuth_start_degrees = Wrap360(start);
  box.azimuth_span_degrees = span;
  box.radius_bottom_px = std::min(p0->radius_px, p1->radius_px);
  box.radius_top_px = top ? top->radius_px : rig_.camera.rim_radius_px;
  const auto& pano = rig_.panorama;
  const double cols_per_degree = (pano.width_px - 1) / 360.0;
  const double rows_per_px = (pano.height_px - 1) / (pano.max_radius_px - pano.min_radius_px);
  box.panorama =
      cv::Rect2d(Wrap360(box.azimuth_start_degrees - pano.start_azimuth_degrees) * cols_per_degree,
                 (pano.max_radius_px - box.radius_top_px) * rows_per_px, span * cols_per_degree,
                 (box.radius_top_px - box.radius_bottom_px) * rows_per_px);
  return box;
}

void ImageConfirmer::TestHeadCircles(const std::vector<cv::Vec3f>& circles, int band_left,
                                     int columns, const camera::PanoramaOptions& local,
                                     double distance, Confirmation* out) const {
  const double centre_column = 0.5 * (columns - 1);
  const double max_offset_px = options_.head_max_offset_meters * out->pixels_per_meter;
  out->reason = ConfirmationReason::kNoHead;
  int best_stage = 0;
  const cv::Mat skin_mask = SkinMask(out->crop, options_.normalise_brightness, options_.skin);
  int examined = 0;
  for (const cv::Vec3f& c : circles) {
    HeadCircle head{.column = c[0] + static_cast<float>(band_left), .row = c[1], .radius_px = c[2]};
    head.diameter_meters = 2.0 * head.radius_px / out->pixels_per_meter;
    {
      const auto& pano = rig_.panorama;
      const double azimuth = camera::PanoramaColumnAzimuthDegrees(head.column, local);
      const double radius = camera::PanoramaRowRadiusPx(head.row, local);
      const double cols_per_degree = (pano.width_px - 1) / 360.0;
      head.panorama_column = Wrap360(azimuth - pano.start_azimuth_degrees) * cols_per_degree;
      head.panorama_row = (pano.max_radius_px - radius) * (pano.height_px - 1) /
                          (pano.max_radius_px - pano.min_radius_px);
      head.panorama_radius_px = head.radius_px * (pano.width_px - 1.0) / (local.width_px - 1.0);
    }
    head.top_height_meters =
        HeightAtRadius(rig_, local.max_radius_px - (head.row - head.radius_px), distance);
    const double ratio = head.top_height_meters / head.diameter_meters;
    // The head sits over the laser cluster, not beside it.
    if (std::abs(head.column - centre_column) > max_offset_px) continue;
    if (++examined > kMaxCircles) break;
    int stage = 1;
    ConfirmationReason reason = ConfirmationReason::kHeadBodyRatio;
    double skin = 0.0, surround = 0.0;
    if (ratio >= options_.head_body_ratio_min && ratio <= options_.head_body_ratio_max) {
      stage = 2;
      skin = SkinFractionInRing(skin_mask, head, 0.0, 0.85);
      surround = SkinFractionInRing(skin_mask, head, 1.3, 1.8);
      reason = ConfirmationReason::kNoSkin;
      if (skin >= options_.min_skin_fraction && surround <= options_.max_surround_skin_fraction) {
        stage = 3;
        reason = ConfirmationReason::kConfirmed;
      }
    }
    if (stage > best_stage) {
      best_stage = stage;
      out->head = head;
      out->head_body_ratio = ratio;
      out->skin_fraction = skin;
      out->reason = reason;
    }
    if (stage == 3) break;
  }
}

Confirmation ImageConfirmer::Confirm(const cv::Mat& omni_bgr,
                                     const PersonCandidate& candidate) const {
  const auto& cam = rig_.camera;
  if (omni_bgr.cols != cam.width_px || omni_bgr.rows != cam.height_px ||
      omni_bgr.type() != CV_8UC3) {
    throw core::InvalidInput("ImageConfirmer: image is " + std::to_string(omni_bgr.cols) + "x" +
                             std::to_string(omni_bgr.rows) + " with " +
                             std::to_string(omni_bgr.channels()) + " channel(s); expected " +
                             std::to_string(cam.width_px) + "x" + std::to_string(cam.height_px) +
                             " 8-bit BGR (the camera's size)");
  }
  Confirmation out;
  out.box = Box(candidate);
  if (candidate.range_meters > options_.max_range_meters) {
    out.reason = ConfirmationReason::kOutOfRange;
    return out;
  }
  const double bearing = 0.5 * (candidate.bearing_min_radians + candidate.bearing_max_radians);
  // The walker's axis lies behind the surface the LRF sees.
  const double distance = candidate.range_meters + 0.1;
  const auto head_polar = ImagePolar(rig_, distance, bearing, 1.6);
  // A person close to the robot reaches past the mirror's annulus (the 2 m line above the rim, the
  // floor inside the camera's own reflection): the box is cut to the annulus; only a head outside
  // it cannot be tested.
  out.box.radius_top_px = std::min(out.box.radius_top_px, cam.rim_radius_px);
  out.box.radius_bottom_px = std::max(out.box.radius_bottom_px, cam.inner_radius_px);
  if (out.box.azimuth_span_degrees <= 0.0 || !head_polar ||
      head_polar->radius_px < cam.inner_radius_px || head_polar->radius_px > cam.rim_radius_px ||
      out.box.radius_bottom_px >= out.box.radius_top_px) {
    out.reason = ConfirmationReason::kOutsideImage;
    return out;
  }
  const camera::PanoramaOptions local = LocalPanorama(rig_, out.box, head_polar->radius_px);
  const int columns = std::max(
      2,
      static_cast<int>(std::ceil(out.box.azimuth_span_degrees * (local.width_px - 1) / 360.0)) + 1);
  out.crop =
      camera::UnwrapPanoramaRegion(omni_bgr, local, cv::Rect(0, 0, columns, local.height_px));
  out.pixels_per_meter = head_polar->radius_px / distance;
  const auto row_of_height = [&](double h) {
    const auto p = ImagePolar(rig_, distance, bearing, h);
    return p ? local.max_radius_px - p->radius_px : 0.0;
  };
  const int margin_cols =
      static_cast<int>(std::lround((options_.box_margin_meters + 0.05) * out.pixels_per_meter));
  const int body_top = static_cast<int>(std::lround(row_of_height(1.35)));
  const int body_bottom = static_cast<int>(std::lround(row_of_height(0.2)));
  out.body_region = cv::Rect(margin_cols, body_top, std::max(1, columns - 2 * margin_cols),
                             std::max(1, body_bottom - body_top)) &
                    cv::Rect(0, 0, out.crop.cols, out.crop.rows);

  // Head test on the equalised head zone.
  const int zone_bottom =
      std::clamp(static_cast<int>(std::lround(row_of_height(options_.head_zone_min_meters))), 1,
                 out.crop.rows);
  cv::Mat gray;
  cv::cvtColor(camera::EqualizeHistogram(out.crop), gray, cv::COLOR_BGR2GRAY);
  // Only columns where a head over the cluster's centre can lie.
  const int half_band = static_cast<int>(std::ceil((options_.head_max_offset_meters +
                                                    0.5 * options_.head_diameter_max_meters) *
                                                   out.pixels_per_meter)) +
                        2;
  const int band_left = std::max(0, static_cast<int>(0.5 * (columns - 1)) - half_band);
  const int band_right = std::min(gray.cols, static_cast<int>(0.5 * (columns - 1)) + half_band + 1);
  const cv::Mat zone = gray(cv::Rect(band_left, 0, band_right - band_left, zone_bottom));
  cv::Mat blurred;
  cv::GaussianBlur(zone, blurred, cv::Size(3, 3), 0.8);
  const int min_r = std::max(
      2,
      static_cast<int>(std::floor(0.5 * options_.head_diameter_min_meters * out.pixels_per_meter)));
  const int max_r = std::max(
      min_r + 1,
      static_cast<int>(std::ceil(0.5 * options_.head_diameter_max_meters * out.pixels_per_meter)));
  std::vector<cv::Vec3f> circles;
  cv::HoughCircles(blurred, circles, cv::HOUGH_GRADIENT, 1.0, 1.0, options_.canny_high_threshold,
                   options_.accumulator_threshold, min_r, max_r);
  TestHeadCircles(circles, band_left, columns, local, distance, &out);
  out.confirmed = out.reason == ConfirmationReason::kConfirmed;
  if (out.confirmed) {
    // The upper line moves down to the head's top.
    const auto top = ImagePolar(rig_, distance, bearing, out.head->top_height_meters);
    if (top) {
      const double rows_per_px = (rig_.panorama.height_px - 1) /
                                 (rig_.panorama.max_radius_px - rig_.panorama.min_radius_px);
      const double bottom = out.box.panorama.y + out.box.panorama.height;
      out.box.radius_top_px = top->radius_px;
      out.box.panorama.y = (rig_.panorama.max_radius_px - top->radius_px) * rows_per_px;
      out.box.panorama.height = bottom - out.box.panorama.y;
    }
  }
  return out;
}

}  // namespace omnilrf::people
