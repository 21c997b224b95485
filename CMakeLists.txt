cmake_minimum_required(VERSION 3.20)
project(lightpaint VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIGHTPAINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LIGHTPAINT_TESTS "Build the tests" ON)
option(LIGHTPAINT_BENCH "Build the benchmarks (Google Benchmark, CGAL anchor)" ON)
option(LIGHTPAINT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# Off in the sanitizer build (make asan): the program only parses flags and prints, over the
# library the other tests run under the sanitizers; its tests mostly re-run that library through
# the program (half of the sanitizer run's time). The Release run (make test) has them all.
option(LIGHTPAINT_APP "Build the lightpaint program and its command-line tests" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs videoio)
find_package(PNG REQUIRED)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Flags every lightpaint target shares, attached per target (no global flags).
add_library(lightpaint_flags INTERFACE)
target_compile_options(lightpaint_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Two false positives of GCC 12 inside libstdc++ and Eigen.
  target_compile_options(lightpaint_flags INTERFACE -Wno-maybe-uninitialized -Wno-restrict)
endif()
if(LIGHTPAINT_SANITIZE)
  target_compile_options(lightpaint_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(lightpaint_flags INTERFACE -fsanitize=address,undefined)
  # Under ASan, Eigen switches to its own aligned allocator (it does not trust ASan's malloc to be
  # 16-byte aligned, which it is on x86-64). Ceres, a prebuilt library, frees with plain free():
  # Eigen's inline functions from both would then mix. Keep Eigen's default allocation.
  target_compile_definitions(lightpaint_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(LIGHTPAINT_FUZZ)
  target_compile_options(lightpaint_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(lightpaint_flags INTERFACE -fsanitize=address,undefined)
endif()

# --- core: geometry, the mesh type, validation -------------------------------------------------
add_library(lightpaint_core
  src/core/curve_fit.cpp
  src/core/display_spec.cpp
  src/core/distance.cpp
  src/core/image.cpp
  src/core/mesh.cpp
  src/core/mesh_topology.cpp
  src/core/mesh_validation.cpp
  src/core/morton.cpp
  src/core/obb.cpp
  src/core/parse.cpp
  src/core/plane.cpp
  src/core/pose.cpp
  src/core/shapes.cpp
  src/core/subdivide.cpp
  src/core/text.cpp
)
target_include_directories(lightpaint_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Headers that are not the library's interface live beside their sources (src/<layer>/).
target_include_directories(lightpaint_core PRIVATE src)
target_link_libraries(lightpaint_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:lightpaint_flags>)

# --- slicing: plane cuts, the paper's octree, the default BVH, stitching, texture colours -------
add_library(lightpaint_slicing
  src/slicing/bvh.cpp
  src/slicing/contour.cpp
  src/slicing/octree.cpp
  src/slicing/plane_sets.cpp
  src/slicing/slice_benchmark.cpp
  src/slicing/slice_mesh.cpp
  src/slicing/slicer.cpp
  src/slicing/stitcher.cpp
  src/slicing/texture.cpp
  src/slicing/traversal.cpp
)
target_link_libraries(lightpaint_slicing PUBLIC lightpaint_core nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags>)
target_include_directories(lightpaint_slicing PRIVATE src)

# --- io: model files (Assimp), images (stb's decoders, libpng), atomic writes ------------------
add_library(lightpaint_io
  src/io/atomic_file.cpp
  src/io/image_io.cpp
  src/io/model.cpp
  src/io/process.cpp
  src/io/scene_export.cpp
  src/io/video_pipe.cpp
  src/io/simple_readers.cpp
)
target_link_libraries(lightpaint_io PUBLIC lightpaint_core nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags> assimp::assimp PNG::PNG)
# Videos (H.264 and Motion JPEG through FFmpeg's libraries), a target of their own: FFmpeg's
# hundred shared libraries cost every program that links them 0.08 s at start-up (measured), and
# only the programs that write videos need them.
add_library(lightpaint_video src/io/video.cpp)
target_link_libraries(lightpaint_video PUBLIC lightpaint_core lightpaint_io
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags> avformat avcodec swscale avutil)

# CGAL's skeletonization and alpha wrapping: heavy templates, kept to one translation unit
# (cgal_skeleton.cpp).
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)
add_library(lightpaint_planning
  src/planning/backbone.cpp
  src/planning/cgal_skeleton.cpp
  src/planning/deterministic_heap.cpp
  src/planning/plan_export.cpp
  src/planning/plan_image.cpp
  src/planning/plan_file.cpp
  src/planning/planner.cpp
)
target_link_libraries(lightpaint_planning PUBLIC lightpaint_core lightpaint_slicing lightpaint_io
  nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags> CGAL::CGAL CGAL::Eigen3_support
  opencv_core opencv_imgproc)  # OpenCV: the plan's picture (plan_image.hpp)
if(LIGHTPAINT_SANITIZE)
  # Under the sanitizers, CGAL's templates (third-party code, checked by CGAL's own tests) are
  # compiled uninstrumented at -O2: instrumenting them took 400 s of the sanitizer build's
  # compile time and most of planning's run time in the tests, for no check of our code. What
  # our code hands to CGAL and takes back stays instrumented on our side.
  set_source_files_properties(src/planning/cgal_skeleton.cpp PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=all;-O2")
endif()

# --- calibration: chessboards, camera intrinsics, hand-eye and robot-world, the synthetic studio --
# Ceres' templates are kept to one translation unit (hand_eye_ceres.cpp).
add_library(lightpaint_calibration
  src/calibration/calibration_files.cpp
  src/calibration/camera_formats.cpp
  src/calibration/camera_calibration.cpp
  src/calibration/camera_model.cpp
  src/calibration/chessboard.cpp
  src/calibration/hand_eye.cpp
  src/calibration/hand_eye_benchmark.cpp
  src/calibration/hand_eye_ceres.cpp
  src/calibration/studio.cpp
)
target_link_libraries(lightpaint_calibration PUBLIC lightpaint_core nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags> lightpaint_io Ceres::ceres opencv_core opencv_imgproc opencv_calib3d)

# --- render: the display model, display frames (later: the long-exposure simulation) ----------
add_library(lightpaint_render
  src/render/camera.cpp
  src/render/contour_stack.cpp
  src/render/display_model.cpp
  src/render/exposure.cpp
  src/render/frame.cpp
  src/render/model_view.cpp
  src/render/triangle_tree.cpp
)
target_link_libraries(lightpaint_render PUBLIC lightpaint_core lightpaint_slicing
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags>)

# --- robot: UR kinematics, the sweep's timing and checks, URScript, RTDE/dashboard/secondary
# clients and the simulated controller. Plain POSIX sockets (docs/robot.md says why not Asio).
find_package(Threads REQUIRED)
add_library(lightpaint_robot
  src/robot/arm_geometry.cpp
  src/robot/collision.cpp
  src/robot/kinematics.cpp
  src/robot/joint_move.cpp
  src/robot/obstacles.cpp
  src/robot/placement.cpp
  src/robot/recording.cpp
  src/robot/pose_log.cpp
  src/robot/rtde_client.cpp
  src/robot/rtde_protocol.cpp
  src/robot/sim_program.cpp
  src/robot/sim_robot.cpp
  src/robot/socket.cpp
  src/robot/sweep.cpp
  src/robot/sweep_json.cpp
  src/robot/joint_spline.cpp
  src/robot/segment_stream.cpp
  src/robot/urscript.cpp
  src/robot/urscript_parse.cpp
  src/robot/urscript_program.cpp
)
target_link_libraries(lightpaint_robot PUBLIC lightpaint_core Threads::Threads
  nlohmann_json::nlohmann_json PRIVATE $<BUILD_INTERFACE:lightpaint_flags>)

# The live loop (issue 15): the pose stream to the display's frames, and the browser display.
# The pages (src/live/pages) are compiled in, the drawing script inlined into each: nothing to
# install, nothing fetched. Boost.Beast is header-only (docs/dependencies.md).
find_package(Boost 1.74 REQUIRED)
find_package(SDL2 REQUIRED)  # the native window
set(LIGHTPAINT_PAGES ${CMAKE_CURRENT_SOURCE_DIR}/src/live/pages)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${LIGHTPAINT_PAGES}/draw.js ${LIGHTPAINT_PAGES}/display.html ${LIGHTPAINT_PAGES}/operator.html)
file(READ ${LIGHTPAINT_PAGES}/draw.js DRAW_JS)
file(READ ${LIGHTPAINT_PAGES}/display.html LIGHTPAINT_DISPLAY_PAGE)
file(READ ${LIGHTPAINT_PAGES}/operator.html LIGHTPAINT_OPERATOR_PAGE)
string(CONFIGURE "${LIGHTPAINT_DISPLAY_PAGE}" LIGHTPAINT_DISPLAY_PAGE @ONLY)
string(CONFIGURE "${LIGHTPAINT_OPERATOR_PAGE}" LIGHTPAINT_OPERATOR_PAGE @ONLY)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/live_pages.hpp CONTENT
"#pragma once
namespace lightpaint {
extern const char* const kDisplayPage;
extern const char* const kOperatorPage;
}  // namespace lightpaint
" @ONLY)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/live_pages.cpp CONTENT
"// Generated by CMake from src/live/pages: edit those.
#include \"live_pages.hpp\"
namespace lightpaint {
const char* const kDisplayPage = R\"LPPAGE(@LIGHTPAINT_DISPLAY_PAGE@)LPPAGE\";
const char* const kOperatorPage = R\"LPPAGE(@LIGHTPAINT_OPERATOR_PAGE@)LPPAGE\";
}  // namespace lightpaint
" @ONLY)
add_library(lightpaint_live
  src/live/live_json.cpp
  src/live/live_loop.cpp
  src/live/demo.cpp
  src/live/live_session.cpp
  src/live/rig.cpp
  src/live/camera_plan.cpp
  src/live/capture.cpp
  src/live/cell_export.cpp
  src/live/kinetic.cpp
  src/live/photo.cpp
  src/live/plan_frames.cpp
  src/live/shoot.cpp
  src/live/pose_source.cpp
  src/live/predictor.cpp
  src/live/qr.cpp
  src/live/stream.cpp
  src/live/web_display.cpp
  src/live/window_display.cpp
  src/live/wire.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/live_pages.cpp
)
target_include_directories(lightpaint_live PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(lightpaint_live PUBLIC lightpaint_robot lightpaint_render lightpaint_planning
  lightpaint_calibration nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:lightpaint_flags> lightpaint_io Boost::headers SDL2::SDL2
  qrencode gphoto2 gphoto2_port)

# --- the command-line program -------------------------------------------------------------------
if(LIGHTPAINT_APP)
add_executable(lightpaint
  apps/lightpaint/main.cpp
  apps/lightpaint/cli.cpp
  apps/lightpaint/cmd_calibrate.cpp
  apps/lightpaint/cmd_demo.cpp
  apps/lightpaint/cmd_frames.cpp
  apps/lightpaint/cmd_live.cpp
  apps/lightpaint/cmd_info.cpp
  apps/lightpaint/cmd_plan.cpp
  apps/lightpaint/cmd_preview.cpp
  apps/lightpaint/cmd_kinetic.cpp
  apps/lightpaint/cmd_program.cpp
  apps/lightpaint/cmd_robot.cpp
  apps/lightpaint/cmd_slice.cpp
  apps/lightpaint/cmd_slice_bench.cpp
)
target_link_libraries(lightpaint PRIVATE $<BUILD_INTERFACE:lightpaint_flags> lightpaint_slicing lightpaint_io
  lightpaint_planning lightpaint_calibration lightpaint_render lightpaint_robot lightpaint_live opencv_core opencv_imgproc
  nlohmann_json::nlohmann_json CLI11::CLI11)
# Two unity files instead of fifteen: every subcommand instantiates CLI11's and nlohmann-json's
# templates, which were most of each file's compile time (measured: 86 s -> 25 s on two cores).
set_target_properties(lightpaint PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# The bundled models: share/lightpaint/data beside the installed program, else the source tree's.
target_compile_definitions(lightpaint PRIVATE
  LIGHTPAINT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LIGHTPAINT_INSTALLED_DATA="${CMAKE_INSTALL_DATADIR}/lightpaint/data"
  LIGHTPAINT_VERSION="${PROJECT_VERSION}")
# Every subcommand includes CLI11, nlohmann/json and Eigen (cli.hpp): parsed once for all of them
# (a quarter of each file's compile time).
target_precompile_headers(lightpaint PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core>
  <Eigen/Geometry>)
endif()

# --- the package: find_package(lightpaint) gives lightpaint::core ... lightpaint::live ------------
# The layers are static libraries: their private dependencies (Assimp, OpenCV, Ceres, CGAL...)
# are linked by the program that uses them, found again by lightpaintConfig.cmake.
include(CMakePackageConfigHelpers)
set(LIGHTPAINT_LAYERS core slicing io video planning calibration render robot live)
foreach(layer IN LISTS LIGHTPAINT_LAYERS)
  set_target_properties(lightpaint_${layer} PROPERTIES EXPORT_NAME ${layer})
  add_library(lightpaint::${layer} ALIAS lightpaint_${layer})
endforeach()
list(TRANSFORM LIGHTPAINT_LAYERS PREPEND lightpaint_ OUTPUT_VARIABLE LIGHTPAINT_LAYER_TARGETS)
install(TARGETS ${LIGHTPAINT_LAYER_TARGETS} EXPORT lightpaintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/lightpaint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT lightpaintTargets NAMESPACE lightpaint::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lightpaint)
configure_package_config_file(cmake/lightpaintConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lightpaintConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lightpaint)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lightpaintConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lightpaintConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/lightpaintConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lightpaint)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lightpaint/data)
if(LIGHTPAINT_APP)
  # calibrate capture's V4L2 source, a program of its own (apps/lightpaint-grab/main.cpp says why).
  add_executable(lightpaint-grab apps/lightpaint-grab/main.cpp)
  target_link_libraries(lightpaint-grab PRIVATE $<BUILD_INTERFACE:lightpaint_flags> opencv_core
    opencv_videoio opencv_imgcodecs)
  # frames' videos, in a program of its own too: FFmpeg loads only when a video is written.
  add_executable(lightpaint-video apps/lightpaint-video/main.cpp)
  target_link_libraries(lightpaint-video PRIVATE $<BUILD_INTERFACE:lightpaint_flags> lightpaint_video)
  add_dependencies(lightpaint lightpaint-grab lightpaint-video)
  install(TARGETS lightpaint lightpaint-grab lightpaint-video RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(LIGHTPAINT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIGHTPAINT_BENCH)
  add_subdirectory(bench)
endif()
if(LIGHTPAINT_FUZZ)
  add_subdirectory(fuzz)
endif()
