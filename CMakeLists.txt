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

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(BASSO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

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
