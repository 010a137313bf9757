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
                  (std::filesystem::path(context.data_dir) / relative).string()});
  r.notes = {
      "Real data (../shared/data/README.md) is not present; pass --data-dir or set "
      "OMNILRF_DATA."};
  return r;
}

}  // namespace omnilrf::experiments::tables
