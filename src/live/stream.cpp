#include "lightpaint/live/stream.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <thread>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

double host_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

namespace {
void sleep_until_host(double host_s) {
  const double wait = host_s - host_now_s();
  if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
}
}  // namespace

ScheduledStream::ScheduledStream(ScheduledSource source, ScheduledStreamOptions options)
    : options_(std::move(options)) {
  if (source.size() == 0) throw InputError("the pose schedule is empty");
  if (!(options_.delay.count() >= 0) || !(options_.jitter.count() >= 0) ||
      !(options_.drop_rate >= 0 && options_.drop_rate < 1))
    throw InputError("the injected delay and jitter must be >= 0 and the drop rate in [0, 1)");
  samples_ = source.samples();
  t0_ = samples_.front().t_s;
  start_host_ = options_.start_host_s > 0 ? options_.start_host_s : host_now_s();
  std::mt19937 rng(options_.seed);
  std::uniform_real_distribution<double> u(0, 1);
  arrival_.resize(samples_.size());
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const bool dropped = options_.drop_rate > 0 && u(rng) < options_.drop_rate;
    arrival_[i] = dropped ? std::numeric_limits<double>::infinity()
                          : start_host_ + (samples_[i].t_s - t0_) + options_.delay.count() +
                                options_.jitter.count() * u(rng);
  }
  by_arrival_.resize(samples_.size());
  std::iota(by_arrival_.begin(), by_arrival_.end(), std::size_t{0});
  std::stable_sort(by_arrival_.begin(), by_arrival_.end(),
                   [&](std::size_t a, std::size_t b) { return arrival_[a] < arrival_[b]; });
}

std::optional<StreamSample> ScheduledStream::wait_newer(std::uint64_t after,
                                                        double deadline_host_s) {
  while (true) {
    const double now = host_now_s();
    // Everything that has arrived by now.
    while (next_ < by_arrival_.size() && arrival_[by_arrival_[next_]] <= now) {
      const std::size_t i = by_arrival_[next_++];
      ++sequence_;
      // With jitter, an older sample can arrive after a newer one: only the newest counts.
      if (!newest_ || samples_[i].t_s > samples_[*newest_].t_s) newest_ = i;
    }
    if (newest_ && sequence_ > after) {
      StreamSample out;
      out.sample = samples_[*newest_];
      out.measured_host_s = start_host_ + (out.sample.t_s - t0_);
      out.arrival_host_s = arrival_[*newest_];
      out.sequence = sequence_;
      return out;
    }
    if (now >= deadline_host_s) return std::nullopt;
    const double next_arrival = next_ < by_arrival_.size()
                                    ? arrival_[by_arrival_[next_]]
                                    : std::numeric_limits<double>::infinity();
    sleep_until_host(std::min(deadline_host_s, next_arrival));
  }
}

double ScheduledStream::controller_time(double host_s) const {
  return t0_ + (host_s - start_host_);
}

std::optional<LivePose> ScheduledStream::truth(double host_s) const {
  const double t = controller_time(host_s);
  if (t < samples_.front().t_s || t > samples_.back().t_s) return std::nullopt;
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                                   [](const LivePose& s, double v) { return s.t_s < v; });
  if (it == samples_.begin()) return *it;
  const LivePose& b = *it;
  const LivePose& a = *(it - 1);
  LivePose out = a;
  const double f = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0;
  out.t_s = t;
  out.T_base_tool = interpolate(a.T_base_tool, b.T_base_tool, f);
  return out;
}

bool ScheduledStream::finished(double host_s) const {
  return controller_time(host_s) >
         samples_.back().t_s + options_.delay.count() + options_.jitter.count();
}

std::unique_ptr<RtdeStream> connect_rtde_stream(
    const std::string& host, std::uint16_t port, double frequency_hz, std::size_t keep,
    const std::function<void(const std::string&)>& note) {
  try {
    return std::make_unique<RtdeStream>(host, port, frequency_hz, keep);
  } catch (const InputError& e) {
    if (frequency_hz <= 125) throw;
    if (note) note(std::string(e.what()) + "; asking for 125 Hz (a CB3)");
    return std::make_unique<RtdeStream>(host, port, 125, keep);
  }
}

std::vector<std::string> live_rtde_outputs() {
  return {"timestamp",     "actual_TCP_pose", "robot_mode",
          "runtime_state", "safety_mode",     "output_int_register_24"};
}

RtdeStream::RtdeStream(const std::string& host, std::uint16_t port, double frequency_hz,
                       std::size_t keep) {
  RtdeClientOptions o;
  o.host = host;
  o.port = port;
  o.frequency = frequency_hz;
  o.outputs = live_rtde_outputs();
  o.ring_capacity = std::max<std::size_t>(keep, 16);
  o.realtime = true;
  client_ = std::make_unique<RtdeClient>(o);
  client_->start();
}

RtdeStream::~RtdeStream() {
  client_->stop();
}

std::optional<StreamSample> RtdeStream::wait_newer(std::uint64_t after, double deadline_host_s) {
  std::uint64_t seq = 0;
  rtde::RobotState state;
  // Polled every 0.25 ms rather than waited for on the client's condition variable: in
  // measurements here (docs/live.md) that wait overslept its timeout by up to 25 ms under load,
  // while a sleep overslept by at most 3 ms; the gate has to wake on time.
  while (!client_->newest(state, &seq) || seq <= after) {
    if (host_now_s() >= deadline_host_s) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::microseconds(250));
  }
  const double arrival = host_now_s();
  // Only the first reading of each package is an arrival time (a later one is a late look).
  if (seq != last_seen_) offset_s_ = std::min(offset_s_, arrival - state.timestamp);
  last_seen_ = seq;
  StreamSample out;
  out.sample.t_s = state.timestamp;
  out.sample.T_base_tool = pose_from_ur(state.actual_TCP_pose);
  out.sample.program_lit = state.output_int_register[24] == 2;
  out.sample.running = state.robot_mode == 7 && state.runtime_state == 2 && state.safety_mode == 1;
  out.measured_host_s = state.timestamp + offset_s_;
  out.arrival_host_s = arrival;
  out.sequence = seq;
  return out;
}

std::string RtdeStream::describe() const {
  return "RTDE at " + std::to_string(client_->actual_frequency()) + " Hz, controller " +
         client_->version().text();
}

}  // namespace lightpaint
