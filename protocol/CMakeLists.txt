# basso_protocol: byte transports (serial, TCP), GRBL and Modbus streamers. Builds on basso_base
# only — never on basso_core or basso_cam: it streams lines. Boost.Asio and libmodbus stay in .cpp files.
file(GLOB BASSO_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basso_protocol ${BASSO_PROTOCOL_SOURCES})
target_include_directories(basso_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
target_link_libraries(basso_protocol PUBLIC basso_base
                                     PRIVATE Boost::boost Boost::system PkgConfig::MODBUS)
basso_warnings(basso_protocol)

# basso_sim: simulated GRBL and Modbus controllers. The only protocol code allowed to use cam
# (for its G-code interpreter and motion model).
add_subdirectory(sim)
