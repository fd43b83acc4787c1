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

# Installation and the Debian package (cpack -G DEB in the build folder; packaging/README.md).
include(GNUInstallDirs)
# Full RELRO, as Debian's hardening flags give (lintian: hardening-no-bindnow); only the link changes.
target_link_options(furrow PRIVATE LINKER:-z,now)
# Placeholders until the project has a domain of its own: change these, the changelog's trailer
# line and the AppStream id (assets/*.metainfo.xml) together.
set(FURROW_MAINTAINER "Furrow developers <furrow-dev@lists.furrow.invalid>" CACHE STRING "Package maintainer")
set(FURROW_HOMEPAGE "https://furrow.invalid/" CACHE STRING "Project homepage")
install(FILES assets/furrow.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES assets/furrow.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES assets/invalid.furrow.Furrow.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES README.md packaging/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The user guide (docs/guide.md, one page per panel with its screenshot; F1 opens the panel's).
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
# Man pages (help2man on the built binary) and changelog.Debian.gz are made at install time, so
# they always describe the binary being packaged.
install(CODE "set(FURROW_BIN \"$<TARGET_FILE:furrow>\")
set(FURROW_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
set(FURROW_MANDIR \"${CMAKE_INSTALL_MANDIR}\")
set(FURROW_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")")
install(SCRIPT packaging/install-generated.cmake)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME furrow)
set(CPACK_PACKAGE_CONTACT "${FURROW_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${FURROW_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${FURROW_HOMEPAGE}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "calibration and segmentation workbench for field-robot vision rigs")
set(CPACK_PACKAGE_DESCRIPTION_FILE "${PROJECT_SOURCE_DIR}/packaging/description.txt")
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)   # Debian revision: 0.1.0-1, matching packaging/changelog
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, fonts-font-awesome")
# The demo workspace's real chessboard images are opencv-doc's left*/right*.jpg.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "opencv-doc")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)   # no debug symbols in the package (the release build has none to split off)
include(CPack)
