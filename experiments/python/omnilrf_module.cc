// The `omnilrf` Python module (pybind11): the solvers, a match on N × 2 numpy arrays, the
// incremental localiser on a log, and the trajectory metrics — as thin as the CLI, calling the
// same functions, so a script's numbers equal `omnilrf`'s for the same inputs and seeds.
// Mistakes raise omnilrf.Error (a RuntimeError; DataError, InvalidOptions and InvalidInput are
// its subclasses) with the CLI's one-line text.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "calibration/rig.h"
#include "calibration/rim_detector.h"
#include "experiments/io/relations.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/basin.h"
#include "experiments/metrics/basin_json.h"
#include "experiments/metrics/errors_json.h"
#include "experiments/metrics/relations.h"
#include "experiments/metrics/trajectory_errors.h"
#include "experiments/pipelines/localize_log.h"
#include "models/camera/image_io.h"
#include "models/core/error.h"
#include "solvers/registry.h"
#include "solvers/scan_matcher.h"

namespace py = pybind11;

namespace {

using namespace omnilrf;
namespace io = experiments::io;
namespace metrics = experiments::metrics;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<Eigen::Vector2d> Points(const Array& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 2) {
    throw core::InvalidInput(std::string(what) + ": expected an N x 2 array of x, y (m), got " +
                             std::to_string(a.ndim()) + " dimensions" +
                             (a.ndim() == 2 ? " of width " + std::to_string(a.shape(1)) : ""));
  }
  std::vector<Eigen::Vector2d> points(static_cast<size_t>(a.shape(0)));
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) points[static_cast<size_t>(i)] = {r(i, 0), r(i, 1)};
  return points;
}

core::Pose2 PoseOf(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) {
    throw core::InvalidInput(std::string(what) + ": expected (x_m, y_m, theta_rad), got " +
                             std::to_string(v.size()) + " values");
  }
  return core::Pose2(v[0], v[1], v[2]);
}

// A trajectory: a path (read by its extension) or an N × 4 array of t, x, y, theta.
std::vector<io::TrajectoryPose> TrajectoryOf(const py::object& o, const char* what) {
  if (py::isinstance<py::str>(o)) return io::ReadTrajectory(o.cast<std::string>());
  const Array a = o.cast<Array>();
  if (a.ndim() != 2 || a.shape(1) != 4) {
    throw core::InvalidInput(std::string(what) +
                             ": expected a trajectory file or an N x 4 array of t, x, y, theta");
  }
  std::vector<io::TrajectoryPose> t(static_cast<size_t>(a.shape(0)));
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    t[static_cast<size_t>(i)] = {r(i, 0), core::Pose2(r(i, 1), r(i, 2), r(i, 3))};
  }
  return t;
}

Array ArrayOf(const std::vector<io::TrajectoryPose>& t) {
  Array a({static_cast<py::ssize_t>(t.size()), py::ssize_t{4}});
  auto w = a.mutable_unchecked<2>();
  for (size_t i = 0; i < t.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    w(k, 0) = t[i].time_seconds;
    w(k, 1) = t[i].pose.x();
    w(k, 2) = t[i].pose.y();
    w(k, 3) = t[i].pose.theta();
  }
  return a;
}

py::dict ResultDict(const solvers::MatchResult& r) {
  py::dict d;
  d["pose"] = py::make_tuple(r.pose.x(), r.pose.y(), r.pose.theta());
  d["cost"] = r.cost;
  d["initial_cost"] = r.initial_cost;
  d["iterations"] = r.iterations;
  d["evaluations"] = r.evaluations;
  d["converged"] = r.converged;
  d["termination"] = std::string(solvers::ToString(r.termination));
  d["message"] = r.message;
  d["wall_time_seconds"] = r.wall_time_seconds;
  return d;
}

// A JSON value of omnilrf's (the --json of the CLI) as the Python value json.loads gives.
py::object FromJson(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(json.dump());
}

metrics::TrajectoryAlignment Alignment(const std::string& name) {
  const auto a = metrics::TrajectoryAlignmentFromString(name);
  if (!a) throw core::InvalidOptions("align = '" + name + "'; must be none or se2");
  return *a;
}

std::vector<metrics::PosePair> Associate(const py::object& reference, const py::object& estimate,
                                         double max_time_difference_seconds) {
  metrics::PoseAssociationOptions options{.max_time_difference_seconds =
                                              max_time_difference_seconds};
  options.Validate();
  return metrics::AssociatePoses(TrajectoryOf(reference, "reference"),
                                 TrajectoryOf(estimate, "estimate"), options);
}

class Matcher {
 public:
  Matcher(const std::string& name, const std::string& options)
      : matcher_(solvers::CreateScanMatcher(name, options)) {}
  py::dict Match(const Array& reference, const Array& source,
                 const std::vector<double>& initial_guess) {
    const auto ref = Points(reference, "reference");
    const auto src = Points(source, "source");
    const core::Pose2 guess = PoseOf(initial_guess, "initial_guess");
    py::gil_scoped_release release;
    const solvers::MatchResult r = matcher_->Match(ref, src, guess);
    py::gil_scoped_acquire acquire;
    return ResultDict(r);
  }
  std::string name() const { return matcher_->name(); }
  void set_seed(std::uint64_t seed) { matcher_->set_seed(seed); }

 private:
  std::unique_ptr<solvers::ScanMatcher> matcher_;
};

}  // namespace

PYBIND11_MODULE(omnilrf, m) {
  m.doc() =
      "omnilrf: 2D laser scan matching, localisation and trajectory metrics (the library behind "
      "the `omnilrf` command line).";
  static py::exception<core::Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<core::DataError> data_error(m, "DataError", error.ptr());
  static py::exception<core::InvalidOptions> invalid_options(m, "InvalidOptions", error.ptr());
  static py::exception<core::InvalidInput> invalid_input(m, "InvalidInput", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::DataError& e) {
      data_error(e.what());
    } catch (const core::InvalidOptions& e) {
      invalid_options(e.what());
    } catch (const core::InvalidInput& e) {
      invalid_input(e.what());
    } catch (const core::Error& e) {
      error(e.what());
    }
  });

  m.def("solvers", &solvers::RegisteredSolverNames,
        "The registered solver names (as `omnilrf solvers`).");
  m.def(
      "solver_options",
      [](const std::string& name) {
        py::list out;
        for (const core::OptionDoc& o : solvers::DescribeSolver(name).options) {
          py::dict d;
          d["key"] = o.key;
          d["default"] = o.default_value;
          d["unit"] = o.unit;
          d["rule"] = o.rule;
          d["description"] = o.description;
          out.append(d);
        }
        return out;
      },
      py::arg("name"), "The options of a solver: key, default, unit, rule, description.");

  py::class_<Matcher>(m, "Matcher")
      .def("match", &Matcher::Match, py::arg("reference"), py::arg("source"),
           py::arg("initial_guess") = std::vector<double>{0.0, 0.0, 0.0},
           "Matches source (N x 2, m) against reference from initial_guess (x, y, theta); "
           "returns pose, cost, initial_cost, iterations, evaluations, converged, termination, "
           "message, wall_time_seconds.")
      .def("set_seed", &Matcher::set_seed, py::arg("seed"))
      .def_property_readonly("name", &Matcher::name);
  m.def(
      "create_matcher",
      [](const std::string& name, const std::string& options) {
        return std::make_unique<Matcher>(name, options);
      },
      py::arg("name"), py::arg("options") = "",
      "A solver by registry name with key=value,... options (unknown keys are refused).");
  m.def(
      "match",
      [](const Array& reference, const Array& source, const std::vector<double>& initial_guess,
         const std::string& solver, const std::string& options) {
        return Matcher(solver, options).Match(reference, source, initial_guess);
      },
      py::arg("reference"), py::arg("source"),
      py::arg("initial_guess") = std::vector<double>{0.0, 0.0, 0.0}, py::arg("solver") = "ceres",
      py::arg("options") = "", "create_matcher(solver, options).match(...) in one call.");

  m.def(
      "localize",
      [](const std::string& log, const std::string& solver, const std::string& solver_options,
         const std::string& localizer_options, const std::string& scan_topic) {
        const io::CarmenLog carmen = io::ReadLaserLog(log, {}, scan_topic);
        const auto options = pipelines::ParseLocalizerOptions(localizer_options);
        py::gil_scoped_release release;
        auto run = pipelines::LocalizeLog(carmen, solver, solver_options, options);
        py::gil_scoped_acquire acquire;
        return ArrayOf(run.trajectory);
      },
      py::arg("log"), py::arg("solver") = "ceres", py::arg("solver_options") = "",
      py::arg("localizer_options") = "", py::arg("scan_topic") = "",
      "Incremental scan matching of a CARMEN log or ROS1 bag (as `omnilrf localize`); an N x 4 "
      "array of t, x, y, theta.");

  m.def(
      "basin",
      [](const std::string& log, const std::string& solver, const std::string& options, int stride,
         std::uint64_t seed, int max_pairs) {
        const io::CarmenLog carmen = io::ReadLaserLog(log);
        metrics::BasinProtocol protocol;
        protocol.stride = stride;
        protocol.seed = seed;
        protocol.max_pairs = max_pairs;
        const std::vector<metrics::PosedScan> scans = metrics::PosedScansOf(carmen);
        const auto pairs = metrics::MakeBasinPairs(scans, protocol);  // points into `scans`
        if (pairs.empty()) {
          throw core::DataError(log, 0, "fewer than two laser scans: no pair to match");
        }
        const auto matcher = solvers::CreateScanMatcher(solver, options);
        const std::string spec = options.empty() ? solver : solver + "[" + options + "]";
        nlohmann::json json;
        {
          py::gil_scoped_release release;
          json = metrics::BasinResultToJson(metrics::RunBasin(*matcher, pairs, protocol), spec);
        }
        return FromJson(json);
      },
      py::arg("log"), py::arg("solver"), py::arg("options") = "", py::arg("stride") = 1,
      py::arg("seed") = 1, py::arg("max_pairs") = 0,
      "The convergence basin of one solver on a log: the entry of `omnilrf match basin --json`'s "
      "\"solvers\" list for the same log, stride, seed and pairs.");

  m.def(
      "calibrate_centre",
      [](const std::string& image, const std::string& feature) {
        if (feature != "rim" && feature != "inner-disc") {
          throw core::InvalidOptions("feature = '" + feature + "'; must be rim or inner-disc");
        }
        const calibration::RimDetectorOptions options =
            feature == "rim" ? calibration::RimDetectorOptions{}
                             : calibration::RimDetectorOptions::InnerDisc();
        calibration::RimDetection detection;
        try {
          detection = calibration::DetectRim(camera::LoadColorImage(image), options);
        } catch (const core::InvalidOptions&) {
          throw;
        } catch (const core::DataError&) {
          throw;
        } catch (const core::Error& e) {
          throw core::DataError(image, 0, e.what());
        }
        calibration::RigCentreImage centre = calibration::CentreImageFromFit(image, detection.fit);
        centre.rays_with_rim = detection.rays_with_rim;
        return FromJson(calibration::ToJson(calibration::RigCentre::Combine(feature, {centre})));
      },
      py::arg("image"), py::arg("feature") = "rim",
      "The projection centre of an omnidirectional image from its mirror rim or inner disc (as "
      "`omnilrf calibrate centre --json`).");

  m.def(
      "read_trajectory", [](const std::string& path) { return ArrayOf(io::ReadTrajectory(path)); },
      py::arg("path"), "A trajectory file (.tum, .kitti or omnilrf's) as N x 4 t, x, y, theta.");
  m.def(
      "write_trajectory",
      [](const std::string& path, const py::object& trajectory) {
        io::WriteTrajectory(path, TrajectoryOf(trajectory, "trajectory"));
      },
      py::arg("path"), py::arg("trajectory"), "Writes N x 4 t, x, y, theta by path's extension.");

  m.def(
      "ape",
      [](const py::object& reference, const py::object& estimate, const std::string& align,
         double max_time_difference_seconds) {
        return FromJson(metrics::TrajectoryErrorsToJson(metrics::ComputeApe(
            Associate(reference, estimate, max_time_difference_seconds), Alignment(align))));
      },
      py::arg("reference"), py::arg("estimate"), py::arg("align") = "none",
      py::arg("max_time_difference_seconds") = 0.01,
      "Absolute pose error as `omnilrf evaluate ape` (trajectories as files or N x 4 arrays).");
  m.def(
      "rpe",
      [](const py::object& reference, const py::object& estimate, double delta,
         const std::string& delta_unit, const std::string& align, bool all_pairs,
         double max_time_difference_seconds) {
        metrics::RpeOptions options;
        options.delta = delta;
        const auto unit = metrics::RpeDeltaUnitFromString(delta_unit);
        if (!unit)
          throw core::InvalidOptions("delta_unit = '" + delta_unit + "'; must be m or frames");
        options.delta_unit = *unit;
        options.alignment = Alignment(align);
        options.all_pairs = all_pairs;
        return FromJson(metrics::TrajectoryErrorsToJson(metrics::ComputeRpe(
            Associate(reference, estimate, max_time_difference_seconds), options)));
      },
      py::arg("reference"), py::arg("estimate"), py::arg("delta") = 1.0,
      py::arg("delta_unit") = "frames", py::arg("align") = "none", py::arg("all_pairs") = false,
      py::arg("max_time_difference_seconds") = 0.01,
      "Relative pose error as `omnilrf evaluate rpe`.");
  m.def(
      "evaluate_relations",
      [](const py::object& trajectory, const std::string& relations, const std::string& log,
         std::optional<double> offset_seconds) {
        const io::CarmenLog carmen = io::ReadLaserLog(log);
        const double offset = offset_seconds
                                  ? *offset_seconds
                                  : metrics::KnownLogTimeOffsetSeconds(log).value_or(0.0);
        const metrics::RelationErrors e = pipelines::LogRelationErrors(
            carmen, TrajectoryOf(trajectory, "trajectory"), io::ReadRelations(relations), offset);
        return FromJson(metrics::RelationErrorsToJson(e));
      },
      py::arg("trajectory"), py::arg("relations"), py::arg("log"),
      py::arg("offset_seconds") = py::none(),
      "Relation errors of Kümmerle et al. 2009 (as `omnilrf evaluate relations`); the log "
      "gives the odometry between scan and relation times, offset_seconds its clock offset "
      "(default: the known one for intel/aces/fr079, else 0).");
}
