cmake_minimum_required(VERSION 3.25)
project(reachcast VERSION 0.1.0 LANGUAGES CXX)

option(REACHCAST_BUILD_TESTS "Build the test suite" ON)
option(REACHCAST_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(REACHCAST_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(REACHCAST_BUILD_VIEWER "Bundle the browser viewer (needs node and viewer/node_modules)" ON)
option(REACHCAST_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, numpy)" ON)
option(REACHCAST_BUILD_FUZZERS "Build the libFuzzer harnesses of the readers (clang)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(REACHCAST_CCACHE ccache)
if(REACHCAST_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${REACHCAST_CCACHE})
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LBFGS REQUIRED IMPORTED_TARGET liblbfgs)

set(REACHCAST_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports -Wrestrict false positives inside std::string concatenation (GCC bug 105329).
  list(APPEND REACHCAST_WARNINGS -Wno-restrict)
  # ... and -Wmaybe-uninitialized ones when a struct holding a std::map is copied at -O3.
  list(APPEND REACHCAST_WARNINGS -Wno-maybe-uninitialized)
endif()
if(REACHCAST_WARNINGS_AS_ERRORS)
  list(APPEND REACHCAST_WARNINGS -Werror)
endif()

add_library(reachcast
  src/pipeline.cpp
  # core
  src/core/parallel.cpp
  src/core/atomic_file.cpp
  src/core/options.cpp
  src/core/input.cpp
  src/core/random.cpp
  src/core/trajectory.cpp
  src/core/motion.cpp
  # model
  src/model/human_model.cpp
  src/model/kinematics.cpp
  # io
  src/io/csv.cpp
  src/io/joint_centres.cpp
  src/io/read_recording.cpp
  src/io/recording.cpp
  src/model/joint_limits.cpp
  # scene
  src/scene/geometry.cpp
  src/scene/scene.cpp
  src/scene/partner.cpp
  src/scene/clearance.cpp
  src/scene/robot_partner.cpp
  # features
  src/features/term.cpp
  src/features/feature_set.cpp
  src/features/registry.cpp
  src/features/smoothness.cpp
  src/features/distance.cpp
  src/features/posture.cpp
  src/features/obstacle.cpp
  src/features/normalization.cpp
  src/features/weights.cpp
  # planning
  src/planning/band_matrix.cpp
  src/planning/cost.cpp
  src/planning/feature_cost.cpp
  src/planning/goal_set_projection.cpp
  src/planning/ik.cpp
  src/planning/joint_limit_projection.cpp
  src/planning/metric.cpp
  src/planning/stomp.cpp
  src/planning/replanner.cpp
  src/planning/predictor.cpp
  src/planning/predictor_registry.cpp
  src/planning/stomp_predictor.cpp
  # evaluation
  src/evaluation/dtw.cpp
  src/evaluation/motion_samples.cpp
  src/evaluation/scores.cpp
  src/evaluation/spectral.cpp
  src/evaluation/statistics.cpp
  # learning
  src/learning/cross_validation.cpp
  src/learning/demonstration.cpp
  src/learning/ioc.cpp
  src/learning/learn.cpp
  src/learning/objective.cpp
  src/learning/sampler.cpp
  # baselines
  src/baselines/min_jerk.cpp
  src/baselines/presets.cpp
  src/baselines/nearest_neighbour.cpp
  # baselines (gmm)
  src/baselines/gmm.cpp
  src/baselines/gmm_gmr.cpp
  # prediction
  src/prediction/registry.cpp
  src/prediction/online.cpp
  src/prediction/stream.cpp
  src/prediction/stream_format.cpp
  # experiments
  src/experiments/experiment.cpp
  src/experiments/runner.cpp
  src/experiments/recovery.cpp
  src/experiments/report.cpp
  src/experiments/selection.cpp
  src/experiments/svg.cpp
  src/experiments/figure.cpp
  src/experiments/viewer_page.cpp
  src/experiments/online_experiment.cpp
  src/experiments/human_robot.cpp
)
add_library(reachcast::reachcast ALIAS reachcast)
target_compile_features(reachcast PUBLIC cxx_std_20)
target_compile_options(reachcast PRIVATE ${REACHCAST_WARNINGS})
# Reproducible arithmetic: no contraction into FMA, so the SIMD clones picked at run time (and
# other architectures) round as baseline x86-64 does; sqrt without errno, so lane loops vectorise.
target_compile_options(reachcast PRIVATE
  "$<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off;-fno-math-errno>")
target_include_directories(reachcast PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann_json is header-only and used by sources only: it stays out of the installed interface.
# urdfdom and liblbfgs are linked by consumers of the static library (reachcastConfig finds them).
target_link_libraries(reachcast
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> PkgConfig::LBFGS)
# Installed files are also looked for beside the running program (<bin>/../share/reachcast), so an
# install moved elsewhere or made with `cmake --install --prefix` finds them.
file(RELATIVE_PATH REACHCAST_SHARE_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_DATADIR}/reachcast)
# Only the two files that look for installed files get the paths, so every other object file is
# the same in any checkout (ccache shares it between worktrees).
set_source_files_properties(src/model/human_model.cpp src/scene/robot_partner.cpp
  PROPERTIES COMPILE_DEFINITIONS
  "REACHCAST_SOURCE_MODEL_DIR=\"${PROJECT_SOURCE_DIR}/models\";REACHCAST_INSTALL_MODEL_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/reachcast/models\";REACHCAST_SHARE_FROM_BIN=\"${REACHCAST_SHARE_FROM_BIN}\"")
find_package(Threads REQUIRED)
target_link_libraries(reachcast PUBLIC Threads::Threads)
if(REACHCAST_BUILD_PYTHON)
  # The Python module links the static library into a shared object. No interposition of the
  # library's own functions is expected, so calls between them stay inlinable.
  set_target_properties(reachcast PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(reachcast PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endif()

# The browser viewer: three.js and viewer/src bundled by esbuild into a generated source, so the
# library carries the page. Without the npm packages the rest builds and `reachcast view` refuses.
find_program(REACHCAST_NODE node)
set(viewer_dir ${PROJECT_SOURCE_DIR}/viewer)
if(REACHCAST_BUILD_VIEWER AND REACHCAST_NODE AND EXISTS ${viewer_dir}/node_modules/three/package.json
   AND EXISTS ${viewer_dir}/node_modules/esbuild/package.json)
  set(viewer_cpp ${PROJECT_BINARY_DIR}/generated/viewer_bundle.cpp)
  add_custom_command(OUTPUT ${viewer_cpp}
    COMMAND ${REACHCAST_NODE} ${viewer_dir}/build.mjs ${viewer_cpp}
    DEPENDS ${viewer_dir}/build.mjs ${viewer_dir}/src/main.js ${viewer_dir}/src/page.html
      ${viewer_dir}/package-lock.json
    COMMENT "Bundling the browser viewer (three.js, esbuild)" VERBATIM)
  target_sources(reachcast PRIVATE ${viewer_cpp})
  set_source_files_properties(${viewer_cpp} PROPERTIES
    INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}/src)
  set_source_files_properties(src/experiments/viewer_page.cpp PROPERTIES
    COMPILE_DEFINITIONS REACHCAST_HAVE_VIEWER INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}/src)
  set(REACHCAST_VIEWER ON)
  message(STATUS "reachcast: browser viewer bundled (three.js from viewer/node_modules)")
else()
  set(REACHCAST_VIEWER OFF)
  message(WARNING "reachcast: building without the browser viewer (node or viewer/node_modules "
    "missing, or REACHCAST_BUILD_VIEWER=OFF); `reachcast view` will refuse. "
    "Run scripts/install-deps.sh and configure again to include it.")
endif()

add_executable(reachcast_cli
  apps/reachcast/main.cpp
  apps/reachcast/cmd_recordings.cpp
  apps/reachcast/cmd_features.cpp
  apps/reachcast/cmd_predict.cpp
  apps/reachcast/cmd_learn.cpp
  apps/reachcast/cmd_recovery.cpp
  apps/reachcast/cmd_experiment.cpp
  apps/reachcast/cmd_options.cpp
  apps/reachcast/cmd_view.cpp
  apps/reachcast/cmd_stream.cpp)
set_target_properties(reachcast_cli PROPERTIES OUTPUT_NAME reachcast)
target_compile_options(reachcast_cli PRIVATE ${REACHCAST_WARNINGS})
target_link_libraries(reachcast_cli PRIVATE reachcast CLI11::CLI11 nlohmann_json::nlohmann_json)
set_source_files_properties(apps/reachcast/cmd_recordings.cpp
  PROPERTIES COMPILE_DEFINITIONS "REACHCAST_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

if(REACHCAST_BUILD_TESTS)
  enable_testing()
endif()
if(REACHCAST_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(REACHCAST_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(REACHCAST_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(REACHCAST_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Install and export: find_package(reachcast) then link reachcast::reachcast.
include(CMakePackageConfigHelpers)
install(TARGETS reachcast EXPORT reachcastTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS reachcast_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/reachcast DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES models/human23.urdf models/tro2016_limits.json models/pr2_like.urdf
              models/pr2_like_map.json models/pr2_like_tro2016_scenario.json
  DESTINATION ${CMAKE_INSTALL_DATADIR}/reachcast/models)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/reachcast/data)
install(EXPORT reachcastTargets NAMESPACE reachcast::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reachcast)
configure_package_config_file(cmake/reachcastConfig.cmake.in
  ${PROJECT_BINARY_DIR}/reachcastConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reachcast)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/reachcastConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/reachcastConfig.cmake
  ${PROJECT_BINARY_DIR}/reachcastConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reachcast)
