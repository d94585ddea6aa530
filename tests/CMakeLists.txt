# One GoogleTest binary per module, mirroring the tree; each links the libraries (never sources).
find_package(GTest REQUIRED)
include(GoogleTest)

function(basso_test_binary name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BASSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             BASSO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  basso_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

find_package(nlohmann_json 3 REQUIRED)
# The server and e2e tests open the daemon's SQLite file themselves (a state a crash leaves;
# PRAGMA integrity_check after each kill).
find_package(SQLite3 REQUIRED)
basso_test_binary(basso_base_tests base basso_base)
basso_test_binary(basso_core_tests core basso_core nlohmann_json::nlohmann_json)
# CGAL as the oracle of basso's curvatures and creases (core/mesh_features_cgal_test.cpp, the only
# CGAL file of the tests; header-only, GMP/MPFR for CGAL's number types).
target_link_libraries(basso_core_tests PRIVATE ${BASSO_MPFR} ${BASSO_GMP})
basso_test_binary(basso_cam_tests cam basso_cam nlohmann_json::nlohmann_json)
# pass_check_test.cpp tests a private header of the raster passes (cam/src/strategy).
target_include_directories(basso_cam_tests PRIVATE ${PROJECT_SOURCE_DIR}/cam/src)
basso_test_binary(basso_protocol_tests protocol basso_protocol basso_sim basso_cam)
basso_test_binary(basso_pipeline_tests pipeline basso_pipeline)
basso_test_binary(basso_server_tests server basso_server basso_cli nlohmann_json::nlohmann_json
                  SQLite::SQLite3)
# The server tests also unit-test private parts (the Api without a socket: server/src/http_api.h).
target_include_directories(basso_server_tests PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
basso_test_binary(basso_cli_tests cli basso_cli basso_sim nlohmann_json::nlohmann_json)
# The driver test drives a private part of the CLI (cli/src/stream_driver.h).
target_include_directories(basso_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/cli/src)
basso_test_binary(basso_e2e_tests e2e basso_server basso_cli nlohmann_json::nlohmann_json
                  SQLite::SQLite3)

# Fuzz harnesses (tests/fuzz): the corpus replay runs in ctest; basso_fuzz runs one target longer.
add_library(basso_fuzz_targets STATIC fuzz/fuzz_targets.cpp)
target_link_libraries(basso_fuzz_targets PUBLIC basso_server nlohmann_json::nlohmann_json)
target_include_directories(basso_fuzz_targets PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_compile_definitions(basso_fuzz_targets PRIVATE BASSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
basso_warnings(basso_fuzz_targets)
add_executable(basso_fuzz_tests fuzz/fuzz_replay_test.cpp)
target_link_libraries(basso_fuzz_tests PRIVATE basso_fuzz_targets GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_definitions(basso_fuzz_tests PRIVATE BASSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
basso_warnings(basso_fuzz_tests)
gtest_discover_tests(basso_fuzz_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_executable(basso_fuzz fuzz/fuzz_driver.cpp)
target_link_libraries(basso_fuzz PRIVATE basso_fuzz_targets)
target_compile_definitions(basso_fuzz PRIVATE BASSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
basso_warnings(basso_fuzz)
# The coverage-guided build (BASSO_FUZZ, clang): one libFuzzer executable per target, fuzz_<target>,
# over the same harnesses; `basso_fuzzers` builds them all (scripts/build.sh fuzz). Not in ctest.
# The target names are read from the table of targets() in fuzz_targets.cpp.
if(BASSO_FUZZ)
  file(STRINGS fuzz/fuzz_targets.cpp fuzz_table REGEX "^ +{\"[a-z_]+\", [a-z_]+},$")
  list(TRANSFORM fuzz_table REPLACE "^ +{\"([a-z_]+)\".*" "\\1" OUTPUT_VARIABLE fuzz_names)
  if(NOT fuzz_names)
    message(FATAL_ERROR "BASSO_FUZZ: no targets found in tests/fuzz/fuzz_targets.cpp")
  endif()
  add_custom_target(basso_fuzzers)
  foreach(target IN LISTS fuzz_names)
    add_executable(fuzz_${target} fuzz/fuzz_libfuzzer.cpp)
    target_link_libraries(fuzz_${target} PRIVATE basso_fuzz_targets)
    target_compile_definitions(fuzz_${target} PRIVATE BASSO_FUZZ_TARGET="${target}")
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    basso_warnings(fuzz_${target})
    add_dependencies(basso_fuzzers fuzz_${target})
  endforeach()
endif()

# The include rules of docs/architecture.md (layers, and cam's folders: gcode/ and simulate/ never
# include strategy/).
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

if(BASSO_BENCH)
  add_subdirectory(bench)
endif()

# The web page in a real browser (tests/ui): headless Chromium with software WebGL, chromedriver
# and Debian's python3-selenium (scripts/deps.sh). The test starts its own bassod. Without a
# browser it fails; BASSO_UI_TESTS=off in the environment skips it explicitly (exit 77).
find_program(BASSO_UI_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BASSO_UI_PYTHON)
  find_program(BASSO_UI_PYTHON NAMES python3 REQUIRED)
endif()
add_test(NAME web_page_ui
         COMMAND ${BASSO_UI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ui/test_web_page.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ui-screenshots)
set_tests_properties(web_page_ui PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
