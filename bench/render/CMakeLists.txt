# Milliseconds per frame of the render sink (bench/render/README.md). Needs the plugin's objects.
if(TARGET shaker_render_objects)
  add_executable(bench_render_frames bench_render_frames.cpp)
  target_include_directories(bench_render_frames PRIVATE ${PROJECT_SOURCE_DIR}/render/tests)
  target_link_libraries(bench_render_frames PRIVATE shaker_render_objects)
  target_compile_definitions(bench_render_frames PRIVATE
    SHAKER_RENDER_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
endif()
