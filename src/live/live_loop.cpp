#include "lightpaint/live/live_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/live/wire.hpp"
#include "lightpaint/render/model_view.hpp"

namespace lightpaint {

// --- the simulated display ----------------------------------------------------------------------

struct SimulatedDisplay::Impl {
  double period_s, transport_s;
  std::mutex mutex;
  std::condition_variable wake;
  bool stop = false;
  // The last frames published (sequence, time), newest last: a refresh shows the newest that
  // had arrived by then.
  std::array<std::pair<std::uint64_t, double>, 16> recent{};
  std::size_t recent_head = 0;
  std::uint64_t shown = 0;
  std::vector<SinkReport> reports;
  std::thread thread;

  void run() {
    double next = std::ceil(host_now_s() / period_s) * period_s;
    std::unique_lock lock(mutex);
    while (!stop) {
      wake.wait_for(lock, std::chrono::duration<double>(std::max(0.0, next - host_now_s())));
      if (stop) break;
      const double now = host_now_s();
      if (now < next) continue;
      // The refresh at `next` shows the newest frame that arrived before it.
      std::pair<std::uint64_t, double> best{0, 0};
      for (const auto& r : recent)
        if (r.first > best.first && r.second + transport_s <= next) best = r;
      if (best.first > shown) {
        reports.push_back({best.first, SinkReport::sent, best.second});
        reports.push_back({best.first, SinkReport::presented, next});
        shown = best.first;
      }
      next += period_s;
      if (next < now) next = std::ceil(now / period_s) * period_s;  // this thread was held up
    }
  }
};

SimulatedDisplay::SimulatedDisplay(double refresh_hz, Seconds transport)
    : impl_(std::make_unique<Impl>()) {
  if (!(refresh_hz >= 1 && refresh_hz <= 1000))
    throw InputError("the simulated display's refresh rate must be 1-1000 Hz");
  impl_->period_s = 1 / refresh_hz;
  impl_->transport_s = transport.count();
  impl_->reports.reserve(1 << 16);
  impl_->thread = std::thread([this] { impl_->run(); });
}

SimulatedDisplay::~SimulatedDisplay() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stop = true;
  }
  impl_->wake.notify_all();
  impl_->thread.join();
}

void SimulatedDisplay::publish(std::uint64_t sequence, const std::vector<std::uint8_t>&) {
  std::lock_guard lock(impl_->mutex);
  impl_->recent[impl_->recent_head] = {sequence, host_now_s()};
  impl_->recent_head = (impl_->recent_head + 1) % impl_->recent.size();
}

void SimulatedDisplay::take_reports(std::vector<SinkReport>& out) {
  std::lock_guard lock(impl_->mutex);
  out.insert(out.end(), impl_->reports.begin(), impl_->reports.end());
  impl_->reports.clear();
}

std::string SimulatedDisplay::describe() const {
  char text[96];
  std::snprintf(text, sizeof text, "simulated display at %.0f Hz, %.1f ms transport",
                1 / impl_->period_s, impl_->transport_s * 1e3);
  return text;
}

// --- figures ------------------------------------------------------------------------------------

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  p.p50 = at(0.5);
  p.p90 = at(0.9);
  p.p99 = at(0.99);
  p.max = v.back();
  return p;
}

// --- the loop -----------------------------------------------------------------------------------

namespace {
ToolPath scene_path(const LiveScene& scene) {
  if (scene.model == nullptr) throw InputError("the live loop needs a model");
  if (scene.stations.size() < 2) throw InputError("the plan has fewer than two stations");
  if (scene.kinetic)
    return kinetic_camera_path(scene.stations, scene.T_base_model,
                               scene.kinetic->T_base_display_fixed,
                               scene.kinetic->T_base_camera_virtual);
  return display_path(scene.stations, scene.T_base_model);
}

// A median of the last N values, in a fixed buffer (no allocation per frame).
class RollingMedian {
 public:
  void add(double v) {
    values_[next_] = v;
    next_ = (next_ + 1) % values_.size();
    count_ = std::min(count_ + 1, values_.size());
  }
  bool empty() const { return count_ == 0; }
  double median() const {
    std::array<double, 32> copy = values_;
    const auto mid = copy.begin() + static_cast<std::ptrdiff_t>(count_ / 2);
    std::nth_element(copy.begin(), mid, copy.begin() + static_cast<std::ptrdiff_t>(count_));
    return *mid;
  }

 private:
  std::array<double, 32> values_{};
  std::size_t next_ = 0, count_ = 0;
};
}  // namespace

LiveLoop::LiveLoop(const LiveScene& scene)
    : scene_(scene), path_(scene_path(scene)), renderer_(*scene.model, scene.display, scene.frame) {
  if (!lit_range(scene_.stations, lit_start_, lit_end_))
    throw InputError("the plan has no lit stations: there is nothing to show");
  spacing_ = (scene_.stations.back().s - scene_.stations.front().s) /
             static_cast<double>(scene_.stations.size() - 1);
  renderer_.set_occlusion(scene_.occlusion);
}

namespace {
// SCHED_FIFO for this thread while it lives, where permitted; the old policy back after.
class RealtimeScope {
 public:
  explicit RealtimeScope(bool want) {
    if (!want) return;
    pthread_getschedparam(pthread_self(), &old_policy_, &old_param_);
    sched_param p{};
    p.sched_priority = 20;
    granted_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  }
  ~RealtimeScope() {
    if (granted_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  }
  bool granted() const { return granted_; }

 private:
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  bool granted_ = false;
};
}  // namespace

Pose LiveLoop::content(const Pose& T_base_tool) const {
  if (scene_.kinetic)
    return kinetic_content_pose(T_base_tool, scene_.T_base_model,
                                scene_.kinetic->T_base_display_fixed,
                                scene_.kinetic->T_base_camera_virtual);
  return scene_.T_base_model.inverse() * T_base_tool;
}

namespace {
// What the sink's presentation reports say: the display latency (ready -> presented, the
// running median of 32) and how long a frame stays on the display (the interval between
// presentations): a frame's light is centred half of it after its presentation, so that is
// where the prediction aims.
struct DisplayTiming {
  explicit DisplayTiming(double given_latency_s) : latency_s(given_latency_s) {}
  void presented(double ready_host_s, double host_s, bool measure_latency) {
    latency.add(host_s - ready_host_s);
    if (measure_latency) latency_s = latency.median();
    if (last_presented_s > 0 && host_s > last_presented_s && host_s - last_presented_s < 0.25) {
      hold.add(host_s - last_presented_s);
      hold_s = hold.median();
    }
    last_presented_s = std::max(last_presented_s, host_s);
  }
  RollingMedian latency, hold;
  double latency_s, hold_s = 1.0 / 60, last_presented_s = -1;
};

// The latencies and sizes over the last 600 lit frames (the running figures, once a second).
void recent_figures(const std::vector<FrameRecord>& records, LiveSummary& sum) {
  std::vector<double> ready, photon, bytes;
  for (std::size_t i = records.size() > 600 ? records.size() - 600 : 0; i < records.size(); ++i) {
    const FrameRecord& r = records[i];
    if (r.state != GateState::lit) continue;
    ready.push_back((r.ready_host_s - r.arrival_host_s) * 1e3);
    bytes.push_back(r.bytes);
    if (!std::isnan(r.presented_host_s))
      photon.push_back((r.presented_host_s - r.measured_host_s) * 1e3);
  }
  sum.bytes = percentiles(bytes);
  sum.ready_ms = percentiles(ready);
  sum.photon_ms = percentiles(photon);
}
}  // namespace

FrameRecord LiveLoop::make_frame(std::uint64_t sequence, const Prediction& p,
                                 const std::optional<StreamSample>& newest, double now,
                                 double horizon_s, VectorFrame& frame,
                                 std::vector<std::uint8_t>& message, LiveSummary& sum) {
  FrameRecord rec;
  rec.sequence = sequence;
  rec.state = p.state;
  if (newest) {
    rec.pose_t_s = newest->sample.t_s;
    rec.measured_host_s = newest->measured_host_s;
    rec.arrival_host_s = newest->arrival_host_s;
    rec.T_measured = newest->sample.T_base_tool;
  }
  rec.s_measured_m = p.s_measured_m;
  rec.s_predicted_m = p.s_predicted_m;
  rec.speed_m_s = p.speed_m_s;
  rec.horizon_s = horizon_s;
  rec.T_predicted = p.T_predicted;
  WireHeader header;
  header.sequence = rec.sequence;
  header.lit = p.lit();
  header.pose_host_ms = rec.measured_host_s * 1e3;
  if (p.lit()) {
    // The neighbouring frames' poses one station along the path (slab, uniform brightness).
    const double s = p.s_predicted_m;
    const Pose T = content(p.T_predicted);
    const Pose prev = content(path_.at(std::max(path_.start(), s - spacing_)));
    const Pose next = content(path_.at(std::min(path_.end(), s + spacing_)));
    renderer_.render_vector(T, frame, s - spacing_ >= path_.start() ? &prev : nullptr,
                            s + spacing_ <= path_.end() ? &next : nullptr);
    rec.crossings = static_cast<std::uint32_t>(renderer_.last_contour().triangles_crossed);
    if (newest && now - newest->arrival_host_s > scene_.predictor.max_age.count()) ++sum.stale_lit;
  }
  rec.ready_host_s = host_now_s();
  header.ready_host_ms = rec.ready_host_s * 1e3;
  encode_frame(header, frame, message);
  rec.bytes = static_cast<std::uint32_t>(message.size());
  return rec;
}

// The run's figures from its frame log (and, where the stream knows it, the truth).
void LiveLoop::final_figures(const PoseStream& stream, bool predict, double hold_s,
                             LiveSummary& sum) {
  sum.frames = records_.size();
  sum.lit = sum.dark = 0;
  std::vector<double> ready, photon, bytes;
  double displacement = 0, uncompensated = 0, worst = 0;
  std::size_t with_truth = 0;
  const double half_refresh = 0.5 / 60;
  for (FrameRecord& r : records_) {
    const bool lit = r.state == GateState::lit;
    sum.lit += lit;
    sum.dark += !lit;
    const bool sent = !std::isnan(r.sent_host_s), shown = !std::isnan(r.presented_host_s);
    sum.sent += sent;
    sum.presented += shown;
    if (!sent && !shown) ++sum.superseded;
    if (!lit) continue;
    ready.push_back((r.ready_host_s - r.arrival_host_s) * 1e3);
    if (sent || shown) bytes.push_back(r.bytes);
    if (!shown) continue;
    photon.push_back((r.presented_host_s - r.measured_host_s) * 1e3);
    // Aimed at the middle of its time on the display (hold_s / 2 after its presentation).
    if (predict &&
        r.presented_host_s + hold_s / 2 - (r.measured_host_s + r.horizon_s) > half_refresh)
      ++sum.late;
    if (const std::optional<LivePose> truth = stream.truth(r.presented_host_s + hold_s / 2)) {
      r.s_true_m = path_.nearest_s(truth->T_base_tool.translation(), r.s_predicted_m);
      const double d = std::abs(r.s_predicted_m - r.s_true_m);
      displacement += d;
      uncompensated += std::abs(r.s_measured_m - r.s_true_m);
      worst = std::max(worst, d);
      ++with_truth;
    }
  }
  sum.ready_ms = percentiles(ready);
  sum.photon_ms = percentiles(photon);
  sum.bytes = percentiles(bytes);
  if (with_truth > 0) {
    sum.mean_displacement_mm = displacement / static_cast<double>(with_truth) * 1e3;
    sum.max_displacement_mm = worst * 1e3;
    sum.mean_uncompensated_mm = uncompensated / static_cast<double>(with_truth) * 1e3;
  }
}

LiveSummary LiveLoop::run(PoseStream& stream, FrameSink& sink, const LiveOptions& o) {
  const RealtimeScope realtime(o.realtime);
  PlanPredictor predictor(path_, scene_.predictor);
  records_.clear();
  records_.reserve(std::max<std::size_t>(o.expected_frames, 1024));
  std::vector<std::uint8_t> message;
  message.reserve(1 << 20);
  std::vector<SinkReport> reports;
  reports.reserve(4096);
  VectorFrame frame;
  LiveSummary sum;
  DisplayTiming timing(o.display_latency.count());
  const double& latency_s = timing.latency_s;
  const double& hold_s = timing.hold_s;
  double last_ready_s = 0.0005;  // the previous frame's arrival -> ready, expected for this one
  GateState last_state = GateState::no_pose;
  bool last_published_lit = true;  // so that the first frame (dark) is published
  std::uint64_t seq_in = 0, seq_out = 0;
  std::optional<StreamSample> newest;
  const double start = host_now_s();
  double next_progress = start + 1;

  auto absorb_reports = [&] {
    reports.clear();
    sink.take_reports(reports);
    for (const SinkReport& r : reports) {
      if (r.sequence == 0 || r.sequence > records_.size()) continue;
      FrameRecord& f = records_[r.sequence - 1];
      if (r.kind == SinkReport::sent) {
        f.sent_host_s = r.host_s;
      } else {
        f.presented_host_s = r.host_s;
        timing.presented(f.ready_host_s, r.host_s, o.auto_latency);
      }
    }
  };

  while (!(o.stop && o.stop->load())) {
    double now = host_now_s();
    if (o.duration.count() > 0 && now - start >= o.duration.count()) break;
    if (o.duration.count() <= 0 && stream.finished(now)) break;
    // Wait for the next pose, but not past the moment the newest one turns stale while lit: a
    // stream that stops is dark max_age after its last pose (12 ms: within a display frame).
    double deadline = now + o.idle.count();
    if (newest && last_published_lit)
      deadline =
          std::min(deadline, newest->arrival_host_s + scene_.predictor.max_age.count() + 2e-4);
    std::optional<StreamSample> got = stream.wait_newer(seq_in, std::max(now, deadline));
    {
      // A wait that returned after its deadline (timed out, or with a pose that arrived while
      // the loop was not running): this computer held the loop up.
      const double late = host_now_s() - std::max(now, deadline);
      sum.max_late_wake_ms = std::max(sum.max_late_wake_ms, late * 1e3);
      if (late > 0.004) ++sum.late_wakes;
    }
    if (got) {
      seq_in = got->sequence;
      if (!newest || got->sample.t_s > newest->sample.t_s) {
        predictor.update(got->sample);
        newest = got;
        ++sum.samples;
      }
    }
    now = host_now_s();
    absorb_reports();
    if (o.on_progress && now >= next_progress) {
      // The figures so far, the latencies over the last 600 frames (once a second).
      next_progress = now + 1;
      sum.seconds = now - start;
      recent_figures(records_, sum);
      sum.display_latency_ms = latency_s * 1e3;
      o.on_progress(sum);
    }
    // The gate judges a pose's age from its arrival: a constant transport delay is latency (the
    // prediction covers it), a stream that stops is stale.
    double horizon = 0;
    Prediction p;
    if (newest) {
      horizon = (now + last_ready_s - newest->measured_host_s) + latency_s + hold_s / 2;
      const double judged_at = newest->sample.t_s + (now - newest->arrival_host_s);
      p = predictor.predict(judged_at, o.predict ? horizon : 0);
    } else {
      p.reason = gate_state_name(GateState::no_pose);
    }
    if (p.state != last_state) {
      ++sum.state_changes;
      if (o.on_state) o.on_state(now, p.state, p.reason);
      last_state = p.state;
    }
    // Without a new pose, a dark display stays dark: nothing to send.
    if (!got && !p.lit() && !last_published_lit) continue;
    if (!got && p.lit()) continue;  // the same pose again: the frame already sent stands

    const FrameRecord rec =
        make_frame(++seq_out, p, newest, now, o.predict ? horizon : 0, frame, message, sum);
    if (newest) last_ready_s = rec.ready_host_s - now;
    sink.publish(rec.sequence, message);
    last_published_lit = p.lit();
    records_.push_back(rec);
    ++sum.frames;  // running counts (the operator page); recounted at the end
    ++(p.lit() ? sum.lit : sum.dark);
  }
  // The last reports (a frame in flight is shown within a refresh or two).
  const double end = host_now_s();
  while (host_now_s() < end + 0.1) {
    absorb_reports();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  absorb_reports();

  // The figures.
  sum.seconds = end - start;
  sum.realtime = realtime.granted();
  sum.display_latency_ms = latency_s * 1e3;
  sum.hold_ms = hold_s * 1e3;
  final_figures(stream, o.predict, hold_s, sum);
  return sum;
}

// --- what was shown -----------------------------------------------------------------------------

ShownSweep LiveLoop::shown_frames(const std::vector<FrameRecord>& log) const {
  ShownSweep out;
  // The display's measured poses: one per pose sample (a frame per new pose; dark ones too).
  std::vector<std::pair<double, Pose>> measured;
  for (const FrameRecord& r : log)
    if (r.measured_host_s > 0) measured.emplace_back(r.measured_host_s, content(r.T_measured));
  std::stable_sort(measured.begin(), measured.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [t, T] : measured)
    if (out.poses.empty() || t > out.poses.back().t_s) out.poses.push_back({t, T});
  if (out.poses.size() < 2)
    throw InputError(
        "the frame log has fewer than two measured poses: nothing to place the "
        "display by");

  // When each frame was lit: its presentation. A sink that reports presentations reports every
  // frame it showed (a frame it received but replaced before the next refresh was not shown);
  // from one that reports none (or lost them), a frame sent was shown at its sending plus the
  // median delay between the two where known. A frame never sent was replaced before it could be.
  std::vector<double> delays;
  for (const FrameRecord& r : log)
    if (!std::isnan(r.sent_host_s) && !std::isnan(r.presented_host_s))
      delays.push_back(r.presented_host_s - r.sent_host_s);
  const double delay = delays.empty() ? 0 : percentiles(delays).p50;
  const bool reports_presentation = !delays.empty();
  struct Lit {
    double t;
    const FrameRecord* r;
  };
  std::vector<Lit> shown;  // every frame shown, lit or dark (a dark one ends the lit before it)
  for (const FrameRecord& r : log) {
    const bool lit = r.state == GateState::lit;
    out.lit_logged += lit;
    double t = r.presented_host_s;
    if (std::isnan(t) && !std::isnan(r.sent_host_s) && !reports_presentation) {
      t = r.sent_host_s + delay;
      out.presented_estimated += lit;
    }
    if (std::isnan(t)) {
      out.never_shown += lit;
      continue;
    }
    shown.push_back({t, &r});
  }
  std::stable_sort(shown.begin(), shown.end(),
                   [](const Lit& a, const Lit& b) { return a.t < b.t; });
  // The last frame stays up for a refresh (the median interval between presentations).
  std::vector<double> intervals;
  for (std::size_t i = 1; i < shown.size(); ++i)
    if (shown[i].t > shown[i - 1].t) intervals.push_back(shown[i].t - shown[i - 1].t);
  const double refresh = intervals.empty() ? 1.0 / 60 : percentiles(intervals).p50;
  out.refresh_s = refresh;
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const FrameRecord& r = *shown[i].r;
    if (r.state != GateState::lit) continue;
    const double until = i + 1 < shown.size() ? shown[i + 1].t : shown[i].t + refresh;
    if (!(until > shown[i].t)) continue;  // replaced within the same refresh: never on screen
    ShownFrame f;
    f.t_s = shown[i].t;
    f.duration_s = until - shown[i].t;
    out.long_holds += f.duration_s > 1.5 * refresh;
    out.longest_hold_s = std::max(out.longest_hold_s, f.duration_s);
    f.T_model_content = content(r.T_predicted);
    // The neighbours as run() drew them: one station along the path either way.
    const double s = r.s_predicted_m;
    f.has_prev = s - spacing_ >= path_.start();
    f.has_next = s + spacing_ <= path_.end();
    if (f.has_prev) f.prev = content(path_.at(s - spacing_));
    if (f.has_next) f.next = content(path_.at(s + spacing_));
    out.frames.push_back(f);
  }
  return out;
}

// --- the frame log ------------------------------------------------------------------------------

namespace {
const char* kFrameLogHeader =
    "sequence,pose_t_s,measured_s,arrival_s,ready_s,sent_s,presented_s,state,s_measured_mm,"
    "s_predicted_mm,speed_mm_s,horizon_ms,x_mm,y_mm,z_mm,rx,ry,rz,mx_mm,my_mm,mz_mm,mrx,mry,mrz,"
    "crossings,bytes,s_true_mm";

}  // namespace

void write_frame_log(const std::string& path, const std::vector<FrameRecord>& records) {
  std::string text = kFrameLogHeader;
  text += '\n';
  char line[640];
  // Times relative to the first frame's arrival would lose the link to other logs: keep the
  // host clock, in seconds, with microseconds.
  for (const FrameRecord& r : records) {
    const URPose p = ur_from_pose(r.T_predicted), m = ur_from_pose(r.T_measured);
    std::snprintf(line, sizeof line,
                  "%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%.4f,%.4f,%.3f,%.3f,%.4f,%.4f,%.4f,%.6f,"
                  "%.6f,%.6f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%u,%u,%.4f\n",
                  static_cast<unsigned long long>(r.sequence), r.pose_t_s, r.measured_host_s,
                  r.arrival_host_s, r.ready_host_s, r.sent_host_s, r.presented_host_s,
                  gate_state_key(r.state), r.s_measured_m * 1e3, r.s_predicted_m * 1e3,
                  r.speed_m_s * 1e3, r.horizon_s * 1e3, p[0] * 1e3, p[1] * 1e3, p[2] * 1e3, p[3],
                  p[4], p[5], m[0] * 1e3, m[1] * 1e3, m[2] * 1e3, m[3], m[4], m[5], r.crossings,
                  r.bytes, r.s_true_m * 1e3);
    text += line;
  }
  write_text_file(path, text);
}

std::vector<FrameRecord> read_frame_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the frame log " + path + ": check the path");
  std::string line;
  if (!std::getline(in, line) || line.rfind("sequence,pose_t_s", 0) != 0)
    throw InputError(path + " is not a lightpaint frame log (its first line is not \"" +
                     std::string(kFrameLogHeader).substr(0, 40) + "...\")");
  std::vector<FrameRecord> out;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 27)
      throw InputError(path + ":" + std::to_string(n) + ": expected 27 columns, found " +
                       std::to_string(f.size()));
    auto num = [&](std::size_t i) {
      char* end = nullptr;
      const double v = std::strtod(f[i].c_str(), &end);
      if (end == f[i].c_str() || *end != 0)
        throw InputError(path + ":" + std::to_string(n) + ": column " + std::to_string(i + 1) +
                         " is not a number (\"" + f[i] + "\")");
      return v;
    };
    FrameRecord r;
    r.sequence = static_cast<std::uint64_t>(num(0));
    r.pose_t_s = num(1);
    r.measured_host_s = num(2);
    r.arrival_host_s = num(3);
    r.ready_host_s = num(4);
    r.sent_host_s = num(5);
    r.presented_host_s = num(6);
    const std::string& st = f[7];
    bool known = false;
    for (GateState s : {GateState::lit, GateState::no_pose, GateState::not_running,
                        GateState::program_dark, GateState::stale, GateState::off_plan})
      if (st == gate_state_key(s)) r.state = s, known = true;
    if (!known) throw InputError(path + ":" + std::to_string(n) + ": unknown state \"" + st + "\"");
    r.s_measured_m = num(8) / 1e3;
    r.s_predicted_m = num(9) / 1e3;
    r.speed_m_s = num(10) / 1e3;
    r.horizon_s = num(11) / 1e3;
    r.T_predicted =
        pose_from_ur({num(12) / 1e3, num(13) / 1e3, num(14) / 1e3, num(15), num(16), num(17)});
    r.T_measured =
        pose_from_ur({num(18) / 1e3, num(19) / 1e3, num(20) / 1e3, num(21), num(22), num(23)});
    r.crossings = static_cast<std::uint32_t>(num(24));
    r.bytes = static_cast<std::uint32_t>(num(25));
    r.s_true_m = num(26) / 1e3;
    out.push_back(r);
  }
  return out;
}

FrameOptions plan_frame_options(const PlanFile& plan, const Mesh& model,
                                const DisplayModel& display, FrameOptions frame,
                                bool uniform_brightness, std::optional<bool> compensate,
                                const std::optional<Pose>& T_base_camera) {
  std::optional<Pose> camera = T_base_camera;
  if (!camera && plan.camera) camera = plan.camera->camera.T_base_camera;
  if (compensate.value_or(camera.has_value())) {
    if (!camera)
      throw InputError(
          "view compensation needs the camera: the plan was made without one (plan it with "
          "--view or --camera-pose) and no calibrated camera was given, or leave compensation "
          "off");
    const Vec3d camera_m = plan.T_base_model.inverse() * camera->translation();
    const double limit_deg = plan.camera ? plan.camera->max_view_angle_deg : 60;
    try {
      frame.view = view_compensation(model, display, plan.stations, camera_m,
                                     limit_deg * std::numbers::pi / 180);
    } catch (const InputError& e) {
      throw InputError(std::string("view compensation for the camera at ") + pose_mm_text(*camera) +
                       ": " + e.what() +
                       " (the plan was made for another camera, or none): plan for this camera "
                       "(plan --handeye handeye.json or --camera-pose), or --compensate off");
    }
  } else if (uniform_brightness) {
    frame.uniform_spacing_m = uniform_reference(model, display, plan.stations, frame);
  }
  return frame;
}

LiveScene plan_scene(const PlanFile& plan, const Mesh& model, const FrameOptions& frame,
                     bool uniform_brightness, std::optional<bool> compensate,
                     const std::optional<Pose>& T_base_camera) {
  LiveScene scene;
  scene.model = &model;
  scene.display = display_model(plan.display.name);
  scene.display.spec = plan.display;
  scene.stations = plan.stations;
  scene.T_base_model = plan.T_base_model;
  scene.frame = plan_frame_options(plan, model, scene.display, frame, uniform_brightness,
                                   compensate, T_base_camera);
  return scene;
}

}  // namespace lightpaint
