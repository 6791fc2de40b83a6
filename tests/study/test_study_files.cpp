// study.json and runs.csv as study-merge reads them: every field range-checked, a one-line error
// naming the file and the key (or line and column) for anything else.
#include "steadyhand/study/report.hpp"
#include "steadyhand/study/study_files.hpp"

#include "steadyhand/base/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace sh {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

StudyDescription two_shards() {
  StudyDescription d;
  d.options.participants = 2;
  d.options.pathways = 1;
  d.options.seed = 5;
  d.options.methods = {Method::UC, Method::DFC6};
  d.options.arm_stiffness_N_mm = 0.2;
  d.options.shard_index = 1;
  d.options.shard_count = 2;
  d.population_hash = study_population_hash("progress_speed_mm_s = 20\n");
  return d;
}

// The text of study_json(two_shards()) with `from` replaced by `to` (which must be in it).
std::string edited(const std::string& from, const std::string& to) {
  std::string t = study_json(two_shards());
  const std::size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? t : t.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_study_json(text, "s0/study.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyJson, RoundTripsTheMethodsThePopulationAndTheShard) {
  const StudyDescription d = two_shards();
  const StudyDescription back = parse_study_json(study_json(d), "study.json");
  EXPECT_EQ(back.options.methods, d.options.methods);
  EXPECT_EQ(back.population_hash, d.population_hash);
  EXPECT_EQ(back.options.seed, 5U);
  EXPECT_EQ(back.options.arm_stiffness_N_mm, 0.2);
  EXPECT_EQ(back.options.shard_index, 1);
  EXPECT_EQ(back.options.shard_count, 2);
  EXPECT_EQ(study_json(back), study_json(d));
  EXPECT_EQ(d.population_hash.size(), 16U);
  EXPECT_NE(study_population_hash("a"), study_population_hash("b"));
}

// The red team's study.json edits: shard_index -1 freed twice, 100000000 wrote out of bounds, 5
// gave a false "given twice", shard_count -1 an internal error, 0, 2^40 and 2^64 a segfault.
TEST(StudyJson, EveryFieldIsRangeCheckedInOneLineNamingTheFileAndKey) {
  struct Case {
    std::string from, to, problem;
  };
  const std::vector<Case> cases = {
      {"\"shard_index\": 1", "\"shard_index\": -1", "key 'shard_index': must be an integer in 0..1, not -1"},
      {"\"shard_index\": 1", "\"shard_index\": 100000000", "key 'shard_index': must be an integer in 0..1"},
      {"\"shard_index\": 1", "\"shard_index\": 5", "key 'shard_index': must be an integer in 0..1, not 5"},
      {"\"shard_index\": 1", "\"shard_index\": 1.5", "key 'shard_index': must be an integer"},
      {"\"shard_index\": 1", "\"shard_index\": \"1\"", "key 'shard_index': must be an integer"},
      {"\"shard_count\": 2", "\"shard_count\": -1", "key 'shard_count': must be an integer in 1..100000, not -1"},
      {"\"shard_count\": 2", "\"shard_count\": 0", "key 'shard_count': must be an integer in 1..100000, not 0"},
      {"\"shard_count\": 2", "\"shard_count\": 1099511627776", "key 'shard_count': must be an integer in 1..100000"},
      {"\"shard_count\": 2", "\"shard_count\": 18446744073709551616", "key 'shard_count': must be an integer"},
      {"\"shard_count\": 2", "\"shard_count\": 18446744073709551615", "key 'shard_count': must be an integer"},
      {"\"participants\": 2", "\"participants\": 0", "key 'participants': must be an integer in 1..1000"},
      {"\"participants\": 2", "\"participants\": 4294967298", "key 'participants': must be an integer in 1..1000"},
      {"\"pathways\": 1", "\"pathways\": 7", "key 'pathways': must be an integer in 1..6"},
      {"\"seed\": 5", "\"seed\": -1", "key 'seed': must be an integer in 0..2^64-1, not -1"},
      {"\"seed\": 5", "\"seed\": 5.5", "key 'seed': must be an integer"},
      {"\"deformation_speed_mm_s\": 20.0", "\"deformation_speed_mm_s\": 1e300",
       "key 'deformation_speed_mm_s': must be"},
      {"\"deformation_speed_mm_s\": 20.0", "\"deformation_speed_mm_s\": -1", "key 'deformation_speed_mm_s': must be"},
      {"\"theta\": null", "\"theta\": 2", "key 'theta': must be a number in [0, 1.5707963267948966], not 2"},
      {"\"theta\": null", "\"theta\": \"x\"", "key 'theta': must be a number"},
      {"\"arm_stiffness_N_mm\": 0.2", "\"arm_stiffness_N_mm\": 9", "key 'arm_stiffness_N_mm': "},
      {"\"arm_stiffness_N_mm\": 0.2", "\"arm_stiffness_N_mm\": -1", "key 'arm_stiffness_N_mm': must be a number"},
      {"\"UC\",", "\"DFC9\",", "key 'methods': unknown method 'DFC9'"},
      {"\"UC\",", "\"DFC6\",", "key 'methods': 'DFC6' given twice"},
      {"\"UC\",", "7,", "key 'methods': must be a list of method names"},
      {"\"population_hash\": \"", "\"population_hash\": \"x", "key 'population_hash': must be 16 lower-case hex"},
      {"\"seed\": 5,", "\"seed\": 5, \"jobs\": 4,", "key 'jobs': unknown key"},
      {"\"seed\": 5,", "", "key 'seed': missing"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(edited(c.from, c.to));
    EXPECT_THAT(e, StartsWith("s0/study.json: ")) << c.to;
    EXPECT_THAT(e, HasSubstr(c.problem)) << c.to;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("s0/study.json: not a study.json (not a JSON object)"));
  EXPECT_THAT(error_of("{\"participants\": "),
              StartsWith("s0/study.json:1: column 18: not a study.json: not valid JSON ("));
  // A file written by an older steadyhand records neither the methods nor the population.
  EXPECT_THAT(error_of(edited("\"population_hash\"", "\"population_hash_\"")), HasSubstr("missing"));
}

// runs.csv of one run of a simulated study, as report_runs_csv writes it.
std::string one_run_csv() {
  ReportRun r;
  r.participant = "S1";
  r.pathway = "p1";
  r.study_seed = 5;
  r.result.replay = "runs/p1-w1-UC.shreplay";
  return report_runs_csv({r});
}

TEST(RunsCsv, EveryCellIsRangeCheckedNamingTheLineAndColumn) {
  const std::string csv = one_run_csv();
  ASSERT_EQ(parse_report_runs_csv(csv, "runs.csv").size(), 1U);
  const std::string header = csv.substr(0, csv.find('\n') + 1);
  const std::string good = csv.substr(header.size(), csv.size() - header.size() - 1);
  const auto with_cell = [&](std::size_t column, const std::string& value) {
    std::vector<std::string> cells;
    std::size_t start = 0;
    for (std::size_t c; (c = good.find(',', start)) != std::string::npos; start = c + 1)
      cells.push_back(good.substr(start, c - start));
    cells.push_back(good.substr(start));
    cells[column - 1] = value;
    std::string row;
    for (const std::string& c : cells) row += (row.empty() ? "" : ",") + c;
    return header + row + "\n";
  };
  struct Case {
    std::size_t column;
    std::string value, problem;
  };
  const std::vector<Case> cases = {
      {1, "robot", "column 1: 'robot' is not one of"},
      {2, "", "column 2: empty"},
      {4, "warmup", "column 4: 'warmup' is not one of"},
      {5, "1e300", "column 5: '1e300' is out of range"},
      {5, "-1", "column 5: '-1' is out of range"},
      {5, "2.5", "column 5: '2.5' is not a whole number"},
      {5, "nan", "column 5: 'nan' is not a finite number"},
      {8, "2", "column 8: '2' is not 0 or 1"},
      {11, "-5", "column 11: '-5' is out of range"},
      {12, "7", "column 12: '7' is out of range"},
      {13, "-1", "column 13: '-1' is out of range"},
      {14, "0.5", "column 14: '0.5' is not 0 or 1"},
      {15, "inf", "column 15: 'inf' is not a finite number"},
      {20, "-000000000000001", "column 20: '-000000000000001' is not 16 hex digits"},
  };
  for (const Case& c : cases) {
    try {
      parse_report_runs_csv(with_cell(c.column, c.value), "s0/runs.csv");
      ADD_FAILURE() << "no error for column " << c.column << " = " << c.value;
    } catch (const InputError& e) {
      EXPECT_THAT(std::string(e.what()), StartsWith("s0/runs.csv:2: ")) << c.value;
      EXPECT_THAT(std::string(e.what()), HasSubstr(c.problem)) << c.value;
    }
  }
}

}  // namespace
}  // namespace sh
