// The browser display's server: Boost.Beast (HTTP/1.1 and WebSocket) on one I/O thread. The
// heavy Beast templates stay in this one translation unit.
#include "lightpaint/live/web_display.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <mutex>
#include <random>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "live_pages.hpp"

namespace lightpaint {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

std::string random_token() {
  std::random_device rd;  // the system's random source
  std::string out;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t v = rd();
    for (int k = 0; k < 8; ++k) out += hex[(v >> (4 * k)) & 15];
  }
  return out;
}

namespace {
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned diff = 0;  // the same time whichever character differs
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned>(a[i] ^ b[i]);
  return diff == 0;
}

struct Target {
  std::string path, token;
};
Target parse_target(std::string_view t) {
  Target out;
  const std::size_t q = t.find('?');
  out.path = std::string(t.substr(0, q));
  if (q == std::string_view::npos) return out;
  std::string_view rest = t.substr(q + 1);
  while (!rest.empty()) {
    const std::size_t amp = rest.find('&');
    const std::string_view kv = rest.substr(0, amp);
    if (kv.substr(0, 6) == "token=") out.token = std::string(kv.substr(6));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return out;
}
}  // namespace

class WsSession;

struct WebDisplay::Impl {
  WebDisplayOptions o;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::uint16_t port = 0;

  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::vector<std::uint8_t> pending, latest;  // the newest frame not yet sent; the newest frame
  std::uint64_t pending_seq = 0;
  bool pending_new = false;
  std::vector<SinkReport> reports;
  DisplayClient client;
  std::string status = "{}";

  std::weak_ptr<WsSession> display;  // the I/O thread only

  void accept();
  void try_send();
};

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, std::shared_ptr<WebDisplay::Impl> impl)
      : ws_(std::move(socket)), impl_(std::move(impl)), pace_(ws_.get_executor()) {}

  void run(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.write_buffer_bytes(1 << 16);
    // Each frame goes out at once: no Nagle delay waiting for the page's acknowledgement.
    beast::error_code nodelay_ec;
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), nodelay_ec);
    std::string address;
    beast::error_code ec;
    const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    if (!ec) address = remote.address().to_string();
    const std::string agent(req[http::field::user_agent]);
    ws_.async_accept(req, [self = shared_from_this(), address, agent](beast::error_code e) {
      if (e) return;
      self->impl_->display = self;
      {
        std::lock_guard lock(self->impl_->mutex);
        self->impl_->client = DisplayClient{};
        self->impl_->client.connected = true;
        self->impl_->client.address = address;
        self->impl_->client.user_agent = agent;
      }
      self->impl_->changed.notify_all();
      self->read();
      self->write();
    });
  }

  void write() {
    if (writing_ || closed_) return;
    if (!texts_.empty()) {
      writing_ = true;
      ws_.text(true);
      ws_.async_write(asio::buffer(texts_.front()),
                      [self = shared_from_this()](beast::error_code e, std::size_t) {
                        self->writing_ = false;
                        self->texts_.pop_front();
                        if (e) return self->close();
                        self->write();
                      });
      return;
    }
    // At most two frames on the way to the page (a slow link gets the newest, not a queue), and
    // at most two per refresh of the page (it draws one: WiFi carries no frames it drops).
    if (in_flight_ >= 2) return;
    const double now = host_now_s();
    const double gap = 0.5 / std::max(30.0, refresh_hz_);
    if (now < last_send_s_ + gap) {
      if (!pace_armed_) {
        pace_armed_ = true;
        pace_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(last_send_s_ + gap - now)));
        pace_.async_wait([self = shared_from_this()](beast::error_code) {
          self->pace_armed_ = false;
          self->write();
        });
      }
      return;
    }
    {
      std::lock_guard lock(impl_->mutex);
      if (!impl_->pending_new) return;
      std::swap(sending_, impl_->pending);
      sending_seq_ = impl_->pending_seq;
      impl_->pending_new = false;
    }
    last_send_s_ = now;
    writing_ = true;
    ws_.binary(true);
    ws_.async_write(
        asio::buffer(sending_), [self = shared_from_this()](beast::error_code e, std::size_t) {
          self->writing_ = false;
          if (e) return self->close();
          ++self->in_flight_;
          {
            std::lock_guard lock(self->impl_->mutex);
            self->impl_->reports.push_back({self->sending_seq_, SinkReport::sent, host_now_s()});
          }
          self->write();
        });
  }

 private:
  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code e, std::size_t) {
      if (e) return self->close();
      try {
        self->on_message(beast::buffers_to_string(self->in_.data()));
      } catch (const nlohmann::json::exception&) {
        // A message of the wrong shape (a field of the wrong type): ignored, like an unknown one.
      }
      self->in_.consume(self->in_.size());
      self->read();
    });
  }

  void on_message(const std::string& text) {
    nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
    if (!m.is_object() || !m.contains("type")) return;
    const std::string type = m.value("type", "");
    if (type == "ping") {
      // The page's clock sync: its time back with ours (ms on this computer's steady clock).
      texts_.push_back(
          nlohmann::json{{"type", "pong"}, {"c", m.value("c", 0.0)}, {"s", host_now_s() * 1e3}}
              .dump());
      write();
    } else if (type == "presented" || type == "dropped") {
      in_flight_ = std::max(0, in_flight_ - 1);
      if (type == "presented") {
        std::lock_guard lock(impl_->mutex);
        impl_->reports.push_back(
            {m.value("seq", std::uint64_t{0}), SinkReport::presented, m.value("t", 0.0) / 1e3});
      }
      write();
    } else if (type == "hello" || type == "state") {
      std::lock_guard lock(impl_->mutex);
      DisplayClient& c = impl_->client;
      c.screen_width = m.value("screen_width", c.screen_width);
      c.screen_height = m.value("screen_height", c.screen_height);
      c.device_pixel_ratio = m.value("dpr", c.device_pixel_ratio);
      c.refresh_hz = m.value("refresh_hz", c.refresh_hz);
      if (c.refresh_hz >= 30 && c.refresh_hz <= 500) refresh_hz_ = c.refresh_hz;
      c.clock_rtt_ms = m.value("rtt_ms", c.clock_rtt_ms);
      c.armed = m.value("armed", c.armed);
      impl_->changed.notify_all();
    }
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    if (impl_->display.lock().get() == this) {
      impl_->display.reset();
      std::lock_guard lock(impl_->mutex);
      impl_->client.connected = false;
      impl_->client.armed = false;
    }
    impl_->changed.notify_all();
    beast::error_code ec;
    pace_.cancel();
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<WebDisplay::Impl> impl_;
  beast::flat_buffer in_;
  std::vector<std::uint8_t> sending_;
  std::uint64_t sending_seq_ = 0;
  std::deque<std::string> texts_;
  asio::steady_timer pace_;
  double last_send_s_ = 0, refresh_hz_ = 60;
  bool writing_ = false, closed_ = false, pace_armed_ = false;
  int in_flight_ = 0;
};

namespace {
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, std::shared_ptr<WebDisplay::Impl> impl)
      : stream_(std::move(socket)), impl_(std::move(impl)) {}
  void run() { read(); }

 private:
  void read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, req_,
                     [self = shared_from_this()](beast::error_code e, std::size_t) {
                       if (e) return self->shutdown();
                       self->route();
                     });
  }

  template <class Body>
  void send(http::response<Body>&& res) {
    res.set(http::field::server, "lightpaint");
    res.set(http::field::cache_control, "no-store");
    res.keep_alive(req_.keep_alive());
    res.prepare_payload();
    auto sp = std::make_shared<http::response<Body>>(std::move(res));
    http::async_write(stream_, *sp,
                      [self = shared_from_this(), sp](beast::error_code e, std::size_t) {
                        if (e || !sp->keep_alive()) return self->shutdown();
                        self->read();
                      });
  }

  void text(http::status status, const std::string& type, std::string body) {
    http::response<http::string_body> res{status, req_.version()};
    res.set(http::field::content_type, type);
    res.body() = std::move(body);
    send(std::move(res));
  }

  void refuse(http::status status, const std::string& why) {
    text(status, "text/plain; charset=utf-8", why + "\n");
  }

  void route() {
    const Target t = parse_target(std::string_view(req_.target().data(), req_.target().size()));
    const bool is_display = t.path == "/display" || t.path == "/ws";
    const bool is_operator = t.path == "/operator" || t.path == "/status" || t.path == "/frame";
    if (!is_display && !is_operator)
      return refuse(http::status::not_found, "no such page: open the URL lightpaint live printed");
    if (t.token.empty())
      return refuse(http::status::unauthorized,
                    "this page needs its token: open the whole URL lightpaint live printed");
    const bool display_ok = same_token(t.token, impl_->o.display_token);
    const bool operator_ok = same_token(t.token, impl_->o.operator_token);
    if ((is_display && !display_ok) || (is_operator && !operator_ok))
      return refuse(http::status::forbidden,
                    "wrong token: open the URL lightpaint live printed for this run");
    if (req_.method() != http::verb::get)
      return refuse(http::status::method_not_allowed, "only GET");

    if (t.path == "/ws") {
      if (!websocket::is_upgrade(req_))
        return refuse(http::status::bad_request, "the display's stream is a WebSocket");
      if (impl_->display.lock())
        return refuse(http::status::conflict,
                      "another display is already connected: close it first (one at a time)");
      std::make_shared<WsSession>(stream_.release_socket(), impl_)->run(std::move(req_));
      return;
    }
    if (t.path == "/display")
      return text(http::status::ok, "text/html; charset=utf-8", kDisplayPage);
    if (t.path == "/operator")
      return text(http::status::ok, "text/html; charset=utf-8", kOperatorPage);
    if (t.path == "/status") {
      std::string body;
      {
        std::lock_guard lock(impl_->mutex);
        body = impl_->status;
      }
      return text(http::status::ok, "application/json", std::move(body));
    }
    // /frame: the newest frame, for the operator's thumbnail.
    http::response<http::vector_body<std::uint8_t>> res{http::status::ok, req_.version()};
    res.set(http::field::content_type, "application/octet-stream");
    {
      std::lock_guard lock(impl_->mutex);
      res.body() = impl_->latest;
    }
    send(std::move(res));
  }

  void shutdown() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
  std::shared_ptr<WebDisplay::Impl> impl_;
};
}  // namespace

void WebDisplay::Impl::accept() {
  acceptor.async_accept([this](beast::error_code e, tcp::socket socket) {
    if (e) return;  // closed: shutting down
    // The Impl outlives the I/O thread, which is joined before it goes.
    std::make_shared<HttpSession>(std::move(socket),
                                  std::shared_ptr<Impl>(std::shared_ptr<Impl>{}, this))
        ->run();
    accept();
  });
}

void WebDisplay::Impl::try_send() {
  if (auto s = display.lock()) s->write();
}

WebDisplay::WebDisplay(WebDisplayOptions options) : impl_(std::make_shared<Impl>()) {
  Impl& m = *impl_;
  m.o = std::move(options);
  if (m.o.display_token.empty()) m.o.display_token = random_token();
  if (m.o.operator_token.empty()) m.o.operator_token = random_token();
  if (m.o.display_token == m.o.operator_token)
    throw InputError("the display and operator tokens must differ");
  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(m.o.host, ec);
  if (ec)
    throw InputError("--web-host \"" + m.o.host +
                     "\" is not an IP address: use 127.0.0.1 (this computer only), 0.0.0.0 (every "
                     "network) or one of this computer's addresses");
  const tcp::endpoint endpoint(address, m.o.port);
  m.acceptor.open(endpoint.protocol(), ec);
  if (!ec) m.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(endpoint, ec);
  if (!ec) m.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw InputError("cannot listen on " + m.o.host + ":" + std::to_string(m.o.port) + " (" +
                     ec.message() + "): choose another --web-port (0: any free one)" +
                     (m.o.host == "127.0.0.1" ? "" : " or another --web-host"));
  m.port = m.acceptor.local_endpoint().port();
  m.pending.reserve(1 << 20);
  m.latest.reserve(1 << 20);
  m.reports.reserve(1 << 14);
  m.accept();
  m.thread = std::thread([&m] { m.ioc.run(); });
}

WebDisplay::~WebDisplay() {
  asio::post(impl_->ioc, [m = impl_.get()] {
    beast::error_code ec;
    m->acceptor.close(ec);
    m->ioc.stop();
  });
  impl_->thread.join();
}

void WebDisplay::publish(std::uint64_t sequence, const std::vector<std::uint8_t>& message) {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->pending.assign(message.begin(), message.end());
    impl_->latest.assign(message.begin(), message.end());
    impl_->pending_seq = sequence;
    impl_->pending_new = true;
  }
  asio::post(impl_->ioc, [m = impl_.get()] { m->try_send(); });
}

void WebDisplay::take_reports(std::vector<SinkReport>& out) {
  std::lock_guard lock(impl_->mutex);
  out.insert(out.end(), impl_->reports.begin(), impl_->reports.end());
  impl_->reports.clear();
}

bool WebDisplay::connected() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->client.connected;
}

DisplayClient WebDisplay::client() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->client;
}

bool WebDisplay::wait_for_display(Seconds timeout, bool armed) const {
  std::unique_lock lock(impl_->mutex);
  return impl_->changed.wait_for(
      lock, timeout, [&] { return impl_->client.connected && (!armed || impl_->client.armed); });
}

void WebDisplay::set_status(const std::string& json) {
  std::lock_guard lock(impl_->mutex);
  impl_->status = json;
}

std::uint16_t WebDisplay::port() const {
  return impl_->port;
}

namespace {
std::string url_host(const std::string& host) {
  if (host != "0.0.0.0" && host != "::") return host;
  return asio::ip::host_name();
}
}  // namespace

std::string WebDisplay::display_url() const {
  return "http://" + url_host(impl_->o.host) + ":" + std::to_string(impl_->port) +
         "/display?token=" + impl_->o.display_token;
}

std::string WebDisplay::operator_url() const {
  return "http://" + url_host(impl_->o.host) + ":" + std::to_string(impl_->port) +
         "/operator?token=" + impl_->o.operator_token;
}

std::string WebDisplay::describe() const {
  const DisplayClient c = client();
  if (!c.connected) return "browser display at " + display_url() + " (not connected)";
  char text[256];
  std::snprintf(text, sizeof text,
                "browser display from %s: %d x %d CSS px at %.2fx, %.0f Hz, clock round trip "
                "%.2f ms%s",
                c.address.c_str(), c.screen_width, c.screen_height, c.device_pixel_ratio,
                c.refresh_hz, c.clock_rtt_ms, c.armed ? ", armed" : ", not armed yet");
  return text;
}

}  // namespace lightpaint
