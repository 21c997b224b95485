find_package(benchmark REQUIRED)
find_package(CGAL REQUIRED)
# One translation unit holds all of CGAL's templates (slicer, AABB tree, simplification).
add_executable(slicing_bench slicing_bench.cpp)
target_link_libraries(slicing_bench PRIVATE lightpaint_flags lightpaint_slicing lightpaint_io
  lightpaint_render CGAL::CGAL benchmark::benchmark)
target_compile_definitions(slicing_bench PRIVATE LIGHTPAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(planning_bench planning_bench.cpp)
target_link_libraries(planning_bench PRIVATE lightpaint_flags lightpaint_planning lightpaint_io
  benchmark::benchmark)
target_compile_definitions(planning_bench PRIVATE LIGHTPAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(preview_bench preview_bench.cpp)
target_link_libraries(preview_bench PRIVATE lightpaint_flags lightpaint_planning lightpaint_render
  lightpaint_io benchmark::benchmark)
target_compile_definitions(preview_bench PRIVATE LIGHTPAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(live_bench live_bench.cpp)
target_link_libraries(live_bench PRIVATE lightpaint_flags lightpaint_live lightpaint_planning
  lightpaint_io benchmark::benchmark)
target_compile_definitions(live_bench PRIVATE LIGHTPAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
