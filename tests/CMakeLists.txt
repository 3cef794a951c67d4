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
  test_rough.cpp
  test_pictures.cpp
  test_picture_thread.cpp
  test_sample_thread.cpp
  test_shell.cpp
  test_checkpoint.cpp
  test_exact_averages.cpp
  test_placement.cpp
  test_model_doc.cpp
  test_band_rule.cpp
  test_paper_table.cpp
  test_schedule.cpp
  test_mixtures.cpp
  test_rough_edges.cpp
  test_sweep_plot.cpp
  test_fit.cpp
  test_mixture_run.cpp
)
target_compile_definitions(test_shaker PRIVATE SHAKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_shaker PRIVATE shaker_core shaker_fit Catch2::Catch2 ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_include_directories(test_shaker PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(test_shaker PRIVATE shaker_shell)  # test_shell.cpp
set_source_files_properties(test_run.cpp test_rough.cpp test_checkpoint.cpp PROPERTIES COMPILE_OPTIONS -Wno-deprecated-copy)
if(TARGET shaker_render)
  # The test binary is not beside the plugin; the picture tests point the loader at it.
  target_compile_definitions(test_shaker PRIVATE SHAKER_RENDER_MODULE_PATH="$<TARGET_FILE:shaker_render>")
endif()
catch_discover_tests(test_shaker TEST_PREFIX "shaker: ")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/theory/CMakeLists.txt)
  add_subdirectory(theory)
endif()
add_subdirectory(stress)

# The command line end to end: exit codes and messages, never a crash.
function(expect_shaker name code stdout_regex stderr_regex)
  list(JOIN ARGN "|" arguments)
  add_test(NAME "cli: ${name}"
           COMMAND ${CMAKE_COMMAND} "-DARGS=$<TARGET_FILE:shaker>|${arguments}"
                   -DEXPECT_CODE=${code} "-DEXPECT_STDOUT=${stdout_regex}" "-DEXPECT_STDERR=${stderr_regex}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/theory/expect_exit.cmake
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
expect_shaker(version 0 "^shaker [0-9]+\\.[0-9]+\\.[0-9]+" "" --version)
expect_shaker(run_help 0 "--set.*--out.*--seed.*docs/model\\.md" "" run --help)
expect_shaker(help_names_model 0 "docs/model\\.md" "" --help)
expect_shaker(sweep_help_names_model 0 "docs/model\\.md" "" sweep --help)
expect_shaker(theory_help_names_model 0 "docs/model\\.md" "" theory --help)
expect_shaker(keys 0 "system\\.rho" "" keys)
expect_shaker(missing_scene 1 "" "nowhere\\.toml: cannot be opened" run nowhere.toml)
expect_shaker(bad_value 1 "" "bad_eps\\.toml: system\\.eps: 1\\.5 is outside \\[0, 1\\]" run ${data}/bad_eps.toml)
expect_shaker(unknown_table 1 "" "typo_table\\.toml: shakr\\.lambda: unknown key \\(did you mean shaker\\.lambda\\?\\)" run ${data}/typo_table.toml)
expect_shaker(bad_set 1 "" "shaker: error: --set: system\\.N: 0 is outside" run ${data}/tiny_sweep.toml --set system.N=0)
expect_shaker(bad_set_not_the_file 1 "" "shaker: error: --set: system\\.eps: 2 is outside \\[0, 1\\]"
              run ${PROJECT_SOURCE_DIR}/scenes/demo.toml --set system.eps=2)
expect_shaker(one_cycle_says_why_no_mean 0 "status: ok — no steady-state means: 1 averaged cycle, and a mean with an error needs at least 2" ""
              run ${data}/tiny_trajectory.toml --set schedule.averaging_cycles=1 --set output.trajectory_every=0 --out one-cycle-test)
expect_shaker(sweep_needs_sweep_command 1 "" "is a sweep of 2 points: use `shaker sweep`" run ${data}/tiny_sweep.toml)
expect_shaker(unwritable_out 1 "" "output\\.dir: cannot write to '/proc/shaker'" run ${data}/tiny_sweep.toml --set system.rho=0.2 --out /proc/shaker)
expect_shaker(no_subcommand 106 "" "" )
expect_shaker(sweep_two_points 0 "\\| rho=0\\.2 \\|.*\\| rho=0\\.4 \\|" "\\[2/2\\]" sweep ${data}/tiny_sweep.toml -j 2 --out sweep-test)
expect_shaker(fit_malformed_csv 1 "" "fit_malformed\\.csv: line 3, column 2 \\(E\\): 'abc' is not a number"
              fit ${data}/fit_malformed.csv --model balance --out fit-test)
expect_shaker(fit_out_of_range 1 "" "fit_out_of_range\\.csv: line 2: measured E = 0\\.01 is below the smallest value .* the lower bound is E = 10\\.4456 at eps = 0"
              fit ${data}/fit_out_of_range.csv --model balance --out fit-test)
expect_shaker(fit_unreachable_state 1 "" "fit_unreachable\\.csv: line 4: a state the base scene .* cannot reach: system\\.rho: rho = 1\\.35 .* out of reach"
              fit ${data}/fit_unreachable.csv --model balance --out fit-test)
expect_shaker(fit_balance_recovers_its_own_eps 0 "\\| balance \\| 0\\.8300 ± 0\\.0021" ""
              fit ${data}/fit_balance.csv --model balance --out fit-test)
add_test(NAME "cli: sweep_table_keeps_what_follows_its_marker"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-sweep-table.sh $<TARGET_FILE:shaker> ${data})
add_test(NAME "cli: sweep_csv_quotes_labels_that_hold_commas"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-sweep-csv.sh $<TARGET_FILE:shaker> ${data})
add_test(NAME "cli: sweep_over_seeds_pools_each_state's_replicas"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-sweep-replicas.sh $<TARGET_FILE:shaker> ${data})
add_test(NAME "cli: sweep_resume_keeps_finished_points_and_continues_interrupted_ones"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-sweep-resume.sh $<TARGET_FILE:shaker> ${data})
# --slurm without a cluster: --dry-run's script, --point by hand, --status, --collect, bad input.
add_test(NAME "cli: sweep_slurm_dry_run_point_status_and_collect_without_a_cluster"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/check-sweep-offline.sh $<TARGET_FILE:shaker> ${data})
expect_shaker(sweep_slurm_option_needs_slurm 107 "" "--partition requires --slurm" sweep ${data}/tiny_sweep.toml --partition main)
expect_shaker(sweep_slurm_excludes_jobs 108 "" "--jobs excludes --slurm" sweep ${data}/tiny_sweep.toml --slurm -j 2)

# Pictures from the command line (DISPLAY unset): `shaker render` on a stored run, `shaker
# figure`, and bad input to both giving a message and a non-zero exit.
if(TARGET shaker_render)
  add_test(NAME "cli: render_stored_run"
           COMMAND ${CMAKE_COMMAND} -DSHAKER=$<TARGET_FILE:shaker> -DSCENE=${data}/tiny_trajectory.toml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/render-test -P ${CMAKE_CURRENT_SOURCE_DIR}/pictures/render_stored_run.cmake)
  add_test(NAME "cli: figure_6_png"
           COMMAND ${CMAKE_COMMAND} -DSHAKER=$<TARGET_FILE:shaker> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/figure-test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/pictures/figure_png.cmake)
  add_test(NAME "cli: render_draws_a_state_saved_by_the_shell"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-render-saved-state.sh $<TARGET_FILE:shaker> ${data}/tiny_trajectory.toml)
  add_test(NAME "cli: figure_reuses_runs_of_the_same_settings_and_draws_the_same_png"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-figure-reuse.sh $<TARGET_FILE:shaker> ${PROJECT_SOURCE_DIR}/scenes)
  add_test(NAME "cli: render_of_a_damaged_run_leaves_no_partial_frames"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pictures/check-render-damaged.sh $<TARGET_FILE:shaker> ${data}/tiny_trajectory.toml)
  add_test(NAME "cli: plot_draws_a_sweeps_mean_against_a_swept_key"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pictures/check-sweep-plot.sh $<TARGET_FILE:shaker> ${data})
  set_tests_properties("cli: plot_draws_a_sweeps_mean_against_a_swept_key" PROPERTIES ENVIRONMENT "DISPLAY=")
  set_tests_properties("cli: render_stored_run" "cli: figure_6_png" PROPERTIES ENVIRONMENT "DISPLAY=")
endif()
# The readers of a run's files (tests/python: h5py, MDAnalysis, VTK's XML readers), by pytest
# under Debian's /usr/bin/python3, not another python on PATH: a missing reader module skips its
# tests with a message.
if(TARGET shaker_render)
  add_test(NAME "python: readers of run.h5, .vtp and .pvd"
           COMMAND /usr/bin/python3 -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_module_sweep_set_render.py)
  set_tests_properties("python: readers of run.h5, .vtp and .pvd" PROPERTIES
    ENVIRONMENT "SHAKER=$<TARGET_FILE:shaker>;SHAKER_WORK=${CMAKE_CURRENT_BINARY_DIR}/python-test;DISPLAY="
    TIMEOUT 300)
endif()
# `import shaker` (python/), from the build tree, against the command line and the engine.
if(TARGET shaker_python)
  add_test(NAME "python: import shaker"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module_sweep_set_render.py)
  set_tests_properties("python: import shaker" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SHAKER_BUILD=${CMAKE_BINARY_DIR};SHAKER=$<TARGET_FILE:shaker>;SHAKER_WORK=${CMAKE_CURRENT_BINARY_DIR}/python-module-test;DISPLAY="
    TIMEOUT 300)
endif()
expect_shaker(render_missing_folder 1 "" "render: '/nonexistent/run' is neither a run's folder nor an H5MD file" render /nonexistent/run)
expect_shaker(render_no_run_h5 1 "" "holds no run\\.h5" render ${data})
expect_shaker(render_bad_every 105 "" "--every" render ${data} --every 0)
expect_shaker(plot_missing_folder 1 "" "plot: '/nonexistent/sweep' is not a folder" plot /nonexistent/sweep --y E)
expect_shaker(plot_needs_y 106 "" "--y is required" plot ${data})
expect_shaker(plot_folder_without_runs 1 "" "holds no summary.json, nor does any folder in it" plot ${data} --y E)
expect_shaker(figure_unknown_number 1 "" "'4' is not a figure this program draws \\(choose 2, 3, 5, 6, 7, 8, 9, 10, 11, 12 or all\\)" figure 4)
expect_shaker(figure_not_a_number 1 "" "'eleven' is not a figure" figure eleven)
expect_shaker(figure_missing_scenes 1 "" "fig8\\.toml: cannot be opened" figure 8 --scenes /nonexistent/scenes --out figure-test)

# The shell and the live view: sessions from -c and from a pipe with checked output,
# errors that do not end them, a prompt under tmux, and `shaker view` under Xvfb (those two are
# skipped, with a message, where tmux or xvfb-run and xdotool are missing; setup.sh installs them).
expect_shaker(shell_commands 0 "> run 2 cycles\nt = 2 \\(cycle 2\\).*running means over 2 whole cycles since t = 0.*E\\* +[0-9.]+ \\+- [0-9.]+" ""
              shell --set system.N=100 -c "run 2 cycles" -c "status")
expect_shaker(shell_error_goes_on 1 "t = 1 \\(cycle 1\\)" "unknown command 'rn': did you mean run\\?.*set system\\.rho: 2 is outside"
              shell --set system.N=100 -c "rn 2 cycles" -c "set system.rho 2" -c "run 1 cycles")
expect_shaker(shell_live_lambda 0 "> set lambda 0\nshaker\\.lambda = 0 from t = 1 on.*> theory\n.*theory: not applicable \\(the box is not shaken" ""
              shell --set system.N=100 -c "run 1 cycles" -c "set lambda 0" -c "theory")
expect_shaker(shell_bad_scene 1 "" "nowhere\\.toml: cannot be opened" shell nowhere.toml)
expect_shaker(view_without_display 1 "" "view needs a display, and DISPLAY is not set" view)
set_tests_properties("cli: view_without_display" PROPERTIES ENVIRONMENT "DISPLAY=")
add_test(NAME "cli: shell_replays_a_piped_session"
         COMMAND ${CMAKE_COMMAND} -DSHAKER=$<TARGET_FILE:shaker> -DSESSION=${CMAKE_CURRENT_SOURCE_DIR}/shell/session.txt
                 -DSCENE=${PROJECT_SOURCE_DIR}/scenes/demo.toml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/shell-test -P ${CMAKE_CURRENT_SOURCE_DIR}/shell/replay_session.cmake)
set_tests_properties("cli: shell_replays_a_piped_session" PROPERTIES ENVIRONMENT "DISPLAY=")
add_test(NAME "cli: shell_under_tmux" COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-shell-tmux.sh $<TARGET_FILE:shaker>)
add_test(NAME "cli: view_under_xvfb" COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-view-xvfb.sh $<TARGET_FILE:shaker>
                                             ${CMAKE_CURRENT_BINARY_DIR}/view-test)
set_tests_properties("cli: shell_under_tmux" "cli: view_under_xvfb" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)

# Inputs the scene fuzzer found (scripts/sanitize-and-fuzz.sh): a clean error, never a crash.
expect_shaker(fuzz_bad_table_key 1 "" "bad_table_key\\.toml: line 24: .*parsing key" run ${data}/fuzz/bad_table_key.toml)
expect_shaker(fuzz_bad_unicode_value 1 "" "bad_unicode_value\\.toml: line 6: .*parsing value" run ${data}/fuzz/bad_unicode_value.toml)
expect_shaker(fuzz_huge_whole_float 1 "" "huge_whole_float\\.toml: system\\.N: .* is outside \\[1, " run ${data}/fuzz/huge_whole_float.toml)
# Four of Table 1's 27-value lists without sweep.zip: 531441 points, 10 s to build, refused at once.
expect_shaker(fuzz_huge_sweep 1 "" "huge_sweep\\.toml: schedule\\.collisions_per_sphere: the sweep would have 531441 points \\(27 x 27 x 27 x 27\\)" sweep ${data}/fuzz/huge_sweep.toml --collect)

# Checkpoints from the command line: SIGINT and SIGTERM mid-run, then --resume, bit for bit.
add_test(NAME "cli: signal_then_resume"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint/signal_resume.sh $<TARGET_FILE:shaker>
                 ${PROJECT_SOURCE_DIR}/scenes/demo.toml ${CMAKE_CURRENT_BINARY_DIR}/signal-test)
expect_shaker(resume_missing 1 "" "/nonexistent/run/checkpoint\\.h5: no checkpoint there" run --resume /nonexistent/run)
expect_shaker(resume_with_scene 108 "" "scene excludes --resume" run ${data}/tiny_sweep.toml --resume /tmp)
expect_shaker(run_needs_scene 106 "" "a scene file or --resume RUN_DIR" run)
# A full disk (a small tmpfs; skipped where mounting is not allowed): a clear error, nothing half-written.
add_test(NAME "cli: disk_full"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint/disk_full.sh $<TARGET_FILE:shaker>
                 ${PROJECT_SOURCE_DIR}/scenes/demo.toml ${CMAKE_CURRENT_BINARY_DIR}/disk-full-test)
set_tests_properties("cli: disk_full" PROPERTIES SKIP_RETURN_CODE 77)

# A Slurm cluster of this machine alone (scripts/slurm-cluster.sh) does what `shaker sweep --slurm`
# relies on (docs/slurm-local.md); skipped, with a message, where slurm-wlm or munge is missing.
set(slurm_test "slurm: local cluster runs an array, signals before the time limit and requeues")
add_test(NAME "${slurm_test}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/check-cluster.sh)
set_tests_properties("${slurm_test}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# `shaker sweep --slurm` on such a cluster: a sweep collected as a local one, a point requeued
# across its time limit bit for bit, a failing point, --dry-run (tests/slurm/check-sweep.sh).
set(slurm_sweep_test "slurm: sweep as a job array collects, requeues bit for bit, reports failures")
add_test(NAME "${slurm_sweep_test}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/check-sweep.sh $<TARGET_FILE:shaker> ${data})
set_tests_properties("${slurm_sweep_test}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
