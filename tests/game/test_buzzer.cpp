// The SDL audio device of the buzz: through SDL's disk driver (a real device whose output stream
// goes to a file) the buzz sounds while in contact and goes silent after; without a usable driver
// it opens "unavailable" with a reason instead of throwing; SDL's audio subsystem is balanced.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/game/buzzer.hpp"

#include "support/alloc_counter.hpp"

#include <SDL.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace sh {
namespace {

using namespace std::chrono_literals;

// Sets an environment variable for one test and restores the previous value after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string open_error(const BuzzerSettings& s) {
  try {
    Buzzer::open(s);
  } catch (const ProgramError& e) {
    return e.what();
  }
  return "(no exception)";
}

std::vector<float> read_floats(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> v(bytes.size() / sizeof(float));
  std::copy(bytes.begin(), bytes.begin() + static_cast<long>(v.size() * sizeof(float)),
            reinterpret_cast<char*>(v.data()));
  return v;
}

std::filesystem::path temp_file(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string("steadyhand-") + name + "-" + std::to_string(::getpid()) + ".f32");
}

/// SDL's disk audio driver for the test's lifetime, writing what the device plays to a fresh file.
struct DiskAudio {
  explicit DiskAudio(const char* name) : file(fresh(temp_file(name))) {}
  static std::filesystem::path fresh(std::filesystem::path f) {
    std::filesystem::remove(f);
    return f;
  }
  const std::filesystem::path file;
  ScopedEnv driver{"SDL_AUDIODRIVER", "disk"};
  ScopedEnv out{"SDL_DISKAUDIOFILE", file.string()};
};

TEST(Buzzer, RejectsOutOfRangeSettingsNamingTheFieldAndValue) {
  EXPECT_EQ(open_error({.enabled = true, .volume = 1.5, .frequency_hz = 110.0}),
            "BuzzerSettings::validate: volume 1.5 is outside [0, 1]");
  EXPECT_EQ(open_error({.enabled = false, .volume = -0.5, .frequency_hz = 110.0}),
            "BuzzerSettings::validate: volume -0.5 is outside [0, 1]");
  EXPECT_EQ(open_error({.enabled = true, .volume = 0.5, .frequency_hz = 10.0}),
            "BuzzerSettings::validate: frequency_hz 10 is outside [20, 2000] Hz");
  EXPECT_EQ(open_error({.enabled = true, .volume = 0.5, .frequency_hz = 2500.0}),
            "BuzzerSettings::validate: frequency_hz 2500 is outside [20, 2000] Hz");
  EXPECT_NO_THROW(BuzzerSettings{}.validate());
}

TEST(Buzzer, DisabledOpensNoDeviceAndSaysSo) {
  const auto b = Buzzer::open({.enabled = false, .volume = 0.5, .frequency_hz = 110.0});
  ASSERT_NE(b, nullptr);
  EXPECT_FALSE(b->available());
  EXPECT_EQ(b->why(), "sound is off in the settings");
  EXPECT_EQ(SDL_WasInit(SDL_INIT_AUDIO), 0u);
  b->set_contact(true, 1.0);  // a no-op, not a crash
}

TEST(Buzzer, UnknownAudioDriverIsUnavailableWithTheReasonNotAThrow) {
  ScopedEnv driver("SDL_AUDIODRIVER", "no-such-driver");
  std::unique_ptr<Buzzer> b;
  ASSERT_NO_THROW(b = Buzzer::open({}));
  EXPECT_FALSE(b->available());
  EXPECT_NE(b->why().find("no-such-driver"), std::string::npos) << b->why();
  EXPECT_EQ(b->why().find('\n'), std::string::npos);  // one line
  EXPECT_TRUE(b->driver().empty());
  b->set_contact(true, 1.0);
  // The failed init left no reference on SDL's audio subsystem.
  EXPECT_EQ(SDL_WasInit(SDL_INIT_AUDIO), 0u);
}

TEST(Buzzer, DefaultDriverNeverThrowsAndEitherPlaysOrSaysWhy) {
  // On a desktop this opens the sound card; on a server it reports why not. Either way, no throw.
  std::unique_ptr<Buzzer> b;
  ASSERT_NO_THROW(b = Buzzer::open({}));
  if (b->available()) {
    EXPECT_TRUE(b->why().empty());
    EXPECT_FALSE(b->driver().empty());
  } else {
    EXPECT_FALSE(b->why().empty());
  }
  RecordProperty("outcome", b->available() ? "driver " + b->driver() : b->why());
  // No contact: on a desktop, running the tests must not buzz the speakers.
  std::this_thread::sleep_for(20ms);
  b.reset();
  EXPECT_EQ(SDL_WasInit(SDL_INIT_AUDIO), 0u);
}

TEST(Buzzer, DiskDriverRecordsTheBuzzWhileInContactLouderWhenDeeperThenSilence) {
  const DiskAudio audio("buzz");
  const auto& file = audio.file;
  const double volume = 0.6;
  const double frequency = 110.0;
  {
    const auto b = Buzzer::open({.enabled = true, .volume = volume, .frequency_hz = frequency});
    ASSERT_TRUE(b->available()) << b->why();
    EXPECT_EQ(b->driver(), "disk");
    EXPECT_TRUE(b->why().empty());
    // The main thread only stores atomics and sleeps here: any operator new counted comes from
    // the audio callback.
    test::start_counting_allocations();
    std::this_thread::sleep_for(60ms);
    b->set_contact(true, 0.0);  // a graze, ...
    std::this_thread::sleep_for(200ms);
    b->set_contact(true, 1.0);  // ... then deep in the wire
    std::this_thread::sleep_for(200ms);
    b->set_contact(false, 0.0);
    std::this_thread::sleep_for(250ms);
    EXPECT_EQ(test::stop_counting_allocations().operator_new, 0);
  }
  const auto v = read_floats(file);
  std::filesystem::remove(file);
  ASSERT_GE(v.size(), std::size_t{kBuzzerBufferFrames});

  const auto loud = [](float x) { return x != 0.0f; };
  const auto first = std::find_if(v.begin(), v.end(), loud);
  ASSERT_NE(first, v.end()) << "the file is all silence";
  const auto last = std::find_if(v.rbegin(), v.rend(), loud).base();  // one past the last
  // Silence before the contact, then the buzz, then silence after the release to the end.
  EXPECT_GT(first - v.begin(), 0);
  EXPECT_GE(v.end() - last, kBuzzerBufferFrames) << "no silence after the contact ended";
  const std::vector<float> buzz(first, last);
  EXPECT_GE(buzz.size(), std::size_t{kBuzzerBufferFrames});

  double peak = 0.0, step = 0.0;
  int up = 0;
  for (std::size_t i = 0; i < buzz.size(); ++i) {
    peak = std::max(peak, std::fabs(double(buzz[i])));
    if (i > 0) {
      step = std::max(step, std::fabs(double(buzz[i]) - buzz[i - 1]));
      up += (buzz[i - 1] < 0.0f && buzz[i] >= 0.0f);
    }
  }
  EXPECT_LE(peak, static_cast<float>(volume));
  EXPECT_GT(peak, 0.5 * volume);
  // The ramps in and out: the first and last buzz samples are within a few envelope steps of 0.
  EXPECT_LT(std::fabs(buzz.front()), 0.05 * volume);
  EXPECT_LT(std::fabs(buzz.back()), 0.05 * volume);
  // The intensity crossed to the audio thread: the deep second part is louder than the graze.
  auto rms = [&](std::size_t from, std::size_t to) {
    double e = 0.0;
    for (std::size_t i = from; i < to; ++i) e += double(buzz[i]) * double(buzz[i]);
    return std::sqrt(e / double(to - from));
  };
  const std::size_t n = buzz.size();
  EXPECT_GT(rms(n * 7 / 10, n * 9 / 10), 1.3 * rms(n / 10, n * 3 / 10))
      << "deep rms " << rms(n * 7 / 10, n * 9 / 10) << " graze rms " << rms(n / 10, n * 3 / 10);
  // The fundamental as played: upward zero crossings per second.
  const double measured_hz = up / (double(buzz.size()) / kBuzzerSampleRate_hz);
  EXPECT_NEAR(measured_hz, frequency, 0.1 * frequency);
}

TEST(Buzzer, ClosingMidBuzzReleasesInsteadOfCutting) {
  const DiskAudio audio("close");
  const auto& file = audio.file;
  const double volume = 1.0;
  {
    const auto b = Buzzer::open({.enabled = true, .volume = volume, .frequency_hz = 110.0});
    ASSERT_TRUE(b->available()) << b->why();
    b->set_contact(true, 1.0);
    std::this_thread::sleep_for(100ms);
  }  // closed while in contact
  const auto v = read_floats(file);
  std::filesystem::remove(file);
  const auto last = std::find_if(v.rbegin(), v.rend(), [](float x) { return x != 0.0f; });
  ASSERT_NE(last, v.rend()) << "nothing was played";
  // The stream ends at the bottom of the release ramp, not somewhere on the wave.
  EXPECT_LE(std::fabs(*last), volume / (kBuzzRelease_s * kBuzzerSampleRate_hz) + 1e-6);
}

TEST(Buzzer, AudioSubsystemIsBalancedAndLeavesVideoAlone) {
  ScopedEnv video("SDL_VIDEODRIVER", "dummy");
  ScopedEnv audio("SDL_AUDIODRIVER", "dummy");
  // As in the game: the window's video subsystem is up before the buzzer and outlives it.
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_VIDEO), 0) << SDL_GetError();
  {
    const auto b = Buzzer::open({});
    ASSERT_TRUE(b->available()) << b->why();
    EXPECT_EQ(b->driver(), "dummy");
    b->set_contact(true, 1.0);
    std::this_thread::sleep_for(30ms);
  }
  EXPECT_EQ(SDL_WasInit(SDL_INIT_AUDIO), 0u);
  EXPECT_NE(SDL_WasInit(SDL_INIT_VIDEO), 0u);

  // Someone else's reference on the audio subsystem survives the buzzer's.
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_AUDIO), 0) << SDL_GetError();
  Buzzer::open({}).reset();
  EXPECT_NE(SDL_WasInit(SDL_INIT_AUDIO), 0u);
  SDL_QuitSubSystem(SDL_INIT_AUDIO);
  EXPECT_EQ(SDL_WasInit(SDL_INIT_AUDIO), 0u);
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

}  // namespace
}  // namespace sh
