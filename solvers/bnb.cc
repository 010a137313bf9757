#include "solvers/bnb.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <vector>

#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

// The lattice field's squared values F² (τ² off the grid) and their minima over blocks of
// 2^d × 2^d nodes, d = 1 … levels — Cartographer's precomputation grids (Hess et al. 2016,
// §V-C), a minimum where theirs is a maximum: level d at node (a, b) holds the minimum of F² over
// [a, a + 2^d) × [b, b + 2^d), computed from level d − 1 as the minimum of four shifted copies.
// Every level shares the layout of DistanceField::PaddedSquaredValues(pad), pad = half + 2^levels,
// so a block of any lattice pose is inside it and a lookup is one load.
class MinPyramid {
 public:
  // Padded nodes [col_lo, col_hi] × [row_lo, row_hi]: where the lattice's blocks start; the levels
  // are computed there only (level d also over the 2^levels − 2^d nodes beyond, which the level
  // above reads).
  struct Region {
    int col_lo, col_hi, row_lo, row_hi;
  };
  static int Pad(int half_cells, int levels) { return half_cells + (1 << levels); }

  MinPyramid(const DistanceField& field, int half_cells, int levels, const Region& region)
      : pad_(Pad(half_cells, levels)), stride_(field.width() + 2 * pad_) {
    levels_.push_back(field.PaddedSquaredValues(pad_).data());
    const size_t size = field.PaddedSquaredValues(pad_).size();
    const int rows = field.height() + 2 * pad_;
    owned_.reserve(static_cast<size_t>(levels));
    for (int d = 1; d <= levels; ++d) {
      const float* below = levels_.back();
      float* level = owned_.emplace_back(std::make_unique_for_overwrite<float[]>(size)).get();
      const int s = 1 << (d - 1);
      const int beyond = (1 << levels) - (1 << d);
      const int b_end = std::min(rows, region.row_hi + beyond + 1);
      const int a_lo = std::max(0, region.col_lo),
                a_end = std::min(stride_, region.col_hi + beyond + 1);
      for (int b = std::max(0, region.row_lo); b < b_end; ++b) {
        const float* r0 = below + static_cast<size_t>(b) * stride_;
        // Rows beyond the last are never read by a lattice block: the row itself stands in.
        const float* r1 = b + s < rows ? r0 + static_cast<size_t>(s) * stride_ : r0;
        float* out = level + static_cast<size_t>(b) * stride_;
        const int inner = std::min(a_end, stride_ - s);
        for (int a = a_lo; a < inner; ++a) {
          out[a] = std::min(std::min(r0[a], r0[a + s]), std::min(r1[a], r1[a + s]));
        }
        for (int a = std::max(a_lo, inner); a < a_end; ++a) out[a] = std::min(r0[a], r1[a]);
      }
      levels_.push_back(level);
    }
  }
  int pad() const { return pad_; }
  int stride() const { return stride_; }
  // Level d (0: F² itself), PaddedSquaredValues(pad())'s layout.
  const float* Level(int d) const { return levels_[static_cast<size_t>(d)]; }

 private:
  int pad_;
  int stride_;
  std::vector<const float*> levels_;
  std::vector<std::unique_ptr<float[]>> owned_;
};

// A block of translations of one heading: lattice columns [i0, i0 + 2^d), rows [j0, j0 + 2^d),
// clipped to the lattice.
struct Block {
  double bound;
  size_t first;  // the lowest lattice index in the block (ties go to it, as in a scan)
  int k, d, i0, j0;
};
struct Later {
  bool operator()(const Block& a, const Block& b) const {
    return a.bound > b.bound || (a.bound == b.bound && a.first > b.first);
  }
};

}  // namespace

void BnbOptions::Validate() const {
  core::CheckRules(*this, "bnb");
  lattice.Validate("bnb");
  refine.Validate();
}

LatticeSearch BranchAndBoundLattice(const Objective& objective, const Lattice& lattice, int depth) {
  const int h = lattice.half_cells, side = lattice.side();
  const double inv_n = 1.0 / static_cast<double>(objective.source_size());
  // Per heading: each point's node at lattice translation (0, 0) in the pyramid's padded layout
  // (its block's first node), and the τ² of the points off the field.
  const int headings = lattice.headings();
  const int corner = MinPyramid::Pad(h, depth) - h;
  std::vector<std::vector<std::int32_t>> columns(static_cast<size_t>(headings)),
      rows(static_cast<size_t>(headings));
  std::vector<float> outside(static_cast<size_t>(headings));
  MinPyramid::Region region{std::numeric_limits<int>::max(), -1, std::numeric_limits<int>::max(),
                            -1};
  for (int k = 0; k < headings; ++k) {
    objective.LatticeNodes(lattice.HeadingCentre(k), &columns[k], &rows[k], &outside[k]);
    for (size_t p = 0; p < columns[k].size(); ++p) {
      region.col_lo = std::min(region.col_lo, columns[k][p] += corner);
      region.col_hi = std::max(region.col_hi, columns[k][p] + side - 1);
      region.row_lo = std::min(region.row_lo, rows[k][p] += corner);
      region.row_hi = std::max(region.row_hi, rows[k][p] + side - 1);
    }
  }
  const MinPyramid pyramid(objective.field(), h, depth, region);
  std::vector<std::vector<std::int32_t>> offsets(static_cast<size_t>(headings));
  for (int k = 0; k < headings; ++k) {
    std::vector<std::int32_t>& o = offsets[k];
    o.resize(columns[k].size());
    for (size_t p = 0; p < o.size(); ++p) o[p] = rows[k][p] * pyramid.stride() + columns[k][p];
  }
  LatticeSearch best;
  best.index = std::numeric_limits<size_t>::max();
  best.cost = std::numeric_limits<double>::infinity();
  auto can_improve = [&](double bound, size_t first) {
    return bound < best.cost || (bound == best.cost && first < best.index);
  };
  // The lattice cost with level d's values: a bound of the block (d > 0), the pose's cost (d = 0),
  // summed as Objective::EvaluateLattice sums (points in order, single precision).
  auto sum_of = [&](int k, int d, int i0, int j0) {
    const std::vector<std::int32_t>& o = offsets[k];
    const float* level = pyramid.Level(d) + j0 * pyramid.stride() + i0;
    float sum = 0.0f;
    for (const std::int32_t offset : o) sum += level[offset];
    return static_cast<double>(sum + outside[k]) * inv_n;
  };
  auto bound_of = [&](int k, int d, int i0, int j0) {
    ++best.bounds;
    return sum_of(k, d, i0, j0);
  };
  std::priority_queue<Block, std::vector<Block>, Later> open;
  const int root = 1 << depth;
  for (int k = 0; k < headings; ++k) {
    for (int j0 = 0; j0 < side; j0 += root) {
      for (int i0 = 0; i0 < side; i0 += root) {
        open.push({bound_of(k, depth, i0, j0), lattice.Index(k, j0, i0), k, depth, i0, j0});
      }
    }
  }
  // sum_of for the (up to) four children of a block at once: four independent sums, each in point
  // order, so the same values as one at a time at a quarter of the additions' latency.
  auto sums_of = [&](int k, int d, const int* i0, const int* j0, int count, double* out) {
    const float* level = pyramid.Level(d);
    std::int32_t shift[4];
    for (int m = 0; m < 4; ++m) {
      const int c = m < count ? m : 0;
      shift[m] = j0[c] * pyramid.stride() + i0[c];
    }
    float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (const std::int32_t offset : offsets[k]) {
      const float* at = level + offset;
      for (int m = 0; m < 4; ++m) sum[m] += at[shift[m]];
    }
    for (int m = 0; m < count; ++m) out[m] = static_cast<double>(sum[m] + outside[k]) * inv_n;
  };
  while (!open.empty()) {
    const Block block = open.top();
    open.pop();
    // Every block left bounds at least this one's bound: none can improve.
    if (!can_improve(block.bound, block.first)) break;
    const int half = 1 << (block.d - 1);
    int i0[4], j0[4], count = 0;
    for (int dj = 0; dj < 2; ++dj) {
      for (int di = 0; di < 2; ++di) {
        i0[count] = block.i0 + di * half;
        j0[count] = block.j0 + dj * half;
        if (i0[count] < side && j0[count] < side) ++count;
      }
    }
    double value[4];
    sums_of(block.k, block.d - 1, i0, j0, count, value);
    for (int m = 0; m < count; ++m) {
      const size_t index = lattice.Index(block.k, j0[m], i0[m]);
      if (block.d == 1) {  // the children are poses: their costs
        ++best.poses;
        if (value[m] < best.cost || (value[m] == best.cost && index < best.index)) {
          best.cost = value[m];
          best.index = index;
        }
      } else {
        ++best.bounds;
        if (can_improve(value[m], index)) {
          open.push({value[m], index, block.k, block.d - 1, i0[m], j0[m]});
        }
      }
    }
  }
  objective.CountEvaluation(best.bounds + best.poses);
  return best;
}

BnbScanMatcher::BnbScanMatcher(const BnbOptions& options) : options_(options) {
  options_.Validate();
}

SolverBudget BnbScanMatcher::budget() const {
  return {.max_iterations =
              options_.refine_on_field ? options_.refine.max_iterations_per_stage : 0};
}

SearchOutcome BnbScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const Objective lattice_objective = MakeLatticeObjective(problem, options_.lattice.field);
  const Lattice lattice = MakeLattice(lattice_objective, problem.window(),
                                      options_.lattice.angular_step_degrees, start);
  const LatticeSearch found = BranchAndBoundLattice(lattice_objective, lattice, options_.depth);
  SearchOutcome outcome;
  outcome.pose = lattice.PoseAt(found.index);
  if (options_.refine_on_field) {
    outcome = RefineOnField(problem, outcome.pose, options_.refine, problem.source());
  }
  outcome.message = "lattice of " + std::to_string(lattice.size()) +
                    " poses: " + std::to_string(found.bounds) + " blocks bounded, " +
                    std::to_string(found.poses) + " poses scored";
  return outcome;
}

SolverEntry BnbSolver() {
  SolverEntry entry = SolverEntryFor<BnbScanMatcher, BnbOptions>(
      "bnb", "branch and bound on the correlative lattice + field refinement (global)",
      [](SolverRole role) {
        return role == SolverRole::kFirstStage ? BnbOptions::Global() : BnbOptions::Default();
      });
  entry.listed_hybrids = {"bnb+field-lm"};
  return entry;
}

}  // namespace omnilrf::solvers
