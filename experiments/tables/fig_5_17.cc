// fig-5.17: vertical lines and LRF corners on renders, paired automatically into the rotation
// offset (thesis §4.2.2–4.2.4, Table 5.6, Figs. 5.14, 5.17).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "calibration/angle_matching.h"
#include "calibration/rotation_offset.h"
#include "calibration/thesis_centre_search.h"
#include "experiments/figures/plot.h"
#include "experiments/tables/omni_fixtures.h"
#include "experiments/tables/registry_entries.h"
#include "models/camera/image_ops.h"
#include "models/camera/omni_renderer.h"
#include "models/core/angles.h"
#include "models/core/rng.h"
#include "models/sensors/lrf_simulator.h"
#include "models/world/scene_io.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

using io::FormatFixed;

io::ResultTable RunFig517(const RunContext& context) {
  // Ming-Da 6F's lab (the thesis' Fig. 5.10-5.11 site): cabinets, pillars and desks give vertical
  // edges at many azimuths.
  const world::Scene scene = world::LoadScene("ncslab");
  const camera::HyperbolicCamera truth;
  const std::uint64_t seed = core::DeriveSeed(context.seed, "fig-5.17");
  // The centre from the thesis' search (same camera), then per rig pose: a render without the
  // board, its panorama and vertical lines, and one LRF scan with its corners.
  const calibration::CentreSearchResult centre =
      calibration::SearchProjectionCentre(RenderCentreScene(truth, seed));
  const camera::PanoramaOptions panorama{.centre_px = centre.fit.circle.centre_px,
                                         .min_radius_px = truth.inner_radius_px + 5.0,
                                         .max_radius_px = truth.rim_radius_px - 5.0};
  const auto pose = [](double x, double y, double degrees) {
    return core::Pose2(x, y, core::DegreesToRadians(degrees));
  };
  const std::vector<core::Pose2> offsets = {pose(0, 0, 0), pose(0.4, 0.3, 25),
                                            pose(-0.4, -0.3, -30), pose(0.3, -0.4, 60)};
  const int pose_count = context.quick ? 2 : 4;
  const std::vector<pipelines::RotationView> views =
      pipelines::RenderRotationViews(scene, truth, camera::OmniRig{.pose = scene.sensor_pose()},
                                     std::span(offsets).first(pose_count), panorama, 0.9, seed,
                                     calibration::ScanCornerOptions{}, /*mask_renders=*/false);
  context.progress(0.8);
  const camera::OmniRig& rig = views.front().rig;
  size_t corner_count = 0, line_count = 0;
  std::vector<calibration::AngleFeatures> features;
  for (const pipelines::RotationView& view : views) {
    corner_count += view.features.lrf_degrees.size();
    line_count += view.features.camera_degrees.size();
    features.push_back(view.features);
  }
  const calibration::AngleMatch match = calibration::MatchAngles(features);
  const std::vector<calibration::AnglePair>& pairs = match.pairs;
  const calibration::RotationOffset& fit = match.offset;
  const std::vector<double>& corners = views.front().features.lrf_degrees;
  const camera::VerticalLineResult& lines = views.front().lines;
  const cv::Mat& image = views.front().image;
  const cv::Mat& pano = views.front().panorama;
  io::ResultTable r;
  r.table.columns = {"feature", "LRF angle (deg)", "camera angle (deg)", "difference (deg)",
                     "residual (deg)"};
  for (size_t i = 0; i < pairs.size(); ++i) {
    r.table.AddRow({"pair " + std::to_string(i + 1), pairs[i].lrf_degrees, pairs[i].camera_degrees,
                    fit.differences_degrees[i], fit.residuals_degrees[i]});
  }
  r.table.AddRow({std::string("offset (circular mean)"), io::Cell{}, io::Cell{}, fit.offset_degrees,
                  io::Cell{}});
  r.table.AddRow({std::string("standard error"), io::Cell{}, io::Cell{}, fit.standard_error_degrees,
                  io::Cell{}});
  r.table.AddRow(
      {std::string("truth"), io::Cell{}, io::Cell{}, rig.rotation_offset_degrees, io::Cell{}});
  r.table.AddRow({std::string("error (offset - truth)"), io::Cell{}, io::Cell{},
                  fit.offset_degrees - rig.rotation_offset_degrees, io::Cell{}});
  r.thesis = io::Table{};
  r.thesis->columns = {"item", "angle 1 (deg)", "angle 2 (deg)", "angle 3 (deg)", "angle 4 (deg)"};
  r.thesis->AddRow({std::string("LRF"), 158.0, 117.5, 25.5, 14.5});
  r.thesis->AddRow({std::string("omnidirectional camera"), 156.5, 113.0, 19.0, 9.0});
  r.thesis_source = "thesis Table 5.6 (its four hand-matched pairs; printed mean 4.75)";
  r.notes = {
      "Rendered ncslab (Ming-Da 601, the thesis' 6F site) from " + std::to_string(pose_count) +
          " rig poses (true rotation offset " + FormatFixed(rig.rotation_offset_degrees, 2) +
          " deg). Camera side (Fig. 4.13): projection centre from the gray-board search, "
          "panorama 350x721 (0.5 deg columns) between the inner disc and the rim, histogram "
          "equalisation, Sobel vertical edges, area filter, vertical lines with their azimuths. "
          "LRF side: one simulated LMS-100 scan per pose; break points (Eq. 4.4-4.5, the edge "
          "placed between the two beams of the jump) and angular points (split at > 0.1 m from "
          "the chord) within 8 m. The views are the rig calibration's rotation step "
          "(pipelines::RenderRotationViews), here without its near-edge correction of the break "
          "points (the rig chain moves them by half the beam divergence, measured right in "
          "corridor-5f; in this lab the plain midpoint pairs better).",
      "Association (automatic, where the thesis matched by hand): the offset most corner/line "
      "differences agree on, then each corner's nearest line within 1.5 deg, refitted and "
      "re-paired within 0.75 deg. " +
          std::to_string(corner_count) + " LRF corners, " + std::to_string(line_count) +
          " vertical lines, " + std::to_string(pairs.size()) + " pairs; offset " +
          FormatFixed(fit.offset_degrees, 3) + " ± " + FormatFixed(fit.standard_error_degrees, 3) +
          " deg, error " + FormatFixed(fit.offset_degrees - rig.rotation_offset_degrees, 3) +
          " deg (done-when: 0.2 deg).",
      "Fig. 5.14 (fig-5.17-fig-5.14.png): the first pose's render and its panorama; Fig. 5.17 "
      "(fig-5.17-vertical-lines.png): its equalised panorama's vertical edges with the detected "
      "lines (red) and "
      "the LRF corners moved by the fitted offset (green ticks)."};
  r.config = {{"scene", "ncslab"},
              {"panorama", "350x721"},
              {"corner_max_range_meters", 8.0},
              {"angular_delta_meters", 0.1},
              {"pair_tolerance_degrees", 0.75}};
  r.seeds = {seed};
  // Figures.
  cv::Mat small;
  cv::resize(image, small, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::Mat pano_small = pano.clone();
  cv::Mat left(std::max(small.rows, pano_small.rows), small.cols + pano_small.cols, CV_8UC3,
               cv::Scalar(255, 255, 255));
  small.copyTo(left(cv::Rect(0, 0, small.cols, small.rows)));
  pano_small.copyTo(left(cv::Rect(small.cols, 0, pano_small.cols, pano_small.rows)));
  figures::WritePng((fs::path(context.out_dir) / "fig-5.17-fig-5.14.png").string(), left);
  cv::Mat edges;
  cv::cvtColor(lines.edges, edges, cv::COLOR_GRAY2BGR);
  cv::Mat equalised = camera::EqualizeHistogram(pano);
  cv::Mat figure;
  cv::vconcat(equalised, edges, figure);
  for (const auto& line : lines.lines) {
    const int x = static_cast<int>(std::lround(line.column_px));
    cv::line(figure, {x, pano.rows}, {x, 2 * pano.rows - 1}, cv::Scalar(0, 0, 255), 1);
  }
  for (double c : corners) {
    const double column =
        (core::RadiansToDegrees(c) - fit.offset_degrees) / 360.0 * (panorama.width_px - 1);
    const double wrapped = column < 0 ? column + panorama.width_px - 1 : column;
    const int x = static_cast<int>(std::lround(wrapped));
    cv::line(figure, {x, pano.rows - 12}, {x, pano.rows + 12}, cv::Scalar(0, 255, 0), 2);
  }
  figures::WritePng((fs::path(context.out_dir) / "fig-5.17-vertical-lines.png").string(), figure);
  r.figures = {"fig-5.17-fig-5.14.png", "fig-5.17-vertical-lines.png"};
  r.figure_captions = {"Fig. 5.14 — rendered omnidirectional image and its 350x721 panorama",
                       "Fig. 5.17 — equalised panorama, Sobel vertical edges, detected lines "
                       "(red) and LRF corners at the fitted offset (green)"};
  return r;
}

}  // namespace

Experiment Fig517() {
  return {"fig-5.17",
          "Vertical lines and LRF corners on a render: the rotation offset (Table 5.6, Figs. "
          "5.14, 5.17)",
          RunFig517};
}

}  // namespace omnilrf::experiments::tables
