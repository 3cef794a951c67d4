# Benchmarks: built in Release, run by hand (see bench/README.md); never part of ctest.
add_executable(bench_engine engine_bench.cpp)
target_link_libraries(bench_engine PRIVATE shaker_core)
set_target_properties(bench_engine PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(accuracy)
