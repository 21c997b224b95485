#pragma once
// TCP sockets for the robot clients and the simulated controller: blocking calls with timeouts
// (poll), so that a silent robot is noticed and every server thread can be stopped.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace lightpaint::net {

class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) : fd_(fd) {}
  Socket(Socket&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Socket& operator=(Socket&& o) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() { close(); }

  bool valid() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void close();
  /// Stops both directions (a blocked reader in another thread returns), keeps the descriptor.
  void shutdown();
  /// Sends everything; false when the peer is gone.
  bool send_all(std::span<const std::uint8_t> data);
  bool send_all(std::string_view text);
  /// Waits up to timeout_ms for data: > 0 bytes read, 0 the peer closed, -1 timed out, -2 error.
  long receive(std::uint8_t* buffer, std::size_t size, int timeout_ms);

 private:
  int fd_ = -1;
};

/// Connects to host:port within timeout_ms. Throws Error naming the address and the reason.
Socket connect_tcp(const std::string& host, std::uint16_t port, int timeout_ms);

class Listener {
 public:
  /// Binds and listens; port 0 takes a free port (see port()). Throws Error (port in use...).
  Listener(const std::string& host, std::uint16_t port);
  std::uint16_t port() const { return port_; }
  /// Waits up to timeout_ms for a connection; an invalid Socket when none came.
  Socket accept(int timeout_ms);

 private:
  Socket socket_;
  std::uint16_t port_ = 0;
};

/// Lines of text from a socket ('\n'-terminated, '\r' dropped).
class LineReader {
 public:
  explicit LineReader(Socket& s) : s_(s) {}
  /// False on timeout or when the peer closed (closed() tells which).
  bool read_line(std::string& line, int timeout_ms);
  bool closed() const { return closed_; }

 private:
  Socket& s_;
  std::string buffer_;
  bool closed_ = false;
};

}  // namespace lightpaint::net
