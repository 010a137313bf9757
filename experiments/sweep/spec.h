// Sweeps: a grid of independent, seeded tasks (logs × solver configurations × seeds on the
// convergence-basin protocol, experiments/metrics/basin.h) that any engine can run in slices —
// GNU parallel on one machine or over ssh, a Slurm job array — and that `omnilrf merge` joins into
// exactly the tables of an unsplit run (README, "Sweeps").
//
// The spec (JSON; the same object is built from `omnilrf sweep` flags):
//
//   {"protocol": "basin",
//    "logs": [{"file": "carmen/intel-corrected.log.gz", "stride": 3}, "other.log"],
//    "solvers": ["pso[swarm_size=10,20,40]", {"name": "icp-line", "options": {"max_iterations":
//    [20, 40]}}], "seeds": "1-5",            (or [1, 2, 3]) "max_pairs": 0}            (optional; 0
//    = every pair)
//
// A relative log file is read from the data folder (--data-dir); it is kept as written in task
// ids and results, so a sweep means the same on every machine. In "NAME[key=v1,v2,...]" a value
// without '=' (or one of "v1|v2") is another value of the key before it; the grid is the
// Cartesian product of the keys in the order written (the first key varies slowest).
//
// Tasks come in a fixed order (log, then solver configuration, then seed). A task's id is
// "<log>-<solver>-<options>-seed<N>-<hash>" (hash: 8 hex digits of FNV-1a over its parameters),
// and its result depends only on those parameters: trials are seeded from the task's seed through
// core::DeriveSeed, never from the task's position in a run.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace omnilrf::experiments::sweep {

struct SweepLog {
  std::string file;  // as written: relative paths are read from the data folder
  int stride = 1;    // pairs (i, i+1) for i = 0, stride, ...
};

// One solver with a grid of option values.
struct SolverGrid {
  std::string name;  // a registry name, e.g. "pso", "nlopt:GN_DIRECT_L", "pso+field-lm"
  std::vector<std::pair<std::string, std::vector<std::string>>> options;  // key → its values

  // "NAME" or "NAME[k=v1,v2|v3,k2=w]". Throws core::InvalidOptions naming `text`.
  static SolverGrid Parse(const std::string& text);
  // The canonical text: "NAME[k=v1|v2,k2=w]" (just "NAME" without options).
  std::string ToString() const;
  // Every configuration as an options string "k=v,k2=w", first key slowest.
  std::vector<std::string> Configurations() const;
};

struct SweepSpec {
  std::string protocol = "basin";
  std::vector<SweepLog> logs;
  std::vector<SolverGrid> solvers;
  std::vector<std::uint64_t> seeds;
  int max_pairs = 0;  // only the first N pairs of each log (0: all)

  // Throws core::DataError(source, 0, ...) naming the key at fault (unknown keys too).
  static SweepSpec FromJson(const nlohmann::json& json, const std::string& source);
  // Reads and parses a spec file.
  static SweepSpec Load(const std::string& path);
  // The canonical JSON (what sweep-spec.json and every task file hold).
  nlohmann::json ToJson() const;
  // 16 hex digits of FNV-1a over the canonical JSON: tells whether two files belong together.
  std::string Hash() const;
};

struct SweepTask {
  size_t index = 0;  // position in the spec's task order
  std::string id;
  std::string log;
  int stride = 1;
  int max_pairs = 0;
  std::string solver;   // registry name
  std::string options;  // "k=v,..." (may be empty)
  std::uint64_t seed = 1;

  // {"protocol", "log", "stride", "max_pairs", "solver", "options", "seed"}: all that the task's
  // result depends on (the id's hash is taken over this object's text).
  nlohmann::json Params() const;
  // "pso[swarm_size=10]" or "pso".
  std::string SolverSpec() const;
  // One human line: "log=... stride=3 max_pairs=0 solver=pso[swarm_size=10] seed=1".
  std::string Describe() const;
};

// Every task of the spec in the fixed order. Throws core::InvalidOptions if two tasks coincide.
std::vector<SweepTask> ExpandTasks(const SweepSpec& spec);

// "1-5", "1,3,7" or "1-3,10". Throws core::InvalidOptions naming `what` on bad text, an empty
// list, a reversed range or a repeated seed.
std::vector<std::uint64_t> ParseSeeds(const std::string& text, const std::string& what = "seeds");

struct Shard {
  int index = 1;  // K, 1-based
  int count = 1;  // N
};
// "K/N" with 1 <= K <= N. Throws core::InvalidOptions quoting the text.
Shard ParseShard(const std::string& text);
// The tasks of slice K of N: task i (0-based, spec order) belongs to slice (i mod N) + 1, so the
// assignment depends only on the spec, and consecutive tasks (e.g. seeds) spread over slices.
std::vector<SweepTask> SelectShard(const std::vector<SweepTask>& tasks, const Shard& shard);

// FNV-1a, 64 bits.
std::uint64_t Fnv1a64(const std::string& text);

}  // namespace omnilrf::experiments::sweep
