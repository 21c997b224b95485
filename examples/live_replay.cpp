// The live loop without a robot: a plan's path replayed as a pose log (what `lightpaint robot
// record` writes; here sampled from the path at the plan's speed), each pose turned into the
// display's frame for where the display will be when it is lit, shown on a simulated 60 Hz display.
//   live_replay PLAN.json [SECONDS]
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/pose_source.hpp"
#include "lightpaint/live/stream.hpp"
#include "lightpaint/planning/plan_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: live_replay PLAN.json [SECONDS]\n");
    return 2;
  }
  try {
    const lightpaint::PlanFile plan = lightpaint::read_plan(argv[1]);
    lightpaint::Mesh model = lightpaint::load_model(plan.model_file).mesh;
    for (lightpaint::Vec3d& p : model.positions) p *= plan.scale;  // model units to metres

    lightpaint::LiveLoop loop(lightpaint::plan_scene(plan, model));

    // The pose log: 125 Hz along the path at the plan's speed.
    std::vector<lightpaint::LoggedPose> log;
    const lightpaint::ToolPath& path = loop.path();
    for (double t = 0; path.start() + t * plan.speed_m_s <= path.end(); t += 1.0 / 125)
      log.push_back({t, path.at(path.start() + t * plan.speed_m_s)});

    lightpaint::ScheduledStreamOptions so;
    so.delay =
        std::chrono::milliseconds(10);  // a LAN's worth of delay, for the loop to predict across
    lightpaint::ScheduledStream stream(
        lightpaint::replay_source(log, path, loop.lit_start(), loop.lit_end()), so);
    lightpaint::SimulatedDisplay display(60, std::chrono::milliseconds(2));
    lightpaint::LiveOptions options;
    options.auto_latency = true;
    options.duration = lightpaint::Seconds(argc == 3 ? std::atof(argv[2]) : 0);
    const lightpaint::LiveSummary sum = loop.run(stream, display, options);
    std::printf(
        "%.1f s: %zu poses, %zu frames (%zu lit), %zu presented; pose to frame ready "
        "p50 %.2f ms, p99 %.2f ms; light %.3f mm from where it belongs\n",
        sum.seconds, sum.samples, sum.frames, sum.lit, sum.presented, sum.ready_ms.p50,
        sum.ready_ms.p99, sum.mean_displacement_mm);
    return sum.presented > 0 ? 0 : 1;
  } catch (const lightpaint::InputError& e) {
    std::fprintf(stderr, "live_replay: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "live_replay: %s\n", e.what());
    return 1;
  }
}
