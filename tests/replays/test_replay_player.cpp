// ReplayPlayer, the viewer's re-simulation: a seek forward steps on, a seek back starts again from
// the first tick, and either way the session at a tick is the one a straight replay reaches there,
// state hash for state hash; every keyframe is checked once.
#include "steadyhand/replays/player.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/driver.hpp"
#include "support/paths.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sh {
namespace {

const std::string kGolden = std::string(sh::test::source_dir()) + "/replays/golden/handle-p4-DFC6.shreplay";

// The state hash a straight replay of the first `ticks` ticks ends with.
std::uint64_t replayed_hash(std::uint64_t ticks) {
  ReplayOptions opt;
  opt.until = ticks;
  return replay_session(ReplaySource::open(kGolden), kGolden, opt).run.state_hash;
}

TEST(ReplayPlayer, SeekingOnAndBackReachesTheStateOfAStraightReplay) {
  ReplayPlayer p(kGolden);
  ASSERT_GE(p.ticks(), 3000U);
  EXPECT_EQ(p.position(), -1);
  EXPECT_TRUE(p.seek(2500));
  EXPECT_EQ(p.position(), 2500);
  EXPECT_EQ(p.session().last().tick, 2500U);
  EXPECT_EQ(p.session().state_hash(), replayed_hash(2501));
  EXPECT_EQ(p.restarts(), 0U);
  // Back: from the first tick again.
  EXPECT_TRUE(p.seek(700));
  EXPECT_EQ(p.position(), 700);
  EXPECT_EQ(p.restarts(), 1U);
  EXPECT_EQ(p.session().state_hash(), replayed_hash(701));
  // On again from there: no restart.
  EXPECT_TRUE(p.seek(2500));
  EXPECT_EQ(p.restarts(), 1U);
  EXPECT_EQ(p.session().state_hash(), replayed_hash(2501));
  // Every keyframe up to tick 2500 checked once, none differing.
  EXPECT_EQ(p.hash_checks(), 25U);
  EXPECT_EQ(p.mismatches(), 0U);
  EXPECT_TRUE(p.complete());
}

TEST(ReplayPlayer, ASeekPastTheEndStopsAtTheLastTickAndABudgetSpreadsIt) {
  ReplayPlayer p(kGolden);
  EXPECT_FALSE(p.seek(1000, 300));
  EXPECT_EQ(p.position(), 299);
  EXPECT_FALSE(p.seek(1000, 300));
  EXPECT_EQ(p.position(), 599);
  EXPECT_TRUE(p.seek(1U << 30));
  EXPECT_EQ(static_cast<std::uint64_t>(p.position()), p.ticks() - 1);
  EXPECT_EQ(p.session().state_hash(), replayed_hash(p.ticks()));
  EXPECT_EQ(p.mismatches(), 0U);
  EXPECT_GT(p.hash_checks(), 0U);
}

TEST(ReplayPlayer, AFileWithoutATickIsRefused) {
  const std::filesystem::path f = std::filesystem::temp_directory_path() / "sh-player-header-only.shreplay";
  std::ifstream in(kGolden, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  {
    ReplayReader r(bytes, kGolden);
    bytes.resize(r.header_end());
  }
  std::ofstream(f, std::ios::binary) << bytes;
  try {
    ReplayPlayer p(f.string());
    FAIL() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no valid tick to play"), std::string::npos) << e.what();
  }
  std::filesystem::remove(f);
}

}  // namespace
}  // namespace sh
