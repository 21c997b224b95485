// The live layer's JSON (live/live_json.hpp): the keys the operator page reads are there, values
// are carried over, and what was not measured is null rather than a number.
#include "lightpaint/live/live_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace lightpaint {
namespace {

LiveSummary summary() {
  LiveSummary s;
  s.seconds = 10;
  s.samples = 5000;
  s.frames = 600;
  s.lit = 550;
  s.dark = 50;
  s.ready_ms = Percentiles{0.3, 0.5, 0.9, 1.2, 600};
  s.mean_displacement_mm = std::nan("");
  s.max_displacement_mm = 0.04;
  return s;
}

TEST(LiveJson, the_summary_carries_its_figures_and_null_for_what_was_not_measured) {
  const nlohmann::json j = live_summary_json(summary());
  EXPECT_DOUBLE_EQ(j["pose_hz"].get<double>(), 500);
  EXPECT_EQ(j["lit"].get<int>(), 550);
  EXPECT_DOUBLE_EQ(j["ready_ms"]["p99"].get<double>(), 0.9);
  EXPECT_EQ(j["ready_ms"]["count"].get<int>(), 600);
  EXPECT_TRUE(j["mean_displacement_mm"].is_null());
  EXPECT_DOUBLE_EQ(j["max_displacement_mm"].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(live_summary_json(LiveSummary{})["pose_hz"].get<double>(), 0);  // no time
}

// Every `s.KEY` operator.html reads is in the status: a renamed key would blank a field.
TEST(LiveJson, the_operator_status_has_every_key_the_operator_page_reads) {
  std::ifstream in(std::string(LIGHTPAINT_TEST_DATA) + "/../src/live/pages/operator.html");
  ASSERT_TRUE(in);
  std::stringstream page;
  page << in.rdbuf();
  const std::string text = page.str();
  const std::regex key(R"(\bs\.([a-z_0-9]+))");
  std::set<std::string> read;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), key); it != std::sregex_iterator();
       ++it)
    read.insert((*it)[1]);
  ASSERT_GE(read.size(), 15u);
  OperatorStatus st;
  st.state = "dark";
  st.reason = "the display left the model";
  st.latency_measured = true;
  const nlohmann::json j = operator_status_json(summary(), st);
  for (const std::string& k : read) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["latency_mode"], "measured");
  EXPECT_EQ(j["reason"], "the display left the model");
  EXPECT_DOUBLE_EQ(j["ready_p99_ms"].get<double>(), 0.9);
}

TEST(LiveJson, a_shoot_times_its_light_from_the_program_start_and_nulls_what_did_not_happen) {
  ShootResult r;
  r.end = ShootEnd::finished;
  r.program_started_host_s = 100;
  r.lit_start_host_s = 103;
  r.lit_end_host_s = 123;
  r.hooks.push_back({"lit-start", "gphoto2 --capture", 102.5, 102.6, 0});
  nlohmann::json j = shoot_result_json(r);
  EXPECT_DOUBLE_EQ(j["lit_start_s"].get<double>(), 3);
  EXPECT_DOUBLE_EQ(j["lit_duration_s"].get<double>(), 20);
  EXPECT_DOUBLE_EQ(j["hooks"][0]["lead_s"].get<double>(), 0.5);
  EXPECT_EQ(j["end"], shoot_end_name(ShootEnd::finished));
  r.lit_start_host_s = r.lit_end_host_s = 0;  // never lit
  j = shoot_result_json(r);
  EXPECT_TRUE(j["lit_start_s"].is_null());
  EXPECT_TRUE(j["lit_duration_s"].is_null());
  EXPECT_TRUE(j["hooks"][0]["lead_s"].is_null());
  FollowFigures f;
  f.lit_speed_m_s = 0.02;
  EXPECT_DOUBLE_EQ(follow_json(f)["lit_speed_mm_s"].get<double>(), 20);
}

}  // namespace
}  // namespace lightpaint
