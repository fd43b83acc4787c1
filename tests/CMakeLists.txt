# One test executable per layer; ctest names are prefixed with the layer: core/..., widgets/..., app/...
include(GoogleTest)
find_package(GTest REQUIRED)

# tests/support: the headless ImGui/EGL harness shared by the widget and app (panel) tests.
file(GLOB FURROW_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(furrow_test_support STATIC ${FURROW_TEST_SUPPORT_SOURCES})
target_include_directories(furrow_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_test_support PUBLIC furrow_widgets GTest::gtest PRIVATE furrow_warnings)
target_compile_definitions(furrow_test_support PRIVATE
  FURROW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  FURROW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

foreach(layer core widgets app)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(furrow_${layer}_tests ${sources})
  target_include_directories(furrow_${layer}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(furrow_${layer}_tests PRIVATE GTest::gtest GTest::gtest_main GTest::gmock furrow_warnings)
  target_compile_definitions(furrow_${layer}_tests PRIVATE
    FURROW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FURROW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
    FURROW_BINARY="$<TARGET_FILE:furrow>")
  gtest_discover_tests(furrow_${layer}_tests TEST_PREFIX "${layer}/" DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "FURROW_TEST=1")
endforeach()
target_link_libraries(furrow_core_tests PRIVATE furrow_core liblzf::liblzf)
# The fuzz targets' entries, replayed over their seeds and past findings (core/fuzz_replay_test.cpp).
target_sources(furrow_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_entries.cpp)
if(TARGET furrow_widgets_tests)
  target_link_libraries(furrow_widgets_tests PRIVATE furrow_widgets furrow_core furrow_test_support)
endif()
if(TARGET furrow_app_tests)
  target_link_libraries(furrow_app_tests PRIVATE furrow_app furrow_test_support)
  add_dependencies(furrow_app_tests furrow)
endif()

# Under the sanitizers: LeakSanitizer's tracer must survive a dynamic TLS block 16 bytes into a
# page (tests/lsan.supp, header). With GCC 12's runtime this fails if the debug preset's
# intercept_tls_get_addr=0 goes; a runtime without the bug (GCC 14, LLVM 17 and later, by the
# reports) passes either way, and the option can then go too. Passes only on the report of the
# one block the program leaks on purpose: the leak check ran to the end.
if(FURROW_SANITIZE)
  add_library(furrow_dtls_block SHARED sanitizer/dtls_block.cpp)
  target_link_libraries(furrow_dtls_block PRIVATE furrow_warnings)
  add_executable(furrow_dtls_exit sanitizer/dtls_exit.cpp)
  target_link_libraries(furrow_dtls_exit PRIVATE furrow_warnings Threads::Threads ${CMAKE_DL_LIBS})
  add_dependencies(furrow_dtls_exit furrow_dtls_block)
  add_test(NAME sanitizer/LeakCheckSurvivesATlsBlockSixteenBytesIntoAPage
           COMMAND furrow_dtls_exit $<TARGET_FILE:furrow_dtls_block>)
  set_tests_properties(sanitizer/LeakCheckSurvivesATlsBlockSixteenBytesIntoAPage PROPERTIES
    PASS_REGULAR_EXPRESSION "Direct leak of 1337 byte"
    FAIL_REGULAR_EXPRESSION "Tracer caught;does not test the tracer")
endif()
