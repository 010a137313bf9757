// Checkerboard corner tables (CSV with a header): one corner per line, grouped by image, as
// ../shared/data/omni ships them — `view,image,corner,u_matlab1,v_matlab1,u0_opencv,v0_opencv,
// X_mm,Y_mm,Z_mm` (OCamCalib VMR) or `image,corner,u0_opencv,v0_opencv,X_sq,Y_sq,Z` (Mei).
// Columns are found by name: `image`, the 0-based pixel `u0_opencv`/`v0_opencv`, and the board
// point `X_*`, `Y_*`, `Z*`; other columns are ignored.
#pragma once

#include <string>
#include <vector>

namespace omnilrf::experiments::io {

class LineReader;

struct CornerView {
  std::string image;
  std::vector<double> u_px, v_px;                 // 0-based pixels
  std::vector<double> board_x, board_y, board_z;  // board units of the file
};

// Views in order of first appearance. Throws core::DataError(path, line, problem): no header or
// a missing column (named), a row with the wrong field count or a non-finite number, no rows.
std::vector<CornerView> ReadCornersCsv(const std::string& path);
std::vector<CornerView> ReadCornersCsv(LineReader& reader);

}  // namespace omnilrf::experiments::io
