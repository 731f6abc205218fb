# The include side of the link rules (cmake/AsekitLinkRules.cmake checks the
# link side at configure time): for each consumer of the Scene, its own headers
# compile with the include path its link interface gives it, and a parser or
# import header does not ("No such file"). The compiler runs with
# -fsyntax-only on the include directories CMake propagates to the target.
set(ASEKIT_PROBE_FLAGS -std=c++20 -fsyntax-only -x c++)
set(ASEKIT_MISSING_HEADER "No such file or directory|file not found")

# asekit_link_probe(TARGET OWN_HEADER): link_<target>_own compiles OWN_HEADER
# (so the include path is complete); link_<target>_no_<x> passes only when a
# file including a forbidden header fails on that header, not found.
function(asekit_link_probe target own_header)
  if(NOT TARGET ${target})
    return()
  endif()
  set(includes "-I$<JOIN:$<TARGET_PROPERTY:${target},INTERFACE_INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>")
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${target})
  file(WRITE ${dir}/own.cpp "#include \"${own_header}\"\n")
  add_test(NAME link_${target}_own
           COMMAND ${CMAKE_CXX_COMPILER} ${ASEKIT_PROBE_FLAGS} ${includes} ${dir}/own.cpp
           COMMAND_EXPAND_LISTS)
  foreach(pair ase:asekit/ase/document.h x:asekit/x/document.h import:asekit/import/options.h
               text:asekit/text/encoding.h)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 name)
    list(GET pair 1 header)
    file(WRITE ${dir}/no_${name}.cpp "#include \"${header}\"\n")
    add_test(NAME link_${target}_no_${name}
             COMMAND ${CMAKE_CXX_COMPILER} ${ASEKIT_PROBE_FLAGS} ${includes} ${dir}/no_${name}.cpp
             COMMAND_EXPAND_LISTS)
    # Passes only when the compiler stops at the forbidden header itself.
    string(REPLACE "." "\\." header_re ${header})
    set_tests_properties(link_${target}_no_${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${header_re}[^\n]*(${ASEKIT_MISSING_HEADER})")
  endforeach()
endfunction()

asekit_link_probe(asekit_scene asekit/scene/scene.h)
asekit_link_probe(asekit_anim asekit/anim/animator.h)
asekit_link_probe(asekit_obj asekit/obj/export.h)
asekit_link_probe(asekit_render asekit/render/renderer.h)
asekit_link_probe(asekit_gltf asekit/gltf/export.h)
asekit_link_probe(asekit_gltf_character asekit/gltf/export_character.h)
asekit_link_probe(asekit_character asekit/character/loaded.h)
asekit_link_probe(asekit_gltf_doc asekit/gltf/reader.h)
