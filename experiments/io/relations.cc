#include "experiments/io/relations.h"

#include <cmath>
#include <string_view>

#include "experiments/io/line_reader.h"

namespace omnilrf::experiments::io {

std::vector<Relation> ReadRelations(const std::string& path) {
  LineReader reader(path);
  return ReadRelations(reader);
}

std::vector<Relation> ReadRelations(LineReader& reader) {
  static constexpr const char* kNames[] = {"t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"};
  std::vector<Relation> relations;
  std::vector<std::string_view> fields;
  std::string_view line;
  while (reader.Next(&line)) {
    SplitFields(line, &fields);
    if (fields.empty() || fields[0].front() == '#') continue;
    if (fields.size() != 8) {
      reader.Fail("expected 8 columns (t1 t2 x y z roll pitch yaw), found " +
                  std::to_string(fields.size()));
    }
    double values[8];
    for (size_t i = 0; i < 8; ++i) {
      if (!ParseDouble(fields[i], &values[i]) || !std::isfinite(values[i])) {
        reader.Fail("column " + std::to_string(i + 1) + " (" + kNames[i] + ") = '" +
                    std::string(fields[i].substr(0, 40)) + "' is not a finite number");
      }
    }
    relations.push_back(Relation{.t1_seconds = values[0],
                                 .t2_seconds = values[1],
                                 .pose = core::Pose2(values[2], values[3], values[7]),
                                 .line = reader.line_number()});
  }
  return relations;
}

}  // namespace omnilrf::experiments::io
