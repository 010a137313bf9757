// The bad-input catalogue (cases.txt): every malformed file, run through every command that reads
// its kind, must end the program with status 2 — never a signal — and exactly one stderr line
// "omnilrf: error: <file>:<line>: <problem>" holding the expected fragment, and must leave the
// output directory as it was (empty). A command the program does not have yet is skipped, so the
// catalogue can list commands before they land.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "tests/support/test_support.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::ReplaceAll;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::Slurp;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const fs::path kCatalogue = fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs";

struct Case {
  std::string file;      // name under files/, or "-" for none
  std::string command;   // arguments after `omnilrf`, with {file}, {out}, {fixtures}
  std::string fragment;  // expected in the message, with {file}
  int manifest_line = 0;
  std::string name;  // GoogleTest name
};

// GoogleTest prints a parameter in test listings; the case's manifest line says what it is.
void PrintTo(const Case& c, std::ostream* os) {
  *os << "cases.txt:" << c.manifest_line << " " << c.file;
}

std::string Trim(std::string s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.back())) s.pop_back();
  size_t i = 0;
  while (i < s.size() && blank(s[i])) ++i;
  return s.substr(i);
}

std::string SafeName(const std::string& text) {
  std::string name;
  for (char c : text) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

// Reads cases.txt; every (case, command of its group) becomes one test.
std::vector<Case> LoadCases() {
  std::ifstream in(kCatalogue / "cases.txt");
  std::map<std::string, std::vector<std::string>> groups;
  std::map<std::string, int> seen;
  std::vector<Case> cases;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '@') {
      const size_t space = line.find(' ');
      groups[line.substr(1, space - 1)].push_back(Trim(line.substr(space + 1)));
      continue;
    }
    const size_t bar1 = line.find(" | "), bar2 = line.find(" | ", bar1 + 3);
    if (bar1 == std::string::npos || bar2 == std::string::npos) {
      cases.push_back({.file = "?",
                       .command = "",
                       .fragment = line,
                       .manifest_line = number,
                       .name = "MalformedManifestLine" + std::to_string(number)});
      continue;
    }
    const std::string file = Trim(line.substr(0, bar1));
    const std::string how = Trim(line.substr(bar1 + 3, bar2 - bar1 - 3));
    const std::string fragment = Trim(line.substr(bar2 + 3));
    std::vector<std::string> commands;
    if (how[0] == '!') {
      commands.push_back(how.substr(1));
    } else {
      commands = groups[how];
      if (commands.empty()) commands.push_back("unknown-group-" + how);
    }
    for (const std::string& command : commands) {
      const std::string words = command.substr(0, command.find(" --"));
      std::string name = SafeName((file == "-" ? "option" : file) + "_" + words);
      if (int n = seen[name]++; n > 0) name += "_" + std::to_string(n + 1);
      cases.push_back({.file = file,
                       .command = command,
                       .fragment = fragment,
                       .manifest_line = number,
                       .name = name});
    }
  }
  return cases;
}

fs::path Scratch(const std::string& name) {
  fs::path dir = omnilrf::testing::ScratchDir("bad_inputs/" + name);
  fs::create_directories(dir / "out");
  return dir;
}

// Whether the program has the (sub)command that `command` starts with, e.g. "match basin".
bool HasCommand(const std::string& command, const fs::path& scratch) {
  static std::map<std::string, bool> known;
  std::istringstream words(command);
  std::string sub, word;
  while (words >> word && word.rfind("--", 0) != 0) sub += (sub.empty() ? "" : " ") + word;
  if (!known.count(sub)) known[sub] = RunOmnilrf(sub + " --help", scratch).exit_code == 0;
  return known[sub];
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, FailsWithOneLineNamingTheFileAndWritesNothing) {
  const Case& c = GetParam();
  ASSERT_FALSE(c.command.empty()) << "cases.txt:" << c.manifest_line << " is malformed";
  ASSERT_EQ(c.command.rfind("unknown-group-", 0), std::string::npos)
      << "cases.txt:" << c.manifest_line << ": " << c.command;
  const fs::path scratch = Scratch(c.name);
  if (!HasCommand(c.command, scratch)) GTEST_SKIP() << "no command: " << c.command;
  const fs::path file = kCatalogue / "files" / c.file;
  if (c.file != "-" && c.file.find("missing") == std::string::npos) {
    ASSERT_TRUE(fs::exists(file)) << file;
  }
  std::string args = ReplaceAll(c.command, "{file}", "'" + file.string() + "'");
  args = ReplaceAll(args, "{out}", (scratch / "out").string());
  args = ReplaceAll(args, "{fixtures}", (kCatalogue / "fixtures").string());
  const std::string fragment = ReplaceAll(c.fragment, "{file}", file.string());

  const CliRun run = RunOmnilrf(args, scratch);
  SCOPED_TRACE("cases.txt:" + std::to_string(c.manifest_line) + ": omnilrf " + args);
  EXPECT_EQ(run.signal, 0) << "killed by signal " << run.signal << "\n" << run.err;
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("omnilrf: error: "));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(fragment));
  std::vector<std::string> written;
  for (const auto& entry : fs::recursive_directory_iterator(scratch / "out"))
    written.push_back(entry.path().string());
  EXPECT_THAT(written, ::testing::IsEmpty()) << "a failed run must write nothing";
}

std::string CaseName(const ::testing::TestParamInfo<Case>& case_info) {
  return case_info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(LoadCases()), CaseName);

TEST(BadInputCatalogue, HoldsAtLeastFiftyFiles) {
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kCatalogue / "files"))
    files += entry.is_regular_file();
  EXPECT_GE(files, 50u);
}

TEST(BadInputCatalogue, EveryFileHasACase) {
  const std::vector<Case> cases = LoadCases();
  for (const auto& entry : fs::directory_iterator(kCatalogue / "files")) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(
        std::any_of(cases.begin(), cases.end(), [&](const Case& c) { return c.file == name; }))
        << name << " has no line in cases.txt";
  }
}

// A failed run leaves an existing output file byte for byte as it was.
TEST(BadInputCatalogue, ExistingOutputFileIsNotTouchedByAFailedRun) {
  const fs::path scratch = Scratch("existing_output");
  if (!HasCommand("localize", scratch)) GTEST_SKIP() << "no localize command";
  const fs::path target = scratch / "out" / "trajectory.txt";
  std::ofstream(target) << "previous result\n";
  const CliRun run = RunOmnilrf(
      "localize --log '" + (kCatalogue / "files" / "carmen_flaser_truncated.log").string() +
          "' --out '" + target.string() + "'",
      scratch);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Slurp(target), "previous result\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch / "out"), fs::directory_iterator()), 1);
}

// Documented behaviour (experiments/io/carmen_log.h): timestamps that go backwards are kept and
// reported as warnings, not errors.
TEST(BadInputCatalogue, BackwardsTimestampsAreWarningsNotErrors) {
  const fs::path scratch = Scratch("backwards");
  const CliRun run = RunOmnilrf(
      "inspect --log '" + (kCatalogue / "warnings" / "carmen_time_backwards.log").string() + "'",
      scratch);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_THAT(run.out, HasSubstr("3 scans"));
  EXPECT_THAT(run.out,
              HasSubstr("carmen_time_backwards.log:3: scan timestamp goes backwards by 0.5 s"));
  EXPECT_THAT(run.out, HasSubstr("ODOM timestamps go backwards"));
}

// An empty log is valid (no scans); the reader says so instead of failing.
TEST(BadInputCatalogue, EmptyLogReadsAsNoScans) {
  const fs::path scratch = Scratch("empty_log");
  const CliRun run = RunOmnilrf(
      "inspect --log '" + (kCatalogue / "files" / "carmen_empty.log").string() + "'", scratch);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("0 scans"));
}

}  // namespace
