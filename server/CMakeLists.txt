# basso_server + bassod: the daemon — HTTP API (Boost.Beast), job queue, SQLite store, workers,
# machine links, config loading; generation runs pipeline/'s stages. No CLI code (that is cli/).
file(GLOB BASSO_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER BASSO_SERVER_SOURCES EXCLUDE REGEX ".*/src/main_bassod\\.cpp$")
add_library(basso_server ${BASSO_SERVER_SOURCES})
target_include_directories(basso_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(basso_server PUBLIC basso_base basso_core basso_cam basso_pipeline basso_protocol basso_sim
                                   PRIVATE Boost::boost Boost::system SQLite::SQLite3
                                           nlohmann_json::nlohmann_json Threads::Threads)
basso_warnings(basso_server)

add_executable(bassod src/main_bassod.cpp)
target_link_libraries(bassod PRIVATE basso_server)
basso_warnings(bassod)
