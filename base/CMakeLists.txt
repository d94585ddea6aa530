# basso_base: the layer under everything — Result/Error/ErrorCode, Clock, CancelToken, text
# positions, GRBL's code tables, parallel_for over an injectable executor, the version, whole-file
# reads and durable writes, the JSON field reader. Only the standard library and the header-only
# nlohmann-json; nothing here links OpenCV or FFTW, so protocol/ can build on it alone.
file(GLOB BASSO_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(basso_base ${BASSO_BASE_SOURCES})
# The version comes from project(VERSION) only.
configure_file(include/basso/base/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/basso/base/version.h @ONLY)
target_include_directories(basso_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             ${CMAKE_CURRENT_BINARY_DIR}/generated
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(nlohmann_json 3 REQUIRED)
# nlohmann is PUBLIC for json_fields.h, which only .cpp files include (never a public header).
target_link_libraries(basso_base PUBLIC Threads::Threads nlohmann_json::nlohmann_json)
basso_warnings(basso_base)
