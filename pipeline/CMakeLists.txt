# basso_pipeline: the job as one typed JobDocument (parsed once, every problem with its field
# path) and the stages picture → relief → toolpath → program → dry run as functions of typed
# inputs. Both front ends run it: bassod (server/) and basso (cli/). Builds on base, core, cam.
file(GLOB BASSO_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basso_pipeline ${BASSO_PIPELINE_SOURCES})
target_include_directories(basso_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(basso_pipeline PUBLIC basso_base basso_core basso_cam
                                     PRIVATE nlohmann_json::nlohmann_json)
basso_warnings(basso_pipeline)
