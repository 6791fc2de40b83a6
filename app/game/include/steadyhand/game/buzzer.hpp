#pragma once
/// The buzz-wire sound: an SDL2 audio device (48 kHz mono float, 512-frame buffers ≈ 10.7 ms)
/// that plays BuzzSynth while the ring touches the wire. Without an audio device (a server, CI)
/// it opens "unavailable" with a one-line reason and every call is a no-op: the game still runs.
#include "steadyhand/game/buzz_synth.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

namespace sh {

struct BuzzerSettings {
  bool enabled = true;          ///< false: open no device (available() false, why() says so)
  double volume = 0.5;          ///< output gain, [0, 1]
  double frequency_hz = 110.0;  ///< fundamental, [kBuzzMinFrequency_hz, kBuzzMaxFrequency_hz]

  /// ProgramError naming the field and the value when one is out of range (the volume is
  /// checked where it is given, audio.volume).
  void validate() const;
};

inline constexpr int kBuzzerSampleRate_hz = 48000;
inline constexpr int kBuzzerBufferFrames = 512;
/// Longest wait in ~Buzzer for the release to finish, s.
inline constexpr double kBuzzerCloseWait_s = 0.2;

class Buzzer {
 public:
  /// Validates the settings (ProgramError, see BuzzerSettings::validate) and, when
  /// enabled, initialises SDL's audio subsystem (SDL_InitSubSystem, balanced in the destructor;
  /// the video subsystem of the window is unaffected) and opens the default output device.
  /// Never throws for a missing or failing device: available() is then false and why() says why.
  /// The audio driver is SDL's choice (SDL_AUDIODRIVER overrides it). Never returns null.
  static std::unique_ptr<Buzzer> open(const BuzzerSettings& settings);

  /// Lets a sounding buzz release first (waits for the audio thread, at most
  /// kBuzzerCloseWait_s), so quitting mid-contact does not click; then closes the device.
  ~Buzzer();
  Buzzer(const Buzzer&) = delete;
  Buzzer& operator=(const Buzzer&) = delete;

  /// True when a device is open and playing (silence until contact).
  bool available() const noexcept { return device_ != 0; }
  /// Why there is no sound (one line, e.g. SDL_GetError()); empty when available().
  const std::string& why() const noexcept { return why_; }
  /// The SDL audio driver in use ("pulseaudio", "alsa", "disk", …); empty when unavailable.
  const std::string& driver() const noexcept { return driver_; }

  /// Call once a frame: buzz while `contact`, intensity 0..1 (buzz_intensity_from_penetration).
  /// On pause, in menus, and on quit: set_contact(false, 0) (the buzz releases in 20 ms).
  /// Lock-free (two atomics), noexcept, allocation-free; a no-op when unavailable.
  void set_contact(bool contact, double intensity) noexcept;

 private:
  explicit Buzzer(const BuzzerSettings& settings);
  static void callback(void* self, std::uint8_t* stream, int bytes) noexcept;

  BuzzSynth synth_;  // touched only by the audio callback once the device is open
  std::atomic<bool> contact_{false};
  std::atomic<double> intensity_{0.0};
  std::atomic<bool> sounding_{false};  // written by the callback: the synth is not silent
  static_assert(std::atomic<double>::is_always_lock_free);
  std::uint32_t device_ = 0;  // SDL_AudioDeviceID; 0: none
  bool audio_initialised_ = false;
  std::string why_;
  std::string driver_;
};

}  // namespace sh
