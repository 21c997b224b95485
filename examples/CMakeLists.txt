# Programs that use lightpaint as a library, built against the *installed* package:
#   cmake --install build --prefix /opt/lightpaint
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/lightpaint && cmake --build build-examples
# (`make examples` does this and runs them.)
cmake_minimum_required(VERSION 3.20)
project(lightpaint_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lightpaint 0.1 REQUIRED)

# Load a model and cut it with a plane.
add_executable(slice_model slice_model.cpp)
target_link_libraries(slice_model PRIVATE lightpaint::io lightpaint::slicing)

# Plan a sweep, write plan.json and read it back.
add_executable(plan_and_read plan_and_read.cpp)
target_link_libraries(plan_and_read PRIVATE lightpaint::io lightpaint::planning)

# The live loop from a replayed pose log, onto a simulated 60 Hz display.
add_executable(live_replay live_replay.cpp)
target_link_libraries(live_replay PRIVATE lightpaint::io lightpaint::planning lightpaint::live)

# A program with its own operator new that links every layer: the allocator stays its own.
add_executable(own_operator_new own_operator_new.cpp)
target_link_libraries(own_operator_new PRIVATE lightpaint::core lightpaint::slicing
  lightpaint::io lightpaint::planning lightpaint::calibration lightpaint::render
  lightpaint::robot lightpaint::live)
