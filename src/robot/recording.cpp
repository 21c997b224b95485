#include "lightpaint/robot/recording.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/urscript.hpp"

namespace lightpaint {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPoll = std::chrono::milliseconds(20);

bool idle(const rtde::RobotState& s) {
  return s.output_int_register[kSweepRegister] == kIdle;
}

}  // namespace

std::vector<rtde::RobotState> record_poses(RtdeClient& client, Seconds duration,
                                           const std::atomic<bool>& stop, bool sweep_only,
                                           const std::function<void(double)>& progress) {
  std::vector<rtde::RobotState> samples;
  samples.reserve(static_cast<std::size_t>(std::max(1.0, duration.count()) * 510));
  const auto t0 = Clock::now();
  while (!stop) {
    const Seconds elapsed = Clock::now() - t0;
    if (duration.count() > 0 && elapsed >= duration) break;
    std::this_thread::sleep_for(kPoll);
    client.drain(samples);
    if (progress) progress(elapsed.count());
  }
  client.stop();
  client.drain(samples);
  order_by_timestamp(samples);
  if (sweep_only) std::erase_if(samples, idle);
  if (samples.empty())
    throw Error("no pose samples were received" +
                std::string(sweep_only ? " while a sweep ran (register 24 stayed 0)" : ""));
  return samples;
}

std::vector<rtde::RobotState> run_program_recorded(RtdeClient& client, const std::string& script,
                                                   const ProgramRunOptions& o) {
  require_remote_control(o.host, o.dashboard_port);
  if (o.stream) o.stream->start();
  send_script(o.host, o.script_port, script);
  std::vector<rtde::RobotState> samples;
  samples.reserve(1 << 16);
  bool started = false, finished = false;
  const auto t0 = Clock::now();
  auto stop_program = [&] {
    DashboardClient d(o.host, o.dashboard_port);
    d.command("stop");
    client.stop();
  };
  while (!finished) {
    if (o.stop && *o.stop) {
      stop_program();
      throw Error("interrupted: the program was stopped (dashboard stop); nothing was written");
    }
    if (!started && Seconds(Clock::now() - t0) > o.start_timeout) {
      stop_program();
      throw Error("the controller did not start the program within " +
                  std::to_string(static_cast<int>(o.start_timeout.count())) +
                  " s: check the pendant for a message (a program too long to compile, Local "
                  "control, a safety pop-up)");
    }
    if (Seconds(Clock::now() - t0) > o.timeout) {
      stop_program();
      throw Error("the program did not finish within --timeout " +
                  std::to_string(o.timeout.count()) + " s: stopped it");
    }
    std::this_thread::sleep_for(kPoll);
    const std::size_t before = samples.size();
    client.drain(samples);
    for (std::size_t i = before; i < samples.size(); ++i) {
      if (samples[i].runtime_state == 2) started = true;
      if (started && samples[i].runtime_state == 1) finished = true;
      if (samples[i].safety_mode != 1 && samples[i].safety_mode != 2) {
        client.stop();
        throw Error("the robot went into a protective stop during the sweep: nothing was written");
      }
    }
    if (o.progress) o.progress();
  }
  client.stop();
  order_by_timestamp(samples);
  std::erase_if(samples, idle);
  if (samples.empty()) throw Error("the program ran but never reported a sweep (register 24)");
  return samples;
}

std::size_t lit_samples(const std::vector<rtde::RobotState>& samples) {
  return static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), [](const auto& s) {
    return s.output_int_register[kSweepRegister] == kLit;
  }));
}

}  // namespace lightpaint
