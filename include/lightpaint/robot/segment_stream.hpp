#pragma once
// Streaming a sweep to the controller (lightpaint program --strategy stream; docs/robot.md):
// a fixed control script, whose size does not depend on the sweep, connects back to lightpaint
// (socket_open, as UR's own driver does with its reverse interface), and lightpaint's sender
// feeds it the sweep's quintic segments a little ahead of the arm. The script keeps them in a
// ring, plays them every period with speedj, and when the ring runs low (the sender fell behind,
// the connection dropped) brakes along the path to a stop, the display dark.
//
// On the wire, lightpaint to the controller, one segment a line, as socket_read_ascii_float reads
// it: "(T,q1..q6,v1..v6,a1..a6,register)" (s, rad, rad/s, rad/s², register 24's value over the
// segment); a segment with T = 0 ends the stream. The controller to lightpaint: "ready" (connected,
// at the start), "go" (playing), and "done" or "dry" at the end.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "lightpaint/core/seconds.hpp"
#include "lightpaint/robot/kinematics.hpp"
#include "lightpaint/robot/socket.hpp"

namespace lightpaint {

struct StreamSegment {
  double T = 0;             ///< s
  Joints q{}, qd{}, qdd{};  ///< the knot at the segment's end
  int reg = 0;              ///< register 24 over the segment
};

/// The control script's ring: how many segments it holds.
constexpr int kStreamRing = 48;
/// The stream's segments are at most this long, so the sender can keep a short buffer.
constexpr double kStreamSegmentS = 0.05;
/// How long the control script takes to brake to a stop along the path, s: it brakes when less
/// than half this (and two periods) of path is left in its ring.
constexpr double kStreamBrakeS = 0.2;

/// The segments file `lightpaint program --strategy stream` puts beside its script (CSV: T_s,
/// q1..q6, v1..v6, a1..a6, register).
std::string stream_segments_csv(const std::vector<StreamSegment>& segments);
/// Reads one; InputError naming the file and line when it is not one.
std::vector<StreamSegment> read_stream_segments(const std::filesystem::path& path);

/// A control script's stream header ("# lightpaint stream: segments=NAME port=N host=H"): the
/// segments file (beside the script), the port and the address it connects back to (where the
/// sender listens); false for other programs.
bool stream_header(const std::string& script, const std::filesystem::path& script_path,
                   std::filesystem::path& segments, std::uint16_t& port, std::string& host);

struct SegmentStreamerOptions {
  std::string host = "127.0.0.1";  ///< where to listen for the controller
  std::uint16_t port = 50002;
  double buffer_s = 1.0;        ///< how far ahead of the arm the sender keeps the controller's ring
  Seconds connect_timeout{30};  ///< the control script must connect back within this
  /// Fault (tests): the sender stands still for pause_for_s, pause_at_s after the go; < 0: never.
  double pause_at_s = -1, pause_for_s = 0;
};

struct StreamReport {
  std::size_t segments = 0, sent = 0;
  double min_buffer_s = 0;  ///< the least the controller held while playing (sender's estimate)
  /// "done" (the controller played every segment), "dry" (it braked and stopped: the sender fell
  /// behind or the connection dropped), or what went wrong ("never connected", "lost").
  std::string ended;
  std::string message;                                ///< a sentence for the user
  std::vector<std::pair<double, double>> buffer_log;  ///< (s since go, buffered s), every 50 ms
};

/// The sender, on a thread of its own: listens (bound in the constructor: InputError when the
/// port is taken), accepts the controller's connection, sends segments paced by the controller's
/// "go", logs the buffer level, and ends when the controller says done or dry, or the
/// connection is lost.
class SegmentStreamer {
 public:
  SegmentStreamer(std::vector<StreamSegment> segments, const SegmentStreamerOptions& options);
  ~SegmentStreamer();
  SegmentStreamer(const SegmentStreamer&) = delete;
  SegmentStreamer& operator=(const SegmentStreamer&) = delete;
  std::uint16_t port() const { return listener_.port(); }
  void start();
  /// Stops the sender (if still sending) and returns what happened.
  StreamReport finish();

 private:
  void run();
  std::vector<StreamSegment> segments_;
  SegmentStreamerOptions o_;
  net::Listener listener_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  StreamReport report_;
};

/// The sender a stream program needs (its header names the segments file, the port and the
/// address to listen on; `listen` overrides the address when not empty), or nothing for another
/// program. Throws InputError for a malformed header, an unreadable segments file, a buffer the
/// ring cannot hold or a port that is taken.
std::unique_ptr<SegmentStreamer> streamer_for_script(const std::string& script,
                                                     const std::filesystem::path& script_path,
                                                     double buffer_s,
                                                     const std::string& listen = "");

}  // namespace lightpaint
