find_package(GTest REQUIRED)
include(GoogleTest)

set(LIGHTPAINT_TEST_DATA "${PROJECT_SOURCE_DIR}/data")

function(lightpaint_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE lightpaint_flags ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LIGHTPAINT_TEST_DATA="${LIGHTPAINT_TEST_DATA}")
  if(LIGHTPAINT_APP)
    target_compile_definitions(${name} PRIVATE LIGHTPAINT_BINARY="$<TARGET_FILE:lightpaint>")
  endif()
  # Every test file includes GoogleTest and Eigen: parsed once per test program, not per file.
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
    <vector> <string>)
  # Test files compiled four to a unity file: GoogleTest's macros and the library's headers are
  # parsed and instantiated once per four files (CI's build). Files whose helpers share a name
  # with another's stay apart (SKIP_UNITY_BUILD_INCLUSION below).
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

set_source_files_properties(apps/robot_cli_test.cpp apps/live_cli_test.cpp
  calibration/chessboard_test.cpp render/vector_frame_test.cpp live/plan_frames_test.cpp
  live/photo_test.cpp robot/collision_test.cpp io/colours_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

lightpaint_test(core_tests
  SOURCES core/mesh_validation_test.cpp core/morton_test.cpp core/plane_test.cpp
          core/subdivide_test.cpp core/image_test.cpp core/pose_test.cpp
  LIBS lightpaint_core)

lightpaint_test(slicing_tests
  SOURCES slicing/slicer_test.cpp slicing/methods_agree_test.cpp slicing/texture_test.cpp
          slicing/plane_sets_test.cpp slicing/slice_benchmark_test.cpp
  LIBS lightpaint_slicing lightpaint_io)

lightpaint_test(io_tests
  SOURCES io/model_test.cpp io/colours_test.cpp io/scene_export_test.cpp io/bad_input_test.cpp io/atomic_file_test.cpp
  LIBS lightpaint_io lightpaint_slicing assimp::assimp)
lightpaint_test(video_tests SOURCES io/video_test.cpp LIBS lightpaint_video avformat avcodec swscale avutil)

# CGAL's Polygon_mesh_slicer as the oracle: heavy templates, kept to this one translation unit.
find_package(CGAL REQUIRED)
lightpaint_test(cgal_oracle_tests
  SOURCES slicing/cgal_oracle_test.cpp
  LIBS lightpaint_slicing lightpaint_io CGAL::CGAL)

lightpaint_test(planning_tests
  SOURCES planning/geometry_test.cpp planning/planner_test.cpp planning/plan_stages_test.cpp
          planning/plan_image_test.cpp planning/plan_export_test.cpp
  LIBS lightpaint_planning lightpaint_io nlohmann_json::nlohmann_json assimp::assimp)
# The planner's stages are tested one by one through their private header.
target_include_directories(planning_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Links the planning layer to read plans and write pose logs in the users' units.
if(LIGHTPAINT_APP)
lightpaint_test(cli_tests SOURCES apps/cli_test.cpp apps/robot_cli_test.cpp apps/live_cli_test.cpp
  LIBS lightpaint_planning lightpaint_robot nlohmann_json::nlohmann_json)
add_dependencies(cli_tests lightpaint)
endif()

lightpaint_test(calibration_tests
  SOURCES calibration/hand_eye_test.cpp calibration/camera_calibration_test.cpp
          calibration/chessboard_test.cpp calibration/calibration_files_test.cpp
          calibration/hand_eye_benchmark_test.cpp calibration/camera_formats_test.cpp
  LIBS lightpaint_calibration lightpaint_io nlohmann_json::nlohmann_json opencv_core)

lightpaint_test(render_tests
  SOURCES render/frame_test.cpp render/exposure_test.cpp render/triangle_tree_test.cpp
          render/vector_frame_test.cpp render/contour_stack_test.cpp
          render/view_compensation_test.cpp
  LIBS lightpaint_render)

lightpaint_test(live_tests SOURCES live/predictor_test.cpp live/pose_source_test.cpp
  live/live_loop_test.cpp live/qr_test.cpp live/photo_test.cpp live/plan_frames_test.cpp
  live/live_json_test.cpp live/camera_plan_test.cpp live/kinetic_test.cpp
  live/cell_export_test.cpp
  LIBS lightpaint_live lightpaint_planning opencv_core zbar assimp::assimp)

lightpaint_test(robot_tests
  SOURCES robot/kinematics_test.cpp robot/sim_e2e_test.cpp robot/rtde_protocol_test.cpp
          robot/rtde_client_test.cpp robot/sim_robot_test.cpp robot/sweep_test.cpp
          robot/collision_test.cpp robot/joint_move_test.cpp robot/urscript_program_test.cpp
  LIBS lightpaint_robot lightpaint_planning lightpaint_io lightpaint_live)

# The display page in a real headless Chromium (Debian's python3-selenium and chromium-driver,
# run by the system's Python, which has them): tests/live/browser_test.py.
if(LIGHTPAINT_APP)
find_program(LIGHTPAINT_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(case shoot photo access faults window)
  add_test(NAME LiveBrowser.${case}
    COMMAND ${LIGHTPAINT_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/live/browser_test.py
            $<TARGET_FILE:lightpaint> ${LIGHTPAINT_TEST_DATA}
            ${CMAKE_CURRENT_BINARY_DIR}/live-browser-${case} ${case})
  # One browser or window at a time: two headless Chromiums on this machine's two cores draw
  # too few frames to judge either (measured: 194 presented where one alone presents 318).
  # COST: started first (a clean build has no timings of its own), so that the short tests fill
  # the other core while the browser tests run one after another.
  set_tests_properties(LiveBrowser.${case} PROPERTIES TIMEOUT 300 RESOURCE_LOCK live_display
    COST 100)
endforeach()
# Every command's flags and arguments with generated bad values (issue 16): no signal, no status
# but 0, 1 and 2, no failure without a message, no hang. Two programs at a time.
add_test(NAME CliBadArgs.generated_bad_values_end_with_a_status_and_a_message
  COMMAND ${LIGHTPAINT_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_args.py
          $<TARGET_FILE:lightpaint> ${LIGHTPAINT_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/bad-args
          --jobs 2)
set_tests_properties(CliBadArgs.generated_bad_values_end_with_a_status_and_a_message PROPERTIES
  TIMEOUT 1200 PROCESSORS 2 COST 200)
endif()
