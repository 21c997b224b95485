#include "lightpaint/robot/segment_stream.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
using Clock = std::chrono::steady_clock;

std::string segment_line(const StreamSegment& g) {
  std::string s = "(";
  char buf[40];
  auto add = [&](double x) {
    std::snprintf(buf, sizeof buf, "%.10g", std::abs(x) < 1e-300 ? 0.0 : x);
    if (s.size() > 1) s += ',';
    s += buf;
  };
  add(g.T);
  for (const Joints* v : {&g.q, &g.qd, &g.qdd})
    for (double x : *v) add(x);
  add(g.reg);
  return s + ")\n";
}
}  // namespace

std::string stream_segments_csv(const std::vector<StreamSegment>& segments) {
  std::string out = "T_s,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6,a1,a2,a3,a4,a5,a6,register\n";
  for (const StreamSegment& g : segments) {
    std::string l = segment_line(g);
    out += l.substr(1, l.size() - 3) + "\n";
  }
  return out;
}

std::vector<StreamSegment> read_stream_segments(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open the stream's segments " + path.string() +
                     " (lightpaint program --strategy stream writes it beside the script)");
  std::vector<StreamSegment> out;
  std::string line;
  std::getline(in, line);  // the header
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(cell, &used));
        if (used != cell.size() || !std::isfinite(v.back())) throw std::invalid_argument(cell);
      } catch (...) {
        throw InputError(path.string() + " line " + std::to_string(ln) + ": \"" + cell +
                         "\" is not a number: write the file again with lightpaint program");
      }
    }
    if (v.size() != 20 || !(v[0] > 0 && v[0] <= kStreamSegmentS + 1e-9))
      throw InputError(path.string() + " line " + std::to_string(ln) +
                       ": a segment is 20 numbers with T in (0, " +
                       std::to_string(kStreamSegmentS) +
                       "] s, which the controller's ring holds: write the file again with "
                       "lightpaint program --strategy stream");
    StreamSegment g;
    g.T = v[0];
    for (int i = 0; i < 6; ++i) g.q[i] = v[1 + i], g.qd[i] = v[7 + i], g.qdd[i] = v[13 + i];
    g.reg = static_cast<int>(v[19]);
    out.push_back(g);
  }
  if (out.empty()) throw InputError(path.string() + " has no segments");
  return out;
}

bool stream_header(const std::string& script, const std::filesystem::path& script_path,
                   std::filesystem::path& segments, std::uint16_t& port, std::string& host) {
  const std::string key = "# lightpaint stream: segments=";
  const std::size_t at = script.find(key);
  if (at == std::string::npos || at > 400) return false;
  const std::size_t end = script.find('\n', at);
  std::stringstream ss(script.substr(at + key.size(), end - at - key.size()));
  std::string name, port_word, host_word;
  ss >> name >> port_word >> host_word;
  if (name.empty() || port_word.rfind("port=", 0) != 0 || host_word.rfind("host=", 0) != 0 ||
      host_word.size() == 5)
    throw InputError(script_path.string() +
                     ": a malformed stream header: write it again with "
                     "lightpaint program --strategy stream");
  segments = script_path.parent_path() / name;
  const int p = std::atoi(port_word.c_str() + 5);
  if (p < 1 || p > 65535)
    throw InputError(script_path.string() + ": the stream's port is not 1..65535");
  port = static_cast<std::uint16_t>(p);
  host = host_word.substr(5);
  return true;
}

SegmentStreamer::SegmentStreamer(std::vector<StreamSegment> segments,
                                 const SegmentStreamerOptions& options)
    : segments_(std::move(segments)), o_(options), listener_([&] {
        if (!(o_.buffer_s >= kStreamBrakeS && o_.buffer_s <= (kStreamRing - 4) * kStreamSegmentS))
          throw InputError("--stream-buffer must be " + std::to_string(kStreamBrakeS) + ".." +
                           std::to_string((kStreamRing - 4) * kStreamSegmentS) +
                           " s: the controller's ring holds " + std::to_string(kStreamRing) +
                           " segments of up to " + std::to_string(kStreamSegmentS) + " s");
        try {
          return net::Listener(o_.host, o_.port);
        } catch (const Error& e) {
          throw InputError("the stream's port " + std::to_string(o_.port) + " on " + o_.host +
                           " cannot be opened (" + e.what() +
                           "): is another lightpaint streaming? Write the program with another "
                           "--stream-port");
        }
      }()) {
  report_.segments = segments_.size();
}

SegmentStreamer::~SegmentStreamer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void SegmentStreamer::start() {
  thread_ = std::thread([this] { run(); });
}

StreamReport SegmentStreamer::finish() {
  // The controller says done or dry when it ends; give it a moment after the program stops.
  const auto until = Clock::now() + std::chrono::seconds(2);
  while (report_.ended.empty() && Clock::now() < until && thread_.joinable())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (report_.ended.empty()) report_.ended = "stopped";
  return report_;
}

void SegmentStreamer::run() {
  StreamReport& r = report_;
  const auto t_connect = Clock::now();
  net::Socket s;
  while (!stop_ && !s.valid()) {
    s = listener_.accept(50);
    if (Clock::now() - t_connect > o_.connect_timeout) break;
  }
  if (!s.valid()) {
    r.ended = "never connected";
    r.message = "the controller never connected back to the stream on port " +
                std::to_string(port()) +
                ": check that the program's --stream-host is this computer's address as the "
                "robot sees it, and that no firewall blocks the port";
    return;
  }
  net::LineReader lines(s);
  std::string line;
  // Until "go": the first buffer's worth, so the controller can start.
  std::size_t next = 0;
  double sent_s = 0;
  auto send_next = [&] {
    if (next < segments_.size()) {
      if (!s.send_all(segment_line(segments_[next]))) return false;
      sent_s += segments_[next].T;
      ++next;
      r.sent = next;
      if (next == segments_.size()) s.send_all(segment_line(StreamSegment{}));  // the end
    }
    return true;
  };
  bool go = false;
  Clock::time_point t0{};
  r.min_buffer_s = o_.buffer_s;
  auto last_log = Clock::now();
  bool paused = false;
  while (!stop_) {
    if (go && !paused && o_.pause_at_s >= 0 &&
        std::chrono::duration<double>(Clock::now() - t0).count() >= o_.pause_at_s) {
      paused = true;
      std::this_thread::sleep_for(std::chrono::duration<double>(o_.pause_for_s));
    }
    const double now_s = go ? std::chrono::duration<double>(Clock::now() - t0).count() : 0;
    // What the controller holds now (before topping up: after a stall of the sender's, this is
    // what it was left with), then keep it buffer_s ahead of where it plays (what its ring
    // cannot take yet waits in the connection).
    if (go && next < segments_.size())
      r.min_buffer_s = std::min(r.min_buffer_s, std::max(0.0, sent_s - now_s));
    while (next < segments_.size() && sent_s < now_s + o_.buffer_s)
      if (!send_next()) break;
    if (go) {
      const double buffered = std::max(0.0, sent_s - now_s);
      if (Clock::now() - last_log > std::chrono::milliseconds(50)) {
        r.buffer_log.emplace_back(now_s, buffered);
        last_log = Clock::now();
      }
    }
    if (lines.read_line(line, 2)) {
      if (line == "go") {
        go = true;
        t0 = Clock::now();
      } else if (line == "done" || line == "dry") {
        r.ended = line;
        r.message =
            line == "done"
                ? "the controller played all " + std::to_string(segments_.size()) + " segments"
                : "the stream ran dry after " + std::to_string(r.sent) + " of " +
                      std::to_string(segments_.size()) +
                      " segments (lightpaint's sender fell behind, or the connection "
                      "stalled): the arm braked along the path and stopped, the display "
                      "dark; give a longer --stream-buffer";
        return;
      }
    } else if (lines.closed()) {
      r.ended = "lost";
      r.message = "the controller closed the stream's connection after " + std::to_string(r.sent) +
                  " segments";
      return;
    }
  }
}

std::unique_ptr<SegmentStreamer> streamer_for_script(const std::string& script,
                                                     const std::filesystem::path& script_path,
                                                     double buffer_s, const std::string& listen) {
  std::filesystem::path segments;
  SegmentStreamerOptions o;
  if (!stream_header(script, script_path, segments, o.port, o.host)) return nullptr;
  if (!listen.empty()) o.host = listen;
  o.buffer_s = buffer_s;
  return std::make_unique<SegmentStreamer>(read_stream_segments(segments), o);
}

}  // namespace lightpaint
