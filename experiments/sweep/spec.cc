#include "experiments/sweep/spec.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <set>

#include "experiments/io/atomic_file.h"
#include "models/core/error.h"

namespace omnilrf::experiments::sweep {
namespace {

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(" \t");
  return text.substr(begin, end - begin + 1);
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t at = text.find(separator, start);
    parts.push_back(Trim(text.substr(start, at - start)));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return parts;
}

bool ParseUnsigned(const std::string& text, std::uint64_t* value) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size();
}

std::string Hex(std::uint64_t value, int digits) {
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(value));
  return std::string(buffer + 16 - digits);
}

// Characters kept in ids (safe in file names and shell words); the rest become '_'.
std::string Slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '=' || c == '+' || c == '-';
    out += keep ? c : '_';
  }
  return out;
}

// "carmen/intel-corrected.log.gz" → "intel-corrected".
std::string LogStem(const std::string& file) {
  std::string name = std::filesystem::path(file).filename().string();
  for (const char* suffix : {".gz", ".log"}) {
    const std::string s(suffix);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
      name.resize(name.size() - s.size());
    }
  }
  return name;
}

std::string OptionValueText(const nlohmann::json& value, const std::string& where) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number()) return value.dump();
  throw core::InvalidOptions(where + ": an option value must be a string, number or boolean");
}

void CheckKeys(const nlohmann::json& object, const std::vector<std::string>& known,
               const std::string& source, const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw core::DataError(source, 0, where + "unknown key '" + it.key() + "'; known: " + list);
    }
  }
}

}  // namespace

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

SolverGrid SolverGrid::Parse(const std::string& text) {
  const std::string spec = Trim(text);
  SolverGrid grid;
  const size_t open = spec.find('[');
  if (open == std::string::npos) {
    grid.name = spec;
  } else {
    if (spec.back() != ']') {
      throw core::InvalidOptions("solver '" + spec +
                                 "': expected NAME or NAME[key=value,...] (values of one key: "
                                 "v1,v2,... or v1|v2|...)");
    }
    grid.name = Trim(spec.substr(0, open));
    const std::string inner = spec.substr(open + 1, spec.size() - open - 2);
    if (!Trim(inner).empty()) {
      for (const std::string& item : Split(inner, ',')) {
        const size_t eq = item.find('=');
        std::string value_text = item;
        if (eq != std::string::npos) {
          const std::string key = Trim(item.substr(0, eq));
          if (key.empty()) throw core::InvalidOptions("solver '" + spec + "': empty option key");
          for (const auto& [k, v] : grid.options) {
            if (k == key) {
              throw core::InvalidOptions("solver '" + spec + "': option '" + key + "' given twice");
            }
          }
          grid.options.push_back({key, {}});
          value_text = item.substr(eq + 1);
        } else if (grid.options.empty()) {
          throw core::InvalidOptions("solver '" + spec + "': '" + item + "' is not key=value");
        }
        for (const std::string& value : Split(value_text, '|')) {
          if (value.empty()) {
            throw core::InvalidOptions("solver '" + spec + "': empty value of option '" +
                                       grid.options.back().first + "'");
          }
          std::vector<std::string>& values = grid.options.back().second;
          if (std::find(values.begin(), values.end(), value) != values.end()) {
            throw core::InvalidOptions("solver '" + spec + "': value '" + value + "' of option '" +
                                       grid.options.back().first + "' given twice");
          }
          values.push_back(value);
        }
      }
    }
  }
  if (grid.name.empty()) throw core::InvalidOptions("solver '" + spec + "': empty solver name");
  return grid;
}

std::string SolverGrid::ToString() const {
  if (options.empty()) return name;
  std::string text = name + "[";
  for (size_t k = 0; k < options.size(); ++k) {
    text += (k ? "," : "") + options[k].first + "=";
    for (size_t v = 0; v < options[k].second.size(); ++v) {
      text += (v ? "|" : "") + options[k].second[v];
    }
  }
  return text + "]";
}

std::vector<std::string> SolverGrid::Configurations() const {
  std::vector<std::string> configurations = {""};
  for (const auto& [key, values] : options) {
    std::vector<std::string> next;
    for (const std::string& prefix : configurations) {
      for (const std::string& value : values) {
        next.push_back(prefix + (prefix.empty() ? "" : ",") + key + "=" + value);
      }
    }
    configurations = std::move(next);
  }
  return configurations;
}

std::vector<std::uint64_t> ParseSeeds(const std::string& text, const std::string& what) {
  std::vector<std::uint64_t> seeds;
  const std::string bad = what + " '" + text + "': expected e.g. 1-5, 1,3,7 or 1-3,10";
  if (Trim(text).empty()) throw core::InvalidOptions(bad);
  for (const std::string& item : Split(text, ',')) {
    const size_t dash = item.find('-');
    std::uint64_t first = 0, last = 0;
    if (dash == std::string::npos) {
      if (!ParseUnsigned(item, &first)) throw core::InvalidOptions(bad);
      last = first;
    } else if (!ParseUnsigned(Trim(item.substr(0, dash)), &first) ||
               !ParseUnsigned(Trim(item.substr(dash + 1)), &last) || last < first) {
      throw core::InvalidOptions(bad);
    }
    if (last - first > 1000000) throw core::InvalidOptions(what + " '" + text + "': too many");
    for (std::uint64_t s = first;; ++s) {
      if (std::find(seeds.begin(), seeds.end(), s) != seeds.end()) {
        throw core::InvalidOptions(what + " '" + text + "': seed " + std::to_string(s) +
                                   " listed twice");
      }
      seeds.push_back(s);
      if (s == last) break;
    }
  }
  return seeds;
}

SweepSpec SweepSpec::FromJson(const nlohmann::json& json, const std::string& source) {
  if (!json.is_object()) throw core::DataError(source, 0, "a sweep spec is a JSON object");
  CheckKeys(json, {"protocol", "logs", "solvers", "seeds", "max_pairs"}, source, "");
  SweepSpec spec;
  try {
    spec.protocol = json.value("protocol", std::string("basin"));
    if (spec.protocol != "basin") {
      throw core::DataError(source, 0,
                            "protocol '" + spec.protocol + "' is not known; known: basin");
    }
    for (const char* key : {"logs", "solvers", "seeds"}) {
      if (!json.contains(key))
        throw core::DataError(source, 0, std::string("'") + key + "' is missing");
    }
    if (!json["logs"].is_array() || json["logs"].empty()) {
      throw core::DataError(source, 0, "'logs' must be a non-empty array");
    }
    for (const nlohmann::json& entry : json["logs"]) {
      SweepLog log;
      if (entry.is_string()) {
        log.file = entry.get<std::string>();
      } else if (entry.is_object()) {
        CheckKeys(entry, {"file", "stride"}, source, "logs: ");
        log.file = entry.at("file").get<std::string>();
        log.stride = entry.value("stride", 1);
      } else {
        throw core::DataError(source, 0, "logs: an entry is a file name or {\"file\", \"stride\"}");
      }
      if (log.file.empty()) throw core::DataError(source, 0, "logs: empty file name");
      if (log.stride < 1) {
        throw core::DataError(
            source, 0,
            "logs: stride of " + log.file + " = " + std::to_string(log.stride) + "; must be >= 1");
      }
      spec.logs.push_back(log);
    }
    if (!json["solvers"].is_array() || json["solvers"].empty()) {
      throw core::DataError(source, 0, "'solvers' must be a non-empty array");
    }
    for (const nlohmann::json& entry : json["solvers"]) {
      if (entry.is_string()) {
        spec.solvers.push_back(SolverGrid::Parse(entry.get<std::string>()));
        continue;
      }
      if (!entry.is_object()) {
        throw core::DataError(source, 0,
                              "solvers: an entry is \"NAME[k=v,...]\" or {\"name\", \"options\"}");
      }
      CheckKeys(entry, {"name", "options"}, source, "solvers: ");
      SolverGrid grid;
      grid.name = entry.at("name").get<std::string>();
      const nlohmann::json options = entry.value("options", nlohmann::json::object());
      if (!options.is_object()) throw core::DataError(source, 0, "solvers: 'options' is an object");
      // nlohmann::json sorts object keys; a spec written as an object therefore has its grid in
      // key order, which is stable (the string form keeps the order written).
      for (auto it = options.begin(); it != options.end(); ++it) {
        const std::string where = "solvers: " + grid.name + "." + it.key();
        std::vector<std::string> values;
        if (it.value().is_array()) {
          for (const nlohmann::json& v : it.value()) values.push_back(OptionValueText(v, where));
        } else {
          values.push_back(OptionValueText(it.value(), where));
        }
        if (values.empty()) throw core::DataError(source, 0, where + ": no values");
        grid.options.push_back({it.key(), values});
      }
      // Round trip through the text form: one set of checks for both spellings.
      spec.solvers.push_back(SolverGrid::Parse(grid.ToString()));
    }
    const nlohmann::json& seeds = json["seeds"];
    if (seeds.is_string()) {
      spec.seeds = ParseSeeds(seeds.get<std::string>());
    } else if (seeds.is_array() && !seeds.empty()) {
      std::string text;
      for (const nlohmann::json& s : seeds) {
        if (!s.is_number_unsigned()) {
          throw core::DataError(source, 0, "seeds: " + s.dump() + " is not an unsigned integer");
        }
        text += (text.empty() ? "" : ",") + s.dump();
      }
      spec.seeds = ParseSeeds(text);
    } else {
      throw core::DataError(source, 0, "'seeds' must be a non-empty array or a text like \"1-5\"");
    }
    spec.max_pairs = json.value("max_pairs", 0);
    if (spec.max_pairs < 0) throw core::DataError(source, 0, "max_pairs must be >= 0");
  } catch (const core::DataError&) {
    throw;
  } catch (const core::Error& e) {
    throw core::DataError(source, 0, e.what());
  } catch (const nlohmann::json::exception& e) {
    throw core::DataError(source, 0, std::string("not a sweep spec: ") + e.what());
  }
  ExpandTasks(spec);  // rejects coinciding tasks up front
  return spec;
}

SweepSpec SweepSpec::Load(const std::string& path) {
  const std::string text = io::ReadFile(path);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw core::DataError(path, 0, std::string("not JSON: ") + e.what());
  }
  try {
    return FromJson(json, path);
  } catch (const core::DataError&) {
    throw;
  } catch (const core::Error& e) {
    throw core::DataError(path, 0, e.what());
  }
}

nlohmann::json SweepSpec::ToJson() const {
  nlohmann::json logs_json = nlohmann::json::array();
  for (const SweepLog& log : logs)
    logs_json.push_back({{"file", log.file}, {"stride", log.stride}});
  nlohmann::json solvers_json = nlohmann::json::array();
  for (const SolverGrid& grid : solvers) solvers_json.push_back(grid.ToString());
  return {{"protocol", protocol},
          {"logs", logs_json},
          {"solvers", solvers_json},
          {"seeds", seeds},
          {"max_pairs", max_pairs}};
}

std::string SweepSpec::Hash() const { return Hex(Fnv1a64(ToJson().dump()), 16); }

nlohmann::json SweepTask::Params() const {
  return {{"protocol", "basin"}, {"log", log},         {"stride", stride}, {"max_pairs", max_pairs},
          {"solver", solver},    {"options", options}, {"seed", seed}};
}

std::string SweepTask::SolverSpec() const {
  return options.empty() ? solver : solver + "[" + options + "]";
}

std::string SweepTask::Describe() const {
  return "log=" + log + " stride=" + std::to_string(stride) +
         " max_pairs=" + std::to_string(max_pairs) + " solver=" + SolverSpec() +
         " seed=" + std::to_string(seed);
}

std::vector<SweepTask> ExpandTasks(const SweepSpec& spec) {
  std::vector<SweepTask> tasks;
  std::set<std::string> ids;
  for (const SweepLog& log : spec.logs) {
    for (const SolverGrid& grid : spec.solvers) {
      for (const std::string& options : grid.Configurations()) {
        for (std::uint64_t seed : spec.seeds) {
          SweepTask task{.index = tasks.size(),
                         .log = log.file,
                         .stride = log.stride,
                         .max_pairs = spec.max_pairs,
                         .solver = grid.name,
                         .options = options,
                         .seed = seed};
          task.id = Slug(LogStem(log.file)) + "-" + Slug(grid.name) +
                    (options.empty() ? "" : "-" + Slug(options)) + "-seed" + std::to_string(seed) +
                    "-" + Hex(Fnv1a64(task.Params().dump()), 8);
          if (!ids.insert(task.id).second) {
            throw core::InvalidOptions("the sweep gives task " + task.id + " (" + task.Describe() +
                                       ") twice");
          }
          tasks.push_back(std::move(task));
        }
      }
    }
  }
  return tasks;
}

Shard ParseShard(const std::string& text) {
  const std::string bad = "--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 1/4";
  const size_t slash = text.find('/');
  std::uint64_t k = 0, n = 0;
  if (slash == std::string::npos || !ParseUnsigned(text.substr(0, slash), &k) ||
      !ParseUnsigned(text.substr(slash + 1), &n) || k < 1 || n < 1 || k > n || n > 1000000) {
    throw core::InvalidOptions(bad);
  }
  return {static_cast<int>(k), static_cast<int>(n)};
}

std::vector<SweepTask> SelectShard(const std::vector<SweepTask>& tasks, const Shard& shard) {
  std::vector<SweepTask> selected;
  for (const SweepTask& task : tasks) {
    if (static_cast<int>(task.index % static_cast<size_t>(shard.count)) == shard.index - 1) {
      selected.push_back(task);
    }
  }
  return selected;
}

}  // namespace omnilrf::experiments::sweep
