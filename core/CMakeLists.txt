# furrow_core: algorithms and data. Links OpenCV, Eigen, Ceres, JSON/YAML; never GL, GLFW, ImGui or VTK.
# Sources are globbed per concern folder so adding a file needs no edit here.
file(GLOB_RECURSE FURROW_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_core STATIC ${FURROW_CORE_SOURCES})
target_include_directories(furrow_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_core
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE yaml-cpp liblzf::liblzf furrow_warnings)
target_include_directories(furrow_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(furrow_core PUBLIC FURROW_VERSION="${PROJECT_VERSION}")
