#include "text_cache.hpp"

#include <glad/gl.h>

#include <SDL.h>
#include <SDL_ttf.h>

#include <stdexcept>

namespace sh::render {

namespace {
const char* file_of(TextStyle s) {
  switch (s) {
    case TextStyle::Bold:
      return "DejaVuSans-Bold.ttf";
    case TextStyle::Mono:
      return "DejaVuSansMono.ttf";
    case TextStyle::Regular:
      break;
  }
  return "DejaVuSans.ttf";
}
}  // namespace

TextCache::TextCache(std::string font_dir)
    : dir_(font_dir.empty() ? std::string(STEADYHAND_FONT_DIR) : std::move(font_dir)) {
  if (!TTF_WasInit() && TTF_Init() != 0) throw std::runtime_error(std::string("SDL_ttf: ") + TTF_GetError());
  font(TextStyle::Regular, 16);  // fail early on a missing font
}

TextCache::~TextCache() {
  for (auto& [k, f] : fonts_) TTF_CloseFont(f);
}

TTF_Font* TextCache::font(TextStyle style, int px) {
  const auto key = std::make_pair(int(style), px);
  if (auto it = fonts_.find(key); it != fonts_.end()) return it->second;
  const std::string path = dir_ + "/" + file_of(style);
  TTF_Font* f = TTF_OpenFont(path.c_str(), px);
  if (!f)
    throw std::runtime_error("cannot open the font " + path + " (Debian package fonts-dejavu-core): " + TTF_GetError());
  TTF_SetFontHinting(f, TTF_HINTING_LIGHT);
  fonts_[key] = f;
  return f;
}

const TextTexture& TextCache::get(const std::string& s, TextStyle style, int px) {
  const auto key = std::make_tuple(s, int(style), px);
  if (auto it = cache_.find(key); it != cache_.end()) {
    it->second.last_used = frame_;
    return it->second;
  }
  SDL_Surface* raw = TTF_RenderUTF8_Blended(font(style, px), s.c_str(), SDL_Color{255, 255, 255, 255});
  if (!raw) throw std::runtime_error(std::string("SDL_ttf cannot render text: ") + TTF_GetError());
  SDL_Surface* rgba = SDL_ConvertSurfaceFormat(raw, SDL_PIXELFORMAT_RGBA32, 0);
  SDL_FreeSurface(raw);
  if (!rgba) throw std::runtime_error(std::string("SDL cannot convert text surface: ") + SDL_GetError());
  TextTexture t;
  t.width = rgba->w;
  t.height = rgba->h;
  t.last_used = frame_;
  glGenTextures(1, &t.texture);
  glBindTexture(GL_TEXTURE_2D, t.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, rgba->pitch / 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, t.width, t.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba->pixels);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  SDL_FreeSurface(rgba);
  return cache_.emplace(key, t).first->second;
}

void TextCache::end_frame() {
  for (auto it = cache_.begin(); it != cache_.end();) {
    if (frame_ - it->second.last_used > 1) {
      glDeleteTextures(1, &it->second.texture);
      it = cache_.erase(it);
    } else {
      ++it;
    }
  }
  ++frame_;
}

void TextCache::clear() {
  for (auto& [k, t] : cache_) glDeleteTextures(1, &t.texture);
  cache_.clear();
}

}  // namespace sh::render
