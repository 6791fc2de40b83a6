#include "steadyhand/render/boxplot.hpp"

#include <SDL.h>
#include <SDL_ttf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace sh {

namespace {

// RAII for the SDL pieces; TTF and SDL are initialised per plot (cheap, and no global state kept).
struct Canvas {
  SDL_Surface* surface = nullptr;
  SDL_Renderer* r = nullptr;
  TTF_Font* font = nullptr;
  TTF_Font* small = nullptr;
  Canvas(int w, int h) {
    if (TTF_Init() != 0) throw std::runtime_error(std::string("SDL_ttf: ") + TTF_GetError());
    surface = SDL_CreateRGBSurfaceWithFormat(0, w, h, 32, SDL_PIXELFORMAT_RGBA32);
    if (!surface) throw std::runtime_error(std::string("SDL: ") + SDL_GetError());
    r = SDL_CreateSoftwareRenderer(surface);
    if (!r) throw std::runtime_error(std::string("SDL software renderer: ") + SDL_GetError());
    font = TTF_OpenFont(kDefaultFont, 17);
    small = TTF_OpenFont(kDefaultFont, 13);
    if (!font || !small) throw std::runtime_error(std::string("cannot open the font ") + kDefaultFont + ": " + TTF_GetError());
    SDL_SetRenderDrawBlendMode(r, SDL_BLENDMODE_BLEND);
  }
  ~Canvas() {
    if (small) TTF_CloseFont(small);
    if (font) TTF_CloseFont(font);
    if (r) SDL_DestroyRenderer(r);
    if (surface) SDL_FreeSurface(surface);
    TTF_Quit();
  }
  void color(Uint8 cr, Uint8 cg, Uint8 cb, Uint8 ca = 255) { SDL_SetRenderDrawColor(r, cr, cg, cb, ca); }
  void rect(int x, int y, int w, int h, bool fill) {
    SDL_Rect q{x, y, w, h};
    fill ? SDL_RenderFillRect(r, &q) : SDL_RenderDrawRect(r, &q);
  }
  void line(int x0, int y0, int x1, int y1) { SDL_RenderDrawLine(r, x0, y0, x1, y1); }
  // Text anchored by (ax, ay) in {0: left/top, 1: centre, 2: right/bottom}.
  void text(const std::string& s, int x, int y, int ax, int ay, bool is_small = false, bool vertical = false) {
    SDL_RenderFlush(r);
    SDL_Surface* t = TTF_RenderUTF8_Blended(is_small ? small : font, s.c_str(), SDL_Color{40, 40, 40, 255});
    if (!t) return;
    SDL_Surface* src = t;
    if (vertical) {
      // Rotate 90° counter-clockwise by copying pixels (SDL2 has no surface rotation).
      src = SDL_CreateRGBSurfaceWithFormat(0, t->h, t->w, 32, t->format->format);
      SDL_LockSurface(t);
      SDL_LockSurface(src);
      for (int yy = 0; yy < t->h; ++yy)
        for (int xx = 0; xx < t->w; ++xx)
          std::memcpy(static_cast<Uint8*>(src->pixels) + (t->w - 1 - xx) * src->pitch + yy * 4,
                      static_cast<Uint8*>(t->pixels) + yy * t->pitch + xx * 4, 4);
      SDL_UnlockSurface(src);
      SDL_UnlockSurface(t);
    }
    SDL_Rect dst{x - (ax * src->w) / 2, y - (ay * src->h) / 2, src->w, src->h};
    SDL_SetSurfaceBlendMode(src, SDL_BLENDMODE_BLEND);
    SDL_BlitSurface(src, nullptr, surface, &dst);
    if (src != t) SDL_FreeSurface(src);
    SDL_FreeSurface(t);
  }
};

double nice_step(double range) {
  const double raw = range / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

}  // namespace

render::Image box_plot(const std::string& title, const std::string& y_label, const std::vector<BoxSeries>& series, int width,
               int height) {
  Canvas c(width, height);
  c.color(255, 255, 255);
  SDL_RenderClear(c.r);
  const int left = 80, right = 30, top = 50, bottom = 60;
  const int pw = width - left - right, ph = height - top - bottom;

  double lo = 0.0, hi = 1e-9;
  // Every value is an outlier or lies within the whiskers.
  for (const BoxSeries& s : series) {
    if (s.box.count > 0) lo = std::min(lo, s.box.whisker_lo), hi = std::max(hi, s.box.whisker_hi);
    for (double v : s.box.outliers) lo = std::min(lo, v), hi = std::max(hi, v);
    if (s.reference) lo = std::min(lo, *s.reference), hi = std::max(hi, *s.reference);
  }
  const double step = nice_step(hi - lo);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  const auto Y = [&](double v) { return top + static_cast<int>(std::lround((hi - v) / (hi - lo) * ph)); };

  // Grid and axis labels.
  for (double v = lo; v <= hi + 1e-9 * step; v += step) {
    c.color(230, 230, 230);
    c.line(left, Y(v), left + pw, Y(v));
    char b[32];
    std::snprintf(b, sizeof b, step < 0.1 ? "%.2f" : (step < 1 ? "%.1f" : "%.0f"), v);
    c.text(b, left - 8, Y(v), 2, 1, true);
  }
  c.color(80, 80, 80);
  c.rect(left, top, pw, ph, false);
  c.text(title, width / 2, 14, 1, 0);
  c.text(y_label, 18, top + ph / 2, 1, 1, true, true);

  const int n = static_cast<int>(series.size());
  for (int i = 0; i < n; ++i) {
    const BoxSeries& s = series[static_cast<std::size_t>(i)];
    const int cx = left + (2 * i + 1) * pw / (2 * n);
    const int half = std::max(8, pw / (5 * n));
    c.text(s.label, cx, top + ph + 10, 1, 0);
    if (s.box.count == 0) continue;
    const BoxStats& b = s.box;
    c.color(70, 110, 170);
    c.line(cx, Y(b.whisker_lo), cx, Y(b.q1));
    c.line(cx, Y(b.q3), cx, Y(b.whisker_hi));
    c.line(cx - half / 2, Y(b.whisker_lo), cx + half / 2, Y(b.whisker_lo));
    c.line(cx - half / 2, Y(b.whisker_hi), cx + half / 2, Y(b.whisker_hi));
    c.color(180, 205, 235);
    c.rect(cx - half, Y(b.q3), 2 * half, std::max(1, Y(b.q1) - Y(b.q3)), true);
    c.color(70, 110, 170);
    c.rect(cx - half, Y(b.q3), 2 * half, std::max(1, Y(b.q1) - Y(b.q3)), false);
    c.color(200, 60, 40);
    c.rect(cx - half, Y(b.median) - 1, 2 * half, 3, true);
    c.color(70, 110, 170);
    for (double o : b.outliers) c.rect(cx - 2, Y(o) - 2, 5, 5, false);
    if (s.reference) {
      // The paper's mean: a dark diamond beside the box.
      c.color(30, 30, 30);
      const int rx = cx + half + 10, ry = Y(*s.reference);
      for (int d = 0; d <= 5; ++d) c.line(rx - 5 + d, ry - d, rx - 5 + d, ry + d), c.line(rx + 5 - d, ry - d, rx + 5 - d, ry + d);
    }
  }
  c.text("box: quartiles, red: median, whiskers: 1.5 IQR, squares: outliers, diamond: the paper's mean", width / 2,
         height - 8, 1, 2, true);
  SDL_RenderPresent(c.r);

  render::Image img(width, height);
  SDL_LockSurface(c.surface);
  for (int y = 0; y < height; ++y)
    std::memcpy(img.rgba.data() + static_cast<std::size_t>(y) * width * 4,
                static_cast<const Uint8*>(c.surface->pixels) + y * c.surface->pitch, static_cast<std::size_t>(width) * 4);
  SDL_UnlockSurface(c.surface);
  return img;
}

}  // namespace sh
