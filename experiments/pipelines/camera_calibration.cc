#include "experiments/pipelines/camera_calibration.h"

#include <algorithm>
#include <filesystem>

#include "calibration/intrinsics.h"
#include "calibration/rim_detector.h"
#include "experiments/io/corners_csv.h"
#include "models/camera/image_io.h"
#include "models/core/error.h"

#include <opencv2/core/persistence.hpp>

namespace omnilrf::pipelines {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// The board's corners in OpenCV's order (row-major over the inner corners), in `square` units.
calibration::UnifiedView DetectedView(const std::string& name,
                                      const std::vector<cv::Point2f>& corners, int columns,
                                      double square) {
  calibration::UnifiedView view{.name = name, .image_px = corners};
  for (size_t k = 0; k < corners.size(); ++k) {
    const auto i = static_cast<double>(k / static_cast<size_t>(columns));
    const auto j = static_cast<double>(k % static_cast<size_t>(columns));
    view.object.emplace_back(static_cast<float>(j * square), static_cast<float>(i * square), 0.f);
  }
  return view;
}

}  // namespace

std::vector<std::string> ImageFiles(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw core::DataError(dir, 0, "not a folder of images");
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string ext = Lower(entry.path().extension().string());
    if (entry.is_regular_file() &&
        (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp")) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw core::DataError(dir, 0, "no .jpg, .jpeg, .png or .bmp image in the folder");
  return files;
}

CameraCalibrationRun CalibrateCameraFromImages(const CameraCalibrationInput& input) {
  input.options.Validate();
  // Mistakes in the cheap inputs first: the model name, the board, the corner table.
  std::vector<std::unique_ptr<calibration::CentralModel>> models;
  if (input.model.empty()) {
    for (const std::string& name : calibration::CentralModelNames()) {
      models.push_back(calibration::MakeCentralModel(name));
    }
  } else {
    models.push_back(calibration::MakeCentralModel(input.model));
  }
  const calibration::CheckerboardOptions board{
      .columns = input.board_columns,
      .rows = input.board_rows,
      .square_size_mm = input.square_mm,
      .sector_based_fallback = input.sector_based_fallback};
  board.Validate();
  CameraCalibrationRun run;
  if (!input.corners_csv.empty()) {
    for (const experiments::io::CornerView& c :
         experiments::io::ReadCornersCsv(input.corners_csv)) {
      run.views.push_back(
          calibration::MakeUnifiedView(c.image, c.board_x, c.board_y, c.board_z, c.u_px, c.v_px));
    }
  }
  run.images = ImageFiles(input.images_dir);
  std::vector<calibration::RigCentreImage> rims;
  std::vector<calibration::RejectedView> undetected;
  std::vector<std::string> refined_names;
  double shift_sum = 0.0, shift_count = 0.0;
  if (input.refine_corners) input.refinement.Validate();
  for (const std::string& path : run.images) {
    const cv::Mat image = camera::LoadColorImage(path);
    const std::string name = fs::path(path).filename().string();
    if (run.image_size.area() == 0) run.image_size = image.size();
    if (image.size() != run.image_size) {
      throw core::DataError(path, 0,
                            "image is " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows) + ", the first is " +
                                std::to_string(run.image_size.width) + "x" +
                                std::to_string(run.image_size.height));
    }
    try {
      rims.push_back(calibration::CentreImageFromFit(name, calibration::DetectRim(image).fit));
    } catch (const core::Error& e) {
      run.no_rim.push_back({name, e.what()});
    }
    calibration::UnifiedView* view = nullptr;
    if (!input.corners_csv.empty()) {
      const auto it =
          std::find_if(run.views.begin(), run.views.end(),
                       [&](const calibration::UnifiedView& v) { return v.name == name; });
      if (it != run.views.end()) view = &*it;
    } else if (auto corners = calibration::DetectCheckerboard(image, board)) {
      run.views.push_back(DetectedView(name, *corners, board.columns, input.square_mm));
      view = &run.views.back();
    } else {
      undetected.push_back({name, "no checkerboard with " + std::to_string(board.columns) + "x" +
                                      std::to_string(board.rows) + " inner corners found"});
    }
    if (input.refine_corners && view != nullptr) {
      calibration::RefinedCorners refined =
          calibration::RefineCorners(image, view->image_px, input.refinement);
      view->image_px = std::move(refined.corners);
      run.refinement_kept_seeds += refined.kept_seeds;
      const auto moved = static_cast<double>(view->image_px.size()) - refined.kept_seeds;
      shift_sum += refined.mean_shift_px * moved;
      shift_count += moved;
      refined_names.push_back(name);
    }
  }
  if (input.refine_corners) {
    for (const calibration::UnifiedView& v : run.views) {
      if (std::find(refined_names.begin(), refined_names.end(), v.name) == refined_names.end()) {
        throw core::DataError(
            input.corners_csv, 0,
            "view '" + v.name + "' has no image of that name in " + input.images_dir +
                " to refine its corners on (--no-refine-corners takes the table as it is)");
      }
    }
    run.refinement_mean_shift_px = shift_count > 0 ? shift_sum / shift_count : 0.0;
  }
  if (run.views.empty()) {
    throw core::DataError(input.images_dir, 0,
                          "no image shows a checkerboard with " + std::to_string(board.columns) +
                              "x" + std::to_string(board.rows) +
                              " inner corners (check --board: inner corners, COLSxROWS)");
  }
  if (!rims.empty()) run.rim = calibration::RigCentre::Combine("rim", std::move(rims));
  calibration::CentralCalibrationOptions options = input.options;
  if (run.rim && !options.initial_centre_px) options.initial_centre_px = run.rim->centre_px;
  for (const std::string& name : input.options.fixed_parameters) {
    const bool known = std::any_of(models.begin(), models.end(), [&](const auto& m) {
      const auto all = m->ParameterNames();
      return std::find(all.begin(), all.end(), name) != all.end();
    });
    if (!known) {
      throw core::InvalidOptions("no model fitted has a parameter \"" + name + "\" to fix");
    }
  }
  for (const auto& model : models) {
    // Each model fixes the parameters it has.
    options.fixed_parameters.clear();
    for (const std::string& name : input.options.fixed_parameters) {
      const auto all = model->ParameterNames();
      if (std::find(all.begin(), all.end(), name) != all.end()) {
        options.fixed_parameters.push_back(name);
      }
    }
    run.fits.push_back(
        calibration::CalibrateCentralModel(*model, run.views, run.image_size, options));
    auto& rejected = run.fits.back().rejected;
    rejected.insert(rejected.begin(), undetected.begin(), undetected.end());
    if (run.fits.back().rms_px < run.fits[run.best].rms_px) run.best = run.fits.size() - 1;
  }
  return run;
}

std::vector<calibration::UnifiedView> ReadOmnidirCorners(const std::string& path,
                                                         cv::Size* image_size) {
  const auto fail = [&](const std::string& problem) { return core::DataError(path, 0, problem); };
  if (!fs::is_regular_file(path)) throw fail("no such file");
  cv::FileStorage file;
  try {
    file.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw fail(std::string("not an OpenCV FileStorage file (") + e.err + ")");
  }
  if (!file.isOpened()) throw fail("not an OpenCV FileStorage file");
  std::vector<cv::Mat> object, image;
  std::vector<double> size;
  try {
    file["objectPoints"] >> object;
    file["imagePoints"] >> image;
    const cv::FileNode node = file["imageSize"];
    if (node.isSeq()) {
      for (const cv::FileNode& value : node) size.push_back(static_cast<double>(value));
    } else if (node.isMap()) {  // a 1 × 2 matrix
      cv::Mat m;
      node >> m;
      m.convertTo(m, CV_64F);
      for (size_t k = 0; k < m.total(); ++k) size.push_back(m.at<double>(static_cast<int>(k)));
    }
  } catch (const cv::Exception& e) {
    throw fail(std::string("unreadable objectPoints / imagePoints / imageSize (") + e.err + ")");
  }
  if (object.empty()) throw fail("no \"objectPoints\" (one matrix of board points per view)");
  if (image.size() != object.size()) {
    throw fail(std::to_string(object.size()) + " views of objectPoints but " +
               std::to_string(image.size()) + " of imagePoints");
  }
  if (size.size() != 2) throw fail("no \"imageSize\" (width, height)");
  *image_size = cv::Size(static_cast<int>(size[0]), static_cast<int>(size[1]));
  if (image_size->area() <= 0) throw fail("a non-positive imageSize");
  std::vector<calibration::UnifiedView> views;
  for (size_t k = 0; k < object.size(); ++k) {
    cv::Mat o, i;
    object[k]
        .reshape(3, static_cast<int>(object[k].total() * object[k].channels() / 3))
        .convertTo(o, CV_32FC3);
    image[k]
        .reshape(2, static_cast<int>(image[k].total() * image[k].channels() / 2))
        .convertTo(i, CV_32FC2);
    if (o.rows != i.rows) {
      throw fail("view " + std::to_string(k) + ": " + std::to_string(o.rows) +
                 " board points but " + std::to_string(i.rows) + " pixels");
    }
    calibration::UnifiedView v{.name = "view" + std::to_string(k)};
    for (int r = 0; r < o.rows; ++r) {
      v.object.push_back(o.at<cv::Point3f>(r));
      v.image_px.push_back(i.at<cv::Point2f>(r));
    }
    views.push_back(std::move(v));
  }
  return views;
}

}  // namespace omnilrf::pipelines
