# Run time against error: the standard error of E* and Gamma against wall and CPU time
# for a scene's sweep point, and the report (table + chart) drawn from it. Run by hand or by
# scripts/error-vs-time.sh; never part of ctest.
add_executable(error_vs_time error_vs_time.cpp)
target_link_libraries(error_vs_time PRIVATE shaker_core)
set_target_properties(error_vs_time PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# The chart is drawn by the render module, which the loader looks for beside the executable:
# point it at the module of this build tree instead (SHAKER_RENDER_MODULE, unless already set).
if(TARGET shaker_render)
  add_dependencies(error_vs_time shaker_render)
  target_compile_definitions(error_vs_time PRIVATE SHAKER_RENDER_MODULE_PATH="$<TARGET_FILE:shaker_render>")
endif()
# A long run's stretches: do the errors an n-cycle run quotes match the scatter of n-cycle means?
add_executable(stretch_errors stretch_errors.cpp)
target_link_libraries(stretch_errors PRIVATE shaker_core)
set_target_properties(stretch_errors PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
