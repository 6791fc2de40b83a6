#pragma once
/// Writing a sequence of frames off-screen: numbered PNGs in a folder and, when ffmpeg is on the
/// PATH, an H.264 video of them.
#include "steadyhand/render/scene.hpp"

#include <functional>
#include <string>

namespace sh::render {

struct FramesOptions {
  std::string dir;    ///< created if missing
  double fps = 30.0;  ///< frames per second of simulated time (for the video), > 0
  int width = 1280;   ///< pixels
  int height = 720;
  bool video = true;  ///< try ffmpeg after the frames
  int samples = 4;    ///< MSAA samples
};

struct FramesResult {
  int frames = 0;
  std::string first_frame;  ///< path of frame 0
  std::string video;        ///< path of the video, empty when none was made
  std::string note;         ///< one line about the video (made, or why not)
};

/// Calls next(k, scene) for k = 0, 1, … until it returns false; each time renders the scene it
/// filled (its width/height are overridden by the options) and writes DIR/frame_NNNNNN.png
/// atomically. Throws InputError on an unwritable folder or bad options.
FramesResult render_frames(const std::function<bool(int frame, Scene& scene)>& next, const FramesOptions& opt);

/// The ffmpeg executable on the PATH, or empty.
std::string find_ffmpeg();

/// Parses "WIDTHxHEIGHT" (each 16..8192); InputError "OPTION 'S': …" otherwise.
void parse_size(const std::string& option, const std::string& s, int* width, int* height);

}  // namespace sh::render
