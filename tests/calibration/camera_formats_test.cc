// The camera formats (calibration/camera_formats.h): a camera exported to OCamCalib, Kalibr or
// OpenCV and imported back projects every point to the same pixel (0.01 px), OCamCalib's inverse
// polynomial agrees with the model, and what a format cannot hold is refused with its line.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "calibration/camera_formats.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

CentralCalibration ExampleCamera(const std::string& model) {
  CentralCalibration c{.model = model, .image_size = {1280, 960}};
  for (std::string_view name : MakeCentralModel(model)->ParameterNames()) {
    c.parameter_names.emplace_back(name);
  }
  if (model == "scaramuzza")
    c.parameters = {640.2, 431.7, 0.9987, 0.0011, -180.0, 2.3e-3, -1.1e-6, 2.0e-9};
  if (model == "unified")
    c.parameters = {396.0, 398.0, 630.0, 431.0, 0.99, -0.04, 0.013, 0.02, -0.0036, 0.0};
  if (model == "eucm") c.parameters = {270.0, 271.0, 630.0, 431.0, 0.62, 1.05};
  if (model == "double-sphere") c.parameters = {250.0, 251.0, 630.0, 431.0, -0.12, 0.57};
  c.parameter_sigma.assign(c.parameters.size(), 0.1);
  return c;
}

// The largest pixel difference between two cameras over rays 20°–120° from the axis.
double LargestDifferencePx(const CentralCalibration& a, const CentralCalibration& b) {
  const auto model = MakeCentralModel(a.model);
  double worst = 0.0;
  for (double polar = 20; polar <= 120; polar += 5) {
    for (double azimuth = 0; azimuth < 360; azimuth += 15) {
      const double p = polar * M_PI / 180, t = azimuth * M_PI / 180;
      const Eigen::Vector3d ray(std::sin(p) * std::cos(t), std::sin(p) * std::sin(t), std::cos(p));
      Eigen::Vector2d pa, pb;
      if (!model->Project(a.parameters, ray, &pa)) continue;
      EXPECT_TRUE(model->Project(b.parameters, ray, &pb)) << polar << " " << azimuth;
      worst = std::max(worst, (pa - pb).norm());
    }
  }
  return worst;
}

TEST(CameraFormats, EveryModelRoundTripsThroughEveryFormatThatHoldsIt) {
  const std::vector<std::pair<std::string, CameraFormat>> pairs = {
      {"scaramuzza", CameraFormat::kOcamCalib},
      {"unified", CameraFormat::kKalibr},
      {"eucm", CameraFormat::kKalibr},
      {"double-sphere", CameraFormat::kKalibr},
      {"unified", CameraFormat::kOpenCv}};
  for (const auto& [model, format] : pairs) {
    const CentralCalibration camera = ExampleCamera(model);
    const CentralCalibration back =
        ImportCamera("camera.txt", ExportCamera(camera, format), format);
    EXPECT_EQ(back.model, model);
    EXPECT_EQ(back.image_size, camera.image_size);
    EXPECT_LT(LargestDifferencePx(camera, back), 0.01) << model;
  }
}

TEST(CameraFormats, OcamCalibInversePolynomialProjectsAsTheModelDoes) {
  const CentralCalibration camera = ExampleCamera("scaramuzza");
  std::istringstream text(ExportCamera(camera, CameraFormat::kOcamCalib));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(text, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    rows.emplace_back();
    for (double v; in >> v;) rows.back().push_back(v);
  }
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<double> invpol(rows[1].begin() + 1, rows[1].end());
  const double xc = rows[2][0], yc = rows[2][1], c = rows[3][0], d = rows[3][1], e = rows[3][2];
  const auto model = MakeCentralModel("scaramuzza");
  for (double polar = 30; polar <= 110; polar += 10) {
    for (double azimuth = 0; azimuth < 360; azimuth += 30) {
      const double p = polar * M_PI / 180, t = azimuth * M_PI / 180;
      const Eigen::Vector3d ray(std::sin(p) * std::cos(t), std::sin(p) * std::sin(t), std::cos(p));
      Eigen::Vector2d expected;
      ASSERT_TRUE(model->Project(camera.parameters, ray, &expected));
      // OCamCalib's world2cam, in its frame (x = our y, y = our x, z = −ours).
      const double x = ray.y(), y = ray.x(), z = -ray.z(), norm = std::hypot(x, y);
      const double theta = std::atan(z / norm);
      double rho = 0.0;
      for (size_t i = invpol.size(); i-- > 0;) rho = rho * theta + invpol[i];
      const double u = x / norm * rho, v = y / norm * rho;
      EXPECT_NEAR(u * c + v * d + xc, expected.y(), 0.01) << polar << " " << azimuth;
      EXPECT_NEAR(u * e + v + yc, expected.x(), 0.01) << polar << " " << azimuth;
    }
  }
}

TEST(CameraFormats, AFormatThatCannotHoldTheModelIsRefusedNamingBoth) {
  EXPECT_THROW(ExportCamera(ExampleCamera("unified"), CameraFormat::kOcamCalib),
               core::InvalidInput);
  EXPECT_THROW(ExportCamera(ExampleCamera("eucm"), CameraFormat::kOpenCv), core::InvalidInput);
  CentralCalibration skewed = ExampleCamera("unified");
  skewed.parameters.back() = -0.6;
  EXPECT_THROW(ExportCamera(skewed, CameraFormat::kKalibr), core::InvalidInput);
}

TEST(CameraFormats, UnsupportedKalibrModelNamesTheFileAndLine) {
  const std::string yaml =
      "cam0:\n  camera_model: pinhole\n  intrinsics: [1, 2, 3, 4]\n  resolution: [640, 480]\n";
  try {
    ImportCamera("camchain.yaml", yaml, CameraFormat::kKalibr);
    FAIL() << "no error";
  } catch (const core::DataError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("camera_model 'pinhole' is not supported"),
              std::string::npos);
  }
}

TEST(CameraFormats, OcamCalibFileWithAnAffineEImagesTheSameRaysTurnedAboutTheAxis) {
  const std::string text =
      "5 -180 0 0.0023 -1.1e-06 2e-09\n4 1 2 3 4\n431.7 640.2\n0.9987 0.0011 0.0120\n960 1280\n";
  const CentralCalibration c = ImportCamera("calib_results.txt", text, CameraFormat::kOcamCalib);
  const auto model = MakeCentralModel("scaramuzza");
  // The centre is the same and a pixel's ray keeps its angle to the axis.
  EXPECT_NEAR(c.parameters[0], 640.2, 1e-12);
  EXPECT_NEAR(c.parameters[1], 431.7, 1e-12);
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(900, 431.7), Eigen::Vector2d(640.2, 200)}) {
    Eigen::Vector3d ray;
    ASSERT_TRUE(model->Unproject(c.parameters, pixel, &ray));
    // OCamCalib's cam2world of the same pixel.
    const double dr = pixel.y() - 431.7, dc = pixel.x() - 640.2, det = 0.9987 - 0.0011 * 0.012;
    const double row = (dr - 0.0011 * dc) / det, column = (-0.012 * dr + 0.9987 * dc) / det;
    const double r = std::hypot(row, column);
    const double f = -180 + 0.0023 * r * r - 1.1e-6 * r * r * r + 2e-9 * r * r * r * r;
    EXPECT_NEAR(ray.z(), -f / std::sqrt(r * r + f * f), 1e-9);
  }
}

}  // namespace
}  // namespace omnilrf::calibration
