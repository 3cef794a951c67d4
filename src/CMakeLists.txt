# The engine and its outputs: everything but the command line, so that tests link it too.
add_library(shaker_core STATIC
  scene/scene.cpp
  scene/closest_name.cpp
  scene/names.cpp
  engine/box_motion.cpp
  engine/event_loop.cpp
  engine/event_loop_checkpoint.cpp
  engine/event_loop_species.cpp
  engine/event_loop_mixture.cpp
  engine/species_tables.cpp
  engine/initial_state.cpp
  engine/packing_lattice.cpp
  engine/packing_random.cpp
  run/run.cpp
  run/cycle_table.cpp
  run/driver.cpp
  run/frame_reporter.cpp
  run/schedule.cpp
  run/steady_state.cpp
  run/velocity_histograms.cpp
  run/density_profiles.cpp
  run/distributions.cpp
  run/run_checkpoint.cpp
  run/statistics.cpp
  run/stored_run.cpp
  run/sweep.cpp
  run/live_keys.cpp
  io/checkpoint.cpp
  io/csv_table.cpp
  io/h5md_layout.cpp
  io/h5md_reader.cpp
  io/h5md_writer.cpp
  io/outputs.cpp
  io/sample_thread.cpp
  io/species_outputs.cpp
  io/theory_inputs.cpp
  pictures/charts.cpp
  pictures/colour_range.cpp
  pictures/render_sinks.cpp
  pictures/picture_thread.cpp
  pictures/run_plot.cpp
  pictures/sweep_plot.cpp
)
# The pair scan computes every candidate's delay and then selects (event_loop.cpp); GCC
# vectorises that only if it may compute a quotient that is then discarded, which
# -fno-trapping-math allows. Nothing enables floating-point traps; values are unchanged.
set_source_files_properties(engine/event_loop.cpp engine/event_loop_mixture.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# include/shaker/ is the contract; src/ holds the internal headers, included by folder
# ("engine/event_loop.hpp"), which the project's own programs, tests and benchmarks also use.
target_include_directories(shaker_core PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
                                              ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shaker_core
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json shaker_theory
  PRIVATE tomlplusplus::tomlplusplus ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(shaker_core PRIVATE ${HDF5_INCLUDE_DIRS})
# Position-independent, so that the Python module (a shared object) can link it too.
set_target_properties(shaker_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET shaker_render_loader)
  target_link_libraries(shaker_core PRIVATE shaker_render_loader)
  target_compile_definitions(shaker_core PRIVATE SHAKER_HAVE_RENDER_LOADER)
endif()

# `shaker fit`: restitution coefficients from measured energies (docs/fit.md).
add_library(shaker_fit STATIC
  fit/measurements.cpp
  fit/fit_problem.cpp
  fit/least_squares.cpp
  fit/balance_fit.cpp
  fit/simulation_fit.cpp
  fit/fit_outputs.cpp
)
target_link_libraries(shaker_fit PUBLIC shaker_core)

add_executable(shaker
  cli/main.cpp
  cli/fit_command.cpp
  cli/report.cpp
  cli/replica_tables.cpp
  cli/render_command.cpp
  cli/figure_command.cpp
  cli/sweep_command.cpp
  cli/sweep_state.cpp
  cli/slurm.cpp
  cli/plot_command.cpp
  figures/figures.cpp
  figures/figure_runs.cpp
  figures/fig_equilibration.cpp
  figures/fig_energy_theory.cpp
  figures/fig_equipartition_ratio.cpp
  figures/fig_velocity_distributions.cpp)
target_link_libraries(shaker PRIVATE shaker_core shaker_fit shaker_theory_cli CLI11::CLI11)
add_subdirectory(shell)  # `shaker shell` and `shaker view`
target_link_libraries(shaker PRIVATE shaker_shell)
target_include_directories(shaker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # figures/ beside cli/
# HDF5 1.10 C++ classes rely on implicit copies that g++ 12 flags.
set_source_files_properties(io/h5md_writer.cpp io/h5md_reader.cpp io/h5md_layout.cpp PROPERTIES COMPILE_OPTIONS -Wno-deprecated-copy)
set_target_properties(shaker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(TARGET shaker_render)
  add_dependencies(shaker shaker_render)  # the plugin sits beside the binary, built with it
endif()
