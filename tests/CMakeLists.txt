# GoogleTest suites, one per source file (engine/foo.cpp <-> tests/engine_foo_test.cpp);
# CLI suites run the built `beams` through tests/cli_runner.h (workbench/cli_common.h is also
# tested in the test process, so beams_cli_tests links the CLI library).
include(GoogleTest)

add_subdirectory(fuzz)

# the onboard library (engine/onboard/), one suite per source file. The header check is
# compiled with nothing but engine/onboard/ and Eigen on its include path (as a robot's
# own build would see the installed headers), so a header that reached for the scene, JSON
# or the simulator would not compile.
add_library(beams_onboard_headers_check OBJECT onboard_headers_test.cpp)
target_include_directories(beams_onboard_headers_check PRIVATE ${PROJECT_SOURCE_DIR}/engine/onboard)
target_link_libraries(beams_onboard_headers_check PRIVATE Eigen3::Eigen GTest::gtest beams_warnings)
add_executable(beams_onboard_tests
  onboard_calibration_test.cpp
  onboard_capture_test.cpp
  onboard_code_test.cpp
  onboard_decoder_test.cpp
  onboard_ekf_test.cpp
  onboard_geometry_test.cpp
  onboard_least_squares_test.cpp
  onboard_total_test.cpp
  onboard_units_test.cpp
  $<TARGET_OBJECTS:beams_onboard_headers_check>
)
target_compile_definitions(beams_onboard_tests PRIVATE BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(beams_onboard_tests PRIVATE beams::onboard GTest::gtest_main beams_warnings)
gtest_discover_tests(beams_onboard_tests DISCOVERY_TIMEOUT 60)

# the repository's own rules (docs/design.md "Layout"): includes point one way, no cycle,
# nothing points outside the tree.
add_executable(beams_repository_tests repository_test.cpp)
target_compile_definitions(beams_repository_tests PRIVATE BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(beams_repository_tests PRIVATE GTest::gtest_main beams_warnings)
gtest_discover_tests(beams_repository_tests DISCOVERY_TIMEOUT 60)

add_executable(beams_engine_tests
  engine_calibrate_test.cpp
  engine_code_design_test.cpp
  engine_enum_names_test.cpp
  engine_grid_test.cpp
  engine_json_reader_test.cpp
  engine_number_format_test.cpp
  engine_odometry_test.cpp
  engine_onboard_defs_test.cpp
  engine_optics_test.cpp
  engine_placement_test.cpp
  engine_pose_test.cpp
  engine_precision_map_test.cpp
  engine_rng_test.cpp
  engine_scene_check_test.cpp
  engine_scene_test.cpp
  engine_simulate_test.cpp
  engine_statistics_test.cpp
  engine_study_test.cpp
  engine_sweep_test.cpp
  engine_thread_pool_test.cpp
  engine_track_test.cpp
  engine_trajectory_test.cpp
)
target_compile_definitions(beams_engine_tests PRIVATE BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(beams_engine_tests PRIVATE beams::engine GTest::gtest_main beams_warnings)
gtest_discover_tests(beams_engine_tests DISCOVERY_TIMEOUT 60)

add_executable(beams_cli_tests
  workbench_calibrate_cli_test.cpp
  workbench_cli_common_test.cpp
  workbench_cli_contract_test.cpp
  workbench_cli_test.cpp
  workbench_determinism_test.cpp
  workbench_drawing_loader_test.cpp
  workbench_exit_codes_test.cpp
  workbench_interrupt_test.cpp
  workbench_positioning_cli_test.cpp
  workbench_progress_test.cpp
  workbench_scene_check_cli_test.cpp
  workbench_study_cli_test.cpp
  workbench_track_cli_test.cpp
)
target_compile_definitions(beams_cli_tests PRIVATE BEAMS_EXE="$<TARGET_FILE:beams>" BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEAMS_BINARY_DIR="${PROJECT_BINARY_DIR}" BEAMS_CMAKE="${CMAKE_COMMAND}" BEAMS_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}")
target_include_directories(beams_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(beams_cli_tests PRIVATE beams::cli GTest::gtest_main nlohmann_json::nlohmann_json beams_warnings)
add_dependencies(beams_cli_tests beams)
gtest_discover_tests(beams_cli_tests DISCOVERY_TIMEOUT 60)

# rendering suites (off-screen OSMesa); DISPLAY is unset for every one of them.
add_executable(beams_render_tests
  workbench_render_chart_test.cpp
  workbench_render_cli_test.cpp
  workbench_render_colour_map_test.cpp
  workbench_render_compare_test.cpp
  workbench_render_draw_test.cpp
  workbench_render_image_test.cpp
  workbench_render_layers_test.cpp
  workbench_render_scene_frame_test.cpp
  workbench_render_scene_render_test.cpp
  workbench_render_snapshot_test.cpp
  workbench_render_snapshots_test.cpp
  workbench_snapshot_suite_cli_test.cpp
)
target_compile_definitions(beams_render_tests PRIVATE BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEAMS_BINARY_DIR="${PROJECT_BINARY_DIR}" BEAMS_EXE="$<TARGET_FILE:beams>")
target_link_libraries(beams_render_tests PRIVATE beams::scene GTest::gtest_main beams_warnings)
add_dependencies(beams_render_tests beams)
gtest_discover_tests(beams_render_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:")

# `beams tune` (docs/workbench.md): the script reader, the interaction model, the saved
# file, headless replays of the built `beams`, and watch mode; DISPLAY is unset.
add_executable(beams_tune_tests
  workbench_tune_analysis_test.cpp
  workbench_tune_headless_test.cpp
  workbench_tune_scene_patch_test.cpp
  workbench_tune_script_test.cpp
  workbench_tune_session_test.cpp
  workbench_tune_state_test.cpp
  workbench_watch_test.cpp
)
target_compile_definitions(beams_tune_tests PRIVATE BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BEAMS_EXE="$<TARGET_FILE:beams>")
target_link_libraries(beams_tune_tests PRIVATE beams::tune GTest::gtest_main nlohmann_json::nlohmann_json beams_warnings)
add_dependencies(beams_tune_tests beams)
gtest_discover_tests(beams_tune_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:")

# the end-to-end test in a real window: it starts its own Xvfb (label xvfb).
find_package(X11 REQUIRED)
add_executable(beams_tune_xvfb_tests workbench_tune_sdl_window_test.cpp)
target_compile_definitions(beams_tune_xvfb_tests PRIVATE BEAMS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BEAMS_EXE="$<TARGET_FILE:beams>")
target_link_libraries(beams_tune_xvfb_tests PRIVATE beams::scene X11::X11 GTest::gtest_main nlohmann_json::nlohmann_json beams_warnings)
add_dependencies(beams_tune_xvfb_tests beams)
# one at a time: each picks the first free display number, which two at once would share.
gtest_discover_tests(beams_tune_xvfb_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS xvfb TIMEOUT 180 RESOURCE_LOCK xvfb)

# the installed package: examples/onboard built against it, the installed CLI and module.
add_test(NAME install.OnboardExampleAndCli
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.OnboardExampleAndCli PROPERTIES TIMEOUT 300
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:;BEAMS_DRAWING_MODULE=unset:")
