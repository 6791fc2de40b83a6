#pragma once
// HUD text: SDL_ttf rasterises a string to white glyphs with alpha, uploaded as a GL texture and
// kept while it is drawn (a string not drawn for a couple of frames is dropped). Internal.
#include <cstdint>
#include <map>
#include <string>
#include <tuple>

typedef struct _TTF_Font TTF_Font;

namespace sh::render {

enum class TextStyle : std::uint8_t { Regular = 0, Bold = 1, Mono = 2 };

struct TextTexture {
  unsigned texture = 0;
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels
  std::uint64_t last_used = 0;
};

class TextCache {
 public:
  /// font_dir: the DejaVu folder (empty: the Debian default). Throws std::runtime_error when
  /// SDL_ttf or a font cannot be opened, naming the file and the package.
  explicit TextCache(std::string font_dir);
  ~TextCache();
  TextCache(const TextCache&) = delete;
  TextCache& operator=(const TextCache&) = delete;

  /// The texture of s (UTF-8, non-empty) in style at px pixels; needs a current GL context.
  const TextTexture& get(const std::string& s, TextStyle style, int px);
  /// Drops the textures not used in this or the previous frame.
  void end_frame();
  /// Deletes every texture (GL context still current).
  void clear();

 private:
  TTF_Font* font(TextStyle style, int px);
  std::string dir_;
  std::map<std::pair<int, int>, TTF_Font*> fonts_;
  std::map<std::tuple<std::string, int, int>, TextTexture> cache_;
  std::uint64_t frame_ = 0;
};

}  // namespace sh::render
