# basso_cli + basso: the command-line front end (one <name>_command.cpp per subcommand, listed in
# commands.cpp) and its HTTP client for bassod (Beast's client side only: no server, no SQLite).
file(GLOB BASSO_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER BASSO_CLI_SOURCES EXCLUDE REGEX ".*/src/main_basso\\.cpp$")
add_library(basso_cli ${BASSO_CLI_SOURCES})
target_include_directories(basso_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(basso_cli PUBLIC basso_base
                                PRIVATE basso_core basso_cam basso_pipeline basso_protocol basso_sim
                                        Boost::boost Boost::system nlohmann_json::nlohmann_json
                                        Threads::Threads)
basso_warnings(basso_cli)

add_executable(basso src/main_basso.cpp)
target_link_libraries(basso PRIVATE basso_cli)
basso_warnings(basso)
