add_executable(asekit_cli main.cpp cli_common.cpp cli_pose.cpp cmd_info.cpp cmd_mesh.cpp cmd_sample.cpp cmd_convert.cpp
               cmd_character.cpp cmd_events.cpp)
set_target_properties(asekit_cli PROPERTIES OUTPUT_NAME asekit)
target_link_libraries(asekit_cli PRIVATE asekit_core asekit_text asekit_ase asekit_scene asekit_import asekit_anim asekit_character asekit_gltf asekit_gltf_character asekit_obj
                      fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(asekit_cli PRIVATE ASEKIT_VERSION="${PROJECT_VERSION}")
asekit_warnings(asekit_cli)
install(TARGETS asekit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET asekit_render)
  target_sources(asekit_cli PRIVATE cmd_render.cpp)
  target_link_libraries(asekit_cli PRIVATE asekit_render)
  target_compile_definitions(asekit_cli PRIVATE ASEKIT_HAVE_RENDER=1)
endif()
# `asekit view`: needs the window context (GLFW) and Dear ImGui with its GLFW
# and OpenGL 3 backends (Debian's libimgui-dev ships them in libimgui.a).
option(ASEKIT_BUILD_VIEWER "Build the interactive viewer `asekit view` (needs GLFW, Dear ImGui)" ON)
if(ASEKIT_BUILD_VIEWER AND TARGET asekit_render_glfw)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ASEKIT_IMGUI imgui)
  if(ASEKIT_IMGUI_FOUND)
    target_sources(asekit_cli PRIVATE cmd_view.cpp view_app.cpp view_panels.cpp view_input.cpp view_crowd.cpp
                view_fonts.cpp view_character.cpp view_character_ui.cpp view_character_hooks.cpp
                view_inspect.cpp)
    # SYSTEM: ImGui's headers are not ours to keep warning-clean.
    target_include_directories(asekit_cli SYSTEM PRIVATE ${ASEKIT_IMGUI_INCLUDE_DIRS})
    # libimgui.a's backends call GLFW and dlopen libGL: GLFW after ImGui.
    target_link_libraries(asekit_cli PRIVATE ${ASEKIT_IMGUI_LINK_LIBRARIES} asekit_render_glfw ${CMAKE_DL_LIBS})
    target_compile_definitions(asekit_cli PRIVATE ASEKIT_HAVE_VIEWER=1)
    # tests/ adds the viewer's tests only when it is built.
    set_property(GLOBAL PROPERTY ASEKIT_HAVE_VIEWER ON)
  else()
    message(STATUS "asekit view: Dear ImGui (libimgui-dev) not found, the viewer is not built")
  endif()
endif()
