# libFuzzer harnesses of the input readers (REACHCAST_BUILD_FUZZERS=ON, clang only; see
# scripts/fuzz.sh). The readers are compiled once more with coverage and sanitizer
# instrumentation, apart from the library, so the other targets stay uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "REACHCAST_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "CMAKE_CXX_COMPILER=clang++, e.g. the fuzz preset")
endif()

set(REACHCAST_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -g)
add_library(reachcast_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/src/core/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/src/core/input.cpp
  ${PROJECT_SOURCE_DIR}/src/core/motion.cpp
  ${PROJECT_SOURCE_DIR}/src/core/options.cpp
  ${PROJECT_SOURCE_DIR}/src/core/parallel.cpp
  ${PROJECT_SOURCE_DIR}/src/core/random.cpp
  ${PROJECT_SOURCE_DIR}/src/core/trajectory.cpp
  ${PROJECT_SOURCE_DIR}/src/model/human_model.cpp
  ${PROJECT_SOURCE_DIR}/src/model/kinematics.cpp
  ${PROJECT_SOURCE_DIR}/src/model/joint_limits.cpp
  ${PROJECT_SOURCE_DIR}/src/io/csv.cpp
  ${PROJECT_SOURCE_DIR}/src/io/recording.cpp
  ${PROJECT_SOURCE_DIR}/src/io/joint_centres.cpp
  ${PROJECT_SOURCE_DIR}/src/io/read_recording.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/geometry.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/scene.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/clearance.cpp
  ${PROJECT_SOURCE_DIR}/src/scene/partner.cpp
  ${PROJECT_SOURCE_DIR}/src/features/feature_set.cpp
  ${PROJECT_SOURCE_DIR}/src/features/registry.cpp
  ${PROJECT_SOURCE_DIR}/src/features/term.cpp
  ${PROJECT_SOURCE_DIR}/src/features/smoothness.cpp
  ${PROJECT_SOURCE_DIR}/src/features/distance.cpp
  ${PROJECT_SOURCE_DIR}/src/features/posture.cpp
  ${PROJECT_SOURCE_DIR}/src/features/obstacle.cpp
  ${PROJECT_SOURCE_DIR}/src/features/normalization.cpp
  ${PROJECT_SOURCE_DIR}/src/features/weights.cpp
  ${PROJECT_SOURCE_DIR}/src/prediction/stream_format.cpp)
target_compile_features(reachcast_fuzz_readers PUBLIC cxx_std_20)
target_compile_options(reachcast_fuzz_readers PRIVATE ${REACHCAST_WARNINGS}
                       PUBLIC ${REACHCAST_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_options(reachcast_fuzz_readers PUBLIC -fsanitize=address,undefined)
target_include_directories(reachcast_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(reachcast_fuzz_readers
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
target_compile_definitions(reachcast_fuzz_readers PRIVATE
  REACHCAST_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models"
  REACHCAST_INSTALL_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/reachcast/models"
  REACHCAST_SHARE_FROM_BIN="${REACHCAST_SHARE_FROM_BIN}")

foreach(name recording joint_centres scene weights limits stream)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_compile_options(${name}_fuzzer PRIVATE ${REACHCAST_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzzer PRIVATE reachcast_fuzz_readers)
endforeach()
