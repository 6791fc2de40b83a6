// `export` writes only what was recorded: a recording whose inputs do not re-simulate to its
// state hashes, or whose summary record the run does not give (every checksum right: only the
// re-simulation can tell), is one line naming the offset, exit 2, and no file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/replays/reader.hpp"
#include "steadyhand/replays/writer.hpp"
#include "support/lying_recordings.hpp"
#include "support/run_binary.hpp"
#include "support/slurp.hpp"
#include "support/temp_dir.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace sh {
namespace {

using test::one_line_error;
using test::run;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

bool holds_only(const fs::path& dir, const std::string& name) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != name) return false;
  return true;
}

// 1500 ticks of a tool moving along a straight pathway; from `tamper_tick` on, the inputs written
// are 1 µm off those the session stepped (so the keyframes' hashes are not the re-simulation's).
void write_recording(const std::string& path, std::uint64_t tamper_tick) {
  SessionConfig cfg;
  cfg.pathway.name = "straight";
  cfg.pathway.points = {Vec3(0, 0, 0), Vec3(40, 0, 0), Vec3(80, 0, 0), Vec3(120, 0, 0)};
  RecordingOptions o;
  o.path = path;
  o.header.device = "scripted";
  Session s(cfg);
  RecordingWriter w(cfg, o);
  TickInput in;
  for (int k = 0; k < 1500; ++k) {
    in.pose.p = Vec3(0.02 * k, 0.3, 0.0);
    TickRecord r = make_tick_record(in, s.step(in));
    if (r.tick >= tamper_tick) r.input.pose.p.y() += 1e-3;
    ASSERT_TRUE(w.push_waiting(r));
  }
  w.close(run_summary(run_result(s)));
}

TEST(ExportVerifies, ARecordingThatDoesNotReSimulateToItsHashesIsRefusedAndNothingIsWritten) {
  test::TempDir d;
  const std::string good = d / "good.shr", bad = d / "bad.shr";
  write_recording(good, ~0ULL);
  write_recording(bad, 700);
  EXPECT_EQ(run("replay " + good).code, 0);
  EXPECT_THAT(run("replay " + bad).text, HasSubstr("replay: DIVERGED"));
  // The chunk whose keyframe differs first: the offset the error names.
  ReplayReader reader(read_file_bytes(bad), bad);
  DecodedChunk chunk;
  ReplayChunkInfo info;
  std::uint64_t offset = 0;
  bool found = false;
  while (!found && reader.next(chunk, &info))
    for (const Keyframe& kf : chunk.keyframes)
      if (kf.tick >= 700 && !found) {
        offset = info.offset;
        found = true;
      }
  ASSERT_TRUE(found);
  for (const char* option : {"--csv", "--hdf5"}) {
    SCOPED_TRACE(option);
    const fs::path out = d.path / "out";
    fs::create_directory(out);
    EXPECT_EQ(run("export " + good + " " + option + " " + (out / "x").string()).code, 0);
    fs::remove(out / "x");
    const auto o = run("export " + bad + " " + option + " " + (out / "x").string());
    EXPECT_TRUE(one_line_error(o, bad + ": corrupt at offset " + std::to_string(offset) + " (chunk "));
    EXPECT_THAT(o.text, HasSubstr("): the state hash recorded at tick "));
    EXPECT_THAT(o.text, HasSubstr("; nothing exported"));
    EXPECT_TRUE(fs::is_empty(out)) << "a file, or a temporary, was left";
    fs::remove_all(out);
  }
}

TEST(ExportVerifies, ASummaryThatDiffersFromTheReSimulationIsRefusedAndNothingIsWritten) {
  test::TempDir d;
  const std::string good = d / "good.shr", bad = d / "bad.shr";
  ASSERT_EQ(run("record --pathway 2 --duration 1 --out " + good).code, 0);
  const std::string bytes = read_file_bytes(good);
  std::ofstream(bad, std::ios::binary) << test::recording_with_another_contact(bytes);
  const ReplayContents c = read_replay(bytes, good);
  for (const auto& [option, name] : {std::pair{"--csv", "bad.csv"}, std::pair{"--hdf5", "bad.h5"}}) {
    SCOPED_TRACE(option);
    const auto o = run("export " + bad + " " + option + " " + (d / name));
    EXPECT_TRUE(one_line_error(o, bad + ": corrupt at offset " + std::to_string(c.tail.chunks_end) +
                                      ": the summary record differs from the re-simulation: contact_percent "
                                      "recorded "));
    EXPECT_FALSE(fs::exists(d / name));
  }
  fs::remove(good);
  EXPECT_TRUE(holds_only(d.path, "bad.shr"));
}

}  // namespace
}  // namespace sh
