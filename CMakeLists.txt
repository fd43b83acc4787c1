# Furrow: a desktop workbench for the vision rigs of field robots.
# Layers: core (algorithms, no GUI) <- widgets (ImGui/GL/VTK views) <- app (shell + CLI).
cmake_minimum_required(VERSION 3.25)
project(furrow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FURROW_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(FURROW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FURROW_BUILD_TESTS "Build the test executables" ON)
# Fuzzing builds furrow_core and the libFuzzer targets in tests/fuzz only, with clang (preset fuzz).
option(FURROW_FUZZ "Build the libFuzzer targets (clang) instead of the application" OFF)

# ccache, when present, makes rebuilds in a second checkout (or after a branch switch) cheap.
find_program(FURROW_CCACHE ccache)
if(FURROW_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${FURROW_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FURROW_CCACHE})
endif()

# Warnings apply to our targets only (third-party headers come in as SYSTEM through imported targets).
add_library(furrow_warnings INTERFACE)
target_compile_options(furrow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers
  # GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(FURROW_WERROR)
  target_compile_options(furrow_warnings INTERFACE -Werror)
endif()
if(FURROW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FURROW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FURROW_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
  endif()
  # Every object is instrumented for coverage and checked by ASan/UBSan; only the fuzz
  # executables link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(liblzf REQUIRED)

add_subdirectory(core)
if(FURROW_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(CLI11 REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersSources RenderingCore
             RenderingOpenGL2 InteractionStyle RenderingFreeType)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(benchmark REQUIRED)

add_subdirectory(widgets)
add_subdirectory(tests/bench)
add_subdirectory(app)
if(FURROW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation and the Debian package (cpack -G DEB in the build folder).
include(GNUInstallDirs)
install(FILES assets/furrow.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES assets/furrow.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME furrow)
set(CPACK_PACKAGE_CONTACT "Furrow developers <furrow@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Calibration and segmentation workbench for field-robot vision rigs")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, fonts-font-awesome")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
