# Render tests: synthetic frames (no engine), DISPLAY unset so that only headless backends run.
if(NOT COMMAND catch_discover_tests)
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
endif()

set(render_test_output ${CMAKE_CURRENT_BINARY_DIR}/output)

# In-process tests against the plugin's own objects.
add_executable(test_render
  test_main.cpp png_readback.cpp test_frame.cpp test_chart.cpp)
target_link_libraries(test_render PRIVATE shaker_render_objects Catch2::Catch2)
target_compile_definitions(test_render PRIVATE SHAKER_RENDER_TEST_OUTPUT="${render_test_output}")
vtk_module_autoinit(TARGETS test_render MODULES ${VTK_LIBRARIES})
catch_discover_tests(test_render TEST_PREFIX "render: "
  PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render)

# The engine's view: only the loader is linked; the module is opened with dlopen. Each test case
# runs in its own process (catch_discover_tests), so the load counters start at zero in each.
add_executable(test_render_loader test_main.cpp test_loader.cpp)
target_link_libraries(test_render_loader PRIVATE shaker_render_loader Catch2::Catch2)
target_compile_definitions(test_render_loader PRIVATE
  SHAKER_RENDER_TEST_OUTPUT="${render_test_output}"
  SHAKER_RENDER_MODULE_PATH="$<TARGET_FILE:shaker_render>")
add_dependencies(test_render_loader shaker_render)
catch_discover_tests(test_render_loader TEST_PREFIX "render loader: "
  PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render)
