// The protocol file: the paper's protocol, every key's error naming the file, line and key, the
// hash, and the schedule it draws.
#include "steadyhand/study/protocol.hpp"
#include "support/paths.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "support/bad_lines.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>

namespace sh {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kPaper = std::string(sh::test::source_dir()) + "/assets/protocols/paper.toml";

const std::string kGood =
    "name = \"t\"\n"                  // 1
    "title = \"T\"\n"                 // 2
    "instructions = \"avoid it\"\n"   // 3
    "order = \"random\"\n"            // 4
    "seed = 7\n"                      // 5
    "blind = false\n"                 // 6
    "countdown_s = 2\n"               // 7
    "[training]\n"                    // 8
    "pathway = \"practice\"\n"        // 9
    "method = \"UC\"\n"               // 10
    "runs = 2\n"                      // 11
    "timeout_s = 30\n"                // 12
    "[test]\n"                        // 13
    "pathways = [\"1\", 2, \"3\"]\n"  // 14
    "methods = [\"UC\", \"dfc6\"]\n"  // 15
    "timeout_s = 90\n"                // 16
    "[breaks]\n"                      // 17
    "every = 3\n"                     // 18
    "seconds = 20\n";                 // 19

// kGood with line `line` (1-based) replaced by `text`.
std::string with_line(int line, const std::string& text) { return test::with_line(kGood, line, text); }

TEST(Protocol, ThePaperProtocolLoads) {
  const Protocol p = load_protocol(kPaper);
  EXPECT_EQ(p.name, "paper");
  EXPECT_EQ(p.path, kPaper);
  EXPECT_THAT(p.instructions, HasSubstr("Avoid contact between the ring and the wire"));
  EXPECT_EQ(p.order, OrderMode::Random);
  EXPECT_TRUE(p.blind);
  EXPECT_EQ(p.test.pathways, (std::vector<std::string>{"1", "2", "3", "4", "5", "6"}));
  EXPECT_EQ(p.test.methods, (std::vector<Method>{kAllMethods.begin(), kAllMethods.end()}));
  EXPECT_EQ(p.test.timeout_s, 180.0);
  EXPECT_EQ(p.training.pathway, "practice");
  EXPECT_EQ(p.training.method, Method::UC);
  EXPECT_EQ(p.training.runs, 3);
  EXPECT_EQ(p.break_every, 10);
  EXPECT_EQ(p.hash, protocol_hash(read_text_file(kPaper, kMaxSettingsFileBytes)));
  EXPECT_EQ(p.hash.size(), 16u);

  const std::vector<ScheduledRun> test = draw_test_order(p, 0);
  ASSERT_EQ(test.size(), 30u);
  // Every pathway × method exactly once, numbered 1..30.
  std::set<std::pair<std::string, Method>> cells;
  for (std::size_t i = 0; i < test.size(); ++i) {
    EXPECT_EQ(test[i].block, "test");
    EXPECT_EQ(test[i].index, static_cast<int>(i) + 1);
    EXPECT_EQ(test[i].timeout_s, 180.0);
    cells.emplace(test[i].pathway, test[i].method);
  }
  EXPECT_EQ(cells.size(), 30u);
  const std::vector<ScheduledRun> all = draw_schedule(p, 0);
  ASSERT_EQ(all.size(), 33u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(all[static_cast<std::size_t>(i)].block, "training");
    EXPECT_EQ(all[static_cast<std::size_t>(i)].index, i + 1);
    EXPECT_EQ(all[static_cast<std::size_t>(i)].pathway, "practice");
  }
  EXPECT_EQ(all[3].pathway, test[0].pathway);
  EXPECT_EQ(all[3].method, test[0].method);
}

TEST(Protocol, TheCoupledProtocolAddsDfc6cAndThePaperProtocolKeepsFive) {
  const Protocol c = load_protocol(std::string(sh::test::source_dir()) + "/assets/protocols/coupled.toml");
  EXPECT_EQ(c.name, "coupled");
  EXPECT_EQ(c.order, OrderMode::Williams);
  EXPECT_EQ(c.test.methods, (std::vector<Method>{kEveryMethod.begin(), kEveryMethod.end()}));
  const std::vector<ScheduledRun> test = draw_test_order(c, 0);
  EXPECT_EQ(test.size(), 36u);
  EXPECT_EQ(std::count_if(test.begin(), test.end(), [](const ScheduledRun& r) { return r.method == Method::DFC6C; }),
            6);
  const Protocol paper = load_protocol(kPaper);
  EXPECT_EQ(std::count(paper.test.methods.begin(), paper.test.methods.end(), Method::DFC6C), 0);
}

TEST(Protocol, ThePracticePathwayLoadsAndIsNoTestPathway) {
  const std::string assets = std::string(sh::test::source_dir()) + "/assets";
  const std::string file = protocol_pathway_file("practice", assets);
  EXPECT_EQ(file, assets + "/pathways/practice.toml");
  EXPECT_EQ(protocol_pathway_file("3", assets), "3");
  const PathwaySpec practice = load_pathway_spec(file);
  EXPECT_FALSE(pathway_spec_error(practice).has_value());
  for (int n = 1; n <= kBuiltinPathwayCount; ++n) {
    const PathwaySpec test = load_pathway_spec(builtin_pathway_path(n, assets));
    EXPECT_NE(practice.name, test.name);
    EXPECT_NE(practice.walk.seed, test.walk.seed);
    EXPECT_NE(practice.points, test.points);
  }
}

TEST(Protocol, ParsesEveryKey) {
  const Protocol p = parse_protocol(kGood, "good.toml");
  EXPECT_EQ(p.name, "t");
  EXPECT_EQ(p.title, "T");
  EXPECT_EQ(p.instructions, "avoid it");
  EXPECT_EQ(p.seed, 7u);
  EXPECT_FALSE(p.blind);
  EXPECT_EQ(p.countdown_s, 2.0);
  EXPECT_EQ(p.training.runs, 2);
  EXPECT_EQ(p.training.timeout_s, 30.0);
  EXPECT_EQ(p.test.pathways, (std::vector<std::string>{"1", "2", "3"}));       // a TOML integer too
  EXPECT_EQ(p.test.methods, (std::vector<Method>{Method::UC, Method::DFC6}));  // any case
  EXPECT_EQ(p.test.timeout_s, 90.0);
  EXPECT_EQ(p.break_every, 3);
  EXPECT_EQ(p.break_s, 20.0);
  EXPECT_EQ(p.path, "good.toml");
  EXPECT_EQ(draw_schedule(p, 4).size(), 2u + 6u);
}

TEST(Protocol, DefaultsForOptionalKeys) {
  const Protocol p = parse_protocol("name = \"d\"\n[test]\npathways = [1]\nmethods = [\"UC\"]\n", "d.toml");
  EXPECT_EQ(p.order, OrderMode::Random);
  EXPECT_EQ(p.seed, 1u);
  EXPECT_TRUE(p.blind);
  EXPECT_EQ(p.countdown_s, 3.0);
  EXPECT_EQ(p.training.runs, 0);
  EXPECT_EQ(p.training.seconds, 0.0);
  EXPECT_EQ(p.test.timeout_s, 180.0);
  EXPECT_EQ(p.break_every, 0);
  EXPECT_EQ(draw_schedule(p, 0).size(), 1u);  // no training
}

// What the participant sees in each block: the practice as blind as the test block unless it
// says otherwise; the participant's own title, never the protocol's.
TEST(Protocol, EachBlockSaysWhetherItIsBlindAndTheParticipantHasATitleOfTheirOwn) {
  const Protocol d = parse_protocol("name = \"d\"\n[test]\npathways = [1]\nmethods = [\"UC\"]\n", "d.toml");
  EXPECT_TRUE(d.training.blind);
  EXPECT_TRUE(block_blind(d, "training"));
  EXPECT_TRUE(block_blind(d, "test"));
  EXPECT_EQ(d.participant_title, "");
  const Protocol open = parse_protocol(kGood, "good.toml");  // blind = false
  EXPECT_FALSE(block_blind(open, "training"));
  EXPECT_FALSE(block_blind(open, "test"));
  const Protocol mixed = parse_protocol(with_line(12, "timeout_s = 30\nblind = true"), "mixed.toml");
  EXPECT_TRUE(block_blind(mixed, "training"));
  EXPECT_FALSE(block_blind(mixed, "test"));
  const Protocol titled = parse_protocol(with_line(2, "participant_title = \"Steady hands\""), "t.toml");
  EXPECT_EQ(titled.participant_title, "Steady hands");
  EXPECT_THAT(
      [&] { parse_protocol(with_line(12, "blind = 1"), "b.toml"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("b.toml:12: key 'training.blind': must be true or false")));
  const Protocol paper = load_protocol(kPaper);
  EXPECT_TRUE(paper.training.blind);
  EXPECT_FALSE(paper.participant_title.empty());
  EXPECT_EQ(paper.participant_title.find("paper"), std::string::npos);
}

// The validity rule: the defaults without a [validity] table, each key read and range-checked.
TEST(Protocol, TheValidityRuleIsTheProtocolsWithDefaults) {
  const Protocol d = parse_protocol("name = \"d\"\n[test]\npathways = [1]\nmethods = [\"UC\"]\n", "d.toml");
  EXPECT_EQ(d.validity, ValidityRule{});
  EXPECT_EQ(d.validity.max_missed_percent, 0.1);
  EXPECT_EQ(d.validity.max_reruns, 2);
  const Protocol p = parse_protocol(kGood +
                                        "[validity]\nmax_missed_percent = 0.5\nmax_lateness_p99_us = 250\n"
                                        "max_reruns = 0\npast_max_reruns = \"invalid\"\n",
                                    "v.toml");
  EXPECT_EQ(p.validity, (ValidityRule{0.5, 250.0, 0, PastMaxReruns::Invalid}));
  const struct {
    const char* line;
    const char* message;
  } bad[] = {
      {"max_missed_percent = 101", "v.toml:21: key 'validity.max_missed_percent': must be in [0, 100] (%)"},
      {"max_lateness_p99_us = 0", "key 'validity.max_lateness_p99_us': must be in (0, 1e+06] (us), not 0"},
      {"max_reruns = 21", "key 'validity.max_reruns': must be in 0..20, not 21"},
      {"past_max_reruns = \"stop\"", "unknown 'stop' (expected degraded or invalid)"},
      {"max_runs = 2", "key 'validity.max_runs': unknown key (known in [validity]: max_missed_percent"},
  };
  for (const auto& b : bad)
    EXPECT_THAT([&] { parse_protocol(kGood + "[validity]\n" + b.line + "\n", "v.toml"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr(b.message)))
        << b.line;
  const Protocol paper = load_protocol(kPaper);
  EXPECT_EQ(paper.validity, (ValidityRule{0.02, 500.0, 2, PastMaxReruns::Degraded}));
}

TEST(Protocol, TrainingByTimeIsOneRunTheRunnerRepeats) {
  const Protocol p = parse_protocol(with_line(11, "seconds = 120"), "time.toml");
  EXPECT_EQ(p.training.runs, 0);
  EXPECT_EQ(p.training.seconds, 120.0);
  const std::vector<ScheduledRun> s = draw_schedule(p, 0);
  ASSERT_EQ(s.size(), 1u + 6u);
  EXPECT_EQ(s[0].block, "training");
  EXPECT_EQ(s[0].timeout_s, 30.0);
  EXPECT_EQ(s[1].block, "test");
}

TEST(Protocol, ErrorsNameFileLineAndKey) {
  const std::vector<test::BadLine> cases = {
      {4, "ordr = \"random\"", "bad.toml:4: key 'ordr'", "unknown key"},
      {11, "rnus = 2", "bad.toml:11: key 'training.rnus'", "unknown key (known in [training]"},
      {13, "[tset]", "bad.toml:13: key 'tset'", "unknown key"},
      {5, "seed = \"7\"", "bad.toml:5: key 'seed'", "integer >= 0"},
      {5, "seed = -1", "bad.toml:5: key 'seed'", "integer >= 0"},
      {6, "blind = 1", "bad.toml:6: key 'blind'", "must be true or false"},
      {7, "countdown_s = \"3\"", "bad.toml:7: key 'countdown_s'", "must be a number"},
      {1, "name = \"a b\"", "bad.toml:1: key 'name'", "not a protocol name"},
      {1, "name = \"\"", "bad.toml:1: key 'name'", "not a protocol name"},
      {1, "name = \"" + std::string(65, 'x') + "\"", "bad.toml:1: key 'name'", "{1,64}"},
      {1, "name = 3", "bad.toml:1: key 'name'", "must be a string"},
      {4, "order = \"latin\"", "bad.toml:4: key 'order'", "unknown order 'latin'"},
      {10, "method = \"XY\"", "bad.toml:10: key 'training.method'", "unknown method 'XY'"},
      {11, "runs = 1.5", "bad.toml:11: key 'training.runs'", "must be an integer"},
      {11, "runs = -1", "bad.toml:11: key 'training.runs'", "0..10000"},
      // More runs than a session's manifest holds within its cap, by count or at the fewest by time.
      {11, "runs = 4000", "bad.toml:11: key 'training.runs'", "4000 practice runs and 6 test runs"},
      {11, "seconds = 86400", "bad.toml:11: key 'training.seconds'", "2880 practice runs at the fewest"},
      {14, "pathways = [\"/etc/passwd\"]", "bad.toml:14: key 'test.pathways[0]'",
       "'/etc/passwd' is not a pathway file"},
      {14, "pathways = [\"" + std::string(600, 'x') + "\"]", "bad.toml:14: key 'test.pathways[0]'", "at most 256"},
      {12, "timeout_s = -1", "bad.toml:12: key 'training.timeout_s'", "(0, 86400]"},
      {12, "seconds = 60", "bad.toml:12: key 'training.seconds'", "not both"},
      {14, "pathways = [\"1\", \"7\"]", "bad.toml:14: key 'test.pathways[1]'", "no built-in pathway 7"},
      {14, "pathways = [\"1\", 1]", "bad.toml:14: key 'test.pathways[1]'", "duplicate pathway '1'"},
      {14, "pathways = [\"nosuch.toml\"]", "bad.toml:14: key 'test.pathways[0]'", "no pathway file 'nosuch.toml'"},
      {14, "pathways = [1.5]", "bad.toml:14: key 'test.pathways[0]'", "must be a built-in pathway number or a string"},
      {9, "pathway = true", "bad.toml:9: key 'training.pathway'", "must be a built-in pathway number or a string"},
      {14, "pathways = []", "bad.toml:14: key 'test.pathways'", "must not be empty"},
      {14, "pathways = \"1\"", "bad.toml:14: key 'test.pathways'", "must be an array"},
      {15, "methods = [\"UC\", \"DFC6\", \"uc\"]", "bad.toml:15: key 'test.methods[2]'", "duplicate method 'UC'"},
      {15, "methods = [\"UC\", \"DFC9\"]", "bad.toml:15: key 'test.methods[1]'", "unknown method 'DFC9'"},
      {15, "methods = [\"UC\", 4]", "bad.toml:15: key 'test.methods[1]'", "must be a string"},
      {15, "", "bad.toml:1: key 'test.methods'", "missing"},
      {16, "timeout_s = 0", "bad.toml:16: key 'test.timeout_s'", "(0, 86400]"},
      {18, "every = -1", "bad.toml:18: key 'breaks.every'", "0..10000"},
      {19, "seconds = 1e9", "bad.toml:19: key 'breaks.seconds'", "[0, 3600]"},
      {19, "secs = 1", "bad.toml:19: key 'breaks.secs'", "unknown key"},
      {2, "title = ", "bad.toml:2: ", "TOML syntax"},
  };
  test::expect_bad_lines(kGood, cases, [](const std::string& text) { parse_protocol(text, "bad.toml"); });
}

TEST(Protocol, ANameWithALineEndIsRefusedOnOneLineNamingTheFile) {
  // fuzz_protocol_toml's 10-minute run: a multi-line string as the name was quoted as it was, so
  // the message spanned three lines (and did not name the file).
  try {
    parse_protocol("name = \"\"\"\nMove the ring.\nThe wire.\n\"\"\"\n[test]\npathways = [1]\nmethods = [\"UC\"]\n",
                   "p.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "p.toml:1: key 'name': 'Move the ring.\\nThe wire.\\n' is not a protocol name ([A-Za-z0-9_-]{1,64}: it "
              "names the session folder)");
  }
}

TEST(Protocol, ATableGivenAsAValueIsRefused) {
  try {
    parse_protocol("name = \"t\"\ntraining = 3\n[test]\npathways = [1]\nmethods = [\"UC\"]\n", "bad.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("bad.toml:2: key 'training': must be a table"));
  }
}

TEST(Protocol, TheHashChangesWithOneByte) {
  const Protocol a = parse_protocol(kGood, "a.toml");
  std::string changed = kGood;
  changed[changed.find("seed = 7") + 7] = '8';
  const Protocol b = parse_protocol(changed, "a.toml");
  EXPECT_NE(a.hash, b.hash);
  // A comment is a byte of the file too: the hash is of the bytes, not of the values.
  EXPECT_NE(a.hash, parse_protocol(kGood + "# note\n", "a.toml").hash);
  EXPECT_EQ(a.hash, parse_protocol(kGood, "elsewhere.toml").hash);
  // FNV-1a 64's published test vectors: "" and "a".
  EXPECT_EQ(protocol_hash(""), "cbf29ce484222325");
  EXPECT_EQ(protocol_hash("a"), "af63dc4c8601ec8c");
}

TEST(Protocol, RelativePathwayFilesAreResolvedAgainstTheProtocolsFolder) {
  std::string t = (fs::temp_directory_path() / "sh-protocol-XXXXXX").string();
  const fs::path dir = ::mkdtemp(t.data());
  fs::create_directories(dir / "mine");
  fs::copy_file(std::string(sh::test::source_dir()) + "/assets/pathways/practice.toml", dir / "mine" / "warmup.toml",
                fs::copy_options::overwrite_existing);
  const std::string file = (dir / "p.toml").string();
  std::ofstream(file) << "name = \"rel\"\n[training]\npathway = \"mine/warmup.toml\"\nruns = 1\n"
                         "[test]\npathways = [\"mine/warmup.toml\", \"2\"]\nmethods = [\"UC\"]\n";
  const Protocol p = load_protocol(file);
  const std::string expected = fs::absolute(dir / "mine" / "warmup.toml").lexically_normal().string();
  EXPECT_EQ(p.training.pathway, expected);
  EXPECT_EQ(p.test.pathways, (std::vector<std::string>{expected, "2"}));
  EXPECT_TRUE(fs::path(p.training.pathway).is_absolute());
  fs::remove_all(dir);
}

TEST(Protocol, BreaksComeAfterEveryNRunsButNotAfterTheLast) {
  const Protocol p = load_protocol(kPaper);
  std::vector<int> after;
  for (int done = 0; done <= 30; ++done)
    if (break_after(p, done, 30)) after.push_back(done);
  EXPECT_EQ(after, (std::vector<int>{10, 20}));
  Protocol none = p;
  none.break_every = 0;
  EXPECT_FALSE(break_after(none, 10, 30));
}

TEST(Protocol, TheRandomOrderDependsOnTheSeedAndTheEnrolmentNumberAlone) {
  const Protocol p = load_protocol(kPaper);
  const auto methods_of = [](const std::vector<ScheduledRun>& runs) {
    std::vector<std::pair<std::string, Method>> v;
    for (const ScheduledRun& r : runs) v.emplace_back(r.pathway, r.method);
    return v;
  };
  EXPECT_EQ(methods_of(draw_test_order(p, 3)), methods_of(draw_test_order(p, 3)));
  EXPECT_NE(methods_of(draw_test_order(p, 3)), methods_of(draw_test_order(p, 4)));
  Protocol other = p;
  other.seed = 2;
  EXPECT_NE(methods_of(draw_test_order(p, 3)), methods_of(draw_test_order(other, 3)));
  EXPECT_THROW(draw_test_order(p, -1), ProgramError);  // --enrolment is checked where it is given
}

TEST(Protocol, TrainingByTimeWithATinyTimeoutIsRefused) {
  // The red team's [training] runs = 4000 passed; so did seconds with a 1 ms time-out (unbounded runs).
  EXPECT_NO_THROW(parse_protocol(with_line(11, "seconds = 60"), "t.toml"));
  std::string tiny = with_line(11, "seconds = 60");
  tiny = test::with_line(tiny, 12, "timeout_s = 0.001");
  EXPECT_THAT(
      [&] { parse_protocol(tiny, "t.toml"); },
      ::testing::ThrowsMessage<InputError>(HasSubstr("t.toml:11: key 'training.seconds': 60000 practice runs")));
}

TEST(Protocol, CheckedWholeItRefusesThePathwayGivenTwiceByContents) {
  const std::string assets = std::string(sh::test::source_dir()) + "/assets";
  Protocol p =
      parse_protocol(with_line(14, "pathways = [\"1\", \"" + assets + "/pathways/01.toml\", \"3\"]"), "t.toml");
  try {
    check_protocol_files(p, assets);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "t.toml: test.pathways[1] '" + assets +
                                         "/pathways/01.toml': the same pathway as test.pathways[0] '1' (the same "
                                         "contents): each pathway once");
  }
}

TEST(Protocol, ItsHashCoversEveryFileItNames) {
  std::string t = (fs::temp_directory_path() / "sh-protocol-XXXXXX").string();
  const fs::path dir = ::mkdtemp(t.data());
  const std::string assets = std::string(sh::test::source_dir()) + "/assets";
  std::string spec = read_text_file(assets + "/pathways/02.toml", kMaxSettingsFileBytes);
  std::ofstream(dir / "mine.toml") << spec;
  const std::string text = with_line(14, "pathways = [\"1\", \"mine.toml\"]");
  const std::string file = (dir / "p.toml").string();
  Protocol a = parse_protocol(text, file);
  const std::string own = a.hash;
  check_protocol_files(a, assets);
  // The protocol itself, the practice pathway, pathway 1 and the file, each with its hash.
  ASSERT_EQ(a.files.size(), 4u);
  EXPECT_EQ(a.files[0].key, "protocol");
  EXPECT_EQ(a.files[0].hash, own);
  EXPECT_EQ(a.files[1].key, "training.pathway");
  EXPECT_EQ(a.files[2].path, assets + "/pathways/01.toml");
  EXPECT_EQ(a.files[3].path, (dir / "mine.toml").string());
  EXPECT_EQ(a.files[3].hash, protocol_hash(spec));
  EXPECT_NE(a.hash, own);
  // One byte of the pathway file changes the protocol's hash.
  std::ofstream(dir / "mine.toml", std::ios::app) << "\n";
  Protocol b = parse_protocol(text, file);
  check_protocol_files(b, assets);
  EXPECT_NE(b.hash, a.hash);
  EXPECT_EQ(b.files[0].hash, a.files[0].hash);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sh
