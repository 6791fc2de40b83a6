// A file-size limit (`ulimit -f`, issue 32 item 9): without SIGXFSZ ignored, a write past the limit
// killed `record`, `export` and `experiment` with no word, and `export` left its temporary. Each is
// now one line (exit 2) naming the file; a temporary is removed, and a recording's .partial stays
// as a cut-off recording that `repair` recovers (a sweep cell's, removed with its cell, is said so).
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include "support/repair_commands.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace sh {
namespace {

namespace fs = std::filesystem;
using test::one_line_error;
using test::Output;

constexpr const char* kTooLarge = "file too large for the limit (ulimit -f)";

// `args` run in `dir` under `ulimit -f blocks` (sh counts 512-byte blocks): what it wrote on stderr
// (its progress on stdout is left out).
Output under_file_size_limit(const fs::path& dir, int blocks, const std::string& args) {
  return test::shell("cd '" + dir.string() + "' && sh -c 'ulimit -f " + std::to_string(blocks) + "; exec " +
                     sh::test::binary_path() + " " + args + " >/dev/null'");
}

// The names of the files under `dir` that are an atomic writer's temporaries.
std::string temporaries_under(const fs::path& dir) {
  std::string found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found += e.path().string() + " ";
  return found;
}

TEST(FileSizeLimit, RecordPastTheLimitIsOneLineAndKeepsAPartialThatRepairRecovers) {
  test::TempDir d;
  const Output o = under_file_size_limit(d.path, 100, "record --pathway 1 --duration 60 --out r.shreplay");
  EXPECT_TRUE(one_line_error(o, "r.shreplay.partial: write failed: " + std::string(kTooLarge)));
  EXPECT_NE(o.text.find("are kept in r.shreplay.partial"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(d / "r.shreplay"));
  ASSERT_TRUE(fs::exists(d / "r.shreplay.partial"));
  EXPECT_LE(fs::file_size(d / "r.shreplay.partial"), 100u * 512u);
  const std::string fixed = d / "fixed.shreplay";
  test::repair_to(d / "r.shreplay.partial", fixed);
  EXPECT_EQ(test::run("replay " + fixed).code, 0);
}

TEST(FileSizeLimit, ExportPastTheLimitIsOneLineAndLeavesNoTemporary) {
  test::TempDir d;
  ASSERT_EQ(test::run("record --pathway 1 --duration 3 --out " + (d / "r.shreplay")).code, 0);
  const Output o = under_file_size_limit(d.path, 100, "export r.shreplay --csv x.csv");
  EXPECT_TRUE(one_line_error(o, "x.csv: write failed: " + std::string(kTooLarge)));
  EXPECT_FALSE(fs::exists(d / "x.csv"));
  EXPECT_EQ(temporaries_under(d.path), "");
}

// The HDF5 writer's failed write: one line naming the file and the limit, no temporary, and no
// crash after it (HDF5 1.10's exit handler once crashed closing the file it could not close).
TEST(FileSizeLimit, AnHdf5ExportPastTheLimitIsOneLineAndLeavesNoTemporary) {
  test::TempDir d;
  ASSERT_EQ(test::run("record --pathway 1 --duration 3 --out " + (d / "r.shreplay")).code, 0);
  const Output o = under_file_size_limit(d.path, 100, "export r.shreplay --hdf5 x.h5");
  EXPECT_TRUE(one_line_error(o, "x.h5: HDF5 cannot write the file: " + std::string(kTooLarge)));
  EXPECT_FALSE(fs::exists(d / "x.h5"));
  EXPECT_EQ(temporaries_under(d.path), "");
}

TEST(FileSizeLimit, AnExperimentDryRunPastTheLimitIsOneLineAndResumesWithoutIt) {
  test::TempDir d;
  std::ofstream(d / "small.toml") << "name = \"small\"\ncountdown_s = 0\n[test]\npathways = [\"1\"]\n"
                                     "methods = [\"UC\", \"DFC3T\"]\ntimeout_s = 30.0\n";
  const std::string args = "experiment --protocol small.toml --participant-id P1 --enrolment 0 --out s --dry-run";
  const Output o = under_file_size_limit(d.path, 100, args);
  EXPECT_TRUE(one_line_error(o, "test-01.shreplay.partial: write failed: " + std::string(kTooLarge)));
  EXPECT_EQ(temporaries_under(d.path), "");
  const fs::path session = d.path / "s" / "small" / "P1";
  EXPECT_TRUE(fs::exists(session / "manifest.json"));
  EXPECT_TRUE(fs::exists(session / "test-01.shreplay.partial"));
  // Without the limit, the session resumes: the cut-off run is run again and the session completes.
  const Output resumed =
      test::shell("cd '" + d.path.string() + "' && " + sh::test::binary_path() + " " + args + " --resume");
  EXPECT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_NE(resumed.text.find("session complete"), std::string::npos) << resumed.text;
}

// A sweep cell is whole or absent: its attempt folder, with the cut-off recording in it, is
// removed. The one line says so (not the writer's "are kept in"), and --resume runs the cell again.
TEST(FileSizeLimit, ASweepCellPastTheLimitSaysItKeptNothingAndResumes) {
  test::TempDir d;
  const std::string args = "sweep " + std::string(sh::test::source_dir()) + "/assets/sweeps/ci-small.toml --out w";
  const Output o = under_file_size_limit(d.path, 100, args + " --jobs 1");
  EXPECT_TRUE(one_line_error(o, ".shreplay.partial: write failed: " + std::string(kTooLarge)));
  EXPECT_EQ(o.text.find("are kept in"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("stopped there and kept nothing: its attempt folder"), std::string::npos) << o.text;
  // What the line says, on the disk: no attempt folder, no recording anywhere, no cell.
  ASSERT_TRUE(fs::is_directory(d.path / "w" / ".partial"));
  EXPECT_TRUE(fs::is_empty(d.path / "w" / ".partial"));
  EXPECT_TRUE(fs::is_empty(d.path / "w" / "cells"));
  for (const auto& e : fs::recursive_directory_iterator(d.path / "w"))
    EXPECT_EQ(e.path().string().find(".shreplay"), std::string::npos) << e.path();
  const Output resumed =
      test::shell("cd '" + d.path.string() + "' && " + sh::test::binary_path() + " " + args + " --resume >/dev/null");
  EXPECT_EQ(resumed.code, 0) << resumed.text;
}

}  // namespace
}  // namespace sh
