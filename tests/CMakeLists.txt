find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file: reachcast_test(model/kinematics_test) builds tests/model/kinematics_test.cpp.
function(reachcast_test path)
  string(REPLACE "/" "_" name ${path})
  add_executable(${name} ${path}.cpp)
  target_link_libraries(${name} PRIVATE reachcast GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${REACHCAST_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    REACHCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    REACHCAST_CLI="$<TARGET_FILE:reachcast_cli>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
    "REACHCAST_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
endfunction()

reachcast_test(core/random_test)
reachcast_test(core/fast_exp_test)
target_include_directories(core_fast_exp_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
reachcast_test(core/options_test)
reachcast_test(core/input_test)
reachcast_test(core/atomic_file_test)
reachcast_test(core/assert_test)
reachcast_test(model/kinematics_test)
target_include_directories(model_kinematics_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
reachcast_test(model/fast_sincos_test)
target_include_directories(model_fast_sincos_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
# scene
reachcast_test(scene/geometry_test)
reachcast_test(scene/scene_test)
reachcast_test(scene/scene_data_test)
reachcast_test(scene/partner_test)
reachcast_test(scene/clearance_test)
target_include_directories(scene_clearance_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
reachcast_test(scene/robot_partner_test)
# io
reachcast_test(io/recording_test)
reachcast_test(io/joint_limits_test)
reachcast_test(io/joint_centres_test)
reachcast_test(io/read_recording_test)
# features
reachcast_test(features/feature_set_test)
reachcast_test(features/term_contract_test)
reachcast_test(features/smoothness_test)
reachcast_test(features/distance_test)
reachcast_test(features/posture_test)
reachcast_test(features/obstacle_test)
reachcast_test(features/feature_data_test)
reachcast_test(features/weights_test)
# evaluation
reachcast_test(evaluation/dtw_test)
reachcast_test(evaluation/spectral_test)
reachcast_test(evaluation/scores_test)
add_test(NAME IndependentDtw.ScoresCsvAgreesWithPythonImplementation
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evaluation/independent_dtw_test.sh
    $<TARGET_FILE:reachcast_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(IndependentDtw.ScoresCsvAgreesWithPythonImplementation
  PROPERTIES SKIP_RETURN_CODE 77)

reachcast_test(planning/metric_test)
reachcast_test(planning/joint_limit_projection_test)
reachcast_test(planning/goal_set_projection_test)
reachcast_test(planning/ik_test)
reachcast_test(planning/stomp_test)
reachcast_test(planning/replanner_test)
reachcast_test(planning/feature_cost_test)
# learning
reachcast_test(learning/demonstration_test)
reachcast_test(learning/objective_test)
reachcast_test(learning/ioc_test)
reachcast_test(learning/cross_validation_test)
reachcast_test(learning/sampler_test)
reachcast_test(learning/learn_test)
# apps
reachcast_test(apps/cli_test)
reachcast_test(apps/stream_test)
# The bad-input table: one test per kind, through the real binary.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_inputs.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_inputs.txt bad_input_rows REGEX "^[a-z]")
foreach(row IN LISTS bad_input_rows)
  string(REGEX MATCH "^[a-z0-9-]+" kind "${row}")
  add_test(NAME BadInput.${kind}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_input_test.py
      $<TARGET_FILE:reachcast_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared/data ${kind})
  set_tests_properties(BadInput.${kind} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
# Missing shared data: skipped with a message, a failure under CI=true (tests/support/data.hpp).
add_test(NAME SharedData.MissingSkipsOrFailsUnderCi
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/missing_data_test.sh
    $<TARGET_FILE:io_read_recording_test> ${PROJECT_SOURCE_DIR} $<TARGET_FILE:reachcast_cli>
    ${Python3_EXECUTABLE})
# The README documents every exit code the CLI uses (a case exiting 3 is in apps/cli_test).
add_test(NAME Readme.DocumentsEveryExitCode
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/apps/exit_codes_test.py
    ${PROJECT_SOURCE_DIR})
# scripts/install-deps.sh installs only packages docs/testing.md says are used, where they are.
add_test(NAME Deps.EveryPackageIsUsed
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/apps/dependencies_test.py
    ${PROJECT_SOURCE_DIR})
# baselines
reachcast_test(baselines/min_jerk_test)
reachcast_test(baselines/nearest_neighbour_test)
# baselines (gmm)
reachcast_test(baselines/gmm_test)
reachcast_test(baselines/gmm_gmr_test)
# prediction
reachcast_test(prediction/predictor_contract_test)
reachcast_test(prediction/online_test)
reachcast_test(prediction/stream_format_test)
# experiments
reachcast_test(experiments/selection_test)
reachcast_test(experiments/experiment_test)
reachcast_test(experiments/report_test)
reachcast_test(experiments/recovery_test)
reachcast_test(experiments/online_experiment_test)
reachcast_test(experiments/human_robot_test)
add_test(NAME Experiment.ShardedRunMergesToTheUnshardedRows
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiments/shard_test.sh
    $<TARGET_FILE:reachcast_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(Experiment.ShardedRunMergesToTheUnshardedRows PROPERTIES SKIP_RETURN_CODE 77)
reachcast_test(experiments/viewer_page_test)
# The report's redraw script on the figure CSVs of a small experiment; skipped (77) without
# matplotlib outside CI.
# The script needs matplotlib, which the tests' interpreter may lack when no Python module is built.
include(${PROJECT_SOURCE_DIR}/cmake/python_with.cmake)
reachcast_python_with(matplotlib plot_python)
if(NOT plot_python)
  set(plot_python ${Python3_EXECUTABLE})
endif()
add_test(NAME Report.RedrawScriptDrawsEveryFigure
  COMMAND ${plot_python} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/redraw_test.py
    $<TARGET_FILE:reachcast_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(Report.RedrawScriptDrawsEveryFigure PROPERTIES SKIP_RETURN_CODE 77
  TIMEOUT 300)
# scripts/person-splits.py on the T-RO training pairs: folds that keep people apart.
add_test(NAME Splits.PersonFoldsKeepTestPeopleOutOfTraining
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/person_splits_test.py
    ${PROJECT_SOURCE_DIR})
set_tests_properties(Splits.PersonFoldsKeepTestPeopleOutOfTraining PROPERTIES SKIP_RETURN_CODE 77
  ENVIRONMENT "REACHCAST_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
# scripts/compare-methods.py: paired differences and bootstrap intervals on synthetic scores.
add_test(NAME Splits.ComparisonPairsMotionsAndBootstraps
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/experiments/compare_methods_test.py
    ${PROJECT_SOURCE_DIR})
# The viewer page in headless Chromium; skipped (77) without node, playwright-core or chromium.
add_test(NAME Viewer.BrowserPage
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.sh $<TARGET_FILE:reachcast_cli>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/viewer-screenshot.png)
set_tests_properties(Viewer.BrowserPage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# An install into a temporary prefix used as a user would: a find_package(reachcast) consumer, the
# installed CLI with its data, the installed Python module.
if(REACHCAST_PYTHON_MODULE)
  set(packaging_python ${Python3_EXECUTABLE} ${REACHCAST_PYTHON_INSTALL_DIR})
endif()
add_test(NAME Packaging.InstalledPrefix
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/packaging_test.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER} ${packaging_python})
# The consumer is compiled with the build's flags (the sanitizer stage's library needs them).
set_tests_properties(Packaging.InstalledPrefix PROPERTIES TIMEOUT 300
  ENVIRONMENT "REACHCAST_CONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}")
