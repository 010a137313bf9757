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

// out[a] = min(r0[a], r0[a + s], r1[a], r1[a + s]) for a in [lo, end): a pyramid level's row.
// Minima are exact, so the AVX2 clone (where the CPU has it) writes the same values.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target_clones("avx2", "default")))
#endif
void MinOfFour(const float* r0, const float* r1, int s, int lo, int end, float* out) {
  for (int a = lo; a < end; ++a) {
    out[a] = std::min(std::min(r0[a], r0[a + s]), std::min(r1[a], r1[a + s]));
  }
}

// Nodes (columns[p] + corner, rows[p] + corner) as offsets r · stride + c into out[p], and their
// lowest and highest column and row into bounds (min c, max c, min r, max r), widened. Plain loops
// the compiler vectorises (AVX2 where the CPU has it).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target_clones("avx2", "default")))
#endif
void AppendNodes(const std::int32_t* columns, const std::int32_t* rows, int n, std::int32_t corner,
                 std::int32_t stride, std::int32_t* out, std::int32_t bounds[4]) {
  for (int p = 0; p < n; ++p) out[p] = (rows[p] + corner) * stride + columns[p] + corner;
  std::int32_t c_lo = bounds[0] - corner, c_hi = bounds[1] - corner;
  std::int32_t r_lo = bounds[2] - corner, r_hi = bounds[3] - corner;
  for (int p = 0; p < n; ++p) {
    c_lo = std::min(c_lo, columns[p]);
    c_hi = std::max(c_hi, columns[p]);
    r_lo = std::min(r_lo, rows[p]);
    r_hi = std::max(r_hi, rows[p]);
  }
  if (n > 0) {
    bounds[0] = c_lo + corner;
    bounds[1] = c_hi + corner;
    bounds[2] = r_lo + corner;
    bounds[3] = r_hi + corner;
  }
}

// out[k] = F(i_lo + k, j)² for field columns [i_lo, i_hi) of field row j, read from the tiles.
void SquaredNodes(const DistanceField& field, int j, int i_lo, int i_hi, float* out) {
  constexpr int kShift = DistanceField::kTileShift, kMask = DistanceField::kTileMask;
  const std::int32_t* tiles =
      field.directory().data() + static_cast<size_t>(j >> kShift) * field.tiles_x();
  const float* within = field.tiles().data() + ((j & kMask) << kShift);
  for (int i = i_lo; i < i_hi;) {
    const int tile = i >> kShift, end = std::min(i_hi, (tile + 1) << kShift);
    const float* node =
        within + static_cast<size_t>(tiles[tile]) * DistanceField::kTileNodes + (i & kMask);
    for (; i < end; ++i, ++node) *out++ = *node * *node;
  }
}

// The lattice field's squared values F² (τ² off the grid) and their minima over blocks of
// 2^d × 2^d nodes, d = 1 … levels — Cartographer's precomputation grids (Hess et al. 2016,
// §V-C), a minimum where theirs is a maximum: level d at node (a, b) holds the minimum of F² over
// [a, a + 2^d) × [b, b + 2^d), computed from level d − 1 as the minimum of four shifted copies.
// Every level shares the layout of DistanceField::PaddedSquaredValues(pad), pad = half + 2^levels
// (the same values), cut to the rows the lattice's blocks read, so a block of any lattice pose is
// inside it and a lookup is one load; and every level, level 0 too, is computed only over the
// region the blocks read, so preparing it follows the source's points, not the field's extent.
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
    // The stored rows: [first_row_, first_row_ + rows) of the padded layout.
    const int padded_rows = field.height() + 2 * pad_;
    first_row_ = std::clamp(region.row_lo, 0, padded_rows);
    const int rows = std::max(0, std::min(padded_rows, region.row_hi + (1 << levels)) - first_row_);
    const int a_lo = std::clamp(region.col_lo, 0, stride_);
    const size_t size = static_cast<size_t>(rows) * stride_;
    owned_.reserve(static_cast<size_t>(levels) + 1);
    float* level0 = owned_.emplace_back(std::make_unique_for_overwrite<float[]>(size)).get();
    {  // level 0 over the region and the 2^levels nodes beyond, which level 1 reads
      const float tau2 = static_cast<float>(field.truncation_meters() * field.truncation_meters());
      const int a_end = std::min(stride_, region.col_hi + (1 << levels));
      const int i_lo = std::clamp(a_lo - pad_, 0, field.width()),
                i_hi = std::clamp(a_end - pad_, 0, field.width());
      for (int b = 0; b < rows; ++b) {
        float* out = level0 + static_cast<size_t>(b) * stride_;
        const int j = first_row_ + b - pad_;
        if (j < 0 || j >= field.height() || i_lo >= i_hi) {
          std::fill(out + a_lo, out + std::max(a_lo, a_end), tau2);
          continue;
        }
        std::fill(out + a_lo, out + i_lo + pad_, tau2);
        SquaredNodes(field, j, i_lo, i_hi, out + i_lo + pad_);
        std::fill(out + i_hi + pad_, out + std::max(i_hi + pad_, a_end), tau2);
      }
    }
    levels_.push_back(level0);
    for (int d = 1; d <= levels; ++d) {
      const float* below = levels_.back();
      float* level = owned_.emplace_back(std::make_unique_for_overwrite<float[]>(size)).get();
      const int s = 1 << (d - 1);
      const int beyond = (1 << levels) - (1 << d);
      const int b_end = std::min(rows, region.row_hi + beyond + 1 - first_row_);
      const int a_end = std::min(stride_, region.col_hi + beyond + 1);
      const int inner = std::min(a_end, stride_ - s);
      for (int b = 0; b < b_end; ++b) {
        const float* r0 = below + static_cast<size_t>(b) * stride_;
        // Rows beyond the last are never read by a lattice block: the row itself stands in.
        const float* r1 = b + s < rows ? r0 + static_cast<size_t>(s) * stride_ : r0;
        float* out = level + static_cast<size_t>(b) * stride_;
        MinOfFour(r0, r1, s, a_lo, inner, out);
        for (int a = std::max(a_lo, inner); a < a_end; ++a) out[a] = std::min(r0[a], r1[a]);
      }
      levels_.push_back(level);
    }
  }
  int pad() const { return pad_; }
  int stride() const { return stride_; }
  // The first stored row: the node at padded column c, row r is at
  // (r − first_row()) · stride() + c.
  int first_row() const { return first_row_; }
  // Level d (0: F² itself), PaddedSquaredValues(pad())'s layout from row first_row() on.
  const float* Level(int d) const { return levels_[static_cast<size_t>(d)]; }

 private:
  int pad_;
  int stride_;
  int first_row_ = 0;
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

// Every heading's points as node offsets into the pyramid's padded layout at lattice translation
// (0, 0) (a block's first node), one flat array, and the τ² of each heading's points off the field.
struct HeadingNodes {
  std::vector<std::int32_t> offsets;
  std::vector<size_t> first;  // heading k's offsets are [first[k], first[k + 1])
  std::vector<float> outside;
};

// The search itself (BranchAndBoundLattice, once the pyramid and the nodes are ready).
class BlockSearch {
 public:
  BlockSearch(const Lattice& lattice, const MinPyramid& pyramid, const HeadingNodes& nodes,
              size_t points)
      : lattice_(lattice),
        pyramid_(pyramid),
        nodes_(nodes),
        inv_n_(1.0 / static_cast<double>(points)) {
    best_.index = std::numeric_limits<size_t>::max();
    best_.cost = std::numeric_limits<double>::infinity();
  }

  LatticeSearch Run(int depth) {
    const int side = lattice_.side(), root = 1 << depth;
    for (int k = 0; k < lattice_.headings(); ++k) {
      int i0[4], j0[4], count = 0;
      for (int j = 0; j < side; j += root) {
        for (int i = 0; i < side; i += root) {
          i0[count] = i;
          j0[count] = j;
          if (++count == 4) Bound(k, depth, i0, j0, &count);
        }
      }
      if (count > 0) Bound(k, depth, i0, j0, &count);
    }
    while (!open_.empty()) {
      const Block block = open_.top();
      open_.pop();
      // Every block left bounds at least this one's bound: none can improve.
      if (!CanImprove(block.bound, block.first)) break;
      const int half = 1 << (block.d - 1);
      int i0[4], j0[4], count = 0;
      for (int dj = 0; dj < 2; ++dj) {
        for (int di = 0; di < 2; ++di) {
          i0[count] = block.i0 + di * half;
          j0[count] = block.j0 + dj * half;
          if (i0[count] < side && j0[count] < side) ++count;
        }
      }
      if (block.d == 1) {  // the children are poses: their costs
        double value[4];
        Sums(block.k, 0, i0, j0, count, value);
        for (int m = 0; m < count; ++m) {
          ++best_.poses;
          const size_t index = lattice_.Index(block.k, j0[m], i0[m]);
          if (value[m] < best_.cost || (value[m] == best_.cost && index < best_.index)) {
            best_.cost = value[m];
            best_.index = index;
          }
        }
      } else {
        Bound(block.k, block.d - 1, i0, j0, &count);
      }
    }
    return best_;
  }

 private:
  bool CanImprove(double bound, size_t first) const {
    return bound < best_.cost || (bound == best_.cost && first < best_.index);
  }
  // The lattice cost with level d's values at up to four blocks (i0[m], j0[m]) of heading k: a
  // bound of each block (d > 0), a pose's cost (d = 0). Four independent sums, each in point order
  // as Objective::EvaluateLattice sums (single precision), so the same values as one at a time at
  // a quarter of the additions' latency.
  void Sums(int k, int d, const int* i0, const int* j0, int count, double* out) const {
    const float* level = pyramid_.Level(d);
    std::int32_t shift[4];
    for (int m = 0; m < 4; ++m) {
      const int c = m < count ? m : 0;
      shift[m] = j0[c] * pyramid_.stride() + i0[c];
    }
    float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    const std::int32_t* offset = nodes_.offsets.data();
    for (size_t p = nodes_.first[k]; p < nodes_.first[k + 1]; ++p) {
      const float* at = level + offset[p];
      for (int m = 0; m < 4; ++m) sum[m] += at[shift[m]];
    }
    const float outside = nodes_.outside[k];
    for (int m = 0; m < count; ++m) out[m] = static_cast<double>(sum[m] + outside) * inv_n_;
  }
  // Bounds the `*count` blocks of level d and queues those that can still improve.
  void Bound(int k, int d, const int* i0, const int* j0, int* count) {
    double value[4];
    Sums(k, d, i0, j0, *count, value);
    for (int m = 0; m < *count; ++m) {
      ++best_.bounds;
      const size_t index = lattice_.Index(k, j0[m], i0[m]);
      if (CanImprove(value[m], index)) open_.push({value[m], index, k, d, i0[m], j0[m]});
    }
    *count = 0;
  }

  const Lattice& lattice_;
  const MinPyramid& pyramid_;
  const HeadingNodes& nodes_;
  double inv_n_;
  LatticeSearch best_;
  std::priority_queue<Block, std::vector<Block>, Later> open_;
};

}  // namespace

void BnbOptions::Validate() const {
  core::CheckRules(*this, "bnb");
  lattice.Validate("bnb");
  refine.Validate();
}

LatticeSearch BranchAndBoundLattice(const Objective& objective, const Lattice& lattice, int depth) {
  const int h = lattice.half_cells, side = lattice.side(), headings = lattice.headings();
  const int corner = MinPyramid::Pad(h, depth) - h;
  // The nodes in the pyramid's padded layout (its stride: the field's width and a pad each side),
  // and the region the lattice's blocks start in.
  const int stride = objective.field().width() + 2 * MinPyramid::Pad(h, depth);
  HeadingNodes nodes;
  nodes.first.assign(1, 0);
  nodes.outside.resize(static_cast<size_t>(headings));
  nodes.offsets.reserve(static_cast<size_t>(headings) * objective.source_size());
  std::vector<std::int32_t> columns, rows;
  // Lowest and highest column and row.
  std::int32_t bounds[4] = {std::numeric_limits<std::int32_t>::max(), -1,
                            std::numeric_limits<std::int32_t>::max(), -1};
  for (int k = 0; k < headings; ++k) {
    objective.LatticeNodes(lattice.HeadingCentre(k), &columns, &rows, &nodes.outside[k]);
    const size_t at = nodes.offsets.size();
    nodes.offsets.resize(at + columns.size());
    AppendNodes(columns.data(), rows.data(), static_cast<int>(columns.size()), corner, stride,
                nodes.offsets.data() + at, bounds);
    nodes.first.push_back(nodes.offsets.size());
  }
  const MinPyramid pyramid(objective.field(), h, depth,
                           {bounds[0], bounds[1] + side - 1, bounds[2], bounds[3] + side - 1});
  const std::int32_t first = pyramid.first_row() * stride;
  for (std::int32_t& offset : nodes.offsets) offset -= first;
  const LatticeSearch best =
      BlockSearch(lattice, pyramid, nodes, objective.source_size()).Run(depth);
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
