#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/core/version.hpp>
#include <set>
#include <thread>

#include "experiments/io/atomic_file.h"
#include "experiments/tables/experiment.h"
#include "models/core/error.h"
#include "models/core/timer.h"
#include "omnilrf/build_info.h"

namespace omnilrf::experiments::tables {

std::vector<const Experiment*> SelectExperiments(const std::string& ids) {
  const auto& registry = Registry();
  std::vector<const Experiment*> selected;
  if (ids.empty()) {
    for (const auto& e : registry) selected.push_back(&e);
    return selected;
  }
  std::set<std::string> seen;
  size_t start = 0;
  while (start <= ids.size()) {
    size_t comma = ids.find(',', start);
    if (comma == std::string::npos) comma = ids.size();
    std::string id = ids.substr(start, comma - start);
    start = comma + 1;
    if (id.empty() || !seen.insert(id).second) continue;
    auto it = std::find_if(registry.begin(), registry.end(),
                           [&](const Experiment& e) { return e.id == id; });
    if (it == registry.end()) {
      std::string known;
      for (const auto& e : registry) known += (known.empty() ? "" : ", ") + e.id;
      throw core::InvalidInput("unknown experiment id '" + id + "'; known: " + known);
    }
    selected.push_back(&*it);
  }
  return selected;
}

std::string RenderReport(const std::vector<io::ResultTable>& results,
                         const ReproduceOptions& options) {
  std::string md = "# omnilrf — reproduced results\n\n";
  md += "Every number in the left-hand columns was computed by this run of omnilrf " +
        std::string(OMNILRF_VERSION) +
        "; columns headed `thesis:` are the values printed in the thesis, typed in and labelled "
        "as the thesis'. Base seed " +
        std::to_string(options.seed) + (options.quick ? ", quick mode (fewer trials)" : "") +
        ".\n\n";
  md += "| id | title | status |\n| --- | --- | --- |\n";
  for (const auto& r : results) {
    md += "| [" + r.id + "](#" + r.id + ") | " + r.title + " | " + r.status + " |\n";
  }
  md += "\n";
  for (const auto& r : results) {
    md += "<a id=\"" + r.id + "\"></a>\n## " + r.id + " — " + r.title + "\n\n";
    if (r.status != "ok") md += "**Status: " + r.status + "**\n\n";
    if (r.thesis) md += "Thesis values from " + r.thesis_source + ".\n\n";
    md += io::SideBySideMarkdown(r) + "\n";
    for (size_t f = 0; f < r.figures.size(); ++f) {
      const std::string caption =
          f < r.figure_captions.size() ? r.figure_captions[f] : r.figures[f];
      md += "![" + caption + "](" + r.figures[f] + ")\n\n*" + caption + "*\n\n";
    }
    for (const auto& note : r.notes) md += "- " + note + "\n";
    if (!r.notes.empty()) md += "\n";
  }
  return md;
}

namespace {

nlohmann::json Manifest(const std::vector<io::ResultTable>& results,
                        const ReproduceOptions& options) {
  nlohmann::json experiments = nlohmann::json::array();
  for (const auto& r : results) {
    experiments.push_back(
        {{"id", r.id}, {"status", r.status}, {"wall_time_seconds", r.wall_time_seconds}});
  }
  return {
      {"program", "omnilrf"},
      {"version", OMNILRF_VERSION},
      {"compiler", OMNILRF_COMPILER},
      {"build_type", OMNILRF_BUILD_TYPE},
      {"dependencies",
       {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                      "." + std::to_string(EIGEN_MINOR_VERSION)},
        {"opencv", CV_VERSION},
        {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                              std::to_string(NLOHMANN_JSON_VERSION_PATCH)}}},
      {"command_line", options.command_line},
      {"quick", options.quick},
      {"full", options.full},
      {"jobs", options.jobs},
      {"seeds", {options.seed}},
      {"data_dir", options.data_dir},
      {"experiments", experiments},
  };
}

}  // namespace

namespace {

namespace fs = std::filesystem;

std::string StagingPrefix(const fs::path& target) {
  return "." + target.filename().string() + ".staging-";
}

// Removes staging folders of earlier runs that were killed (their process is gone).
void RemoveStaleStaging(const fs::path& target) {
  std::error_code ec;
  const std::string prefix = StagingPrefix(target);
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)) continue;
    fs::remove_all(entry.path(), ec);
  }
}

// Makes `staging` hold what `target` holds now (hard links; copies where links fail), so a run
// with --only keeps the other experiments' results.
void SeedStaging(const fs::path& target, const fs::path& staging) {
  std::error_code ec;
  if (!fs::is_directory(target, ec)) return;
  for (const auto& entry : fs::directory_iterator(target)) {
    if (!entry.is_regular_file()) continue;
    const fs::path destination = staging / entry.path().filename();
    fs::create_hard_link(entry.path(), destination, ec);
    if (ec) fs::copy_file(entry.path(), destination, fs::copy_options::overwrite_existing);
  }
}

// Replaces `target` by `staging` in one step (renameat2 RENAME_EXCHANGE), then removes the old
// contents; readers see either the old folder or the new one, never a mixture.
void Publish(const fs::path& staging, const fs::path& target) {
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    fs::rename(staging, target);
    return;
  }
  if (renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(staging, ec);
    return;
  }
  // File systems without RENAME_EXCHANGE: two renames (a brief moment without `target`).
  const fs::path old = staging.string() + ".old";
  fs::rename(target, old);
  fs::rename(staging, target);
  fs::remove_all(old, ec);
}

// Runs `experiments` on options.jobs threads, the costliest first, writing each one's files into
// `staging`; returns the results in selection order. The first exception (in selection order)
// is rethrown after every thread has stopped; no experiment starts after one has failed.
std::vector<io::ResultTable> RunExperiments(const std::vector<const Experiment*>& experiments,
                                            const ReproduceOptions& options,
                                            const std::string& staging) {
  const size_t n = experiments.size();
  if (n == 0) return {};
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return experiments[a]->cost_seconds > experiments[b]->cost_seconds;
  });
  std::vector<io::ResultTable> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::mutex callbacks;  // on_start / on_progress one at a time
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  const auto work = [&] {
    for (size_t k = next++; k < n && !failed; k = next++) {
      const size_t i = order[k];
      const Experiment& e = *experiments[i];
      try {
        {
          const std::lock_guard<std::mutex> lock(callbacks);
          options.on_start(i, n, e);
        }
        RunContext context{.out_dir = staging,
                           .data_dir = options.data_dir,
                           .quick = options.quick,
                           .full = options.full,
                           .seed = options.seed,
                           .progress = [&, i](double fraction) {
                             const std::lock_guard<std::mutex> lock(callbacks);
                             options.on_progress(i, fraction);
                           }};
        core::Stopwatch watch;
        io::ResultTable result = e.run(context);
        result.id = e.id;
        if (result.title.empty()) result.title = e.title;
        result.wall_time_seconds = watch.ElapsedSeconds();
        io::WriteResultFiles(result, staging);
        results[i] = std::move(result);
        const std::lock_guard<std::mutex> lock(callbacks);
        options.on_progress(i, 1.0);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  const size_t threads = std::clamp<size_t>(static_cast<size_t>(std::max(options.jobs, 1)), 1, n);
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (size_t t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return results;
}

}  // namespace

std::vector<io::ResultTable> Reproduce(const std::vector<const Experiment*>& experiments,
                                       const ReproduceOptions& options) {
  const fs::path target = fs::absolute(fs::path(options.out_dir) / "").parent_path();
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    throw core::InvalidInput(target.string() + ": exists and is not a directory");
  }
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw core::Error("cannot create " + target.parent_path().string() + ": " + ec.message());
  RemoveStaleStaging(target);
  const fs::path staging =
      target.parent_path() / (StagingPrefix(target) + std::to_string(getpid()));
  fs::remove_all(staging, ec);
  fs::create_directory(staging);
  std::vector<io::ResultTable> results;
  try {
    SeedStaging(target, staging);
    results = RunExperiments(experiments, options, staging.string());
    // The report covers every experiment whose results are in the folder, in registry order:
    // those of this run and those an earlier run left there.
    std::vector<io::ResultTable> report;
    for (const auto& e : Registry()) {
      auto it = std::find_if(results.begin(), results.end(),
                             [&](const io::ResultTable& r) { return r.id == e.id; });
      if (it != results.end()) {
        report.push_back(*it);
        continue;
      }
      const fs::path json = staging / (e.id + ".json");
      if (!fs::exists(json, ec)) continue;
      try {
        report.push_back(io::ResultFromJson(nlohmann::json::parse(io::ReadFile(json.string())),
                                            (target / (e.id + ".json")).string()));
      } catch (const std::exception&) {
        // An unreadable leftover from another version is not reported (and gets replaced the
        // next time that experiment runs).
      }
    }
    io::WriteFileAtomically((staging / "REPORT.md").string(), RenderReport(report, options));
    io::WriteFileAtomically((staging / "manifest.json").string(),
                            Manifest(results, options).dump(2) + "\n");
    Publish(staging, target);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  return results;
}

}  // namespace omnilrf::experiments::tables
