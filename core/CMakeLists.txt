# basso_core: Heightfield, Mesh, image/heightmap/mesh IO, relief algorithms, Poisson solver,
# shaded previews. Builds on basso_base. The picture codecs (libpng, libjpeg-turbo, libtiff,
# libdeflate) and FFTW are private: only .cpp adapters see them. No OpenCV imgcodecs: they pull in ~140 shared
# libraries (GDAL, HDF5, …) and cost 0.2 s at every start of `basso` (issue 12, item 6); OpenCV's
# core and imgproc are in the basso_opencv module below.
file(GLOB BASSO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basso_core ${BASSO_CORE_SOURCES})
target_include_directories(basso_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
# libdeflate: the PNG writer's whole-buffer deflate (src/png_encode.cpp).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
find_package(nlohmann_json 3 REQUIRED)
# OpenCV's core + imgproc only (no imgcodecs, which is what pulls in GDAL, HDF5, ...): the line
# drawings' Gaussian, Canny, morphology, components and contours (src/line_drawing.cpp).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_link_libraries(basso_core PUBLIC basso_base Eigen3::Eigen Threads::Threads ${CMAKE_DL_LIBS}
                                 PRIVATE PNG::PNG JPEG::JPEG TIFF::TIFF PkgConfig::FFTW3F PkgConfig::LIBDEFLATE
                                         nlohmann_json::nlohmann_json)
basso_warnings(basso_core)
# OpenCV (and the TBB, LAPACK, GLX and X11 it loads: ~10 ms at every process start) lives in a
# module of its own, dlopen'ed by src/opencv_kernels.cpp the first time a line drawing is made.
add_library(basso_opencv MODULE src/opencv/line_kernels.cpp)
target_include_directories(basso_opencv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(basso_opencv SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(basso_opencv PRIVATE basso_base Eigen3::Eigen opencv_core opencv_imgproc)
set_target_properties(basso_opencv PROPERTIES CXX_VISIBILITY_PRESET hidden)
basso_warnings(basso_opencv)
add_dependencies(basso_core basso_opencv)
set_property(SOURCE src/opencv_kernels.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             BASSO_OPENCV_MODULE="$<TARGET_FILE:basso_opencv>")
# CGAL (header-only, Debian libcgal-dev) for mesh repair, in exactly one translation unit
# (src/mesh_repair_cgal.cpp). Its flags go on that file only: CGAL::CGAL would put
# -frounding-math on every core source. GMP/MPFR back the exact predicates.
find_library(BASSO_GMP gmp REQUIRED)
find_library(BASSO_MPFR mpfr REQUIRED)
target_link_libraries(basso_core PRIVATE ${BASSO_MPFR} ${BASSO_GMP})
set_source_files_properties(src/mesh_repair_cgal.cpp PROPERTIES COMPILE_OPTIONS "-frounding-math")
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # clang 19 rejects CGAL 5.5's graph iterators when it parses their templates (`this->base()`,
  # never instantiated); parsing template bodies at instantiation only lets the file build (the
  # fuzz build, BASSO_FUZZ, compiles every library with clang).
  set_property(SOURCE src/mesh_repair_cgal.cpp APPEND PROPERTY COMPILE_OPTIONS
               -fdelayed-template-parsing -Wno-delayed-template-parsing-in-cxx20 -Wno-deprecated-declarations)
endif()
# The relief pipeline's per-sample loops (sqrt, selects, fast pow) vectorise only when sqrt need
# not set errno and FP selects may be if-converted; results are unchanged (no -ffast-math).
set_source_files_properties(src/gradient_relief.cpp src/bas_relief.cpp src/dct_rows.cpp src/smoothing.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
