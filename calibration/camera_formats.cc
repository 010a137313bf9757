#include "calibration/camera_formats.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/core/persistence.hpp>
#include <sstream>

#include "models/core/dense.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

constexpr const char* kFormatNames[] = {"ocamcalib", "kalibr", "opencv"};

std::string Number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

double Parameter(const CentralCalibration& camera, std::string_view name) {
  for (size_t i = 0; i < camera.parameter_names.size(); ++i) {
    if (camera.parameter_names[i] == name) return camera.parameters.at(i);
  }
  throw core::InvalidInput("camera model \"" + camera.model + "\" has no parameter " +
                           std::string(name));
}

// A camera read from a file: the model's names, no views, σ unknown.
CentralCalibration Imported(const std::string& model, std::vector<double> parameters,
                            const cv::Size& size) {
  CentralCalibration c{.model = model, .image_size = size};
  for (std::string_view name : MakeCentralModel(model)->ParameterNames()) {
    c.parameter_names.emplace_back(name);
  }
  c.parameters = std::move(parameters);
  c.parameter_sigma.assign(c.parameters.size(), std::numeric_limits<double>::quiet_NaN());
  return c;
}

// ---- OCamCalib calib_results.txt

// The world2cam polynomial ρ(θ), θ = atan(z_ocam / r), fitted to the direct model over every
// radius the image holds: the lowest degree whose largest error is below 0.005 px (up to 20).
std::vector<double> FitInversePolynomial(const CentralCalibration& camera) {
  const double cx = Parameter(camera, "cx_px"), cy = Parameter(camera, "cy_px");
  const double c = Parameter(camera, "c"), d = Parameter(camera, "d");
  const double a[5] = {Parameter(camera, "a0_px"), 0.0, Parameter(camera, "a2_per_px"),
                       Parameter(camera, "a3_per_px2"), Parameter(camera, "a4_per_px3")};
  double rho_max = 0.0;
  for (const double u : {0.0, camera.image_size.width - 1.0}) {
    for (const double v : {0.0, camera.image_size.height - 1.0}) {
      const double column = u - cx, row = (v - cy - d * column) / c;
      rho_max = std::max(rho_max, std::hypot(row, column));
    }
  }
  constexpr int kSamples = 2000;
  Eigen::VectorXd theta(kSamples), rho(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double r = rho_max * (k + 1) / kSamples;
    double f = 0.0;
    for (int i = 4; i >= 0; --i) f = f * r + a[i];
    theta[k] = std::atan(f / r);
    rho[k] = r;
  }
  std::vector<double> best;
  for (int degree = 4; degree <= 20; ++degree) {
    Eigen::MatrixXd vandermonde(kSamples, degree + 1);
    for (int k = 0; k < kSamples; ++k) {
      double power = 1.0;
      for (int i = 0; i <= degree; ++i, power *= theta[k]) vandermonde(k, i) = power;
    }
    const Eigen::VectorXd coefficients = core::LeastSquares(vandermonde, rho);
    const double error = (vandermonde * coefficients - rho).cwiseAbs().maxCoeff();
    best.assign(coefficients.data(), coefficients.data() + coefficients.size());
    if (error < 0.005) break;
  }
  return best;
}

std::string ExportOcamCalib(const CentralCalibration& camera) {
  std::ostringstream out;
  out << "#polynomial coefficients for the DIRECT mapping function (ocam_model.ss in MATLAB). "
         "These are used by cam2world\n\n5 "
      << Number(Parameter(camera, "a0_px")) << " 0 " << Number(Parameter(camera, "a2_per_px"))
      << " " << Number(Parameter(camera, "a3_per_px2")) << " "
      << Number(Parameter(camera, "a4_per_px3")) << "\n\n";
  const std::vector<double> inverse = FitInversePolynomial(camera);
  out << "#polynomial coefficients for the inverse mapping function (ocam_model.invpol in "
         "MATLAB). These are used by world2cam\n\n"
      << inverse.size();
  for (double v : inverse) out << " " << Number(v);
  out << "\n\n#center: \"row\" and \"column\", starting from 0 (C convention)\n\n"
      << Number(Parameter(camera, "cy_px")) << " " << Number(Parameter(camera, "cx_px"))
      << "\n\n#affine parameters \"c\", \"d\", \"e\"\n\n"
      << Number(Parameter(camera, "c")) << " " << Number(Parameter(camera, "d")) << " 0\n\n"
      << "#image size: \"height\" and \"width\"\n\n"
      << camera.image_size.height << " " << camera.image_size.width << "\n";
  return out.str();
}

// The numbers of one line; throws naming the line when a field is not a finite number.
std::vector<double> Numbers(const std::string& file, int line, const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || !std::isfinite(v)) {
      throw core::DataError(file, line, "'" + word + "' is not a finite number");
    }
    out.push_back(v);
  }
  return out;
}

CentralCalibration ImportOcamCalib(const std::string& file, std::string_view text) {
  // The five data lines, in order: ss, invpol, centre, affine, size.
  std::vector<std::pair<int, std::vector<double>>> rows;
  std::istringstream in{std::string(text)};
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    rows.emplace_back(number, Numbers(file, number, line));
  }
  if (rows.size() != 5) {
    throw core::DataError(file, 0,
                          std::to_string(rows.size()) +
                              " data lines; an OCamCalib calib_results.txt has 5 (ss, invpol, "
                              "centre, affine, size)");
  }
  const auto expect = [&](size_t row, size_t count, const std::string& what) {
    if (rows[row].second.size() != count) {
      throw core::DataError(file, rows[row].first,
                            what + ": expected " + std::to_string(count) + " numbers, found " +
                                std::to_string(rows[row].second.size()));
    }
  };
  const std::vector<double>& ss = rows[0].second;
  if (ss.empty() || ss[0] != 5.0) {
    throw core::DataError(file, rows[0].first,
                          "the direct polynomial must have 5 coefficients a0..a4 (omnilrf's "
                          "Scaramuzza model), found " +
                              (ss.empty() ? std::string("none") : Number(ss[0])));
  }
  expect(0, 6, "direct polynomial (count and a0..a4)");
  if (ss[2] != 0.0) {
    throw core::DataError(file, rows[0].first,
                          "a1 = " + Number(ss[2]) + "; the Scaramuzza model has a1 = 0");
  }
  expect(2, 2, "centre (row, column)");
  expect(3, 3, "affine (c, d, e)");
  expect(4, 2, "image size (height, width)");
  const double row0 = rows[2].second[0], column0 = rows[2].second[1];
  const double c = rows[3].second[0], d = rows[3].second[1], e = rows[3].second[2];
  // A = s · [c' d'; 0 1] · Q (RQ): Q's second row along A's, s its length.
  const double s = std::hypot(e, 1.0);
  const Eigen::Vector2d q2(e / s, 1.0 / s), q1(q2.y(), -q2.x());
  const Eigen::Vector2d a_row(c, d);
  const double c_new = a_row.dot(q1) / s, d_new = a_row.dot(q2) / s;
  if (!(c_new > 0.0)) throw core::DataError(file, rows[3].first, "affine matrix is singular");
  std::vector<double> p = {column0,   row0,      c_new,           d_new,
                           ss[1] * s, ss[3] / s, ss[4] / (s * s), ss[5] / (s * s * s)};
  return Imported(
      "scaramuzza", std::move(p),
      cv::Size(static_cast<int>(rows[4].second[1]), static_cast<int>(rows[4].second[0])));
}

// ---- Kalibr camchain.yaml

struct KalibrModel {
  const char* kalibr;                   // camera_model
  const char* model;                    // ours
  std::vector<const char*> intrinsics;  // our parameter names in Kalibr's order
  std::vector<const char*> distortion;  // radtan only
};

const std::vector<KalibrModel>& KalibrModels() {
  static const std::vector<KalibrModel> models = {
      {"omni", "unified", {"xi", "fx_px", "fy_px", "cx_px", "cy_px"}, {"k1", "k2", "p1", "p2"}},
      {"eucm", "eucm", {"alpha", "beta", "fx_px", "fy_px", "cx_px", "cy_px"}, {}},
      {"ds", "double-sphere", {"xi", "alpha", "fx_px", "fy_px", "cx_px", "cy_px"}, {}}};
  return models;
}

std::string List(const CentralCalibration& camera, const std::vector<const char*>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) {
    out += (i ? ", " : "") + Number(Parameter(camera, names[i]));
  }
  return out + "]";
}

std::string ExportKalibr(const CentralCalibration& camera) {
  for (const KalibrModel& k : KalibrModels()) {
    if (camera.model != k.model) continue;
    if (camera.model == "unified" && Parameter(camera, "skew") != 0.0) {
      throw core::InvalidInput("Kalibr's omni-radtan model has no skew; this camera's skew is " +
                               Number(Parameter(camera, "skew")) +
                               " px (calibrate rig --fix skew holds it at 0)");
    }
    return std::string("cam0:\n  camera_model: ") + k.kalibr +
           "\n  intrinsics: " + List(camera, k.intrinsics) +
           "\n  distortion_model: " + (k.distortion.empty() ? "none" : "radtan") +
           "\n  distortion_coeffs: " + List(camera, k.distortion) + "\n  resolution: [" +
           std::to_string(camera.image_size.width) + ", " +
           std::to_string(camera.image_size.height) + "]\n";
  }
  throw core::InvalidInput("Kalibr has no model for omnilrf's \"" + camera.model +
                           "\" (it reads unified, eucm, double-sphere)");
}

// cam0's "key: value" lines (the first camera of the chain), with their line numbers.
std::map<std::string, std::pair<int, std::string>> KalibrCamera(const std::string& file,
                                                                std::string_view text) {
  std::map<std::string, std::pair<int, std::string>> keys;
  std::istringstream in{std::string(text)};
  std::string line;
  bool inside = false, seen = false;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line[start] == '#') continue;
    if (start == 0) {
      if (seen) break;
      inside = line.rfind("cam", 0) == 0 && line.back() == ':';
      seen = inside;
      continue;
    }
    const size_t colon = line.find(':');
    if (!inside || line[start] == '-' || colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    keys[line.substr(start, colon - start)] = {number, value};
  }
  if (!seen) throw core::DataError(file, 0, "no camera (a top-level key cam0:) in the file");
  return keys;
}

// "[a, b, c]" as numbers.
std::vector<double> FlowList(const std::string& file, int line, std::string value) {
  if (value.size() < 2 || value.front() != '[' || value.back() != ']') {
    throw core::DataError(file, line, "expected a list [a, b, ...], found '" + value + "'");
  }
  value = value.substr(1, value.size() - 2);
  std::replace(value.begin(), value.end(), ',', ' ');
  return Numbers(file, line, value);
}

CentralCalibration ImportKalibr(const std::string& file, std::string_view text) {
  const auto keys = KalibrCamera(file, text);
  const auto get = [&](const std::string& key) -> const std::pair<int, std::string>& {
    const auto it = keys.find(key);
    if (it == keys.end()) throw core::DataError(file, 0, "cam0 has no " + key);
    return it->second;
  };
  const auto& [model_line, kalibr_model] = get("camera_model");
  const auto known = std::find_if(KalibrModels().begin(), KalibrModels().end(),
                                  [&](const KalibrModel& k) { return kalibr_model == k.kalibr; });
  if (known == KalibrModels().end()) {
    throw core::DataError(file, model_line,
                          "camera_model '" + kalibr_model +
                              "' is not supported (omnilrf reads omni with radtan, eucm, ds)");
  }
  const auto& [intrinsics_line, intrinsics_text] = get("intrinsics");
  const std::vector<double> intrinsics = FlowList(file, intrinsics_line, intrinsics_text);
  if (intrinsics.size() != known->intrinsics.size()) {
    throw core::DataError(file, intrinsics_line,
                          "intrinsics of '" + kalibr_model + "' need " +
                              std::to_string(known->intrinsics.size()) + " numbers, found " +
                              std::to_string(intrinsics.size()));
  }
  std::map<std::string, double> values;
  for (size_t i = 0; i < intrinsics.size(); ++i) values[known->intrinsics[i]] = intrinsics[i];
  const auto distortion_model = keys.find("distortion_model");
  const std::string distortion_name =
      distortion_model == keys.end() ? "none" : distortion_model->second.second;
  if (!known->distortion.empty() && distortion_name != "none") {
    if (distortion_name != "radtan") {
      throw core::DataError(file, distortion_model->second.first,
                            "distortion_model '" + distortion_name +
                                "' is not supported with omni (omnilrf reads radtan)");
    }
    const auto& [line, coefficients_text] = get("distortion_coeffs");
    const std::vector<double> coefficients = FlowList(file, line, coefficients_text);
    if (coefficients.size() != 4) {
      throw core::DataError(
          file, line,
          "radtan needs 4 distortion_coeffs, found " + std::to_string(coefficients.size()));
    }
    for (size_t i = 0; i < 4; ++i) values[known->distortion[i]] = coefficients[i];
  } else if (distortion_name != "none") {
    throw core::DataError(file, distortion_model->second.first,
                          "distortion_model '" + distortion_name + "' with '" + kalibr_model +
                              "' is not supported (omnilrf reads none)");
  }
  const auto& [resolution_line, resolution_text] = get("resolution");
  const std::vector<double> resolution = FlowList(file, resolution_line, resolution_text);
  if (resolution.size() != 2) {
    throw core::DataError(file, resolution_line, "resolution needs [width, height]");
  }
  std::vector<double> p;
  for (std::string_view name : MakeCentralModel(known->model)->ParameterNames()) {
    p.push_back(values[std::string(name)]);  // absent ones (skew, distortion "none") are 0
  }
  return Imported(known->model, std::move(p),
                  cv::Size(static_cast<int>(resolution[0]), static_cast<int>(resolution[1])));
}

// ---- OpenCV omnidir YAML

std::string ExportOpenCv(const CentralCalibration& camera) {
  if (camera.model != "unified") {
    throw core::InvalidInput("OpenCV's omnidir YAML holds the unified model, not \"" +
                             camera.model + "\"");
  }
  const cv::Matx33d k(Parameter(camera, "fx_px"), Parameter(camera, "skew"),
                      Parameter(camera, "cx_px"), 0.0, Parameter(camera, "fy_px"),
                      Parameter(camera, "cy_px"), 0.0, 0.0, 1.0);
  const cv::Matx14d d(Parameter(camera, "k1"), Parameter(camera, "k2"), Parameter(camera, "p1"),
                      Parameter(camera, "p2"));
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << camera.image_size.width << "image_height" << camera.image_size.height
     << "camera_matrix" << cv::Mat(k) << "D" << cv::Mat(d) << "xi"
     << cv::Mat(1, 1, CV_64F, cv::Scalar(Parameter(camera, "xi"))) << "rms" << camera.rms_px;
  return fs.releaseAndGetString();
}

CentralCalibration ImportOpenCv(const std::string& file, std::string_view text) {
  try {
    cv::FileStorage fs(std::string(text), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    if (!fs.isOpened()) throw core::DataError(file, 0, "not an OpenCV YAML or XML file");
    const auto matrix = [&](const char* key, int rows, int cols) {
      cv::Mat m;
      if (fs[key].isNone()) throw core::DataError(file, 0, std::string("no ") + key);
      if (fs[key].isReal()) {
        m = cv::Mat(1, 1, CV_64F, cv::Scalar(static_cast<double>(fs[key])));
      } else {
        fs[key] >> m;
      }
      m.convertTo(m, CV_64F);
      if (m.total() != static_cast<size_t>(rows * cols)) {
        throw core::DataError(file, 0,
                              std::string(key) + " has " + std::to_string(m.total()) +
                                  " entries, expected " + std::to_string(rows * cols));
      }
      return m.reshape(1, rows);
    };
    const cv::Mat k = matrix("camera_matrix", 3, 3), d = matrix("D", 1, 4), xi = matrix("xi", 1, 1);
    if (fs["image_width"].isNone() || fs["image_height"].isNone()) {
      throw core::DataError(file, 0, "no image_width / image_height");
    }
    return Imported(
        "unified",
        {k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2), k.at<double>(1, 2),
         xi.at<double>(0), d.at<double>(0), d.at<double>(1), d.at<double>(2), d.at<double>(3),
         k.at<double>(0, 1)},
        cv::Size(static_cast<int>(fs["image_width"]), static_cast<int>(fs["image_height"])));
  } catch (const cv::Exception& e) {
    throw core::DataError(file, 0, "OpenCV cannot parse it: " + e.err);
  }
}

}  // namespace

std::vector<std::string> CameraFormatNames() {
  return {std::begin(kFormatNames), std::end(kFormatNames)};
}

CameraFormat CameraFormatFromName(std::string_view name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kFormatNames[i]) return static_cast<CameraFormat>(i);
  }
  throw core::InvalidOptions("unknown camera format \"" + std::string(name) +
                             "\" (known: ocamcalib, kalibr, opencv)");
}

std::string ExportCamera(const CentralCalibration& camera, CameraFormat format) {
  switch (format) {
    case CameraFormat::kOcamCalib:
      if (camera.model != "scaramuzza") {
        throw core::InvalidInput(
            "OCamCalib's calib_results.txt holds the scaramuzza model, not \"" + camera.model +
            "\"");
      }
      return ExportOcamCalib(camera);
    case CameraFormat::kKalibr:
      return ExportKalibr(camera);
    case CameraFormat::kOpenCv:
      return ExportOpenCv(camera);
  }
  throw core::InvalidInput("unknown camera format");
}

CentralCalibration ImportCamera(const std::string& file_name, std::string_view text,
                                CameraFormat format) {
  switch (format) {
    case CameraFormat::kOcamCalib:
      return ImportOcamCalib(file_name, text);
    case CameraFormat::kKalibr:
      return ImportKalibr(file_name, text);
    case CameraFormat::kOpenCv:
      return ImportOpenCv(file_name, text);
  }
  throw core::InvalidInput("unknown camera format");
}

}  // namespace omnilrf::calibration
