file(GLOB BASSO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basso_sim ${BASSO_SIM_SOURCES})
target_include_directories(basso_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(basso_sim PUBLIC basso_protocol basso_base
                                PRIVATE basso_cam Boost::boost Boost::system PkgConfig::MODBUS)
basso_warnings(basso_sim)
