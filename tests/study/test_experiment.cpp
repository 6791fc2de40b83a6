// The experiment runner with a front end of the test's own: what it asks to show and run, what
// the manifest says after aborted, invalid, failed and quit runs, breaks, training by time, and
// the validity rule.
#include "steadyhand/study/experiment.hpp"
#include "support/paths.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/file_lock.hpp"
#include "steadyhand/study/session_manifest.hpp"

#include "support/slurp.hpp"
#include "support/temp_dir.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

namespace sh {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr const char* kProtocol = R"(
name = "small"
instructions = "Avoid contact between the ring and the wire."
countdown_s = 0.0
[training]
runs = 1
timeout_s = 0.05
[test]
pathways = ["1", "2"]
methods = ["UC", "DFC6"]
timeout_s = 0.05
[breaks]
every = 2
seconds = 30.0
)";

using TempDir = test::TempDir;

// Runs nothing: each run ends as `ending(run)` says, with a summary of 50 ticks, and writes a
// stand-in recording so the folder looks as a real front end leaves it.
struct FakeFrontEnd : ExperimentFrontEnd {
  std::function<RunResult(const ExperimentRun&)> ending = [](const ExperimentRun&) {
    RunResult r;
    r.end = RunEnd::Finished;
    r.phase = Phase::TimedOut;
    r.ticks = 50;
    return r;
  };
  std::vector<ExperimentScreen> screens;
  std::vector<double> countdowns;
  std::vector<ExperimentRun> runs;
  ScreenEnd show(const ExperimentScreen& s, double countdown_s, bool) override {
    screens.push_back(s);
    countdowns.push_back(countdown_s);
    return ScreenEnd::Continue;
  }
  RunResult run(const ExperimentRun& r) override {
    runs.push_back(r);
    std::FILE* f = std::fopen(r.recording_path.c_str(), "w");
    std::fclose(f);
    return ending(r);
  }
  /// Test run `index` ends as `e` (no summary); every other as before.
  void end_test_run(int index, RunEnd e) {
    ending = [normal = ending, index, e](const ExperimentRun& r) {
      if (r.info.block != "test" || r.info.run_index != index) return normal(r);
      RunResult x;
      x.end = e;
      return x;
    };
  }
};

ExperimentOptions options(const TempDir& d) {
  ExperimentOptions o;
  o.participant_id = "P01";
  o.out = d.path.string();
  o.enrolment = 0;
  return o;
}

Protocol protocol(const std::string& text = kProtocol) { return parse_protocol(text, "small.toml"); }

std::string clock_now() { return "2026-12-16T17:00:00Z"; }

// A session of the small protocol in a fresh folder, and the fake front end it is run with.
struct SmallExperiment : ::testing::Test {
  TempDir d;
  ExperimentSession session{protocol(), options(d), clock_now};
  FakeFrontEnd fe;
};

TEST_F(SmallExperiment, RunsTheInstructionsTrainingAndTestBlockWithABreakEveryTwoRuns) {
  EXPECT_TRUE(session.run(fe, nullptr));
  ASSERT_EQ(fe.runs.size(), 5u);
  EXPECT_EQ(fe.runs[0].info.block, "training");
  EXPECT_TRUE(fe.runs[0].info.blind);  // practice is as blind as the test block unless the protocol says
  EXPECT_EQ(fe.runs[1].info.block, "test");
  EXPECT_EQ(fe.runs[1].info.run_index, 1);
  EXPECT_EQ(fe.runs[1].info.run_count, 4);
  EXPECT_TRUE(fe.runs[1].info.blind);
  EXPECT_EQ(fe.runs[1].info.participant_id, "P01");
  EXPECT_EQ(fe.runs[1].title.rfind("run 1 of 4 · pathway ", 0), 0u) << fe.runs[1].title;
  EXPECT_EQ(fe.screens.front().lines.front(), "Avoid contact between the ring and the wire.");
  // One break, after the second test run (after the fourth the session is over).
  EXPECT_EQ(std::count(fe.countdowns.begin(), fe.countdowns.end(), 30.0), 1);
  for (const ManifestRun& r : session.manifest().runs) EXPECT_EQ(r.status, RunStatus::Finished);
  // Blind: the screens before test runs never name the method.
  for (const ExperimentScreen& sc : fe.screens)
    for (const std::string& line : sc.lines)
      if (sc.title == "Next run") {
        EXPECT_THAT(line, ::testing::Not(HasSubstr("method")));
      }
}

// Whether `text` names a method as a word ("DFC6", not the "UC" of "INSTRUCTIONS").
bool names_a_method(const std::string& text) {
  for (const Method m : kEveryMethod) {
    const std::string name(method_name(m));
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
      const auto word = [&](std::size_t i) {
        return i < text.size() && std::isalnum(static_cast<unsigned char>(text[i]));
      };
      if ((at == 0 || !word(at - 1)) && !word(at + name.size())) return true;
    }
  }
  return false;
}

std::string screen_text(const ExperimentScreen& s) {
  std::string t = s.title + "\n" + s.prompt + "\n";
  for (const std::string& l : s.lines) t += l + "\n";
  return t;
}

// A blind session names no method on any participant screen, run title or file name; the
// recording's session configuration keeps the method (a replay needs it), and the protocol's
// name and title never reach the participant.
TEST(Experiment, ABlindSessionNamesNoMethodOnScreenOrInFileNames) {
  TempDir d;
  std::string text = kProtocol;
  text.replace(text.find("name = \"small\""), 14, "name = \"DFC6-study\"\ntitle = \"UC against DFC6\"");
  text.replace(text.find("methods = [\"UC\", \"DFC6\"]"), 24, "methods = [\"UC\", \"DFC3T\", \"DFC6C\"]");
  ExperimentSession session(protocol(text), options(d), clock_now);
  FakeFrontEnd fe;
  ASSERT_TRUE(session.run(fe, nullptr));
  ASSERT_EQ(fe.runs.size(), 7u);
  EXPECT_EQ(fe.screens.front().title, "Instructions");
  for (const ExperimentScreen& sc : fe.screens) {
    EXPECT_FALSE(names_a_method(screen_text(sc))) << screen_text(sc);
    EXPECT_THAT(screen_text(sc), ::testing::Not(HasSubstr("study"))) << "the protocol's name";
  }
  std::set<Method> recorded;
  for (const ExperimentRun& r : fe.runs) {
    EXPECT_TRUE(r.blind) << r.info.block;
    EXPECT_TRUE(r.info.blind);
    EXPECT_FALSE(names_a_method(r.title)) << r.title;
    EXPECT_FALSE(names_a_method(fs::path(r.recording_path).filename().string())) << r.recording_path;
    recorded.insert(r.config.method);
  }
  EXPECT_EQ(recorded, (std::set<Method>{Method::UC, Method::DFC3T, Method::DFC6C}));
  for (const fs::directory_entry& e : fs::directory_iterator(session.folder()))
    EXPECT_FALSE(names_a_method(e.path().filename().string())) << e.path();
}

// The protocol says what each block shows: practice may name its method, the test block not;
// the instructions are titled with the participant's title, each screen has one prompt.
TEST(Experiment, APracticeBlockThatIsNotBlindNamesItsMethodAndTheTestBlockDoesNot) {
  TempDir d;
  std::string text = kProtocol;
  text.replace(text.find("[training]"), 10, "participant_title = \"The steady hand\"\n[training]\nblind = false");
  ExperimentSession session(protocol(text), options(d), clock_now);
  FakeFrontEnd fe;
  ASSERT_TRUE(session.run(fe, nullptr));
  EXPECT_EQ(fe.screens.front().kind, ScreenKind::Instructions);
  EXPECT_EQ(fe.screens.front().title, "The steady hand");
  for (const ExperimentScreen& sc : fe.screens) {
    EXPECT_EQ(sc.prompt.empty(), sc.kind == ScreenKind::Break) << sc.title;
    if (!sc.prompt.empty()) {
      EXPECT_THAT(sc.prompt, HasSubstr("Press Space"));
    }
    for (const std::string& l : sc.lines) EXPECT_THAT(l, ::testing::Not(HasSubstr("Press"))) << "the prompt twice";
    if (sc.title == "Practice") {
      EXPECT_THAT(screen_text(sc), HasSubstr("method UC"));
    }
    if (sc.title == "Next run") {
      EXPECT_FALSE(names_a_method(screen_text(sc))) << screen_text(sc);
    }
  }
  EXPECT_FALSE(fe.runs.front().blind);
  EXPECT_TRUE(fe.runs.back().blind);
}

// The terminal names no method unless the operator asked for it (--operator-unblinded).
TEST(Experiment, TheProgressLinesNameTheMethodOnlyForAnUnblindedOperator) {
  for (const bool unblinded : {false, true}) {
    TempDir d;
    ExperimentOptions o = options(d);
    o.operator_unblinded = unblinded;
    ExperimentSession session(protocol(), o, clock_now);
    FakeFrontEnd fe;
    const std::string log_file = (d.path / "log.txt").string();
    std::FILE* log = std::fopen(log_file.c_str(), "w");
    ASSERT_TRUE(session.run(fe, log));
    std::fclose(log);
    const std::string out = read_text_file(log_file, 1 << 20, "the log");
    EXPECT_THAT(out, HasSubstr("test run 1 of 4"));
    EXPECT_EQ(names_a_method(out), unblinded) << out;
  }
}

// The protocol's validity rule: a cell whose loop keeps missing deadlines is run again at most
// max_reruns times, then its last run is kept degraded (counted) or invalid as the protocol says;
// a lost device is never degraded. The manifest says for every run which rule it met or broke.
TEST(Experiment, ACellIsRunAgainAtMostMaxRerunsTimesThenDegradedOrInvalidAsTheProtocolSays) {
  struct Case {
    const char* past;
    bool lost;
    RunStatus last;
  };
  for (const Case c : {Case{"degraded", false, RunStatus::Degraded}, Case{"invalid", false, RunStatus::Invalid},
                       Case{"degraded", true, RunStatus::Invalid}}) {
    SCOPED_TRACE(std::string(c.past) + (c.lost ? ", device lost" : ""));
    TempDir d;
    const std::string text = std::string(kProtocol) +
                             "[validity]\nmax_missed_percent = 0.5\nmax_lateness_p99_us = 300\n" +
                             "max_reruns = 2\npast_max_reruns = \"" + c.past + "\"\n";
    ExperimentSession session(protocol(text), options(d), clock_now);
    FakeFrontEnd fe;
    std::string first_pathway;
    fe.ending = [&](const ExperimentRun& r) {
      RunResult x;
      x.end = RunEnd::Finished;
      x.phase = Phase::TimedOut;
      x.ticks = 10000;
      LoopTimingSummary t;
      t.ticks = 10000;
      t.missed_deadlines = 20;  // 0.2 %: within 0.5 %
      t.lateness_p99_us = 40.0;
      // Test run 1's cell (its pathway and method) breaks the rule every time it is run.
      const bool bad_cell = r.info.block == "test" && (r.info.run_index == 1 || r.info.run_index > 4);
      if (bad_cell) {
        t.missed_deadlines = 100;  // 1 %
        t.device_lost = c.lost;
      }
      x.timing = t;
      return x;
    };
    ASSERT_TRUE(session.run(fe, nullptr));
    const auto& runs = session.manifest().runs;
    std::vector<const ManifestRun*> cell;
    for (const ManifestRun& r : runs)
      if (r.block == "test" && (r.index == 1 || r.rerun_of == 1)) cell.push_back(&r);
    ASSERT_EQ(cell.size(), 3u);  // the run and its two re-runs, no more
    EXPECT_EQ(cell[0]->status, RunStatus::Invalid);
    EXPECT_EQ(cell[1]->status, RunStatus::Invalid);
    EXPECT_EQ(cell[2]->status, c.last);
    EXPECT_THAT(cell[2]->reason, HasSubstr(c.last == RunStatus::Degraded ? "kept, degraded" : "not run again"));
    EXPECT_THAT(cell[2]->reason, HasSubstr("its cell has had its 2 re-runs"));
    EXPECT_THAT(cell[0]->validity, HasSubstr("broke: missed 1.00 % > 0.5 %, lateness p99 40 us <= 300 us"));
    EXPECT_EQ(session.manifest().validity_rule.max_reruns, 2);
    for (const ManifestRun& r : runs)
      if (r.block == "test" && r.index != 1 && r.rerun_of != 1) {
        EXPECT_EQ(r.status, RunStatus::Finished);
        EXPECT_EQ(r.validity, "met: missed 0.20 % <= 0.5 %, lateness p99 40 us <= 300 us");
      }
    // The manifest as written holds the same.
    const Manifest on_disk = parse_manifest(
        read_text_file((fs::path(session.folder()) / "manifest.json").string(), 1 << 20, "m"), "manifest.json");
    EXPECT_EQ(on_disk.version, 3);
    EXPECT_EQ(on_disk.runs.size(), runs.size());
    EXPECT_EQ(on_disk.validity_rule, session.protocol().validity);
  }
}

// The operator's view on the terminal: every run's end is one record (its place, run, pathway,
// status and why, the loop's timing, what comes next), and each thing to act on is a WARNING line
// of its own: a run invalid and queued again, a lost device, a cell's re-runs used up. The
// participant's next screen says only "please call the experimenter"; nothing names a method.
TEST(Experiment, EachRunEndIsOneRecordAndEveryWarningIsShownNotOnlyLogged) {
  TempDir d;
  const std::string text = std::string(kProtocol) + "[validity]\nmax_missed_percent = 0.5\nmax_reruns = 1\n";
  ExperimentSession session(protocol(text), options(d), clock_now);
  struct Recording : FakeFrontEnd {
    std::vector<RunEndRecord> records;
    std::vector<std::size_t> screens_then;  // screens shown before each record
    void run_ended(const RunEndRecord& r) override {
      records.push_back(r);
      screens_then.push_back(screens.size());
    }
  } fe;
  fe.ending = [](const ExperimentRun& r) {
    RunResult x;
    x.end = RunEnd::Finished;
    x.phase = Phase::TimedOut;
    x.ticks = 10000;
    LoopTimingSummary t;
    t.ticks = 10000;
    t.missed_deadlines = 5;  // 0.05 %
    t.lateness_p99_us = 40.0;
    // Test run 1's cell misses 1 % every time; test run 2 loses the device.
    if (r.info.block == "test" && (r.info.run_index == 1 || r.info.run_index == 5)) t.missed_deadlines = 100;
    t.device_lost = r.info.block == "test" && r.info.run_index == 2;
    x.timing = t;
    return x;
  };
  const std::string log_file = (d.path / "log.txt").string();
  std::FILE* log = std::fopen(log_file.c_str(), "w");
  ASSERT_TRUE(session.run(fe, log));
  std::fclose(log);
  const std::string out = read_text_file(log_file, 1 << 20, "the log");
  EXPECT_FALSE(names_a_method(out)) << out;
  std::vector<std::string> records, warnings;
  for (std::size_t a = 0; a < out.size();) {
    const std::size_t b = out.find('\n', a);
    const std::string line = out.substr(a, b - a);
    if (line.rfind("experiment: run ", 0) == 0) records.push_back(line);
    if (line.rfind("WARNING: ", 0) == 0) warnings.push_back(line);
    a = b + 1;
  }
  // 1 practice run, 4 test runs, a re-run of test run 1 (degraded) and of test run 2.
  ASSERT_EQ(session.manifest().runs.size(), 7u);
  ASSERT_EQ(records.size(), 7u) << out;
  ASSERT_EQ(fe.records.size(), 7u);
  for (const std::string& r : records) {
    EXPECT_THAT(r, ::testing::MatchesRegex("experiment: run [1-7]/[5-7] · (practice run|test run) [0-9]+ of [0-9]+ · "
                                           "pathway [a-z0-9]+: [a-z-]+.* · loop missed [0-9.]+ %, p99 [0-9]+ us · "
                                           "next: .+"));
  }
  EXPECT_THAT(records[1], HasSubstr("test run 1 of 5 · pathway"));  // its re-run counted
  EXPECT_THAT(records[1], HasSubstr(": invalid (missed 1.00 % > 0.5 %) · loop missed 1.00 %, p99 40 us · next: "));
  EXPECT_THAT(records.back(), HasSubstr("next: end of session"));
  ASSERT_EQ(warnings.size(), 4u) << out;
  EXPECT_THAT(warnings[0], ::testing::MatchesRegex("WARNING: test run 1 of 5 · pathway [12] is invalid \\(missed 1.00 "
                                                   "% > 0.5 %\\): queued again as test run 5 of 5"));
  EXPECT_THAT(warnings[1], HasSubstr("WARNING: the device was lost during test run 2 of 6"));
  EXPECT_THAT(warnings[2], HasSubstr("is invalid (the device was lost): queued again as test run 6 of 6"));
  EXPECT_THAT(warnings[3], HasSubstr("test run 5 of 6 · pathway"));
  EXPECT_THAT(warnings[3], HasSubstr("is degraded (missed 1.00 % > 0.5 %): its cell's 1 re-runs are used up"));
  // The screen after a run with a warning calls the experimenter; the others do not.
  for (std::size_t k = 0; k < fe.records.size(); ++k) {
    if (fe.screens_then[k] >= fe.screens.size()) continue;  // the last run: no screen after it
    const std::string next = screen_text(fe.screens[fe.screens_then[k]]);
    EXPECT_EQ(next.find(kCallTheExperimenter) != std::string::npos, !fe.records[k].warnings.empty()) << next;
    EXPECT_FALSE(names_a_method(next)) << next;
  }
  EXPECT_EQ(fe.records[1].status, RunStatus::Invalid);
  EXPECT_TRUE(fe.records[1].timed);
  EXPECT_DOUBLE_EQ(fe.records[1].missed_percent, 1.0);
}

TEST(Experiment, TheLatenessLimitBreaksTheRuleToo) {
  RunSummary s;
  s.timing = LoopTimingSummary{};
  s.timing->ticks = 10000;
  s.timing->lateness_p99_us = 620.0;
  const ValidityRule rule{0.5, 500.0, 2, PastMaxReruns::Degraded};
  const ValidityCheck c = check_validity(s, rule);
  EXPECT_TRUE(c.judged);
  EXPECT_TRUE(c.timing_broken);
  EXPECT_EQ(c.reason, "the haptic loop's lateness p99 was 620 us (more than 500 us)");
  EXPECT_EQ(c.summary, "broke: missed 0.00 % <= 0.5 %, lateness p99 620 us > 500 us");
  s.timing.reset();
  EXPECT_FALSE(check_validity(s, rule).judged);
  EXPECT_EQ(check_validity(s, rule).summary, "");
}

// 7 of 30,000 is 0.0233 %: beside a 0.02 % limit it is said with the digit that tells them apart.
TEST(Experiment, AMissedShareJustOverTheLimitIsNotPrintedAsTheLimit) {
  RunSummary s;
  s.timing = LoopTimingSummary{};
  s.timing->ticks = 30000;
  s.timing->missed_deadlines = 7;
  const ValidityRule rule{0.02, 500.0, 2, PastMaxReruns::Degraded};
  const ValidityCheck c = check_validity(s, rule);
  EXPECT_EQ(c.summary, "broke: missed 0.023 % > 0.02 %, lateness p99 0 us <= 500 us");
  EXPECT_EQ(c.reason, "the haptic loop missed 7 of 30000 deadlines (0.023 %, more than 0.02 %)");
  s.timing->missed_deadlines = 6;  // 0.02 % exactly: met, and said so
  EXPECT_EQ(check_validity(s, rule).summary, "met: missed 0.02 % <= 0.02 %, lateness p99 0 us <= 500 us");
}

TEST_F(SmallExperiment, AnAbortedRunIsKeptMarkedAndRunAgainAtTheEndOfItsBlock) {
  fe.end_test_run(2, RunEnd::Aborted);
  EXPECT_TRUE(session.run(fe, nullptr));
  const auto& runs = session.manifest().runs;
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[2].status, RunStatus::Aborted);
  EXPECT_EQ(runs[2].reason, "aborted by the operator");
  EXPECT_TRUE(fs::exists(fs::path(session.folder()) / runs[2].recording));
  EXPECT_EQ(runs.back().rerun_of, 2);
  EXPECT_EQ(runs.back().index, 5);
  EXPECT_EQ(runs.back().pathway, runs[2].pathway);
  EXPECT_EQ(runs.back().method, runs[2].method);
  EXPECT_EQ(runs.back().status, RunStatus::Finished);
}

TEST_F(SmallExperiment, ALostDeviceOrMissedDeadlinesMakeARunInvalid) {
  RunSummary s;
  EXPECT_EQ(invalid_reason(s), std::nullopt);  // no haptic loop: nothing to hold against it
  s.timing = LoopTimingSummary{};
  s.timing->ticks = 10000;
  s.timing->missed_deadlines = 10;  // 0.1 %: still valid
  EXPECT_EQ(invalid_reason(s), std::nullopt);
  s.timing->missed_deadlines = 11;
  EXPECT_THAT(invalid_reason(s).value_or(""), HasSubstr("missed 11 of 10000 deadlines"));
  s.timing->missed_deadlines = 0;
  s.timing->device_lost = true;
  EXPECT_EQ(invalid_reason(s), "the device was lost");

  const auto normal = fe.ending;
  fe.ending = [&](const ExperimentRun& r) {
    RunResult x = normal(r);
    if (r.info.block == "test" && r.info.run_index == 1) x.timing = s.timing;
    return x;
  };
  EXPECT_TRUE(session.run(fe, nullptr));
  EXPECT_EQ(session.manifest().runs[1].status, RunStatus::Invalid);
  EXPECT_EQ(session.manifest().runs[1].reason, "the device was lost");
  EXPECT_EQ(session.manifest().runs.back().rerun_of, 1);
}

TEST(Experiment, AQuitStopsTheSessionAndResumeFinishesIt) {
  TempDir d;
  {
    ExperimentSession s(protocol(), options(d), clock_now);
    FakeFrontEnd fe;
    fe.end_test_run(3, RunEnd::Quit);
    EXPECT_FALSE(s.run(fe, nullptr));
    EXPECT_EQ(fe.runs.size(), 4u);
  }
  ExperimentOptions o = options(d);
  o.resume = true;
  o.enrolment.reset();
  ExperimentSession s(protocol(), o, clock_now);
  FakeFrontEnd fe;
  EXPECT_TRUE(s.run(fe, nullptr));
  // Test run 4, then the re-run of 3.
  ASSERT_EQ(fe.runs.size(), 2u);
  EXPECT_EQ(fe.runs[0].info.run_index, 4);
  EXPECT_EQ(fe.runs[1].info.run_index, 5);
  EXPECT_EQ(s.manifest().runs[3].reason, "the operator quit during the run");
}

TEST(Experiment, TrainingByTimeRepeatsThePracticeRunUntilItsTimeHasPassed) {
  TempDir d;
  std::string text = kProtocol;
  text.replace(text.find("runs = 1"), 8, "seconds = 0.12");
  ExperimentSession s(protocol(text), options(d), clock_now);
  FakeFrontEnd fe;  // every run lasts 50 ticks = 0.05 s
  EXPECT_TRUE(s.run(fe, nullptr));
  int training = 0;
  for (const ManifestRun& r : s.manifest().runs) training += r.block == "training";
  EXPECT_EQ(training, 3);  // 0.05, 0.10, 0.15 s ≥ 0.12 s
}

TEST(Experiment, RefusesAFolderThatHoldsAnotherSessionOrNoSession) {
  TempDir d;
  ExperimentOptions o = options(d);
  { ExperimentSession s(protocol(), o, clock_now); }
  EXPECT_THAT([&] { ExperimentSession s(protocol(), o, clock_now); },
              ThrowsMessage<InputError>(HasSubstr("add --resume to continue it")));
  o.participant_id = "P02";
  o.resume = true;
  EXPECT_THAT([&] { ExperimentSession s(protocol(), o, clock_now); },
              ThrowsMessage<InputError>(HasSubstr("no session to resume")));
  o.resume = false;
  o.enrolment.reset();
  EXPECT_THAT([&] { ExperimentSession s(protocol(), o, clock_now); },
              ThrowsMessage<InputError>(HasSubstr("--enrolment: required")));
  o.participant_id = "P 1";
  EXPECT_THAT([&] { ExperimentSession s(protocol(), o, clock_now); },
              ThrowsMessage<InputError>(HasSubstr("--participant-id 'P 1'")));
}

ExperimentOptions resume_options(const TempDir& d) {
  ExperimentOptions o = options(d);
  o.resume = true;
  o.enrolment.reset();
  return o;
}

TEST(Experiment, ASecondProcessOnTheFolderIsRefusedNamingTheHoldersPid) {
  TempDir d;
  ExperimentSession first(protocol(), options(d), clock_now);
  // A second session of the folder while the first is open: a resume, or a new one.
  const std::string holder = "is in use by another process (PID " + std::to_string(::getpid()) + ")";
  EXPECT_THAT([&] { ExperimentSession s(protocol(), resume_options(d), clock_now); },
              ThrowsMessage<InputError>(HasSubstr(first.folder() + ": " + holder)));
  EXPECT_THAT([&] { ExperimentSession s(protocol(), options(d), clock_now); },
              ThrowsMessage<InputError>(HasSubstr(holder)));
}

TEST_F(SmallExperiment, AReRunMeetsTheSameWireAsTheRunItReplaces) {
  ExperimentSession& s = session;
  fe.end_test_run(2, RunEnd::Aborted);
  EXPECT_TRUE(s.run(fe, nullptr));
  ASSERT_EQ(fe.runs.size(), 6u);
  const ExperimentRun& aborted = fe.runs[2];
  const ExperimentRun& again = fe.runs.back();
  ASSERT_EQ(again.info.run_index, 5);
  EXPECT_EQ(again.config.seed, aborted.config.seed);
  EXPECT_EQ(s.manifest().runs.back().seed, s.manifest().runs[2].seed);
  // Every other run its own wire.
  EXPECT_NE(fe.runs[1].config.seed, aborted.config.seed);
  EXPECT_NE(fe.runs[3].config.seed, aborted.config.seed);
}

TEST(Experiment, ARunThatFailsToStartIsFailedToStartNotCutOff) {
  TempDir d;
  {
    ExperimentSession s(protocol(), options(d), clock_now);
    FakeFrontEnd fe;
    // Test run 1: the front end reports that it could not begin; run 2: it throws before recording.
    fe.ending = [normal = fe.ending](const ExperimentRun& r) {
      if (r.info.block != "test" || r.info.run_index != 1) return normal(r);
      RunResult x;
      x.end = RunEnd::Failed;
      x.message = "the device did not answer";
      return x;
    };
    EXPECT_FALSE(s.run(fe, nullptr));
    EXPECT_EQ(s.manifest().runs[1].status, RunStatus::FailedToStart);
    EXPECT_EQ(s.manifest().runs[1].reason, "could not start: the device did not answer");
  }
  struct Throwing : FakeFrontEnd {
    RunResult run(const ExperimentRun& r) override {
      if (r.info.run_index == 2) throw InputError("/dev/x: cannot open the device");
      return FakeFrontEnd::run(r);
    }
  } fe;
  {
    ExperimentSession s(protocol(), resume_options(d), clock_now);
    EXPECT_THAT([&] { s.run(fe, nullptr); }, ThrowsMessage<InputError>(HasSubstr("cannot open the device")));
  }
  ExperimentSession s(protocol(), resume_options(d), clock_now);
  const ManifestRun& second = s.manifest().runs[2];
  EXPECT_EQ(second.index, 2);
  EXPECT_EQ(second.status, RunStatus::FailedToStart);
  EXPECT_EQ(second.reason, "could not start: /dev/x: cannot open the device");
  EXPECT_EQ(second.recording, "");
  for (const ManifestRun& r : s.manifest().runs) EXPECT_NE(r.status, RunStatus::CutOff) << r.index;
}

TEST(Experiment, TrainingByTimeIsBoundedHoweverShortTheRuns) {
  TempDir d;
  std::string text = kProtocol;
  text.replace(text.find("runs = 1"), 8, "seconds = 1.0");
  ExperimentSession s(protocol(text), options(d), clock_now);
  FakeFrontEnd fe;
  // Every practice run ends at once (0 ticks): the time never passes.
  fe.ending = [normal = fe.ending, &fe](const ExperimentRun& r) {
    if (fe.runs.size() > 2000) throw std::runtime_error("unbounded practice");
    RunResult x = normal(r);
    if (r.info.block == "training") x.ticks = 0;
    return x;
  };
  EXPECT_TRUE(s.run(fe, nullptr));
  int training = 0;
  for (const ManifestRun& r : s.manifest().runs) training += r.block == "training";
  EXPECT_EQ(training, kMaxProtocolRuns - 4);
}

TEST(Experiment, ProtocolsAreCheckedWholeBeforeTheFolderIsMade) {
  TempDir d;
  std::string text = kProtocol;
  // Pathway 1 and its own file: the same pathway twice.
  const std::string two = "pathways = [\"1\", \"2\"]";
  text.replace(text.find(two), two.size(),
               "pathways = [\"1\", \"" + std::string(sh::test::source_dir()) + "/assets/pathways/01.toml\"]");
  EXPECT_THAT([&] { ExperimentSession s(protocol(text), options(d), clock_now); },
              ThrowsMessage<InputError>(HasSubstr("test.pathways[1]")));
  EXPECT_TRUE(fs::is_empty(d.path));
}

// A session of the small protocol run to the end by the dry run's front end: real recordings.
struct RecordedSession : ::testing::Test {
  TempDir d;
  fs::path folder;
  void SetUp() override {
    ExperimentSession s(protocol(), options(d), clock_now);
    DryRunFrontEnd fe(0, 1);
    ASSERT_TRUE(s.run(fe, nullptr));
    folder = s.folder();
  }
  // The manifest as a kill during test run `index` leaves it: that run running, the later ones pending.
  void cut_at(int index) {
    nlohmann::json m = nlohmann::json::parse(read_text_file((folder / "manifest.json").string(), 1 << 20));
    nlohmann::json runs = nlohmann::json::array();
    for (auto r : m["runs"]) {
      const bool later = r["block"] == "test" && r["index"].get<int>() >= index;
      if (later && r["index"] != index && !r["recording"].get<std::string>().empty())
        fs::remove(folder / r["recording"].get<std::string>());
      if (later && r["rerun_of"] != 0) continue;  // a re-run an earlier resume scheduled
      if (later) {
        r["status"] = r["index"] == index ? "running" : "pending";
        r["utc_end"] = "";
        r["duration_s"] = 0.0;
        if (r["index"] != index) r["recording"] = "";
      }
      runs.push_back(r);
    }
    m["runs"] = runs;
    std::ofstream(folder / "manifest.json") << m.dump(2);
  }
  Manifest resume() { return ExperimentSession(protocol(), resume_options(d), clock_now).manifest(); }
};

TEST_F(RecordedSession, ResumeFinishesARunningRunWhoseRecordingIsComplete) {
  cut_at(3);
  const std::string bytes = read_text_file((folder / "test-03.shreplay").string(), 1 << 30);
  const Manifest m = resume();
  ASSERT_EQ(m.runs.size(), 5u);  // not run again
  EXPECT_EQ(m.runs[3].status, RunStatus::Finished);
  EXPECT_EQ(m.runs[3].recording, "test-03.shreplay");
  EXPECT_DOUBLE_EQ(m.runs[3].duration_s, 0.05);
  EXPECT_EQ(read_text_file((folder / "test-03.shreplay").string(), 1 << 30), bytes);
}

TEST_F(RecordedSession, ResumeRenamesACompletePartialIntoPlaceAndFinishesIt) {
  cut_at(3);
  fs::rename(folder / "test-03.shreplay", folder / "test-03.shreplay.partial");
  const Manifest m = resume();
  ASSERT_EQ(m.runs.size(), 5u);
  EXPECT_EQ(m.runs[3].status, RunStatus::Finished);
  EXPECT_EQ(m.runs[3].recording, "test-03.shreplay");
  EXPECT_TRUE(fs::exists(folder / "test-03.shreplay"));
  EXPECT_FALSE(fs::exists(folder / "test-03.shreplay.partial"));
}

TEST_F(RecordedSession, ResumeMarksACutEmptyOrMissingRecordingAsSuchAndRunsItAgain) {
  const std::string whole = read_text_file((folder / "test-03.shreplay").string(), 1 << 30);
  const struct {
    std::string partial;  // the .partial's bytes, or "none" for no file at all
    std::string recording, reason;
  } cases[] = {
      {whole.substr(0, whole.size() - 40), "test-03.shreplay.partial", "cut off: the session stopped during the run"},
      {"", "test-03.shreplay.partial", "cut off before any of the run was recorded: test-03.shreplay.partial is empty"},
      {"none", "", "cut off before its recording began: no file on disk"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.reason);
    cut_at(3);
    fs::remove(folder / "test-03.shreplay");
    fs::remove(folder / "test-03.shreplay.partial");
    if (c.partial != "none") std::ofstream(folder / "test-03.shreplay.partial", std::ios::binary) << c.partial;
    const Manifest m = resume();
    ASSERT_EQ(m.runs.size(), 6u);
    EXPECT_EQ(m.runs[3].status, RunStatus::CutOff);
    EXPECT_EQ(m.runs[3].recording, c.recording);
    EXPECT_THAT(m.runs[3].reason, HasSubstr(c.reason));
    EXPECT_EQ(m.runs.back().rerun_of, 3);
    EXPECT_EQ(m.runs.back().seed, m.runs[3].seed);
  }
}

TEST(Experiment, ResumeRefusesAnEditedPathwayFileNamingIt) {
  // The small protocol with a pathway file of its own.
  TempDir d2;
  const fs::path pathway = d2.path / "mine.toml";
  std::string spec = read_text_file(std::string(sh::test::source_dir()) + "/assets/pathways/02.toml", 1 << 20);
  std::ofstream(pathway) << spec;
  std::string text = kProtocol;
  text.replace(text.find("\"2\"]"), 4, "\"" + pathway.string() + "\"]");
  { ExperimentSession s(protocol(text), options(d2), clock_now); }
  std::ofstream(pathway, std::ios::app) << "# edited\n";
  EXPECT_THAT([&] { ExperimentSession s(protocol(text), resume_options(d2), clock_now); },
              ThrowsMessage<InputError>(HasSubstr("test.pathways[1], the pathway " + pathway.string() +
                                                  ", has changed since the session began")));
}

TEST_F(RecordedSession, AVersion1ManifestIsResumedWithTheSeedsItGaveItsRuns) {
  cut_at(3);
  nlohmann::json m = nlohmann::json::parse(read_text_file((folder / "manifest.json").string(), 1 << 20));
  const Protocol p = protocol();
  m["version"] = 1;
  m["protocol_hash"] = p.hash;  // version 1 hashed the protocol's own file alone
  m.erase("protocol_files");
  m.erase("validity_rule");
  for (auto& r : m["runs"]) r.erase("seed"), r.erase("validity");
  std::ofstream(folder / "manifest.json") << m.dump(2);
  const Manifest back = resume();
  EXPECT_EQ(back.runs[3].status, RunStatus::Finished);
  for (const ManifestRun& r : back.runs)
    EXPECT_EQ(r.seed, run_seed(p.seed, back.enrolment, r.block, r.index)) << r.block << r.index;
  const Manifest saved = parse_manifest(read_text_file((folder / "manifest.json").string(), 1 << 20), "m");
  EXPECT_EQ(saved.version, 3);
  EXPECT_EQ(saved.validity_rule, p.validity);  // the protocol's rule, from the resume on
}

// A version 2 manifest (no rule, no verdicts) is resumed and saved as version 3 with the rule.
TEST_F(RecordedSession, AVersion2ManifestIsResumedAndGainsTheProtocolsRule) {
  cut_at(3);
  nlohmann::json m = nlohmann::json::parse(read_text_file((folder / "manifest.json").string(), 1 << 20));
  m["version"] = 2;
  m.erase("validity_rule");
  for (auto& r : m["runs"]) r.erase("validity");
  std::ofstream(folder / "manifest.json") << m.dump(2);
  const Manifest back = resume();
  EXPECT_EQ(back.runs[3].status, RunStatus::Finished);
  EXPECT_EQ(back.validity_rule, protocol().validity);
  EXPECT_EQ(parse_manifest(read_text_file((folder / "manifest.json").string(), 1 << 20), "m").version, 3);
}

// Issue 32 item 14: SIGINT in the window's countdown ended the run before its recording was begun,
// and the manifest still named test-NN.shreplay, a file that never existed.
TEST(Experiment, ARunEndedBeforeItsRecordingBeganNamesNoRecording) {
  // Test run 2 is quit in its countdown: nothing is written.
  struct QuitInTheCountdown : FakeFrontEnd {
    RunResult run(const ExperimentRun& r) override {
      if (r.info.block != "test" || r.info.run_index != 2) return FakeFrontEnd::run(r);
      runs.push_back(r);
      RunResult x;
      x.end = RunEnd::Quit;
      return x;
    }
  };
  TempDir d;
  ExperimentSession s(protocol(), options(d), clock_now);
  QuitInTheCountdown fe;
  EXPECT_FALSE(s.run(fe, nullptr));
  const ManifestRun& quit = s.manifest().runs[2];
  EXPECT_EQ(quit.status, RunStatus::Aborted);
  EXPECT_EQ(quit.recording, "");
  EXPECT_FALSE(fs::exists(fs::path(s.folder()) / "test-02.shreplay"));
  // Every recording the manifest names is on disk.
  for (const ManifestRun& r : s.manifest().runs) {
    if (!r.recording.empty()) {
      EXPECT_TRUE(fs::exists(fs::path(s.folder()) / r.recording)) << r.recording;
    }
  }
}

}  // namespace
}  // namespace sh

namespace sh {
namespace {

constexpr const char* kFormsProtocol = R"(
[forms]
consent = "You may stop at any time."
[[forms.information]]
id = "handedness"
prompt = "Which hand do you write with?"
choices = ["left", "right"]
[[forms.questionnaire]]
id = "tlx"
after = "test-run"
nasa_tlx = true
[[forms.questionnaire]]
id = "end"
after = "test-block"
[[forms.questionnaire.likert]]
id = "enjoy"
prompt = "I enjoyed it."
points = 5
labels = ["no", "yes"]
)";

// Answers as a test chooses: the scripted answer, or quit at the Nth question asked, or decline.
struct FormsFrontEnd : FakeFrontEnd {
  std::vector<FormQuestion> asked;
  long quit_at = -1;  // the index in `asked` at which to quit
  bool decline = false;
  std::optional<int> ask(const FormQuestion& q, int scripted) override {
    asked.push_back(q);
    if (static_cast<long>(asked.size()) - 1 == quit_at) return std::nullopt;
    if (q.form == "consent") return decline ? 1 : 0;
    return scripted;
  }
};

Protocol forms_protocol() { return protocol(std::string(kProtocol) + kFormsProtocol); }

std::vector<std::string> answer_lines(const fs::path& folder) {
  std::vector<std::string> lines;
  std::ifstream f(folder / kAnswersFileName);
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  return lines;
}

TEST(ExperimentForms, ConsentAndInformationFirstThenATlxAfterEachTestRunAndOneAfterTheBlock) {
  TempDir d;
  ExperimentSession s(forms_protocol(), options(d), clock_now);
  FormsFrontEnd fe;
  ASSERT_TRUE(s.run(fe, nullptr));
  ASSERT_GE(fe.asked.size(), 2u);
  EXPECT_EQ(fe.asked[0].form, "consent");
  EXPECT_EQ(fe.asked[1].form, "information");
  // consent, information, 4 test runs x 6 subscales, the block's one item.
  EXPECT_EQ(fe.asked.size(), 1u + 1u + 4u * 6u + 1u);
  const std::vector<AnswerRecord>& a = s.answers().records();
  ASSERT_EQ(a.size(), 1u + 1u + 4u + 1u);
  EXPECT_EQ(a[2].form, "tlx");
  EXPECT_EQ(a[2].after, "test-01");
  EXPECT_EQ(a[5].after, "test-04");
  EXPECT_EQ(a[6].form, "end");
  EXPECT_EQ(a[6].after, "block:test");
  EXPECT_EQ(a[2].answers.size(), 6u);
  // The file says the same, line by line.
  EXPECT_EQ(parse_answers(test::slurp(fs::path(s.folder()) / kAnswersFileName), "a"), a);
  // The training run has no questionnaire: the protocol names test runs.
  for (const AnswerRecord& r : a) EXPECT_EQ(r.after.find("training"), std::string::npos);
  // The same seed and enrolment: the same answers in another folder.
  TempDir d2;
  ExperimentSession again(forms_protocol(), options(d2), clock_now);
  FormsFrontEnd fe2;
  ASSERT_TRUE(again.run(fe2, nullptr));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(again.answers().records()[i].answers, a[i].answers);
}

TEST(ExperimentForms, ADeclinedConsentIsRecordedAndNothingMoreIsWritten) {
  TempDir d;
  {
    ExperimentSession s(forms_protocol(), options(d), clock_now);
    FormsFrontEnd fe;
    fe.decline = true;
    EXPECT_FALSE(s.run(fe, nullptr));
    EXPECT_TRUE(s.declined());
    EXPECT_TRUE(fe.runs.empty());
    EXPECT_EQ(fe.asked.size(), 1u);  // not even the information step
    for (const ManifestRun& r : s.manifest().runs) EXPECT_EQ(r.status, RunStatus::Pending);
  }
  const fs::path folder = d.path / "small" / "P01";
  const std::vector<std::string> lines = answer_lines(folder);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_THAT(lines[0], HasSubstr(R"("consent":"declined")"));
  // Nothing but the declined record (and the lock the session held): no manifest, no recording.
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(folder)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"answers.jsonl", ".session.lock"}));
  // A resume, or a new session, is refused before anything is touched: the participant said no.
  ExperimentOptions o = options(d);
  o.resume = true;
  EXPECT_THAT([&] { ExperimentSession(forms_protocol(), o, clock_now); },
              ThrowsMessage<InputError>(HasSubstr("declined consent")));
  EXPECT_THAT([&] { ExperimentSession(forms_protocol(), options(d), clock_now); },
              ThrowsMessage<InputError>(HasSubstr("declined consent")));
  EXPECT_FALSE(fs::exists(folder / "manifest.json"));
  EXPECT_EQ(answer_lines(folder), lines);
}

// A kill after the declined record, before the session's files went: they are there again (the
// manifest as the session began), and the next command removes them as it refuses.
TEST(ExperimentForms, ASessionLeftByAKillAfterADeclineIsRemovedAsItIsRefused) {
  TempDir d;
  const fs::path folder = d.path / "small" / "P01";
  std::string manifest;
  {
    ExperimentSession s(forms_protocol(), options(d), clock_now);
    manifest = test::slurp(folder / "manifest.json");
    FormsFrontEnd fe;
    fe.decline = true;
    EXPECT_FALSE(s.run(fe, nullptr));
  }
  std::ofstream(folder / "manifest.json") << manifest;
  ExperimentOptions o = options(d);
  o.resume = true;
  EXPECT_THAT([&] { ExperimentSession(forms_protocol(), o, clock_now); },
              ThrowsMessage<InputError>(HasSubstr("declined consent")));
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(folder)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"answers.jsonl", ".session.lock"}));
}

// The session found beside a declined record is another participant's (a folder copied or
// renamed): refused, and nothing of theirs is removed.
TEST(ExperimentForms, ADeclineNeverRemovesAnotherParticipantsSession) {
  TempDir d;
  const fs::path folder = d.path / "small" / "P01";
  {
    ExperimentSession s(forms_protocol(), options(d), clock_now);
    FormsFrontEnd fe;
    fe.decline = true;
    EXPECT_FALSE(s.run(fe, nullptr));
  }
  // P02's session, begun in a folder of its own, its manifest then put in P01's.
  TempDir other;
  ExperimentOptions o2 = options(other);
  o2.participant_id = "P02";
  { ExperimentSession s(forms_protocol(), o2, clock_now); }
  const std::string theirs = test::slurp(other.path / "small" / "P02" / "manifest.json");
  ASSERT_THAT(theirs, HasSubstr(R"("P02")"));
  std::ofstream(folder / "manifest.json") << theirs;
  std::ofstream(folder / "DRY-RUN") << "P02's marker\n";
  for (const bool resume : {false, true}) {
    ExperimentOptions o = options(d);
    o.resume = resume;
    EXPECT_THAT([&] { ExperimentSession(forms_protocol(), o, clock_now); },
                ThrowsMessage<InputError>(
                    HasSubstr("manifest.json: holds participant P02's session, not P01's, who declined consent: "
                              "left as it is")));
    EXPECT_EQ(test::slurp(folder / "manifest.json"), theirs);
    EXPECT_TRUE(fs::exists(folder / "DRY-RUN"));
  }
}

// A quit (or a kill) before the consent is answered leaves a session to resume, which asks it.
TEST(ExperimentForms, ASessionStoppedBeforeItsConsentResumesAndAsksIt) {
  TempDir d;
  {
    ExperimentSession s(forms_protocol(), options(d), clock_now);
    FormsFrontEnd fe;
    fe.quit_at = 0;
    EXPECT_FALSE(s.run(fe, nullptr));
  }
  EXPECT_TRUE(answer_lines(d.path / "small" / "P01").empty());
  ExperimentOptions o = options(d);
  o.resume = true;
  ExperimentSession s(forms_protocol(), o, clock_now);
  FormsFrontEnd fe;
  EXPECT_TRUE(s.run(fe, nullptr));
  ASSERT_FALSE(fe.asked.empty());
  EXPECT_EQ(fe.asked.front().form, "consent");
}

// Quit in the middle of the second TLX: nothing of it is written; on resume it is asked again
// from its first item, and every other form is asked once.
TEST(ExperimentForms, AQuestionnaireCutOffIsAskedAgainFromItsFirstItemOnResume) {
  TempDir d;
  std::vector<AnswerRecord> before;
  {
    ExperimentSession s(forms_protocol(), options(d), clock_now);
    FormsFrontEnd fe;
    fe.quit_at = 2 + 6 + 3;  // consent, information, the first TLX, then the 4th item of the second
    EXPECT_FALSE(s.run(fe, nullptr));
    before = s.answers().records();
    ASSERT_EQ(before.size(), 3u);
    EXPECT_EQ(before[2].after, "test-01");
  }
  ExperimentOptions o = options(d);
  o.resume = true;
  ExperimentSession s(forms_protocol(), o, clock_now);
  FormsFrontEnd fe;
  ASSERT_TRUE(s.run(fe, nullptr));
  ASSERT_FALSE(fe.asked.empty());
  EXPECT_EQ(fe.asked[0].form, "tlx");
  EXPECT_EQ(fe.asked[0].item, "mental");  // from its first item
  const std::vector<AnswerRecord>& a = s.answers().records();
  ASSERT_EQ(a.size(), 7u);
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(a[i], before[i]);
  EXPECT_EQ(a[3].after, "test-02");
  std::set<std::pair<std::string, std::string>> keys;
  for (const AnswerRecord& r : a) EXPECT_TRUE(keys.insert({r.form, r.after}).second) << r.form << " " << r.after;
}

}  // namespace
}  // namespace sh
