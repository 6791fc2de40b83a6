#include "steadyhand/render/render_frames.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/render/gl_context.hpp"
#include "steadyhand/render/renderer.hpp"

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

extern char** environ;

namespace sh::render {

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string p = path;
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find(':', start), p.size());
    const std::string dir = p.substr(start, end - start);
    const std::string exe = (dir.empty() ? std::string(".") : dir) + "/ffmpeg";
    if (access(exe.c_str(), X_OK) == 0) return exe;
    start = end + 1;
  }
  return "";
}

void parse_size(const std::string& option, const std::string& s, int* width, int* height) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError(option + " '" + s + "': expected WIDTHxHEIGHT in pixels, each 16..8192 (e.g. 1280x720)");
  *width = w;
  *height = h;
}

namespace {
/// Runs argv, waits; returns the exit status (−1 when it cannot start).
int run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

FramesResult render_frames(const std::function<bool(int, Scene&)>& next, const FramesOptions& opt) {
  if (!(opt.fps > 0) || !std::isfinite(opt.fps)) throw InputError("--fps " + format_double(opt.fps) + ": must be > 0");
  if (opt.dir.empty()) throw InputError("--render: an output folder is needed");
  std::error_code ec;
  std::filesystem::create_directories(opt.dir, ec);
  if (ec || !std::filesystem::is_directory(opt.dir))
    throw InputError(opt.dir + ": cannot create the frames folder (" + ec.message() + ")");

  auto ctx = create_offscreen_context(opt.width, opt.height);
  RendererOptions ro;
  ro.samples = opt.samples;
  Renderer renderer(ro);
  Image img;
  Scene scene;
  FramesResult r;
  for (int k = 0;; ++k) {
    if (!next(k, scene)) break;
    scene.width = opt.width;
    scene.height = opt.height;
    renderer.draw(scene);
    renderer.read_pixels(opt.width, opt.height, img);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    const std::string path = opt.dir + "/" + name;
    write_png(path, img);
    if (k == 0) r.first_frame = path;
    r.frames = k + 1;
  }
  if (!opt.video || r.frames == 0) {
    r.note = "video: not requested";
    return r;
  }
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) {
    r.note = "video: ffmpeg not found on the PATH, PNG frames only (apt-get install ffmpeg for a video)";
    return r;
  }
  const std::string video = opt.dir + "/video.mp4";
  const int st = run_process({ffmpeg, "-loglevel", "error", "-y", "-framerate", format_double(opt.fps), "-i",
                              opt.dir + "/frame_%06d.png", "-c:v", "libx264", "-pix_fmt", "yuv420p", video});
  if (st == 0) {
    r.video = video;
    r.note = "video: " + video;
  } else {
    r.note = "video: ffmpeg failed (exit " + std::to_string(st) + "), PNG frames only";
  }
  return r;
}

}  // namespace sh::render
