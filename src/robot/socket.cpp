#include "lightpaint/robot/socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "lightpaint/core/error.hpp"

namespace lightpaint::net {

namespace {
std::string where(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

int poll_one(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    return r;
  }
}
}  // namespace

Socket& Socket::operator=(Socket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void Socket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Socket::shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

bool Socket::send_all(std::span<const std::uint8_t> data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd_, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

bool Socket::send_all(std::string_view text) {
  return send_all(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

long Socket::receive(std::uint8_t* buffer, std::size_t size, int timeout_ms) {
  if (fd_ < 0) return -2;
  const int r = poll_one(fd_, POLLIN, timeout_ms);
  if (r == 0) return -1;
  if (r < 0) return -2;
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer, size, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return (errno == ECONNRESET || errno == ENOTCONN) ? 0 : -2;
    return static_cast<long>(n);
  }
}

Socket connect_tcp(const std::string& host, std::uint16_t port, int timeout_ms) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port);
  if (const int e = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &res); e != 0)
    throw Error("cannot resolve robot address " + host + ": " + gai_strerror(e));
  std::string reason = "no address";
  for (addrinfo* a = res; a; a = a->ai_next) {
    Socket s(::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol));
    if (!s.valid()) continue;
    const int flags = ::fcntl(s.fd(), F_GETFL, 0);
    ::fcntl(s.fd(), F_SETFL, flags | O_NONBLOCK);
    int r = ::connect(s.fd(), a->ai_addr, a->ai_addrlen);
    if (r < 0 && errno == EINPROGRESS) {
      r = poll_one(s.fd(), POLLOUT, timeout_ms);
      if (r == 0) {
        reason = "timed out after " + std::to_string(timeout_ms) + " ms";
        continue;
      }
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(s.fd(), SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        reason = std::strerror(err);
        continue;
      }
    } else if (r < 0) {
      reason = std::strerror(errno);
      continue;
    }
    ::fcntl(s.fd(), F_SETFL, flags);
    const int one = 1;
    ::setsockopt(s.fd(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::freeaddrinfo(res);
    return s;
  }
  ::freeaddrinfo(res);
  throw Error("cannot connect to " + where(host, port) + " (" + reason +
              "): check that the robot (or lightpaint sim-robot) is on, the address is right and "
              "the interface is enabled in the robot's security settings");
}

Listener::Listener(const std::string& host, std::uint16_t port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1)
    throw InputError("cannot listen on \"" + host + "\": give an IPv4 address such as 127.0.0.1");
  socket_ = Socket(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  const int one = 1;
  ::setsockopt(socket_.fd(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(socket_.fd(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0)
    throw InputError("cannot listen on " + where(host, port) + " (" + std::strerror(errno) +
                     "): choose another port");
  ::listen(socket_.fd(), SOMAXCONN);
  socklen_t len = sizeof addr;
  ::getsockname(socket_.fd(), reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

Socket Listener::accept(int timeout_ms) {
  if (poll_one(socket_.fd(), POLLIN, timeout_ms) <= 0) return Socket();
  Socket s(::accept4(socket_.fd(), nullptr, nullptr, SOCK_CLOEXEC));
  if (s.valid()) {
    const int one = 1;
    ::setsockopt(s.fd(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  return s;
}

bool LineReader::read_line(std::string& line, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      line = buffer_.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      buffer_.erase(0, nl + 1);
      return true;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) return false;
    std::uint8_t buf[4096];
    const long n = s_.receive(buf, sizeof buf, static_cast<int>(left));
    if (n == 0 || n == -2) {
      closed_ = true;
      return false;
    }
    if (n > 0) buffer_.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
  }
}

}  // namespace lightpaint::net
