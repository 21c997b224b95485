#include "lightpaint/live/live_session.hpp"

#include <chrono>
#include <cstdio>

#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/live/kinetic.hpp"
#include "lightpaint/live/live_json.hpp"
#include "lightpaint/live/pose_source.hpp"
#include "lightpaint/live/rig.hpp"
#include "lightpaint/robot/pose_log.hpp"

namespace lightpaint {

LiveDisplayKind parse_live_display(const std::string& name) {
  if (name == "web") return LiveDisplayKind::web;
  if (name == "window") return LiveDisplayKind::window;
  if (name == "none") return LiveDisplayKind::simulated;
  throw InputError(
      "--display must be web (a browser page), window (a screen wired to this computer) or none "
      "(a simulated display, for rehearsals), not '" +
      name + "'");
}

std::unique_ptr<LiveSession> open_live_session(const LiveSessionOptions& o) {
  auto su = std::make_unique<LiveSession>();
  su->plan_path = o.plan;
  std::optional<LiveScene::Kinetic> kinetic;
  std::optional<Pose> compensate_for;  // the camera the frames are view-compensated for
  if (is_kinetic_file(o.plan)) {
    // The kinetic file holds the rig: the fixed display and the viewpoint's virtual camera.
    if (!o.handeye.empty())
      throw InputError(o.plan.string() +
                       " is a kinetic file: it holds the rig and the viewpoint; leave out "
                       "--handeye");
    const KineticFile k = read_kinetic(o.plan);
    su->plan = k.plan;
    kinetic = LiveScene::Kinetic{k.rig.T_base_display, kinetic_virtual_camera(k, o.viewpoint)};
    compensate_for = kinetic->T_base_camera_virtual;
  } else {
    su->plan = read_plan(o.plan);
  }
  su->loaded = load_model(su->plan.model_file);
  Mesh& model = su->loaded.mesh;
  for (Vec3d& p : model.positions) p *= su->plan.scale;
  if (!o.handeye.empty()) {
    const HandEyeFile he = read_hand_eye_file(o.handeye);
    if (he.setup == Setup::camera_on_robot) throw InputError(kinetic_first(o.handeye));
    su->T_base_camera = compensate_for = he.T_base_fixed;
  }
  // View-compensated for the calibrated camera (kinetic: the virtual one), else the plan's
  // (live_loop.hpp).
  su->scene = plan_scene(su->plan, model, o.frame, o.uniform_brightness, o.view_compensation,
                         compensate_for);
  su->scene.kinetic = kinetic;
  su->loop.emplace(su->scene);
  switch (o.display) {
    case LiveDisplayKind::web: {
      auto w = std::make_unique<WebDisplay>(o.web);
      su->web = w.get();
      su->sink = std::move(w);
      break;
    }
    case LiveDisplayKind::window: {
      auto w = std::make_unique<WindowDisplay>(o.window);
      su->window = w.get();
      su->sink = std::move(w);
      break;
    }
    case LiveDisplayKind::simulated:
      su->sink =
          std::make_unique<SimulatedDisplay>(o.simulated_refresh_hz, std::chrono::milliseconds(2));
  }
  return su;
}

bool LiveSession::wait_for_display(Seconds timeout, const std::atomic<bool>& stop) const {
  if (web == nullptr || timeout.count() <= 0) return true;
  const double until = host_now_s() + timeout.count();
  while (!stop && !web->wait_for_display(std::chrono::milliseconds(100), true))
    if (host_now_s() > until)
      throw Error("no display page connected and armed within " +
                  std::to_string(static_cast<int>(timeout.count())) + " s: open " +
                  web->display_url() + " on the display and tap it (or --wait-display 0)");
  return !stop;
}

nlohmann::json LiveSession::describe_json() const {
  nlohmann::json j = {{"display", sink->describe()},
                      {"mode", scene.kinetic ? "kinetic" : "light_painting"},
                      {"view_compensation", scene.frame.view.on()}};
  if (window) j["window"] = window_json(window->figures());
  return j;
}

std::optional<FollowFigures> LiveSession::follow(
    const std::vector<rtde::RobotState>& samples) const {
  if (samples.empty()) return std::nullopt;  // kinetic: the loop's path is the camera's
  return follow_figures(samples, loop->path(), loop->lit_start(), loop->lit_end(), plan.speed_m_s);
}

void LiveSession::feed_operator_page(LiveOptions& o, const std::string& source,
                                     std::function<bool()> connected) {
  if (web == nullptr) return;
  o.on_state = [this, next = o.on_state](double t, GateState s, const std::string& why) {
    gate_state_ = s == GateState::lit ? "lit" : "dark";
    dark_reason_ = s == GateState::lit ? "" : why;
    if (next) next(t, s, why);
  };
  o.on_progress = [this, next = o.on_progress, source, connected = std::move(connected),
                   measured = o.auto_latency](const LiveSummary& sum) {
    const OperatorStatus st{
        gate_state_, dark_reason_, source, web->describe(), connected ? connected() : true,
        measured};
    web->set_status(operator_status_json(sum, st).dump(-1, ' ', false,
                                                       nlohmann::json::error_handler_t::replace));
    if (next) next(sum);
  };
}

std::unique_ptr<PoseStream> rehearsal_stream(const LiveSession& su,
                                             const std::vector<LoggedPose>& replay, double rate_hz,
                                             ScheduledStreamOptions faults) {
  const LiveLoop& loop = *su.loop;
  if (!replay.empty())
    return std::make_unique<ScheduledStream>(
        replay_source(replay, loop.path(), loop.lit_start(), loop.lit_end()), std::move(faults));
  if (!(su.plan.speed_m_s > 0))
    throw InputError(su.plan_path.string() + " has no speed: plan it again");
  if (!(rate_hz >= 1 && rate_hz <= 10000)) throw InputError("--rate-hz must be 1-10000");
  char d[96];
  std::snprintf(d, sizeof d, "the plan's clock at %.0f Hz (%.1f mm/s)", rate_hz,
                su.plan.speed_m_s * 1e3);
  faults.description = d;
  return std::make_unique<ScheduledStream>(
      plan_speed_source(loop.path(), su.plan.speed_m_s, loop.lit_start(), loop.lit_end(), rate_hz),
      std::move(faults));
}

}  // namespace lightpaint
