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
reachcast_test(model/kinematics_test)
