# Benchmarks: built in Release, run by hand (see bench/README.md); never part of ctest.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
