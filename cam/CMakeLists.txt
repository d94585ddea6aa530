# basso_cam: one library in folders by concept (docs/architecture.md): the root holds the shared
# vocabulary (Toolpath, tools, tool library) and job planning; cl/ cutter-location maps and the
# gouge check; strategy/ raster, roughing, waterline, linking, simplification; gcode/ lexer,
# reader, interpreter, writer, dialects; simulate/ dry run, run-time planner, error map, machine
# profiles. Public headers mirror the folders (basso/cam/gcode/gcode_writer.h); private headers are
# included from src/ with their folder ("cl/cl_eval.h"). Builds on basso_core and basso_base.
file(GLOB BASSO_CAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/src/cl/*.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/src/strategy/*.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/src/gcode/*.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/src/simulate/*.cpp)
add_library(basso_cam ${BASSO_CAM_SOURCES})
target_include_directories(basso_cam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(basso_cam PUBLIC basso_base basso_core PRIVATE nlohmann_json::nlohmann_json)
basso_warnings(basso_cam)
