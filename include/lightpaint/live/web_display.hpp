#pragma once
// The browser display (docs/live.md): an HTTP + WebSocket server (Boost.Beast) that serves the
// display page to one tablet and streams it the frames, and an operator page with the loop's
// figures. Each page's URL carries its own random token; requests without it are refused (401),
// with a wrong one too (403); a second display is refused (409) while one is connected.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lightpaint/live/live_loop.hpp"

namespace lightpaint {

struct WebDisplayOptions {
  std::string host = "127.0.0.1";  ///< where to listen: loopback unless the user says otherwise
  std::uint16_t port = 8765;       ///< 0: any free port
  std::string display_token, operator_token;  ///< empty: random (128 bits)
};

/// What the page said about the device when it connected.
struct DisplayClient {
  bool connected = false;
  std::string address, user_agent;
  int screen_width = 0, screen_height = 0;  ///< CSS pixels
  double device_pixel_ratio = 0;
  double refresh_hz = 0;    ///< measured from requestAnimationFrame
  double clock_rtt_ms = 0;  ///< the best round trip of its clock sync
  bool armed = false;       ///< tapped: full screen, nothing but the frame
};

class WebDisplay final : public FrameSink {
 public:
  /// Binds and starts serving. Throws InputError when the address cannot be bound (a port in
  /// use, an address not of this computer), naming it and what to change.
  explicit WebDisplay(WebDisplayOptions options);
  ~WebDisplay() override;
  WebDisplay(const WebDisplay&) = delete;
  WebDisplay& operator=(const WebDisplay&) = delete;

  void publish(std::uint64_t sequence, const std::vector<std::uint8_t>& message) override;
  void take_reports(std::vector<SinkReport>& out) override;
  bool connected() const override;
  std::string describe() const override;

  std::uint16_t port() const;
  /// http://HOST:PORT/display?token=... (HOST as given; for 0.0.0.0, this computer's name).
  std::string display_url() const;
  std::string operator_url() const;
  DisplayClient client() const;
  /// Waits until a display page is connected (and armed, when `armed`); false on timeout.
  bool wait_for_display(Seconds timeout, bool armed) const;
  /// The operator page's figures (a JSON object), replaced whenever the loop reports.
  void set_status(const std::string& json);

  struct Impl;  // the server's state (web_display.cpp)

 private:
  std::shared_ptr<Impl> impl_;
};

/// A random token: 32 hex digits from the system's random source.
std::string random_token();

}  // namespace lightpaint
