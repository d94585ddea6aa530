# basso_cam: tools and profiles, cutter-location maps, strategies, Toolpath IR, G-code writer and
# reader, dry-run simulator, run-time planner. Builds on basso_core only.
file(GLOB BASSO_CAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basso_cam ${BASSO_CAM_SOURCES})
target_include_directories(basso_cam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(basso_cam PUBLIC basso_core PRIVATE nlohmann_json::nlohmann_json)
basso_warnings(basso_cam)
