# basso_server + bassod: the daemon — HTTP API (Boost.Beast), job queue, SQLite or PostgreSQL store, workers,
# machine links, config loading; generation runs pipeline/'s stages. No CLI code (that is cli/).
file(GLOB BASSO_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER BASSO_SERVER_SOURCES EXCLUDE REGEX ".*/src/main_bassod\\.cpp$")
# The web page (server/web): this list is its allow-list; the files are embedded into bassod
# (cmake/embed_web.cmake), so the page needs no path at run time and no build step.
set(BASSO_WEB_FILES
    index.html app.css app.js api.js live.js ui.js chips.js queue.js newjob.js job.js machine.js
    login.js view3d.js presets.json icon.svg
    vendor/three.module.min.js vendor/OrbitControls.js vendor/three-LICENSE.txt vendor/VERSION.txt)
set(BASSO_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
string(JOIN "," BASSO_WEB_LIST ${BASSO_WEB_FILES})
list(TRANSFORM BASSO_WEB_FILES PREPEND ${BASSO_WEB_DIR}/ OUTPUT_VARIABLE BASSO_WEB_PATHS)
set(BASSO_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${BASSO_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${BASSO_WEB_DIR} -DOUT=${BASSO_WEB_CPP} -DFILES=${BASSO_WEB_LIST}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_web.cmake
  DEPENDS ${BASSO_WEB_PATHS} ${PROJECT_SOURCE_DIR}/cmake/embed_web.cmake
  COMMENT "Embedding the web page (server/web)" VERBATIM)
set_source_files_properties(${BASSO_WEB_CPP} PROPERTIES COMPILE_OPTIONS "-Wno-overlength-strings")
add_library(basso_server ${BASSO_SERVER_SOURCES} ${BASSO_WEB_CPP})
target_include_directories(basso_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# libpq (Debian libpq-dev): the PostgreSQL job store, only inside server/src/pg_*.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
target_link_libraries(basso_server PUBLIC basso_base basso_core basso_cam basso_pipeline basso_protocol basso_sim
                                   PRIVATE Boost::boost Boost::system SQLite::SQLite3 PkgConfig::LIBPQ
                                           nlohmann_json::nlohmann_json Threads::Threads)
basso_warnings(basso_server)

add_executable(bassod src/main_bassod.cpp)
target_link_libraries(bassod PRIVATE basso_server)
basso_warnings(bassod)
