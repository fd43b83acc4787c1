# The benchmark suites, linked into the furrow executable so that `furrow bench` runs them.
file(GLOB FURROW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_bench OBJECT ${FURROW_BENCH_SOURCES})
target_link_libraries(furrow_bench PUBLIC furrow_core benchmark::benchmark PRIVATE furrow_warnings)
