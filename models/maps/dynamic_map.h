// Static and dynamic occupancy maps after Wolf & Sukhatme 2004, "Online simultaneous
// localization and mapping in dynamic environments" (ICRA), as used in thesis §3.3.2 (Table 3.2,
// Eq. 3.7) and §5.3.3 (Figs. 5.23/5.24).
//
// Each scan is first turned into per-cell observations by ray tracing (free along a beam,
// occupied at its end point, nothing for no-return beams; one observation per cell and scan,
// occupied winning). Then, with S^{t−1} the static map's state *before* this scan:
//
//   dynamic map, Table 3.2 (p(D^t | Z^t, S^{t−1})):  S^{t−1} free ∧ Z occupied → high,
//                                                     every other combination → low;
//   static map (the complementary model of Wolf & Sukhatme): Z free → miss;
//                Z occupied ∧ S^{t−1} free → no update (the object moved into free space: it is
//                dynamic); Z occupied ∧ S^{t−1} unknown or occupied → hit.
//
// The dynamic map is updated with Eq. 3.7 in log-odds form,
//   l_D^t = l_D^{t−1} + logit p(D^t | Z^t, S^{t−1}) − logit p(D),
// p(D) being the prior of a cell being dynamic.
//
// The model's known failure, reproduced on purpose (thesis Fig. 3.5 and 5.24): an object first
// seen where the static map is still unknown — a pedestrian ahead of a robot entering a new
// corridor — is taken as static. The remedy (§4.3.4) comes from the detector: the `people` mask
// of InsertScan (or the `skip` mask, which drops the beams altogether). Value type; not thread-safe for writes.
#pragma once

#include <span>

#include "models/maps/occupancy_grid.h"

namespace omnilrf::maps {

struct DynamicMapOptions {
  // The static map's grid, hit/miss model and Table 3.1 thresholds.
  OccupancyGridOptions grid;
  // p(D): prior that a cell holds a moving object. 0.5 makes Eq. 3.7's prior factor 1.
  double dynamic_prior = 0.5;
  // Table 3.2 "High": a free cell now occupied is dynamic. 0.9 makes one such observation
  // enough to pass the 0.8 threshold of Table 3.1.
  double dynamic_high_probability = 0.9;
  // Table 3.2 "Low": every other observation. 0.3 fades a walker's trail within two free
  // observations.
  double dynamic_low_probability = 0.3;
  // "S^{t−1} free" of Table 3.2 also asks every cell within this many cells to be not occupied:
  // a wall's end points scatter over the cells along it (range noise, and a wall on a cell
  // border), and the beams grazing it free those cells, so without a margin a static wall
  // flickers as "dynamic" along its whole length. 0 is the plain model.
  int static_margin_cells = 1;
  // Throws core::InvalidOptions("DynamicMapOptions::<field> = <value>; must be ...").
  void Validate() const;
};

class DynamicMap {
 public:
  DynamicMap(const GridBounds& bounds, const DynamicMapOptions& options = {});

  // `skip` (empty or one per beam): beams left out entirely. `people` (empty or one per beam):
  // beams ending on a detected pedestrian (§4.3.4): their end cell never becomes static and is
  // raised in the dynamic map as a moving object (Table 3.2's "high"), whatever the static map
  // held — the detector's remedy for the model's failure on objects first seen in unknown space;
  // the free space before them is traced like any beam's.
  void InsertScan(const sensors::LaserScan& scan, const core::Pose2& sensor_pose,
                  const std::vector<bool>& skip = {}, const std::vector<bool>& people = {});

  const OccupancyGrid& static_map() const { return static_; }
  // p(D) per cell in the same geometry; State() ≥ 0.8 means "dynamic" (Table 3.1 thresholds).
  const OccupancyGrid& dynamic_map() const { return dynamic_; }
  const DynamicMapOptions& options() const { return options_; }

 private:
  // Table 3.2's "S^{t−1} free", with the static margin.
  bool FreeForDynamic(int i, int j) const;

  DynamicMapOptions options_;
  OccupancyGrid static_;
  OccupancyGrid dynamic_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t scan_counter_ = 0;
  double high_delta_ = 0.0;
  double low_delta_ = 0.0;
  std::vector<std::pair<int, int>> scratch_;
};

}  // namespace omnilrf::maps
