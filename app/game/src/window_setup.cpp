#include "window_setup.hpp"

#include <cstdio>
#include <string>

namespace sh {

std::unique_ptr<Buzzer> open_buzzer(const GameSettings& g, const char* prefix) {
  BuzzerSettings bs;
  bs.enabled = g.audio_enabled;
  bs.volume = g.audio_volume;
  std::unique_ptr<Buzzer> buzzer = Buzzer::open(bs);
  if (buzzer->available())
    std::printf("%s: sound: %s\n", prefix, buzzer->driver().c_str());
  else if (g.audio_enabled)
    std::printf("%s: no sound: %s\n", prefix, buzzer->why().c_str());
  return buzzer;
}

render::RendererOptions renderer_options(const GameSettings& g, const render::Window& win) {
  render::RendererOptions ro;
  // Auto (0): 4× MSAA on a GPU; none on Mesa's software rasterisers, where 4× MSAA costs about 2.5×
  // the frame time (bench-render) and the display rate matters more.
  const std::string gl = win.description();
  const bool software = gl.find("llvmpipe") != std::string::npos || gl.find("softpipe") != std::string::npos;
  ro.samples = g.samples > 0 ? g.samples : (software ? 1 : 4);
  return ro;
}

}  // namespace sh
