// Poses outside the workspace (engine/workspace.hpp) through the real binary: `trace` refuses the
// row as an input error naming its line, and a recording holding such hand targets replays and
// exports with zero forces there (before: fx = 1.4e299 N, power = -inf, NaN cells).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include "steadyhand/cli/trace.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/replays/export_columns.hpp"
#include "steadyhand/replays/writer.hpp"

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace sh {
namespace {

using test::one_line_error;
using ::testing::HasSubstr;

std::string trace_input(const test::TempDir& d, const std::string& second_row) {
  const std::string f = d / "in.csv";
  std::ofstream(f) << kTraceInputHeader << "\n0,0,0,1,1,0,0,0,0,0,0,1,0,0,0\n" << second_row << "\n";
  return f;
}

TEST(Workspace, TraceRefusesAPositionOutsideTheWorkspaceNamingTheLine) {
  test::TempDir d;
  const std::string out = d / "out.csv";
  std::string in = trace_input(d, "1,1e300,-1e300,0,1,0,0,0,0,0,0,1,0,0,0");
  EXPECT_TRUE(one_line_error(test::run("trace -i " + in + " -o " + out),
                             in + ":3: columns 2-4 (x..z): the position (1e+300, -1e+300, 0) mm is outside the "
                                  "workspace (at most 10000 mm from the origin)"));
  in = trace_input(d, "1,0,0,1,1,0,0,0,0,0,10001,1,0,0,0");
  EXPECT_TRUE(one_line_error(test::run("trace -i " + in + " -o " + out), in + ":3: columns 9-11 (tx..tz)"));
  in = trace_input(d, "1,0,0,1,1e300,0,0,0,0,0,0,1,0,0,0");
  EXPECT_TRUE(
      one_line_error(test::run("trace -i " + in + " -o " + out), in + ":3: columns 5-8 (qw..qz): quaternion norm"));
  EXPECT_FALSE(std::filesystem::exists(out));
  // Trace keeps its own tolerance on quaternions: 1e-6, tighter than the session's 1e-3.
  in = trace_input(d, "1,0,0,1,1.00001,0,0,0,0,0,0,1,0,0,0");
  EXPECT_TRUE(one_line_error(test::run("trace -i " + in + " -o " + out), "is off from 1 by more than 1e-6"));
  in = trace_input(d, "1,0,0,9999,1,0,0,0,0,0,0,1,0,0,0");
  EXPECT_EQ(test::run("trace -i " + in + " -o " + out).code, 0);
}

// A hand-target recording: the handle follower's targets for 300 ticks, then absurd ones (a
// hand-crafted file: no device gives them), then the follower again.
std::string absurd_recording(const test::TempDir& d) {
  SessionConfig c;
  c.pathway = load_pathway_spec(builtin_pathway_path(1, (std::string(sh::test::source_dir()) + "/assets")));
  c.method = Method::DFC6;
  c.input = InputKind::HandTarget;
  Session s(c);
  PathFollower f(FollowerSettings{}, 3);
  RecordingOptions o;
  o.path = d / "absurd.shr";
  o.header.device = "handle-follower";
  RecordingWriter w(c, o);
  for (int k = 0; k < 600; ++k) {
    TickInput in;
    in.pose = f.next(s.pathway(), 0.001);
    if (k >= 300 && k < 310) in.pose.p = Vec3(k % 2 ? 1e300 : -1e300, 1e300, -1e300);
    if (k >= 310 && k < 320) in.pose.q = Quat(1e300, 0, 0, 0);
    const TickRecord r = make_tick_record(in, s.step(in));
    while (!w.push(r)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  w.close();
  return o.path;
}

TEST(Workspace, AbsurdHandTargetsExportAndReplayWithZeroForcesThere) {
  test::TempDir d;
  const std::string rec = absurd_recording(d);
  const std::string csv = d / "out.csv";
  const test::Output e = test::run("export " + rec + " --csv " + csv);
  ASSERT_EQ(e.code, 0) << e.text;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, export_csv_header(kExportColumnCount));  // a hand-target session: every column
  std::size_t rows = 0;
  for (; std::getline(in, line); ++rows) {
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      const double v = std::stod(cell);
      ASSERT_TRUE(std::isfinite(v)) << "row " << rows << ": " << line;
    }
  }
  EXPECT_EQ(rows, 600u);
  const test::Output r = test::run("replay " + rec + " --json");
  ASSERT_EQ(r.code, 0) << r.text;
  EXPECT_THAT(r.text, HasSubstr("\"fault_ticks\": 20,"));
  EXPECT_THAT(r.text, ::testing::Not(HasSubstr("e+")));  // no 1e299 N peak force, no -inf power
}

}  // namespace
}  // namespace sh
