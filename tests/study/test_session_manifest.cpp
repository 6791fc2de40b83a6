// The session manifest: it round-trips, refuses what this program would not write, and schedules
// re-runs at the end of their block.
#include "steadyhand/study/session_manifest.hpp"

#include "steadyhand/base/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace sh {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

Manifest two_blocks() {
  Manifest m;
  m.protocol = "paper";
  m.protocol_hash = "0123456789abcdef";
  m.participant_id = "P03";
  m.order = "random";
  const auto add = [&](const char* block, int i, std::string pathway, Method method) {
    ManifestRun r;
    r.block = block;
    r.index = i;
    r.pathway = std::move(pathway);
    r.method = method;
    r.timeout_s = 60.0;
    m.runs.push_back(r);
  };
  for (int i = 1; i <= 2; ++i) add("training", i, "practice", Method::UC);
  for (int i = 1; i <= 3; ++i) add("test", i, std::to_string(i), Method::DFC6);
  return m;
}

TEST(SessionManifest, RoundTripsExactly) {
  Manifest m = two_blocks();
  m.runs[0].seed = 0xfedcba9876543210ULL;  // above 2^63: a seed is unsigned
  m.protocol_files = {{"protocol", "p.toml", "0123456789abcdef"},
                      {"test.pathways[0]", "/x/1.toml", "fedcba9876543210"}};
  m.runs[0].status = RunStatus::Finished;
  m.runs[0].recording = "training-01.shreplay";
  m.runs[0].utc_start = "2026-12-16T17:02:13Z";
  m.runs[0].duration_s = 12.345;
  const std::string j = manifest_json(m);
  EXPECT_EQ(manifest_json(parse_manifest(j, "manifest.json")), j);
}

TEST(SessionManifest, ARerunGoesToTheEndOfItsBlockWithTheNextIndex) {
  Manifest m = two_blocks();
  m.runs[0].status = RunStatus::Aborted;
  schedule_rerun(m, 0);
  ASSERT_EQ(m.runs.size(), 6u);
  EXPECT_EQ(m.runs[2].block, "training");
  EXPECT_EQ(m.runs[2].index, 3);
  EXPECT_EQ(m.runs[2].rerun_of, 1);
  EXPECT_EQ(m.runs[2].status, RunStatus::Pending);
  EXPECT_EQ(run_label(m, 2), "practice run 3 of 3");
  m.runs[4].status = RunStatus::Invalid;
  schedule_rerun(m, 4);
  EXPECT_EQ(m.runs.back().index, 4);
  EXPECT_EQ(m.runs.back().rerun_of, 2);
  EXPECT_EQ(run_label(m, 3), "run 1 of 4");
}

TEST(SessionManifest, TheNextRunIsTheFirstPendingOrRunningOne) {
  Manifest m = two_blocks();
  EXPECT_EQ(next_run(m), 0u);
  m.runs[0].status = RunStatus::Finished;
  m.runs[1].status = RunStatus::Running;
  EXPECT_EQ(next_run(m), 1u);
  for (ManifestRun& r : m.runs) r.status = RunStatus::Finished;
  EXPECT_EQ(next_run(m), std::nullopt);
}

TEST(SessionManifest, RefusesUnknownKeysStatusesAndPathsOutsideTheFolder) {
  const std::string j = manifest_json(two_blocks());
  std::string extra = j;
  extra.insert(extra.find("\"runs\""), "\"colour\": 1, ");
  EXPECT_THAT([&] { parse_manifest(extra, "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("m.json: unknown key 'colour'")));
  std::string status = j;
  status.replace(status.find("\"pending\""), 9, "\"done\"");
  EXPECT_THAT([&] { parse_manifest(status, "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("m.json: runs[0]: unknown status 'done'")));
  std::string path = j;
  path.replace(path.find("\"recording\": \"\""), 15, "\"recording\": \"../x\"");
  EXPECT_THAT([&] { parse_manifest(path, "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("is not a file name in the session folder")));
  // Not JSON: the file, line and column, in this program's words (not nlohmann's tag).
  EXPECT_THAT([&] { parse_manifest("{", "m.json"); },
              ThrowsMessage<InputError>(StartsWith("m.json:1: column 2: not a valid manifest: not valid JSON (")));
  EXPECT_THAT([&] { parse_manifest("{\n  \"format\": 1,\n}\n", "m.json"); },
              ThrowsMessage<InputError>(StartsWith("m.json:3: column 1: not a valid manifest: not valid JSON (")));
  EXPECT_THAT([&] { parse_manifest("{", "m.json"); }, ThrowsMessage<InputError>(Not(HasSubstr("json.exception"))));
}

TEST(SessionManifest, ParticipantIdsAreShortAndPlain) {
  EXPECT_TRUE(valid_participant_id("P03"));
  EXPECT_TRUE(valid_participant_id("lab-2_subject-17"));
  EXPECT_FALSE(valid_participant_id(""));
  EXPECT_FALSE(valid_participant_id("../P03"));
  EXPECT_FALSE(valid_participant_id("P 03"));
  EXPECT_FALSE(valid_participant_id(std::string(33, 'a')));
}

TEST(SessionManifest, AReRunKeepsTheSeedOfTheRunItRepeats) {
  Manifest m = two_blocks();
  m.runs[3].seed = 77;
  m.runs[3].status = RunStatus::CutOff;
  ASSERT_TRUE(schedule_rerun(m, 3));
  EXPECT_EQ(m.runs.back().rerun_of, 2);
  EXPECT_EQ(m.runs.back().seed, 77u);
}

TEST(SessionManifest, ReadsVersion1WithoutSeedsOrFiles) {
  nlohmann::json j = nlohmann::json::parse(manifest_json(two_blocks()));
  j["version"] = 1;
  j.erase("protocol_files");
  j.erase("validity_rule");
  for (auto& r : j["runs"]) r.erase("seed"), r.erase("validity");
  const Manifest m = parse_manifest(j.dump(), "m.json");
  EXPECT_EQ(m.version, 1);
  EXPECT_EQ(m.runs.size(), 5u);
  // Version 2's keys are refused in version 1, and required in version 2.
  j["runs"][0]["seed"] = 3;
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); }, ThrowsMessage<InputError>(HasSubstr("unknown key 'seed'")));
  j["version"] = 2;
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("key 'protocol_files' is missing")));
  j["version"] = 4;
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("manifest version 4, this program reads versions 1 to 3")));
}

// Version 3 adds the protocol's validity rule and each run's verdict; version 2 is still read,
// with the default rule and no verdicts, and refuses version 3's keys.
TEST(SessionManifest, Version3RecordsTheRuleAndEachRunsVerdictAndVersion2IsStillRead) {
  Manifest m = two_blocks();
  m.validity_rule = {0.5, 500.0, 3, PastMaxReruns::Invalid};
  m.runs[2].status = RunStatus::Degraded;
  m.runs[2].reason = "the haptic loop missed 60 of 10000 deadlines (0.60 %, more than 0.5 %)";
  m.runs[2].validity = "broke: missed 0.60 % > 0.5 %, lateness p99 41 us <= 500 us";
  const std::string text = manifest_json(m);
  const Manifest back = parse_manifest(text, "m.json");
  EXPECT_EQ(back.version, 3);
  EXPECT_EQ(back.validity_rule, m.validity_rule);
  EXPECT_EQ(back.runs[2].status, RunStatus::Degraded);
  EXPECT_EQ(back.runs[2].validity, m.runs[2].validity);
  EXPECT_EQ(manifest_json(back), text);
  nlohmann::json j = nlohmann::json::parse(text);
  j["version"] = 2;
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("unknown key 'validity")));
  j.erase("validity_rule");
  for (auto& r : j["runs"]) r.erase("validity");
  const Manifest v2 = parse_manifest(j.dump(), "m.json");
  EXPECT_EQ(v2.version, 2);
  EXPECT_EQ(v2.validity_rule, ValidityRule{});
  EXPECT_EQ(v2.runs[2].validity, "");
  j = nlohmann::json::parse(text);
  j["validity_rule"]["past_max_reruns"] = "ignore";
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("past_max_reruns 'ignore' is not 'degraded' or 'invalid'")));
  j = nlohmann::json::parse(text);
  j["validity_rule"]["max_reruns"] = 99;
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); }, ThrowsMessage<InputError>(HasSubstr("max_reruns 99")));
  j.erase("validity_rule");
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); },
              ThrowsMessage<InputError>(HasSubstr("key 'validity_rule' is missing")));
}

TEST(SessionManifest, EveryFieldIsRangeChecked) {
  const nlohmann::json good = nlohmann::json::parse(manifest_json(two_blocks()));
  const struct {
    const char* key;
    nlohmann::json value;
    const char* message;
  } cases[] = {
      {"index", 0, "runs[0]: index 0 is not an integer in 1..400"},
      {"index", 1.5, "index 1.5 is not an integer"},
      {"rerun_of", 1, "runs[0]: rerun_of 1 is not an integer in 0..0"},
      {"seed", -1, "seed -1 is not an integer >= 0"},
      {"timeout_s", -1.0, "timeout_s -1.0 is not in"},
      {"duration_s", 1e300, "duration_s 1e+300 is not in"},
      {"recording", std::string(5000, 'a'), "is not a file name in the session folder"},
      {"recording", "a/b", "is not a file name in the session folder"},
      {"pathway", std::string(600, 'p'), "pathway of 600 bytes: at most 256"},
  };
  for (const auto& c : cases) {
    nlohmann::json j = good;
    j["runs"][0][c.key] = c.value;
    EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); }, ThrowsMessage<InputError>(HasSubstr(c.message))) << c.key;
  }
  nlohmann::json j = good;
  j["enrolment"] = -1;
  EXPECT_THAT([&] { parse_manifest(j.dump(), "m.json"); }, ThrowsMessage<InputError>(HasSubstr("enrolment -1")));
}

// The longest manifest a session can write stays within the reader's 1 MiB cap with room: the
// most runs, each with the longest pathway, reason and recording name.
TEST(SessionManifest, AtItsLongestItFitsItsCapWithRoom) {
  Manifest m = two_blocks();
  m.protocol_path = std::string(4096, '"');
  m.device = std::string(256, 'd');
  m.runs.clear();
  for (int i = 1; i <= kMaxSessionRuns; ++i) {
    ManifestRun r;
    r.block = "test";
    r.index = i;
    r.rerun_of = i - 1;
    r.seed = ~std::uint64_t{0};
    r.method = Method::DFC6C;
    r.timeout_s = 86399.123456789;
    r.status = RunStatus::FailedToStart;
    r.reason = manifest_reason(std::string(1000, '"'));  // each escaped: two bytes of JSON
    // The longest verdict check_validity writes.
    r.validity =
        "broke: missed 100.00 % > 0.000123456789012 %, lateness p99 1000000 us > 0.000123456789012 us, the "
        "device was lost";
    r.pathway = "/" + std::string(kMaxProtocolPathwayBytes - 1, '"');
    r.recording = "training-600.shreplay.partial";
    r.utc_start = r.utc_end = "2026-12-16T17:02:13Z";
    r.duration_s = 86399.123456789;
    m.runs.push_back(r);
  }
  // The files: pathway files as long as the parser lets them be, and the protocol, the practice
  // and the six built-in pathways at any length a path may have.
  for (int i = 0; i < kMaxProtocolRuns - 6; ++i)
    m.protocol_files.push_back({"test.pathways[249]", std::string(kMaxProtocolPathwayBytes, '"'), "0123456789abcdef"});
  for (int i = 0; i < 8; ++i)
    m.protocol_files.push_back({"training.pathway", std::string(4096, '"'), "0123456789abcdef"});
  const std::string j = manifest_json(m);
  EXPECT_LT(j.size(), std::size_t{1} << 20) << j.size();
  EXPECT_LT(j.size(), std::size_t{800} << 10) << j.size();
  EXPECT_EQ(parse_manifest(j, "m.json").runs.size(), std::size_t(kMaxSessionRuns));
  // And no re-run past the most.
  Manifest full = m;
  EXPECT_FALSE(schedule_rerun(full, 0));
  EXPECT_EQ(full.runs.size(), std::size_t(kMaxSessionRuns));
  EXPECT_THAT(full.runs[0].reason, HasSubstr("not run again"));
}

TEST(SessionManifest, AReasonIsCutAtACharacter) {
  const std::string r = manifest_reason(std::string(199, 'a') + "é and more");
  EXPECT_EQ(r, std::string(199, 'a'));
  EXPECT_EQ(manifest_reason("short\nline"), "short line");
}

// Issue 32 item 14: "-rf", "--help" and "-" were accepted as folder names.
TEST(SessionManifest, AParticipantIdMayNotBeginWithADash) {
  for (const char* id : {"-rf", "--help", "-", "-P03"}) EXPECT_FALSE(valid_participant_id(id)) << id;
  EXPECT_TRUE(valid_participant_id("P-"));
  EXPECT_TRUE(valid_participant_id("_P03"));
}

}  // namespace
}  // namespace sh
