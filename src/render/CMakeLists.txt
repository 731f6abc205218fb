# asekit_render: OpenGL 3.3 core renderer of a Scene + poses (never a parser),
# with a headless EGL context. GL entry points come from libepoxy.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ASEKIT_EPOXY REQUIRED epoxy)
pkg_check_modules(ASEKIT_EGL REQUIRED egl)

# The shaders are .glsl files, embedded at build time as raw string literals
# (cmake/EmbedShaders.cmake; declared in shaders.h), so the library reads
# nothing at run time and installs nothing extra.
set(ASEKIT_SHADERS mesh.vert.glsl mesh.frag.glsl line.vert.glsl line.frag.glsl)
list(TRANSFORM ASEKIT_SHADERS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/shaders/)
string(REPLACE ";" "|" ASEKIT_SHADER_ARG "${ASEKIT_SHADERS}")
set(ASEKIT_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/shaders.cpp)
add_custom_command(OUTPUT ${ASEKIT_SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ASEKIT_SHADERS_CPP} -DNAMESPACE=asekit::render::shaders
          -DINPUTS=${ASEKIT_SHADER_ARG} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${ASEKIT_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding the renderer's GLSL shaders" VERBATIM)

# Libraries are linked by their full paths (not pkg-config imported targets)
# so the installed CMake package needs nothing extra to re-create them.
asekit_module(asekit_render
  SOURCES context_egl.cpp camera.cpp picking.cpp scene_gpu.cpp
          renderer.cpp draw_list.cpp passes.cpp overlays.cpp offline.cpp offline_framing.cpp ${ASEKIT_SHADERS_CPP}
  DEPS asekit_core asekit_scene asekit_anim asekit_image
  PRIVATE_DEPS ${ASEKIT_EPOXY_LINK_LIBRARIES} ${ASEKIT_EGL_LINK_LIBRARIES})
target_include_directories(asekit_render PRIVATE ${ASEKIT_EPOXY_INCLUDE_DIRS}
                           ${ASEKIT_EGL_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR}/testing)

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
