# asekit_render: OpenGL 3.3 core renderer of a Scene + poses (never a parser),
# with a headless EGL context. GL entry points come from libepoxy.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ASEKIT_EPOXY REQUIRED epoxy)
pkg_check_modules(ASEKIT_EGL REQUIRED egl)

# Libraries are linked by their full paths (not pkg-config imported targets)
# so the installed CMake package needs nothing extra to re-create them.
asekit_module(asekit_render
  SOURCES context_egl.cpp camera.cpp picking.cpp scene_gpu.cpp
          renderer.cpp overlays.cpp offline.cpp
  DEPS asekit_core asekit_scene asekit_anim asekit_image
  PRIVATE_DEPS ${ASEKIT_EPOXY_LINK_LIBRARIES} ${ASEKIT_EGL_LINK_LIBRARIES})
target_include_directories(asekit_render PRIVATE ${ASEKIT_EPOXY_INCLUDE_DIRS}
                           ${ASEKIT_EGL_INCLUDE_DIRS})

# asekit_render_glfw: the window implementation of Context, for the viewer.
# Optional: without GLFW the headless renderer and `asekit render` still build.
pkg_check_modules(ASEKIT_GLFW glfw3)
if(ASEKIT_GLFW_FOUND)
  add_library(asekit_render_glfw STATIC glfw/glfw_context.cpp)
  target_include_directories(asekit_render_glfw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/glfw/include
                             PRIVATE ${ASEKIT_EPOXY_INCLUDE_DIRS} ${ASEKIT_GLFW_INCLUDE_DIRS})
  target_link_libraries(asekit_render_glfw PUBLIC asekit_render ${ASEKIT_GLFW_LINK_LIBRARIES}
                        ${ASEKIT_EPOXY_LINK_LIBRARIES})
  asekit_warnings(asekit_render_glfw)
endif()
