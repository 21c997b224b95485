#include "lightpaint/calibration/hand_eye.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

constexpr double kDeg = M_PI / 180.0;

double rot_err_deg(const Pose& a, const Pose& b) {
  return rotation_angle_between(a.linear(), b.linear()) / kDeg;
}
double trans_err_mm(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() * 1000;
}

StudioScene noise_free(Setup setup, int poses, std::uint64_t seed, bool placed) {
  StudioOptions o;
  o.setup = setup;
  o.poses = poses;
  o.seed = seed;
  o.corner_noise_px = 0;
  o.robot_rotation_noise_deg = 0;
  o.robot_translation_noise_mm = 0;
  if (placed) o.display = display_preset("ipad-pro-12.9");
  return make_studio_scene(o);
}

class EveryMethod : public ::testing::TestWithParam<std::tuple<Setup, HandEyeMethod>> {};

TEST_P(EveryMethod, recovers_noise_free_transforms_to_1e9) {
  const auto [setup, method] = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const StudioScene s = noise_free(setup, 10, seed, seed == 2);
    HandEyeOptions o;
    o.method = method;
    const HandEyeResult r = calibrate_hand_eye(setup, s.board, s.camera, s.samples(), o);
    EXPECT_LT(rot_err_deg(r.T_ee_mounted, s.true_mounted()) * kDeg, 1e-9) << "seed " << seed;
    EXPECT_LT(trans_err_mm(r.T_ee_mounted, s.true_mounted()) / 1000, 1e-9) << "seed " << seed;
    EXPECT_LT(rot_err_deg(r.T_base_fixed, s.true_fixed()) * kDeg, 1e-9) << "seed " << seed;
    EXPECT_LT(trans_err_mm(r.T_base_fixed, s.true_fixed()) / 1000, 1e-9) << "seed " << seed;
    EXPECT_LT(r.rms_px, 1e-6);
    EXPECT_EQ(r.samples_used, 10);
    EXPECT_EQ(r.in_display_frame, seed == 2);
  }
}

INSTANTIATE_TEST_SUITE_P(HandEye, EveryMethod,
                         ::testing::Combine(::testing::Values(Setup::display_on_robot,
                                                              Setup::camera_on_robot),
                                            ::testing::ValuesIn(all_hand_eye_methods())),
                         [](const auto& param_info) {
                           std::string name =
                               std::string(to_string(std::get<0>(param_info.param))) + "_" +
                               std::string(to_string(std::get<1>(param_info.param)));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The data of OpenCV issue 24871 (OpenCV's regression test
// Calib3d_CalibrateHandEye.regression_24871): a camera on the gripper, five poses, exact data.
// Debian's OpenCV 4.6 gets TSAI, HORAUD and DANIILIDIS wrong on it; our default must not.
TEST(HandEye, default_solves_opencv_issue_24871) {
  auto R = [](std::initializer_list<double> v) {
    Eigen::Matrix3d m;
    auto it = v.begin();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = *it++;
    return m;
  };
  auto pose = [](const Eigen::Matrix3d& rot, const Vec3d& t) {
    Pose T = Pose::Identity();
    T.linear() = rot;
    T.translation() = t;
    return T;
  };
  std::vector<PoseSample> s(4);
  s[0].T_camera_board = pose(R({0.04964505493834381, 0.5136826827431226, 0.8565427426404346,
                                -0.3923117691818854, 0.7987004864191318, -0.4562554205214679,
                                -0.9184916136152514, -0.3133809733274676, 0.2411752915926112}),
                             {-1.588728904724121, 0.07843752950429916, -1.002813339233398});
  s[0].T_base_ee = pose(R({-0.4143743581399177, -0.6105088815982459, -0.6749613298595637,
                           -0.1598851232573451, -0.6812625208693498, 0.71436554019614,
                           -0.895952364066927, 0.4039310376145889, 0.1846864320259794}),
                        {-1.249274406461827, -1.916570771580279, 2.005069553422765});
  s[1].T_camera_board = pose(R({-0.3048000068139332, 0.6971848192711539, 0.6488684640388026,
                                -0.9377589344241749, -0.3387497187353627, -0.07652979135179161,
                                0.1664486009369332, -0.6318084803439735, 0.7570422097951847}),
                             {-1.906493663787842, -0.07281044125556946, 0.6088893413543701});
  s[1].T_base_ee = pose(R({0.7262439860936567, -0.201662933718935, -0.6571923111439066,
                           -0.4640017362244384, -0.8491808316335328, -0.2521791108852766,
                           -0.5072199339965884, 0.4880819361030014, -0.7102844234575628}),
                        {-0.7375172846804027, -2.579760910816792, 1.336561572270101});
  s[2].T_camera_board = pose(R({-0.590234879685801, -0.7051138289845309, -0.3929850823848928,
                                0.6017371069678565, -0.7088332765096816, 0.3680595606834615,
                                -0.5380847896941907, -0.01923211603859842, 0.8426712792141644}),
                             {-0.9809040427207947, -0.2707894444465637, -0.2577074766159058});
  s[2].T_base_ee = pose(R({0.2541996332132083, 0.6186461729765909, 0.7434106934499181,
                           0.2194912986375709, 0.711701808961156, -0.6673111005698995,
                           -0.9419161938817396, 0.3328024155303503, 0.04512688689130734}),
                        {-1.040123533893404, -0.1303773962721222, 1.068029475621886});
  s[3].T_camera_board = pose(R({0.7643667483125168, -0.08523002870239212, 0.63912386614923,
                                -0.2583463792779588, 0.8676987164647345, 0.424683512464778,
                                -0.5907627462764713, -0.489729292214425, 0.6412211770980741}),
                             {-1.58987033367157, -1.924914002418518, -0.3109001517295837});
  s[3].T_base_ee = pose(R({0.116348305340805, -0.9917998080681939, 0.0528792261688552,
                           -0.2760629007224059, 0.01884966191381591, 0.9609547154213178,
                           -0.9540714578526358, -0.1264034452126562, -0.2716060057313114}),
                        {-2.551899142554571, -2.986937398237611, 1.317613923218308});
  const Pose X_true = pose(R({0, 0, -1, 1, 0, 0, 0, -1, 0}), {0.1, 0.2, 0.3});
  const HandEyeResult r = solve_hand_eye_poses(Setup::camera_on_robot, s, HandEyeMethod::bundle);
  EXPECT_LT(rotation_angle_between(r.T_ee_mounted.linear(), X_true.linear()), 1e-9);
  EXPECT_LT((r.T_ee_mounted.translation() - X_true.translation()).norm(), 1e-9);
  // PARK and ANDREFF are right on these data in OpenCV 4.6 too (docs/calibration.md).
  for (HandEyeMethod m : {HandEyeMethod::park, HandEyeMethod::andreff}) {
    const HandEyeResult o = solve_hand_eye_poses(Setup::camera_on_robot, s, m);
    EXPECT_LT((o.T_ee_mounted.translation() - X_true.translation()).norm(), 1e-6) << to_string(m);
  }
}

struct Errors {
  double rot_deg, trans_mm;
};

Errors mounted_error(const HandEyeResult& r, const StudioScene& s) {
  return {rot_err_deg(r.T_ee_mounted, s.true_mounted()),
          trans_err_mm(r.T_ee_mounted, s.true_mounted())};
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

StudioScene noisy_scene(Setup setup, int poses, std::uint64_t seed, double px) {
  StudioOptions o;
  o.setup = setup;
  o.poses = poses;
  o.seed = seed;
  o.corner_noise_px = px;
  return make_studio_scene(o);
}

TEST(HandEye, bundle_error_is_within_its_reported_3_sigma_on_most_seeds) {
  for (lightpaint::Setup setup : {Setup::display_on_robot, Setup::camera_on_robot}) {
    int within = 0;
    const int seeds = 20;
    for (int seed = 100; seed < 100 + seeds; ++seed) {
      const StudioScene s = noisy_scene(setup, 20, static_cast<std::uint64_t>(seed), 0.3);
      const HandEyeResult r = calibrate_hand_eye(setup, s.board, s.camera, s.samples());
      ASSERT_TRUE(r.rotation_std_deg[0] && r.translation_std_mm[0]);
      const Errors e = mounted_error(r, s);
      within +=
          e.rot_deg <= 3 * *r.rotation_std_deg[0] && e.trans_mm <= 3 * *r.translation_std_mm[0];
      // The reported uncertainty is not absurdly pessimistic either. With the camera on the
      // robot, the arm's 0.05 degree repeatability moves the view of a board a metre away by
      // about 2 px, which dominates: millimetres, honestly reported.
      const bool on_robot = setup == lightpaint::Setup::camera_on_robot;
      EXPECT_LT(*r.rotation_std_deg[0], on_robot ? 0.2 : 0.1);
      EXPECT_LT(*r.translation_std_mm[0], on_robot ? 3.0 : 0.5);
    }
    EXPECT_GE(within, seeds * 8 / 10) << to_string(setup);
  }
}

TEST(HandEye, bundle_beats_every_closed_form_from_10_poses) {
  for (int poses : {10, 20}) {
    std::vector<std::vector<double>> rot(all_hand_eye_methods().size()), trans(rot.size());
    for (int seed = 200; seed < 215; ++seed) {
      const StudioScene s =
          noisy_scene(Setup::display_on_robot, poses, static_cast<std::uint64_t>(seed), 0.3);
      const auto methods = all_hand_eye_methods();
      for (std::size_t m = 0; m < methods.size(); ++m) {
        HandEyeOptions o;
        o.method = methods[m];
        const Errors e =
            mounted_error(calibrate_hand_eye(s.setup, s.board, s.camera, s.samples(), o), s);
        rot[m].push_back(e.rot_deg);
        trans[m].push_back(e.trans_mm);
      }
    }
    const auto methods = all_hand_eye_methods();
    ASSERT_EQ(methods[0], HandEyeMethod::bundle);
    for (std::size_t m = 1; m < methods.size(); ++m) {
      EXPECT_LT(median_of(rot[0]), median_of(rot[m])) << to_string(methods[m]) << " n=" << poses;
      EXPECT_LT(median_of(trans[0]), median_of(trans[m]))
          << to_string(methods[m]) << " n=" << poses;
    }
    if (poses == 20) {  // the issue's bar, here on 15 seeds (the benchmark uses 50)
      EXPECT_LE(median_of(rot[0]), 0.05);
      EXPECT_LE(median_of(trans[0]), 0.25);
    }
  }
}

TEST(HandEye, bundle_leaves_out_a_sample_whose_robot_pose_is_wrong) {
  StudioScene s = noisy_scene(Setup::display_on_robot, 15, 7, 0.3);
  auto samples = s.samples();
  // Sample 5's robot pose belongs to another moment: 3 degrees and 10 mm off.
  Pose wrong = Pose::Identity();
  wrong.linear() = rotation_from_vector(Vec3d(0, 3 * kDeg, 0));
  wrong.translation() = Vec3d(0.01, 0, 0);
  samples[4].T_base_ee = samples[4].T_base_ee * wrong;
  const HandEyeResult r = calibrate_hand_eye(s.setup, s.board, s.camera, samples);
  EXPECT_FALSE(r.samples[4].used);
  EXPECT_NE(r.samples[4].reason.find("outlier"), std::string::npos) << r.samples[4].reason;
  EXPECT_EQ(r.samples_used, 14);
  const Errors e = mounted_error(r, s);
  EXPECT_LT(e.rot_deg, 0.1);
  EXPECT_LT(e.trans_mm, 0.5);
}

// --- degenerate input: each refused with the reason --------------------------------------------

std::vector<HandEyeSample> samples_for(const StudioScene& s, const std::vector<Pose>& A) {
  std::vector<HandEyeSample> out;
  for (std::size_t i = 0; i < A.size(); ++i) {
    const Pose B = s.T_base_fixed.inverse() * A[i] * s.T_ee_board_or_camera;  // display on robot
    HandEyeSample h{"pose " + std::to_string(i), A[i], {}};
    for (const Vec3d& p : s.board.corners()) h.corners.push_back(project(s.camera, B * p));
    out.push_back(h);
  }
  return out;
}

std::string error_of(const StudioScene& s, const std::vector<HandEyeSample>& samples) {
  try {
    calibrate_hand_eye(Setup::display_on_robot, s.board, s.camera, samples);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The first pose of a scene, turned about the board's centre (so the board stays in view).
Pose turned_about_board(const StudioScene& s, const Vec3d& axis_board, double angle_deg) {
  Pose C = Pose::Identity();
  C.translation() = Vec3d((s.board.cols - 1) * s.board.square_m / 2,
                          (s.board.rows - 1) * s.board.square_m / 2, 0);
  Pose turn = Pose::Identity();
  turn.linear() = rotation_from_vector(axis_board.normalized() * angle_deg * kDeg);
  const Pose ee_centre = s.T_ee_board_or_camera * C;
  return s.T_base_ee_true[0] * ee_centre * turn * ee_centre.inverse();
}

TEST(HandEyeInput, fewer_than_three_poses_is_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 2, 3, false);
  const std::string e = error_of(s, s.samples());
  EXPECT_NE(e.find("at least 3"), std::string::npos) << e;
}

TEST(HandEyeInput, pure_translations_are_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 1, 3, false);
  std::vector<Pose> A;
  for (int i = 0; i < 5; ++i) {
    Pose a = s.T_base_ee_true[0];
    a.translation() += Vec3d(0.01 * i, -0.008 * i, 0.005 * (i % 2));
    A.push_back(a);
  }
  const std::string e = error_of(s, samples_for(s, A));
  EXPECT_NE(e.find("translations only"), std::string::npos) << e;
}

TEST(HandEyeInput, rotations_about_one_axis_are_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 1, 3, false);
  std::vector<Pose> A;
  for (int i = 0; i < 5; ++i) A.push_back(turned_about_board(s, Vec3d(0, 0, 1), 8.0 * i));
  const std::string e = error_of(s, samples_for(s, A));
  EXPECT_NE(e.find("same axis"), std::string::npos) << e;
  // Turning about a second axis too makes it solvable.
  A.push_back(turned_about_board(s, Vec3d(1, 0, 0), 15));
  A.push_back(turned_about_board(s, Vec3d(0, 1, 0), 15));
  EXPECT_EQ(error_of(s, samples_for(s, A)), "");
}

TEST(HandEyeInput, board_not_visible_leaves_the_sample_out_and_too_few_is_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 6, 4, false);
  auto samples = s.samples();
  samples[1].corners.clear();                                  // board not found in that image
  for (auto& c : samples[2].corners) c.x() += s.camera.width;  // off the image
  const HandEyeResult r = calibrate_hand_eye(s.setup, s.board, s.camera, samples);
  EXPECT_EQ(r.samples_used, 4);
  EXPECT_EQ(r.samples[1].reason, "board not found");
  EXPECT_NE(r.samples[2].reason.find("outside"), std::string::npos);
  for (int i = 3; i < 6; ++i) samples[static_cast<std::size_t>(i)].corners.clear();
  const std::string e = error_of(s, samples);
  EXPECT_NE(e.find("at least 3 samples"), std::string::npos) << e;
  EXPECT_NE(e.find("board not found"), std::string::npos) << e;
}

TEST(HandEyeInput, robot_translations_in_the_wrong_unit_are_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 8, 5, false);
  auto samples = s.samples();
  for (auto& h : samples) h.T_base_ee.translation() *= 1000;  // millimetres given as metres
  const std::string e = error_of(s, samples);
  EXPECT_NE(e.find("inconsistent units"), std::string::npos) << e;
}

TEST(HandEyeInput, robot_poses_that_do_not_match_the_images_are_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 8, 5, false);
  auto samples = s.samples();
  // The robot's log and the images out of step by one.
  std::rotate(samples.begin(), samples.begin() + 1, samples.end());
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i].T_base_ee = s.T_base_ee[i];
  const std::string e = error_of(s, samples);
  EXPECT_NE(e.find("different angles"), std::string::npos) << e;
}

TEST(HandEyeInput, a_board_that_looks_the_same_turned_is_refused) {
  const StudioScene s = noise_free(Setup::display_on_robot, 5, 5, false);
  Board b = s.board;
  b.cols = 8;  // 8 x 6: symmetric under a half turn
  EXPECT_THROW(calibrate_hand_eye(s.setup, b, s.camera, s.samples()), InputError);
}

TEST(HandEye, names_round_trip_and_unknown_names_are_refused) {
  for (HandEyeMethod m : all_hand_eye_methods()) EXPECT_EQ(parse_hand_eye_method(to_string(m)), m);
  EXPECT_THROW(parse_hand_eye_method("tsay"), InputError);
  EXPECT_THROW(parse_setup("robot-on-display"), InputError);
}

TEST(SuggestedPoses, keep_the_board_in_view_and_make_a_well_posed_run) {
  for (lightpaint::Setup setup : {Setup::display_on_robot, Setup::camera_on_robot}) {
    StudioScene s = noise_free(setup, 1, 9, true);
    const auto poses = suggest_calibration_poses(setup, s.camera, s.board, s.true_fixed(),
                                                 s.true_mounted(), 12, 0.6, 1.2);
    ASSERT_EQ(poses.size(), 12u);
    std::vector<HandEyeSample> samples;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Pose B =
          setup == Setup::display_on_robot
              ? Pose(s.T_base_fixed.inverse() * poses[i] * s.T_ee_board_or_camera)
              : Pose(s.T_ee_board_or_camera.inverse() * poses[i].inverse() * s.T_base_fixed);
      HandEyeSample h{"suggested " + std::to_string(i), poses[i], {}};
      for (const Vec3d& p : s.board.corners()) {
        const Vec3d c = B * p;
        ASSERT_GT(c.z(), 0.5);
        const Vec2d px = project(s.camera, c);
        EXPECT_TRUE(px.x() > 0 && px.y() > 0 && px.x() < s.camera.width &&
                    px.y() < s.camera.height);
        h.corners.push_back(px);
      }
      samples.push_back(h);
    }
    const HandEyeResult r = calibrate_hand_eye(setup, s.board, s.camera, samples);
    EXPECT_EQ(r.samples_used, 12);
    EXPECT_GE(r.pairs_used, 60);  // of 66 motions, nearly all turn enough to inform
    EXPECT_LT(trans_err_mm(r.T_ee_mounted, s.true_mounted()), 1e-6);
  }
}

TEST(HandEyeInput, a_wrong_square_size_is_warned_about) {
  StudioScene s = noisy_scene(Setup::display_on_robot, 15, 31, 0.3);
  const HandEyeResult right = calibrate_hand_eye(s.setup, s.board, s.camera, s.samples());
  for (const auto& w : right.warnings) EXPECT_EQ(w.find("square_mm"), std::string::npos) << w;
  Board printed = s.board;
  printed.square_m = 0.025 * 25 / 21.8442;  // the printed board's size given for the displayed one
  const HandEyeResult wrong = calibrate_hand_eye(s.setup, printed, s.camera, s.samples());
  bool warned = false;
  for (const auto& w : wrong.warnings) warned = warned || w.find("square_mm") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace lightpaint
