# Render tests: synthetic frames (no engine), DISPLAY unset so that only headless backends run.
if(NOT COMMAND catch_discover_tests)
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
endif()
enable_testing()

set(render_test_output ${CMAKE_CURRENT_BINARY_DIR}/output)

# In-process tests against the plugin's own objects.
add_executable(test_render
  test_main.cpp synthetic_frames.cpp test_frame.cpp)
target_link_libraries(test_render PRIVATE shaker_render_objects Catch2::Catch2)
target_compile_definitions(test_render PRIVATE SHAKER_RENDER_TEST_OUTPUT="${render_test_output}")
vtk_module_autoinit(TARGETS test_render MODULES ${VTK_LIBRARIES})
catch_discover_tests(test_render TEST_PREFIX "render: "
  PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:" LABELS render)
