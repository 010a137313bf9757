// real-omni-consistency: is a camera `calibrate rig` fits on some images the same camera in other
// images? Each real catadioptric set of ../shared/data/omni is split into two disjoint halves of
// its views (alternate views in name order, the views `calibrate rig` keeps, corners as it finds
// and refines them); every model is fitted to each half alone, and
//  - each parameter of the two fits is compared against their combined σ (consistent intrinsics
//    and centre: the difference within 3 combined σ),
//  - each half's camera, held fixed, is checked on the other half's views (only the board poses
//    fitted: `CentralCalibrationOptions::initial_parameters` with every parameter fixed), beside
//    the RMS that half's own fit reaches — a calibration that holds on images it has not seen.
// Across sets: mei-gsoc2015's camera (the views `calibrate rig` keeps) against the same camera's
// corners in another public set (OpenCV's omnidir tutorial data, omni/opencv-ccalib), the same
// comparisons with A = mei-gsoc2015 and B = the other set.
// --quick runs VMR only.
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/pipelines/camera_calibration.h"
#include "experiments/tables/real_data.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

// The set compared with another public set of the same camera's corners (kOtherSetCorners: 15
// views × 54 corners, 1280 × 960, ../shared/data/README.md).
constexpr const char* kCrossSet = "mei-gsoc2015";
constexpr const char* kOtherSetCorners = "omni/opencv-ccalib/omni_calib_data.xml";

// The model of `fit`, its parameters held fixed, on `views`: only the board poses are fitted.
calibration::CentralCalibration CheckedOn(const calibration::CentralModel& model,
                                          const calibration::CentralCalibration& fit,
                                          const std::vector<calibration::UnifiedView>& views,
                                          const cv::Size& image_size) {
  return calibration::CalibrateCentralModel(model, views, image_size,
                                            calibration::HeldFixedOptions(fit));
}

// `options` fitting the terms `whole` (the set's own calibration) kept and holding those it held
// at 0: both fits of a comparison are the same model, not each its own choice of terms.
calibration::CentralCalibrationOptions SameTerms(calibration::CentralCalibrationOptions options,
                                                 const calibration::CentralCalibration& whole) {
  options.term_significance = 0.0;
  for (const calibration::HeldTerms& h : whole.held_terms) {
    options.fixed_parameters.insert(options.fixed_parameters.end(), h.parameters.begin(),
                                    h.parameters.end());
  }
  return options;
}

io::ResultTable RunRealOmniConsistency(const RunContext& context) {
  const std::vector<CheckerboardSet>& sets = CatadioptricCheckerboardSets();
  if (!RealDataPresent(context, sets[0].images)) return RealDataNotFound(context, sets[0].images);
  io::ResultTable r;
  r.table.columns = {"set",
                     "model",
                     "views A",
                     "views B",
                     "RMS A (px)",
                     "RMS B (px)",
                     "A's camera on B's views RMS (px)",
                     "B's camera on A's views RMS (px)",
                     "principal point A u (px)",
                     "principal point A v (px)",
                     "principal point B u (px)",
                     "principal point B v (px)",
                     "principal point difference (px)",
                     "principal point difference / combined sigma",
                     "parameters within 3 combined sigma",
                     "largest difference / combined sigma",
                     "parameter of the largest"};
  std::vector<std::string> notes;
  // One row: fits `a` and `b` of `model` on `views_a` and `views_b`.
  const auto compare =
      [&](const std::string& set, const calibration::CentralModel& model,
          const calibration::CentralCalibration& a, const calibration::CentralCalibration& b,
          const std::vector<calibration::UnifiedView>& views_a,
          const std::vector<calibration::UnifiedView>& views_b, const cv::Size& image_size) {
        const calibration::CentralCalibration a_on_b = CheckedOn(model, a, views_b, image_size);
        const calibration::CentralCalibration b_on_a = CheckedOn(model, b, views_a, image_size);
        int within = 0;
        double largest = 0.0;
        std::string largest_name;
        for (size_t i = 0; i < a.parameters.size(); ++i) {
          const double combined = std::hypot(a.parameter_sigma[i], b.parameter_sigma[i]);
          const double difference = std::abs(a.parameters[i] - b.parameters[i]);
          // Held at the same value by both (an optional term neither half needs): the same.
          const double z = combined == 0.0 && difference == 0.0 ? 0.0 : difference / combined;
          if (z <= 3.0) ++within;
          if (!(z <= largest)) {  // NaN (an unobservable σ) counts as the largest
            largest = z;
            largest_name = a.parameter_names[i];
          }
        }
        const Eigen::Vector2d pa = a.PrincipalPointPx(), pb = b.PrincipalPointPx();
        const Eigen::Vector2d sa = a.PrincipalPointSigmaPx(), sb = b.PrincipalPointSigmaPx();
        const double pp_z = std::max(std::abs(pa.x() - pb.x()) / std::hypot(sa.x(), sb.x()),
                                     std::abs(pa.y() - pb.y()) / std::hypot(sa.y(), sb.y()));
        r.table.AddRow({set, a.model, static_cast<double>(a.views.size()),
                        static_cast<double>(b.views.size()), a.rms_px, b.rms_px, a_on_b.rms_px,
                        b_on_a.rms_px, pa.x(), pa.y(), pb.x(), pb.y(), (pa - pb).norm(), pp_z,
                        std::to_string(within) + " of " + std::to_string(a.parameters.size()),
                        largest, largest_name});
        if (a_on_b.views.size() != views_b.size() || b_on_a.views.size() != views_a.size()) {
          notes.push_back(set + " " + a.model +
                          ": a half's camera could not pose every view of the other half (" +
                          std::to_string(a_on_b.rejected.size() + b_on_a.rejected.size()) +
                          " rejected); its RMS is over the views it posed.");
        }
      };
  std::optional<pipelines::CameraCalibrationRun> cross_run;  // kCrossSet's, for the cross-set rows
  std::vector<calibration::UnifiedView> cross_views;
  size_t done = 0;
  for (const CheckerboardSet& s : sets) {
    const fs::path images = fs::path(context.data_dir) / s.images;
    if (!fs::exists(images) || (context.quick && done > 0)) continue;  // --quick: VMR only
    pipelines::CameraCalibrationInput input{
        .images_dir = images.string(), .board_columns = s.columns, .board_rows = s.rows};
    if (*s.corners) input.corners_csv = (fs::path(context.data_dir) / s.corners).string();
    const pipelines::CameraCalibrationRun run = pipelines::CalibrateCameraFromImages(input);
    // The views the chosen model kept, split alternately.
    std::vector<calibration::UnifiedView> halves[2];
    for (const calibration::UnifiedView& v : run.views) {
      for (const calibration::CalibratedView& kept : run.Best().views) {
        if (kept.name != v.name) continue;
        halves[(halves[0].size() + halves[1].size()) % 2].push_back(v);
        break;
      }
    }
    calibration::CentralCalibrationOptions options = input.options;
    if (run.rim) options.initial_centre_px = run.rim->centre_px;
    for (const calibration::CentralCalibration& whole : run.fits) {
      const auto model = calibration::MakeCentralModel(whole.model);
      const calibration::CentralCalibrationOptions same = SameTerms(options, whole);
      const calibration::CentralCalibration a =
          calibration::CalibrateCentralModel(*model, halves[0], run.image_size, same);
      const calibration::CentralCalibration b =
          calibration::CalibrateCentralModel(*model, halves[1], run.image_size, same);
      compare(s.name, *model, a, b, halves[0], halves[1], run.image_size);
    }
    if (std::string_view(s.name) == kCrossSet) {
      cross_run = run;
      for (const calibration::UnifiedView& v : run.views) {
        for (const calibration::CalibratedView& kept : run.Best().views) {
          if (kept.name == v.name) cross_views.push_back(v);
        }
      }
    }
    context.progress(static_cast<double>(++done) / static_cast<double>(sets.size()));
  }
  // Across sets: the same camera's corners in another public set (OpenCV's omnidir tutorial
  // data), fitted on its own and each camera checked on the other set's views.
  const fs::path other = fs::path(context.data_dir) / kOtherSetCorners;
  if (cross_run && fs::exists(other)) {
    cv::Size other_size;
    const std::vector<calibration::UnifiedView> other_views =
        pipelines::ReadOmnidirCorners(other.string(), &other_size);
    if (other_size != cross_run->image_size) {
      notes.push_back(std::string(kOtherSetCorners) + ": another image size than " + kCrossSet +
                      "'s; not compared.");
    } else {
      calibration::CentralCalibrationOptions options;
      if (cross_run->rim) options.initial_centre_px = cross_run->rim->centre_px;
      for (const calibration::CentralCalibration& whole : cross_run->fits) {
        const auto model = calibration::MakeCentralModel(whole.model);
        const calibration::CentralCalibration b = calibration::CalibrateCentralModel(
            *model, other_views, other_size, SameTerms(options, whole));
        compare(std::string(kCrossSet) + " vs opencv-ccalib", *model, whole, b, cross_views,
                other_views, other_size);
      }
    }
  }
  r.notes = {
      "Each set's views that `calibrate rig` keeps (its defaults: corners from the table or the "
      "detector, refined on the images) split alternately in name order into halves A and B; "
      "every model fitted to each half alone as `calibrate rig` fits it (started from the rim "
      "centre of all the set's images), with the optional terms the whole set's fit kept (those it "
      "held at 0 held in both halves), so that both halves are the same model.",
      "Consistency of the intrinsics: each parameter's difference between the two fits over the "
      "combined sigma sqrt(sigma_A^2 + sigma_B^2) — an honest sigma puts about 99.7 % of them "
      "within 3; 'principal point difference / combined sigma' is the larger of u's and v's.",
      "Consistency on unseen images: each half's camera held fixed on the other half's views, "
      "only the board poses fitted (CentralCalibrationOptions::initial_parameters, every "
      "parameter fixed; `omnilrf calibrate check` does this for a rig file and any image set). "
      "Beside the RMS that half reaches with its own fit: a camera that holds on images it has "
      "not seen reprojects them nearly as well.",
      "'mei-gsoc2015 vs opencv-ccalib': A is the camera `calibrate rig` fits to mei-gsoc2015's "
      "images (all the views it keeps), B the same model fitted to the corners of OpenCV's omnidir "
      "tutorial (omni/opencv-ccalib/omni_calib_data.xml: 15 views of the same camera, read by "
      "pipelines::ReadOmnidirCorners; no images, so started from mei-gsoc2015's rim centre, "
      "corners as the file has them) — the same camera in images nobody here calibrated on. Its "
      "halves of 6 views each are the weakest sessions of the table: there the decentred mirror's "
      "tangential terms and the centre trade, and the linearised sigma is optimistic."};
  r.notes.insert(r.notes.end(), notes.begin(), notes.end());
  r.config = {{"split", "alternate views in name order"}, {"quick", context.quick}};
  return r;
}

}  // namespace

Experiment RealOmniConsistency() {
  return {"real-omni-consistency",
          "The same camera in other images: every model fitted to two disjoint halves of each real "
          "catadioptric set, the parameters against their combined sigma and each half's camera "
          "on the other half's views",
          RunRealOmniConsistency, /*cost_seconds=*/20};
}

}  // namespace omnilrf::experiments::tables
