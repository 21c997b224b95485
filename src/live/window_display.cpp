#include "lightpaint/live/window_display.hpp"

#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "lightpaint/live/wire.hpp"

namespace lightpaint {

struct WindowDisplay::Impl {
  WindowDisplayOptions o;
  std::thread thread;
  mutable std::mutex mutex;
  std::condition_variable ready_cv;
  bool ready = false, stop = false;
  std::string error;
  // The newest frame published and not yet taken.
  std::vector<std::uint8_t> pending;
  std::uint64_t pending_seq = 0;
  bool pending_new = false;
  std::vector<SinkReport> reports;
  WindowFigures figures;

  void run();
  // The window on the chosen screen, its renderer and their figures; false (after fail())
  // when there is none.
  bool open(SDL_Window*& window, SDL_Renderer*& renderer, double& hz, int& w, int& h);
  // Each refresh: the newest frame published, drawn and presented, until stop.
  void present_loop(SDL_Renderer* renderer, double hz, int w, int h);
  void fail(const std::string& why) {
    std::lock_guard lock(mutex);
    error = why;
    ready = true;
    ready_cv.notify_all();
  }
};

namespace {
// The frame as triangles in window pixels: each segment a quad the line's width wide, each point
// a disc (round joins and caps), polygons as fans.
void build_geometry(const DecodedFrame& d, int w, int h, std::vector<SDL_Vertex>& v,
                    std::vector<int>& idx) {
  v.clear();
  idx.clear();
  const VectorFrame& f = d.frame;
  if (!d.header.lit || f.width <= 0 || f.height <= 0) return;
  const float s = std::min(static_cast<float>(w) / f.width, static_cast<float>(h) / f.height);
  const float ox = (w - f.width * s) / 2, oy = (h - f.height * s) / 2;
  const float r = 0.5f * f.line_width_px * s;
  auto colour = [](const std::array<float, 3>& c) {
    // Decoded colours are sRGB in [0, 1] (what the wire carries).
    return SDL_Color{static_cast<Uint8>(std::lround(c[0] * 255)),
                     static_cast<Uint8>(std::lround(c[1] * 255)),
                     static_cast<Uint8>(std::lround(c[2] * 255)), 255};
  };
  auto vertex = [&](float x, float y, SDL_Color c) {
    v.push_back(SDL_Vertex{SDL_FPoint{x, y}, c, SDL_FPoint{0, 0}});
    return static_cast<int>(v.size() - 1);
  };
  auto px = [&](const Vec2f& p) { return Vec2f(ox + p.x() * s, oy + p.y() * s); };
  auto disc = [&](const Vec2f& c, SDL_Color col) {
    const int centre = vertex(c.x(), c.y(), col);
    constexpr int kSides = 8;
    const int first = static_cast<int>(v.size());
    for (int k = 0; k < kSides; ++k) {
      const float a = static_cast<float>(2 * M_PI * k / kSides);
      vertex(c.x() + r * std::cos(a), c.y() + r * std::sin(a), col);
    }
    for (int k = 0; k < kSides; ++k) {
      idx.push_back(centre);
      idx.push_back(first + k);
      idx.push_back(first + (k + 1) % kSides);
    }
  };
  auto segment = [&](const Vec2f& a, const Vec2f& b, SDL_Color col) {
    const Vec2f dir = b - a;
    const float len = dir.norm();
    if (!(len > 1e-6f)) return;
    const Vec2f n = Vec2f(-dir.y(), dir.x()) * (r / len);
    const int i0 = vertex(a.x() + n.x(), a.y() + n.y(), col);
    vertex(b.x() + n.x(), b.y() + n.y(), col);
    vertex(b.x() - n.x(), b.y() - n.y(), col);
    vertex(a.x() - n.x(), a.y() - n.y(), col);
    for (int k : {0, 1, 2, 0, 2, 3}) idx.push_back(i0 + k);
  };
  for (std::size_t k = 0; k < f.polygons(); ++k) {
    const std::uint32_t b = f.polygon_begin[k], e = f.polygon_begin[k + 1];
    if (e - b < 3) continue;
    const SDL_Color col = colour(f.polygon_rgb[k]);
    const int first = static_cast<int>(v.size());
    for (std::uint32_t i = b; i < e; ++i) {
      const Vec2f p = px(f.polygon_points[i]);
      vertex(p.x(), p.y(), col);
    }
    for (std::uint32_t i = 1; i + 1 < e - b; ++i) {
      idx.push_back(first);
      idx.push_back(first + static_cast<int>(i));
      idx.push_back(first + static_cast<int>(i) + 1);
    }
  }
  for (const VectorFrame::Line& l : f.lines) {
    const std::uint32_t n = l.end - l.begin;
    for (std::uint32_t i = 0; i < n; ++i) {
      const Vec2f a = px(f.points[l.begin + i]);
      const SDL_Color col = colour(f.rgb[l.begin + i]);
      disc(a, col);
      if (i + 1 < n)
        segment(a, px(f.points[l.begin + i + 1]), col);
      else if (l.closed && n > 2)
        segment(a, px(f.points[l.begin]), col);
    }
  }
}
}  // namespace

bool WindowDisplay::Impl::open(SDL_Window*& window, SDL_Renderer*& renderer, double& hz, int& w,
                               int& h) {
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    fail(std::string("cannot open a window: ") + SDL_GetError() +
         " (is there a display? $DISPLAY, or run under Xvfb; or use --display web)");
    return false;
  }
  const int screens = SDL_GetNumVideoDisplays();
  if (o.screen < 0 || o.screen >= screens) {
    SDL_Quit();
    fail("--screen " + std::to_string(o.screen) + " does not exist: this computer has " +
         std::to_string(screens) + " screen(s), 0 to " + std::to_string(screens - 1));
    return false;
  }
  SDL_DisplayMode mode{};
  SDL_GetDesktopDisplayMode(o.screen, &mode);
  SDL_Rect bounds{};
  SDL_GetDisplayBounds(o.screen, &bounds);
  hz = o.refresh_hz > 0 ? o.refresh_hz : (mode.refresh_rate > 0 ? mode.refresh_rate : 60);
  const Uint32 flags =
      SDL_WINDOW_BORDERLESS | SDL_WINDOW_SHOWN | (o.fullscreen ? SDL_WINDOW_FULLSCREEN_DESKTOP : 0);
  window = SDL_CreateWindow("lightpaint", bounds.x, bounds.y, bounds.w, bounds.h, flags);
  if (!window) {
    const std::string why = SDL_GetError();
    SDL_Quit();
    fail("cannot open a window: " + why);
    return false;
  }
  SDL_ShowCursor(SDL_DISABLE);
  renderer = SDL_CreateRenderer(window, -1, SDL_RENDERER_ACCELERATED | SDL_RENDERER_PRESENTVSYNC);
  if (!renderer) renderer = SDL_CreateRenderer(window, -1, SDL_RENDERER_SOFTWARE);
  if (!renderer) {
    const std::string why = SDL_GetError();
    SDL_DestroyWindow(window);
    SDL_Quit();
    fail("cannot draw in the window: " + why);
    return false;
  }
  SDL_RendererInfo info{};
  SDL_GetRendererInfo(renderer, &info);
  SDL_GetRendererOutputSize(renderer, &w, &h);
  // Warm up: the first geometry drawn makes the driver build its pipeline (30 ms with Mesa's
  // software OpenGL), which would cost the first lit frame a refresh. A black triangle, twice.
  for (int k = 0; k < 2; ++k) {
    const SDL_Vertex warm[3] = {{{0, 0}, {0, 0, 0, 255}, {0, 0}},
                                {{8, 0}, {0, 0, 0, 255}, {0, 0}},
                                {{0, 8}, {0, 0, 0, 255}, {0, 0}}};
    SDL_SetRenderDrawColor(renderer, 0, 0, 0, 255);
    SDL_RenderClear(renderer);
    SDL_RenderGeometry(renderer, nullptr, warm, 3, nullptr, 0);
    SDL_RenderPresent(renderer);
  }
  {
    std::lock_guard lock(mutex);
    figures.refresh_hz = hz;
    figures.width = w;
    figures.height = h;
    figures.vsync = (info.flags & SDL_RENDERER_PRESENTVSYNC) != 0;
    figures.driver = std::string(SDL_GetCurrentVideoDriver()) + "/" + info.name;
    ready = true;
  }
  ready_cv.notify_all();
  return true;
}

void WindowDisplay::Impl::present_loop(SDL_Renderer* renderer, double hz, int w, int h) {
  const double period = 1 / hz;
  std::vector<std::uint8_t> message;
  message.reserve(1 << 20);
  std::vector<SDL_Vertex> vertices;
  std::vector<int> indices;
  double last_present = 0, next_slot = std::ceil(host_now_s() / period) * period;
  // Whether the driver's vsync is real: presents that return at once are not waiting for one.
  bool paced = !figures.vsync;
  int probes = 0;
  double probe_sum = 0;
  while (true) {
    {
      std::lock_guard lock(mutex);
      if (stop) break;
    }
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
    }
    if (paced) {
      const double wait = next_slot - host_now_s();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      next_slot += period;
      if (next_slot < host_now_s()) next_slot = std::ceil(host_now_s() / period) * period;
    }
    std::uint64_t seq = 0;
    {
      std::lock_guard lock(mutex);
      if (pending_new) {
        std::swap(message, pending);
        seq = pending_seq;
        pending_new = false;
        reports.push_back({seq, SinkReport::sent, host_now_s()});
      }
    }
    if (seq != 0) {
      try {
        build_geometry(decode_frame(message.data(), message.size()), w, h, vertices, indices);
      } catch (const InputError&) {
        vertices.clear();
        indices.clear();
      }
    }
    SDL_SetRenderDrawColor(renderer, 0, 0, 0, 255);
    SDL_RenderClear(renderer);
    if (!indices.empty())
      SDL_RenderGeometry(renderer, nullptr, vertices.data(), static_cast<int>(vertices.size()),
                         indices.data(), static_cast<int>(indices.size()));
    SDL_RenderPresent(renderer);
    const double now = host_now_s();
    std::lock_guard lock(mutex);
    if (seq != 0) reports.push_back({seq, SinkReport::presented, now});
    if (last_present > 0) {
      const double gap = now - last_present;
      if (!paced && probes < 30) {
        probe_sum += gap;
        if (++probes == 30 && probe_sum / 30 < 0.7 * period) paced = true, figures.vsync = false;
      }
      const auto periods = static_cast<long>(std::lround(gap / period));
      if (periods > 1) figures.missed_refreshes += static_cast<std::uint64_t>(periods - 1);
    }
    last_present = now;
    ++figures.presents;
  }
}

void WindowDisplay::Impl::run() {
  SDL_Window* window = nullptr;
  SDL_Renderer* renderer = nullptr;
  double hz = 60;
  int w = 0, h = 0;
  if (!open(window, renderer, hz, w, h)) return;
  present_loop(renderer, hz, w, h);
  SDL_DestroyRenderer(renderer);
  SDL_DestroyWindow(window);
  SDL_Quit();
}

WindowDisplay::WindowDisplay(WindowDisplayOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->o = options;
  impl_->pending.reserve(1 << 20);
  impl_->reports.reserve(1 << 14);
  impl_->thread = std::thread([this] { impl_->run(); });
  std::unique_lock lock(impl_->mutex);
  impl_->ready_cv.wait(lock, [&] { return impl_->ready; });
  if (!impl_->error.empty()) {
    const std::string why = impl_->error;
    lock.unlock();
    impl_->thread.join();
    throw Error(why);
  }
}

WindowDisplay::~WindowDisplay() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stop = true;
  }
  if (impl_->thread.joinable()) impl_->thread.join();
}

void WindowDisplay::publish(std::uint64_t sequence, const std::vector<std::uint8_t>& message) {
  std::lock_guard lock(impl_->mutex);
  impl_->pending.assign(message.begin(), message.end());
  impl_->pending_seq = sequence;
  impl_->pending_new = true;
}

void WindowDisplay::take_reports(std::vector<SinkReport>& out) {
  std::lock_guard lock(impl_->mutex);
  out.insert(out.end(), impl_->reports.begin(), impl_->reports.end());
  impl_->reports.clear();
}

WindowFigures WindowDisplay::figures() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->figures;
}

std::string WindowDisplay::describe() const {
  const WindowFigures f = figures();
  char text[200];
  std::snprintf(text, sizeof text, "window %d x %d on screen %d (%s), %.0f Hz, %s", f.width,
                f.height, impl_->o.screen, f.driver.c_str(), f.refresh_hz,
                f.vsync ? "vsync" : "paced by a clock (no vsync)");
  return text;
}

}  // namespace lightpaint
