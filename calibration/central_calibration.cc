#include "calibration/central_calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "calibration/board_pose.h"
#include "models/core/dense.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One corner's reprojection error: the model's pixel of the board point moved by the view's pose
// (angle-axis, translation) minus the observed pixel. The model's own Jacobians (central_model.h)
// chained with the pose's (Jets of six).
class ReprojectionCost : public ceres::CostFunction {
 public:
  ReprojectionCost(const CentralModel& model, const Eigen::Vector3d& board,
                   const Eigen::Vector2d& observed)
      : model_(model), board_(board), observed_(observed) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(model.NumParameters()));
    mutable_parameter_block_sizes()->push_back(6);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    using J = ceres::Jet<double, 6>;
    J angle_axis[3], board[3], camera[3];
    for (int k = 0; k < 3; ++k) {
      angle_axis[k] = J(parameters[1][k], k);
      board[k] = J(board_[k]);
    }
    ceres::AngleAxisRotatePoint(angle_axis, board, camera);
    for (int k = 0; k < 3; ++k) camera[k] += J(parameters[1][3 + k], 3 + k);
    const size_t n = model_.NumParameters();
    const Eigen::Vector3d point(camera[0].a, camera[1].a, camera[2].a);
    std::vector<double> d_params(2 * n);
    double d_point[6];
    Eigen::Vector2d pixel;
    const bool want = jacobians != nullptr;
    if (!model_.Project(std::span(parameters[0], n), point, &pixel,
                        want ? d_params.data() : nullptr, want ? d_point : nullptr)) {
      return false;
    }
    residuals[0] = pixel.x() - observed_.x();
    residuals[1] = pixel.y() - observed_.y();
    if (want && jacobians[0] != nullptr) std::copy(d_params.begin(), d_params.end(), jacobians[0]);
    if (want && jacobians[1] != nullptr) {
      for (int r = 0; r < 2; ++r) {
        for (int j = 0; j < 6; ++j) {
          double sum = 0.0;
          for (int k = 0; k < 3; ++k) sum += d_point[r * 3 + k] * camera[k].v[j];
          jacobians[1][r * 6 + j] = sum;
        }
      }
    }
    return true;
  }

 private:
  const CentralModel& model_;
  Eigen::Vector3d board_;
  Eigen::Vector2d observed_;
};

struct ViewData {
  std::string name;
  std::vector<Eigen::Vector3d> board;
  std::vector<Eigen::Vector2d> pixels;
  std::array<double, 6> pose{};  // angle-axis, translation
};

// The view's reprojected corners at `params` and `pose`; false when one cannot be imaged.
bool Reproject(const CentralModel& model, const std::vector<double>& params, const ViewData& view,
               const std::array<double, 6>& pose, std::vector<Eigen::Vector2d>* out) {
  out->clear();
  for (const Eigen::Vector3d& b : view.board) {
    Eigen::Vector3d camera;
    ceres::AngleAxisRotatePoint(pose.data(), b.data(), camera.data());
    camera += Eigen::Vector3d(pose[3], pose[4], pose[5]);
    Eigen::Vector2d pixel;
    if (!model.Project(params, camera, &pixel)) return false;
    out->push_back(pixel);
  }
  return true;
}

double Rms(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
  return a.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.size()));
}

// The view's pose from its corners' rays under `params`, and its RMS there (∞ without a pose).
double StartView(const CentralModel& model, const std::vector<double>& params, ViewData* view) {
  std::vector<Eigen::Vector3d> rays;
  std::vector<Eigen::Vector2d> board;
  for (size_t i = 0; i < view->pixels.size(); ++i) {
    Eigen::Vector3d ray;
    if (!model.Unproject(params, view->pixels[i], &ray)) continue;
    rays.push_back(ray);
    board.push_back(view->board[i].head<2>());
  }
  const std::optional<BoardPose> pose = BoardPoseFromRays(rays, board);
  if (!pose) return kInfinity;
  const Eigen::AngleAxisd angle_axis(pose->rotation);
  const Eigen::Vector3d aa = angle_axis.angle() * angle_axis.axis();
  view->pose = {
      aa.x(), aa.y(), aa.z(), pose->translation.x(), pose->translation.y(), pose->translation.z()};
  std::vector<Eigen::Vector2d> reprojected;
  if (!Reproject(model, params, *view, view->pose, &reprojected)) return kInfinity;
  return Rms(reprojected, view->pixels);
}

double Median(std::vector<double> values) {
  if (values.empty()) return kInfinity;
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

// Each view posed from its corners' rays under `params`; those that cannot be are moved to
// `rejected`.
void PoseAtStart(const CentralModel& model, const std::vector<double>& params,
                 std::vector<ViewData>* views, std::vector<RejectedView>* rejected) {
  std::vector<ViewData> kept;
  for (ViewData& view : *views) {
    if (std::isfinite(StartView(model, params, &view))) {
      kept.push_back(std::move(view));
    } else {
      rejected->push_back({view.name,
                           "no board pose from its corners' rays at the start (a corner outside "
                           "the start model's field of view, or a degenerate board)"});
    }
  }
  *views = std::move(kept);
}

// The sweep of horizon radii: the parameters whose views' median start RMS is least, the views
// posed there, and those that could not be (moved to `rejected`).
std::vector<double> Start(const CentralModel& model, const Eigen::Vector2d& centre,
                          double short_side, const CentralCalibrationOptions& options,
                          std::vector<ViewData>* views, std::vector<RejectedView>* rejected,
                          double* radius_px) {
  double best_score = kInfinity;
  for (int k = 0; k < options.sweep_steps; ++k) {
    const double fraction =
        options.sweep_min_fraction *
        std::pow(options.sweep_max_fraction / options.sweep_min_fraction,
                 static_cast<double>(k) / static_cast<double>(options.sweep_steps - 1));
    const std::vector<double> params = model.ParabolicParameters(centre, fraction * short_side);
    std::vector<double> rms;
    for (ViewData& view : *views) rms.push_back(StartView(model, params, &view));
    const double score = Median(rms);
    if (score < best_score) {
      best_score = score;
      *radius_px = fraction * short_side;
    }
  }
  if (!std::isfinite(best_score)) {
    throw core::DataError(std::string(model.Name()) + " model", 0,
                          "no horizon radius from " + std::to_string(options.sweep_min_fraction) +
                              " to " + std::to_string(options.sweep_max_fraction) +
                              " of the short side poses half the views");
  }
  const std::vector<double> params = model.ParabolicParameters(centre, *radius_px);
  PoseAtStart(model, params, views, rejected);
  return params;
}

// The bundle adjustment; returns Ceres' summary.
ceres::Solver::Summary Adjust(const CentralModel& model, const CentralCalibrationOptions& options,
                              const std::vector<int>& fixed, std::vector<double>* params,
                              std::vector<ViewData>* views, ceres::Problem* problem) {
  for (ViewData& view : *views) {
    for (size_t i = 0; i < view.board.size(); ++i) {
      problem->AddResidualBlock(new ReprojectionCost(model, view.board[i], view.pixels[i]),
                                new ceres::HuberLoss(options.huber_px), params->data(),
                                view.pose.data());
    }
  }
  if (fixed.size() == params->size()) {
    problem->SetParameterBlockConstant(params->data());
  } else if (!fixed.empty()) {
    problem->SetManifold(params->data(),
                         new ceres::SubsetManifold(static_cast<int>(params->size()), fixed));
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;  // a small problem; QR copes with the poor scaling
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-14;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-14;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem, &summary);
  return summary;
}

// Views whose RMS breaks the rejection rule, moved from `views` to `rejected`; true if any.
bool RejectOutliers(const CentralModel& model, const std::vector<double>& params,
                    const CentralCalibrationOptions& options, std::vector<ViewData>* views,
                    std::vector<RejectedView>* rejected) {
  std::vector<double> rms;
  for (const ViewData& view : *views) {
    std::vector<Eigen::Vector2d> reprojected;
    rms.push_back(Reproject(model, params, view, view.pose, &reprojected)
                      ? Rms(reprojected, view.pixels)
                      : kInfinity);
  }
  const double median = Median(rms);
  const double limit = std::max(options.reject_min_rms_px, options.reject_rms_multiple * median);
  std::vector<ViewData> kept;
  for (size_t i = 0; i < views->size(); ++i) {
    if (rms[i] <= limit) {
      kept.push_back((*views)[i]);
      continue;
    }
    std::ostringstream why;
    why.precision(3);
    why << "RMS " << rms[i] << " px after the adjustment, above " << limit << " px (max of "
        << options.reject_min_rms_px << " px and " << options.reject_rms_multiple
        << " x the median view RMS " << median << " px)";
    rejected->push_back({(*views)[i].name, why.str()});
  }
  if (kept.size() == views->size()) return false;  // (the views stay where the problem has them)
  *views = std::move(kept);
  return true;
}

// The covariance of the model's parameters: (J^T J)^-1 at the optimum with every pose free,
// scaled by the residual variance. J's columns are scaled to unit norm before the inversion (the
// polynomial's coefficients differ by ten orders of magnitude, Ceres' own Covariance calls that
// rank deficient); NaN when a direction is unobservable even so; 0 for a fixed parameter (the
// Jacobian has a column per free one).
std::vector<double> ParameterSigma(ceres::Problem* problem, std::vector<double>* params,
                                   const std::vector<int>& fixed, std::vector<ViewData>* views,
                                   double residual_variance) {
  std::vector<size_t> free;
  for (size_t i = 0; i < params->size(); ++i) {
    if (std::find(fixed.begin(), fixed.end(), static_cast<int>(i)) == fixed.end()) {
      free.push_back(i);
    }
  }
  const auto n = static_cast<Eigen::Index>(free.size());
  std::vector<double> sigma(params->size(), std::numeric_limits<double>::quiet_NaN());
  for (int i : fixed) sigma[static_cast<size_t>(i)] = 0.0;
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks.push_back(params->data());
  for (ViewData& view : *views) evaluate.parameter_blocks.push_back(view.pose.data());
  evaluate.num_threads = 1;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(evaluate, nullptr, nullptr, nullptr, &crs)) return sigma;
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) j(r, crs.cols[k]) = crs.values[k];
  }
  // (Loops, not Eigen's reductions: GCC 12 sees a null dereference in those at -O3.)
  std::vector<double> norms(static_cast<size_t>(j.cols()));
  for (Eigen::Index c = 0; c < j.cols(); ++c) {
    double sum = 0.0;
    for (Eigen::Index r = 0; r < j.rows(); ++r) sum += j(r, c) * j(r, c);
    norms[static_cast<size_t>(c)] = std::sqrt(sum);
    if (!(sum > 0.0)) return sigma;
    for (Eigen::Index r = 0; r < j.rows(); ++r) j(r, c) /= norms[static_cast<size_t>(c)];
  }
  const core::Svd svd = core::SingularValueDecomposition(j, /*full=*/false);
  const Eigen::VectorXd& s = svd.values;
  const Eigen::Index last = s.size() - 1;
  if (last < 0 || !(s[last] > 1e-10 * s[0])) return sigma;  // sorted, largest first
  const Eigen::MatrixXd& v = svd.v;
  for (Eigen::Index i = 0; i < n; ++i) {
    double scaled = 0.0;
    for (Eigen::Index k = 0; k <= last; ++k) scaled += v(i, k) * v(i, k) / (s[k] * s[k]);
    sigma[free[static_cast<size_t>(i)]] =
        std::sqrt(scaled * residual_variance) / norms[static_cast<size_t>(i)];
  }
  return sigma;
}

// The indices of `names` in the model's parameters, sorted; throws core::InvalidOptions for a
// name the model does not have.
std::vector<int> FixedIndices(const CentralModel& model, const std::vector<std::string>& names,
                              const std::string& what) {
  std::vector<int> fixed;
  const auto all = model.ParameterNames();
  for (const std::string& name : names) {
    const auto it = std::find(all.begin(), all.end(), name);
    if (it == all.end()) {
      std::string known;
      for (std::string_view n : all) known += (known.empty() ? "" : ", ") + std::string(n);
      throw core::InvalidOptions(what + " has no parameter \"" + name + "\" to fix (it has " +
                                 known + ")");
    }
    fixed.push_back(static_cast<int>(it - all.begin()));
  }
  std::sort(fixed.begin(), fixed.end());
  fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());
  return fixed;
}

}  // namespace

void CentralCalibrationOptions::Validate() const {
  core::CheckRules(*this, "CentralCalibrationOptions");
  core::RequireOption(sweep_max_fraction > sweep_min_fraction, "CentralCalibrationOptions",
                      "sweep_max_fraction", sweep_max_fraction, "> sweep_min_fraction");
}

CentralCalibrationOptions HeldFixedOptions(const CentralCalibration& camera) {
  CentralCalibrationOptions options;
  options.initial_parameters = camera.parameters;
  options.fixed_parameters = camera.parameter_names;
  options.min_views = 1;
  return options;
}

Eigen::Vector2d CentralCalibration::PrincipalPointPx() const {
  const auto ids = MakeCentralModel(model)->PrincipalPointIndices();
  return {parameters.at(ids[0]), parameters.at(ids[1])};
}

Eigen::Vector2d CentralCalibration::PrincipalPointSigmaPx() const {
  const auto ids = MakeCentralModel(model)->PrincipalPointIndices();
  return {parameter_sigma.at(ids[0]), parameter_sigma.at(ids[1])};
}

namespace {

// The calibration with every term the options leave free (CalibrateCentralModel's adjustment).
CentralCalibration CalibrateOnce(const CentralModel& model, const std::vector<UnifiedView>& input,
                                 const cv::Size& image_size,
                                 const CentralCalibrationOptions& options) {
  if (image_size.area() <= 0) throw core::InvalidInput("CalibrateCentralModel: empty image size");
  const std::string what = std::string(model.Name()) + " model";
  CentralCalibration out{.model = std::string(model.Name()), .image_size = image_size};
  for (std::string_view name : model.ParameterNames()) out.parameter_names.emplace_back(name);
  std::vector<ViewData> views;
  for (const UnifiedView& v : input) {
    if (v.object.size() != v.image_px.size()) {
      throw core::InvalidInput(what + ": view '" + v.name + "' has " +
                               std::to_string(v.object.size()) + " board points and " +
                               std::to_string(v.image_px.size()) + " image points");
    }
    if (v.object.size() < 6) {
      out.rejected.push_back(
          {v.name, std::to_string(v.object.size()) + " corners (a board pose needs at least 6)"});
      continue;
    }
    ViewData d{.name = v.name};
    for (size_t i = 0; i < v.object.size(); ++i) {
      d.board.emplace_back(v.object[i].x, v.object[i].y, v.object[i].z);
      d.pixels.emplace_back(v.image_px[i].x, v.image_px[i].y);
    }
    views.push_back(std::move(d));
  }
  const std::vector<int> fixed = FixedIndices(model, options.fixed_parameters, what);
  const auto too_few = [&] {
    std::string message = std::to_string(views.size()) + " of " + std::to_string(input.size()) +
                          " views left (need " + std::to_string(options.min_views) + ")";
    for (const RejectedView& r : out.rejected) message += "; " + r.view + ": " + r.why;
    return core::DataError(what, 0, message);
  };
  if (static_cast<int>(views.size()) < options.min_views) throw too_few();
  const Eigen::Vector2d centre = options.initial_centre_px.value_or(
      Eigen::Vector2d(0.5 * (image_size.width - 1), 0.5 * (image_size.height - 1)));
  std::vector<double> params;
  if (options.initial_parameters) {
    params = *options.initial_parameters;
    if (params.size() != model.NumParameters()) {
      throw core::InvalidOptions(what + ": the start has " + std::to_string(params.size()) +
                                 " parameters, the model " + std::to_string(model.NumParameters()));
    }
    PoseAtStart(model, params, &views, &out.rejected);
  } else {
    params = Start(model, centre, std::min(image_size.width, image_size.height), options, &views,
                   &out.rejected, &out.initial_horizon_radius_px);
  }
  // Adjust, drop the views the rule rejects, adjust again (the problem must hold the final views:
  // the covariance is computed on it).
  std::unique_ptr<ceres::Problem> problem;
  bool stale = true;
  for (int round = 0; round < 4 && stale; ++round) {
    if (static_cast<int>(views.size()) < options.min_views) break;
    problem = std::make_unique<ceres::Problem>();
    const ceres::Solver::Summary summary =
        Adjust(model, options, fixed, &params, &views, problem.get());
    out.iterations += static_cast<int>(summary.iterations.size());
    out.termination = summary.BriefReport();
    stale = RejectOutliers(model, params, options, &views, &out.rejected);
  }
  if (stale && static_cast<int>(views.size()) >= options.min_views) {
    problem = std::make_unique<ceres::Problem>();
    out.iterations += static_cast<int>(
        Adjust(model, options, fixed, &params, &views, problem.get()).iterations.size());
  }
  if (static_cast<int>(views.size()) < options.min_views) throw too_few();
  double sum_sq = 0.0, sum_abs = 0.0;
  size_t corners = 0;
  for (const ViewData& view : views) {
    CalibratedView c{.name = view.name, .corners = static_cast<int>(view.board.size())};
    c.rotation = {view.pose[0], view.pose[1], view.pose[2]};
    c.translation = {view.pose[3], view.pose[4], view.pose[5]};
    Reproject(model, params, view, view.pose, &c.reprojected_px);
    c.rms_px = Rms(c.reprojected_px, view.pixels);
    for (size_t i = 0; i < view.pixels.size(); ++i) {
      const double e = (c.reprojected_px[i] - view.pixels[i]).norm();
      sum_sq += e * e;
      sum_abs += e;
    }
    corners += view.pixels.size();
    out.views.push_back(std::move(c));
  }
  out.rms_px = std::sqrt(sum_sq / static_cast<double>(corners));
  out.mean_error_px = sum_abs / static_cast<double>(corners);
  const double dof = 2.0 * static_cast<double>(corners) -
                     static_cast<double>(params.size() - fixed.size() + 6 * views.size());
  out.parameter_sigma = fixed.size() == params.size()
                            ? std::vector<double>(params.size(), 0.0)
                            : ParameterSigma(problem.get(), &params, fixed, &views,
                                             dof > 0 ? sum_sq / dof : kInfinity);
  out.parameters = std::move(params);
  return out;
}

// The upper-tail quantile of the chi-square distribution with `dof` degrees of freedom: exact for
// 1 (the square of the normal quantile, by bisection on erfc) and 2 (−2 ln p), Wilson–Hilferty's
// cube-root approximation above.
double ChiSquareQuantile(double p, int dof) {
  if (dof == 2) return -2.0 * std::log(p);
  // z with P(Z > z) = p' for the standard normal.
  const auto normal_upper = [](double tail) {
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(mid / std::sqrt(2.0)) > tail ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  if (dof == 1) {
    const double z = normal_upper(0.5 * p);
    return z * z;
  }
  const double k = dof, z = normal_upper(p);
  const double c = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

double SumSquares(const CentralCalibration& c) {
  double total = 0.0;
  for (const CalibratedView& v : c.views) total += v.rms_px * v.rms_px * v.corners;
  return total;
}

size_t Corners(const CentralCalibration& c) {
  size_t n = 0;
  for (const CalibratedView& v : c.views) n += static_cast<size_t>(v.corners);
  return n;
}

}  // namespace

CentralCalibration CalibrateCentralModel(const CentralModel& model,
                                         const std::vector<UnifiedView>& input,
                                         const cv::Size& image_size,
                                         const CentralCalibrationOptions& options) {
  options.Validate();
  CentralCalibration current = CalibrateOnce(model, input, image_size, options);
  if (options.term_significance <= 0.0) return current;
  const auto names = model.ParameterNames();
  const auto index = [&](std::string_view name) {
    return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  CentralCalibrationOptions held = options;
  for (const CentralModel::TermGroup& group : model.OptionalTerms()) {
    // A group the caller fixed stays as the caller set it.
    bool free = true;
    for (std::string_view p : group.parameters) {
      free &= std::find(options.fixed_parameters.begin(), options.fixed_parameters.end(), p) ==
              options.fixed_parameters.end();
    }
    if (!free) continue;
    CentralCalibrationOptions trial = held;
    std::vector<double> start = current.parameters;
    for (std::string_view p : group.parameters) {
      start[index(p)] = 0.0;
      trial.fixed_parameters.emplace_back(p);
    }
    trial.initial_parameters = start;
    CentralCalibration reduced;
    try {
      reduced = CalibrateOnce(model, input, image_size, trial);
    } catch (const core::DataError&) {
      continue;  // too few views left without the terms: keep them
    }
    // Comparable only on the same views.
    if (reduced.views.size() != current.views.size()) continue;
    const size_t corners = Corners(current);
    size_t unknowns = 6 * current.views.size();
    for (double s : current.parameter_sigma) unknowns += s > 0.0 ? 1 : 0;
    if (2 * corners <= unknowns) continue;
    const double variance = SumSquares(current) / static_cast<double>(2 * corners - unknowns);
    if (!(variance > 0.0)) continue;
    const double statistic = (SumSquares(reduced) - SumSquares(current)) / variance;
    const int dof = static_cast<int>(group.parameters.size());
    const double threshold = ChiSquareQuantile(options.term_significance, dof);
    if (statistic > threshold) continue;  // the corners need these terms
    HeldTerms h{.group = std::string(group.name), .statistic = statistic, .threshold = threshold};
    for (std::string_view p : group.parameters) h.parameters.emplace_back(p);
    std::vector<HeldTerms> so_far = std::move(current.held_terms);
    so_far.push_back(std::move(h));
    const double radius = current.initial_horizon_radius_px;
    const int iterations = current.iterations;
    current = std::move(reduced);
    current.held_terms = std::move(so_far);
    current.initial_horizon_radius_px = radius;
    current.iterations += iterations;
    held = trial;
  }
  return current;
}

}  // namespace omnilrf::calibration
