#include "steadyhand/game/buzzer.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/base/number_format.hpp"

#include <SDL.h>

#include <unistd.h>

#include <string_view>

namespace sh {

namespace {
std::string sdl_error() {
  const char* e = SDL_GetError();
  return e != nullptr && e[0] != '\0' ? std::string(e) : std::string("(SDL gave no reason)");
}
}  // namespace

void BuzzerSettings::validate() const {
  // The volume is checked where it is given (audio.volume), the frequency is the program's.
  auto fail = [](const char* field, double v, const char* range) {
    throw ProgramError("BuzzerSettings::validate",
                       std::string(field) + " " + format_double(v) + " is outside " + range);
  };
  if (!(volume >= 0.0 && volume <= 1.0)) fail("volume", volume, "[0, 1]");
  if (!(frequency_hz >= kBuzzMinFrequency_hz && frequency_hz <= kBuzzMaxFrequency_hz)) {
    fail("frequency_hz", frequency_hz, "[20, 2000] Hz");
  }
}

std::unique_ptr<Buzzer> Buzzer::open(const BuzzerSettings& settings) {
  settings.validate();
  return std::unique_ptr<Buzzer>(new Buzzer(settings));
}

Buzzer::Buzzer(const BuzzerSettings& settings) : synth_(kBuzzerSampleRate_hz, settings.frequency_hz, settings.volume) {
  if (!settings.enabled) {
    why_ = "sound is off in the settings";
    return;
  }
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) {
    // A failed SDL_InitSubSystem leaves no reference behind: nothing to quit.
    why_ = "no audio: " + sdl_error();
    return;
  }
  audio_initialised_ = true;
  // ALSA without any sound card (no /proc/asound: a server, a container) cannot open a device,
  // and libasound would print its failure to stderr in several lines: say it in one instead.
  if (const char* d = SDL_GetCurrentAudioDriver();
      d && std::string_view(d) == "alsa" && ::access("/proc/asound", F_OK) != 0) {
    why_ = "no audio device: ALSA has no sound card (/proc/asound is missing)";
    SDL_QuitSubSystem(SDL_INIT_AUDIO);
    audio_initialised_ = false;
    return;
  }
  SDL_AudioSpec want{};
  want.freq = kBuzzerSampleRate_hz;
  want.format = AUDIO_F32SYS;
  want.channels = 1;
  want.samples = kBuzzerBufferFrames;
  want.callback = &Buzzer::callback;
  want.userdata = this;
  SDL_AudioSpec have{};
  // No allowed changes: SDL converts to whatever the hardware wants, so the callback always
  // sees 48 kHz mono float.
  device_ = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
  if (device_ == 0) {
    why_ = "no audio device: " + sdl_error();
    SDL_QuitSubSystem(SDL_INIT_AUDIO);
    audio_initialised_ = false;
    return;
  }
  if (const char* name = SDL_GetCurrentAudioDriver()) driver_ = name;
  SDL_PauseAudioDevice(device_, 0);
}

Buzzer::~Buzzer() {
  if (device_ != 0) {
    set_contact(false, 0.0);
    // Closing mid-buzz would cut the wave (a click): give the audio thread time to release.
    const Uint64 start = SDL_GetTicks64();
    while (sounding_.load(std::memory_order_acquire) &&
           double(SDL_GetTicks64() - start) < 1000.0 * kBuzzerCloseWait_s) {
      SDL_Delay(2);
    }
    // SDL_CloseAudioDevice waits for a running callback to return before the synth goes away.
    SDL_CloseAudioDevice(device_);
  }
  if (audio_initialised_) SDL_QuitSubSystem(SDL_INIT_AUDIO);
}

void Buzzer::set_contact(bool contact, double intensity) noexcept {
  intensity_.store(intensity, std::memory_order_relaxed);
  contact_.store(contact, std::memory_order_release);
}

// The audio thread: reads the two atomics once per buffer and renders. No lock, no allocation.
void Buzzer::callback(void* self, std::uint8_t* stream, int bytes) noexcept {
  auto* buzzer = static_cast<Buzzer*>(self);
  const bool contact = buzzer->contact_.load(std::memory_order_acquire);
  const double intensity = buzzer->intensity_.load(std::memory_order_relaxed);
  buzzer->synth_.set_contact(contact, intensity);
  const auto frames = static_cast<std::size_t>(bytes) / sizeof(float);
  buzzer->synth_.render(reinterpret_cast<float*>(stream), frames);
  buzzer->sounding_.store(!buzzer->synth_.silent(), std::memory_order_release);
}

}  // namespace sh
