#include "experiments/tables/real_data.h"

#include <filesystem>

namespace omnilrf::experiments::tables {

bool RealDataPresent(const RunContext& context, const std::string& relative) {
  std::error_code ec;
  return !context.data_dir.empty() &&
         std::filesystem::exists(std::filesystem::path(context.data_dir) / relative, ec);
}

io::ResultTable RealDataNotFound(const RunContext& context, const std::string& relative) {
  io::ResultTable r;
  r.status = "data not found";
  r.table.columns = {"status"};
  r.table.AddRow({std::string("data not found: ") +
                  (std::filesystem::path(context.data_dir) / relative).string() +
                  "; get it with `scripts/fetch-data.sh " + context.data_dir + "`"});
  r.notes = {"Real public data (data/README.md names every file and its origin) is not in " +
             context.data_dir + ": `scripts/fetch-data.sh " + context.data_dir +
             "` downloads what has a public address; or pass --data-dir / set OMNILRF_DATA."};
  return r;
}

const std::vector<CheckerboardSet>& CatadioptricCheckerboardSets() {
  static const std::vector<CheckerboardSet> sets = {
      {"ocamcalib-vmr", "omni/ocamcalib-vmr", "omni/ocamcalib-vmr/VMRImage_corners.csv", 6, 7},
      {"mei-gsoc2015", "omni/mei-gsoc2015/omnidir_images", "", 9, 6}};
  return sets;
}

}  // namespace omnilrf::experiments::tables
