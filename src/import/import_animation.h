// import_animation.h — private to asekit_scene: the ASE animation import.
//
// Called by import_ase() once every node exists (Scene::nodes, names and rest
// matrices filled, in Scene::axes). Fills Scene::animation from the document's
// TM_ANIMATION / CAMERA_ANIMATION / LIGHT_ANIMATION blocks. Implemented in
// import_animation.cpp.
#pragma once

#include "asekit/ase/document.h"
#include "asekit/core/diagnostics.h"
#include "asekit/scene/scene.h"

namespace asekit {

void import_ase_animation(const ase::Document& doc, Scene& scene, Diagnostics& diags);

}  // namespace asekit
