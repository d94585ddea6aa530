# Google Benchmark targets: one executable per file, bench_<file>. Results go to docs/performance.md.
find_package(benchmark REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(JPEG REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(stem ${src} NAME_WE)
  add_executable(bench_${stem} ${src})
  target_link_libraries(bench_${stem} PRIVATE basso_server basso_cli benchmark::benchmark Threads::Threads
                        ${OpenCV_LIBS} PkgConfig::FFTW3F JPEG::JPEG)
  target_include_directories(bench_${stem} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(bench_${stem} PRIVATE BASSO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  basso_warnings(bench_${stem})
endforeach()
# The output-stage benchmark times libpng's own decode as the PNG reader's peer.
find_package(PNG REQUIRED)
target_link_libraries(bench_stl_export PRIVATE PNG::PNG)
# The mesh benchmark also times assimp's readers as the peer (bench only: basso does not link it).
find_package(assimp REQUIRED)
target_link_libraries(bench_mesh_relief PRIVATE assimp::assimp)
target_include_directories(bench_mesh_relief PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The toolpath benchmark shares the property tests' checks (tests/cam/toolpath_checks.h).
target_include_directories(bench_toolpath PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(bench_waterline_roughing PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The claims benchmark starts a real PostgreSQL (tests/support/pg_server.h).
target_include_directories(bench_store_claims PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The scale-out benchmark starts a real PostgreSQL and bassod processes (tests/e2e/daemon_process.h).
target_include_directories(bench_scale_out PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_scale_out PRIVATE BASSO_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(bench_scale_out bassod)
