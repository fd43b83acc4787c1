# furrow_widgets: ImGui + OpenGL + VTK views that know nothing of calibration or segmentation.
file(GLOB_RECURSE FURROW_WIDGETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(furrow_widgets STATIC ${FURROW_WIDGETS_SOURCES})
target_include_directories(furrow_widgets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_widgets
  PUBLIC PkgConfig::IMGUI OpenGL::GL OpenGL::EGL glfw ${OpenCV_LIBS} ${VTK_LIBRARIES}
  PRIVATE furrow_warnings)
target_include_directories(furrow_widgets SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# ImGui's .pc does not define IMGUI_IMPL_OPENGL_LOADER; the backend uses its own loader in 1.86.
target_compile_definitions(furrow_widgets PUBLIC GL_GLEXT_PROTOTYPES)
vtk_module_autoinit(TARGETS furrow_widgets MODULES ${VTK_LIBRARIES})
