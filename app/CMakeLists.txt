# furrow_app: the shell (window, menus, panels, jobs, workspace) and the CLI subcommands.
# Everything but main.cpp goes into a library so that tests/app can drive it headless.
file(GLOB_RECURSE FURROW_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FURROW_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(furrow_app STATIC ${FURROW_APP_SOURCES})
target_include_directories(furrow_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_app PUBLIC furrow_core furrow_widgets furrow_bench CLI11::CLI11 PRIVATE furrow_warnings)
target_compile_definitions(furrow_app PUBLIC FURROW_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")

add_executable(furrow main.cpp)
target_link_libraries(furrow PRIVATE furrow_app furrow_warnings)
set_target_properties(furrow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
install(TARGETS furrow RUNTIME DESTINATION bin)
