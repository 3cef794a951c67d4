find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Engine, scenes, statistics and runs. Physics tests with longer runs carry the tag [physics].
add_executable(test_shaker
  main.cpp
  test_box_motion.cpp
  test_collisions.cpp
  test_engine.cpp
  test_scene.cpp
  test_statistics.cpp
  test_equilibrium.cpp
  test_run.cpp
)
target_compile_definitions(test_shaker PRIVATE SHAKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_shaker PRIVATE shaker_core Catch2::Catch2 ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(test_shaker PRIVATE ${HDF5_INCLUDE_DIRS})
set_source_files_properties(test_run.cpp PROPERTIES COMPILE_OPTIONS -Wno-deprecated-copy)
catch_discover_tests(test_shaker TEST_PREFIX "shaker: ")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/theory/CMakeLists.txt)
  add_subdirectory(theory)
endif()
