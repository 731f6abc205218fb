# The dependency arrows between asekit's targets are the architecture
# (docs/architecture.md "Targets"). asekit_check_links() fails the configure
# step when a target's link closure (public and private deps, followed through
# every asekit target) reaches a target it must not: render, anim, the
# exporters and the Scene itself never link a parser or the import layer.
# tests/link/ proves the include side (a parser header does not compile there).

# The asekit_* targets `target` links, directly or through other asekit_*
# targets, into the variable `out`.
function(asekit_link_closure target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(NOT libs)
      continue()
    endif()
    foreach(lib IN LISTS libs)
      # $<LINK_ONLY:x> and $<BUILD_INTERFACE:x> wrap a target name; keep the name.
      string(REGEX REPLACE "^\\$<[A-Z_]+:(.*)>$" "\\1" lib "${lib}")
      if(lib MATCHES "^asekit_" AND TARGET ${lib} AND NOT lib IN_LIST seen)
        list(APPEND seen ${lib})
        list(APPEND todo ${lib})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

function(asekit_forbid_links target)
  if(NOT TARGET ${target})
    return()
  endif()
  asekit_link_closure(${target} closure)
  foreach(forbidden IN LISTS ARGN)
    if(forbidden IN_LIST closure)
      message(FATAL_ERROR "${target} links ${forbidden} (through: ${closure}); "
                          "docs/architecture.md \"Targets\" forbids it")
    endif()
  endforeach()
endfunction()

function(asekit_check_links)
  set(parsers asekit_ase asekit_x asekit_import asekit_text asekit_character)
  asekit_forbid_links(asekit_scene ${parsers} asekit_anim asekit_render asekit_gltf asekit_obj)
  asekit_forbid_links(asekit_anim ${parsers} asekit_render asekit_gltf asekit_obj)
  asekit_forbid_links(asekit_obj ${parsers} asekit_render asekit_gltf)
  asekit_forbid_links(asekit_render ${parsers} asekit_gltf asekit_obj)
  asekit_forbid_links(asekit_image asekit_scene ${parsers})
  # The glTF exporter links asekit_character (it writes loaded characters),
  # whose load_character reads model files, so the parsers are in its link
  # closure; their headers still are not (character links asekit_import
  # privately; tests/link checks it).
  asekit_forbid_links(asekit_gltf asekit_render asekit_obj)
  asekit_forbid_links(asekit_ase asekit_x asekit_scene asekit_import)
  asekit_forbid_links(asekit_x asekit_ase asekit_scene asekit_import)
endfunction()
