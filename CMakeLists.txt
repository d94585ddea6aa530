cmake_minimum_required(VERSION 3.25)
project(basso VERSION 0.1.0 LANGUAGES CXX)

# basso — pictures and meshes to carved reliefs, toolpaths, G-code and machine streams.
# Layers with one-way dependencies, enforced by PRIVATE links (see docs/architecture.md):
#   basso_base <- basso_core <- basso_cam <- basso_pipeline <- basso_server (bassod) | basso_cli (basso)
#   basso_base <- basso_protocol <- basso_sim (also uses cam)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BASSO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BASSO_WERROR "Treat warnings as errors on project targets" ON)
option(BASSO_BENCH "Build the Google Benchmark targets in tests/bench" ON)
# The coverage-guided fuzz build (scripts/build.sh fuzz, build/fuzz): clang with libFuzzer, ASan and
# UBSan (the sources of BASSO_FUZZ_SOURCES, below); tests/fuzz links one libFuzzer executable per
# target, whose -fsanitize=fuzzer brings libFuzzer's main.
option(BASSO_FUZZ "Build the libFuzzer executables of tests/fuzz (clang only; ASan + UBSan)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(BASSO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BASSO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BASSO_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-19")
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()
# The sources the fuzz targets exercise (parsers, readers, decoders, the HTTP path, the spec
# readers; a regular expression over their paths) get libFuzzer's coverage, ASan and UBSan (a
# UBSan report aborts, so libFuzzer keeps it as a crash). The rest of the link (relief
# algorithms, strategies, stores, simulators), which no fuzz input reaches, is built at -O0
# without instrumentation: a third of the build's CPU time on a small machine. ".*" instruments
# everything.
set(BASSO_FUZZ_SOURCES
    "/(base|protocol)/src/[^/]+\\.cpp$|/tests/fuzz/|/cam/src/gcode/|/cam/src/(arc_geometry|job_spec|tool|tool_json|tool_library)\\.cpp$|/cam/src/simulate/machine_profile\\.cpp$|/core/src/(heightfield|heightmap_io|image_header|image_io|bmp_codec|jpeg_codec|png_codec|tiff_codec|mesh|mesh_io|mesh_read_[a-z]+)\\.cpp$|/pipeline/src/(job_document|relief_spec|mesh_relief_spec)\\.cpp$|/server/src/(api_json|config|http_[a-z_]+|json_depth|json_text|multipart|session_auth|job_overrides|metrics)\\.cpp$"
    CACHE STRING "BASSO_FUZZ: the sources instrumented for fuzzing (a regex over their paths)")
function(basso_fuzz_instrument)
  foreach(target IN LISTS ARGN)
    get_target_property(sources ${target} SOURCES)
    get_target_property(dir ${target} SOURCE_DIR)
    foreach(source IN LISTS sources)
      cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${dir} OUTPUT_VARIABLE path)
      if(path MATCHES "${BASSO_FUZZ_SOURCES}")
        set(options -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
      else()
        set(options -O0 -g0)
      endif()
      set_property(SOURCE ${source} TARGET_DIRECTORY ${target} APPEND PROPERTY COMPILE_OPTIONS ${options})
    endforeach()
  endforeach()
endfunction()

# Warnings for project targets only (third-party headers are included as SYSTEM by their packages).
function(basso_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                            -Wno-missing-field-initializers
                                            # GCC 12 false positives on std::string (bug 105329)
                                            -Wno-restrict)
  if(BASSO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(BASSO_SANITIZE)
    # GCC 12's flow analysis gives false maybe-uninitialized reports on instrumented code
    # (std::function inside std::regex); the warning stays on in the normal build.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(base)
add_subdirectory(core)
add_subdirectory(cam)
add_subdirectory(pipeline)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BASSO_FUZZ)
  basso_fuzz_instrument(basso_base basso_core basso_cam basso_pipeline basso_protocol basso_sim
                        basso_server basso_fuzz_targets)
endif()
