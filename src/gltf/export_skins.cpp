// Scene skins → glTF skins (export_builder.h).
#include "export_builder.h"

namespace asekit::gltf::export_detail {

// The identity node put above a root node `root` (once), replacing it in the
// scene's root list; extras.asekit.role "skeleton_root" (asekit's importer
// folds it away).
int Builder::skeleton_root(std::int32_t root) {
  if (auto it = skeleton_root_of_.find(root); it != skeleton_root_of_.end()) return it->second;
  nodes_.push_back({{"name", "asekit.skeleton_root"},
                    {"children", Json::array({root})},
                    {"extras", {{"asekit", {{"role", "skeleton_root"}}}}}});
  const int k = static_cast<int>(nodes_.size() - 1);
  std::replace(roots_.begin(), roots_.end(), static_cast<int>(root), k);
  skeleton_root_of_[root] = k;
  return k;
}

// The rest skinning matrix (joint world · inverse bind) of the joint with
// the largest total weight, when it is finite, invertible and keeps the
// winding; the identity otherwise (and for a mesh already at its bind pose).
Mat4 Builder::rest_rebind(const Skin& sk) const {
  std::vector<double> total(sk.joints.size(), 0.0);
  for (std::size_t v = 0; v < sk.joint_indices.size() && v < sk.joint_weights.size(); ++v)
    for (int i = 0; i < 4; ++i)
      if (sk.joint_indices[v][i] < total.size()) total[sk.joint_indices[v][i]] += sk.joint_weights[v][i];
  const auto best = std::max_element(total.begin(), total.end());
  if (best == total.end()) return Mat4(1.f);
  const std::int32_t joint = sk.joints[static_cast<std::size_t>(best - total.begin())];
  if (joint < 0 || static_cast<std::size_t>(joint) >= scene_.nodes.size()) return Mat4(1.f);
  const Mat4 m = scene_.nodes[static_cast<std::size_t>(joint)].world * sk.offsets[static_cast<std::size_t>(best - total.begin())];
  const float det = glm::determinant(glm::mat3(m));
  for (int c = 0; c < 4; ++c)
    if (!std::isfinite(m[c].x) || !std::isfinite(m[c].y) || !std::isfinite(m[c].z) || !std::isfinite(m[c].w))
      return Mat4(1.f);
  if (!(det > 1e-6f) || std::abs(m[0][3]) + std::abs(m[1][3]) + std::abs(m[2][3]) > 0.f) return Mat4(1.f);
  Mat4 d = m - Mat4(1.f);
  float off = 0.f;
  for (int c = 0; c < 4; ++c) off = std::max({off, std::abs(d[c].x), std::abs(d[c].y), std::abs(d[c].z)});
  return off < 1e-6f ? Mat4(1.f) : m;
}

// Skinned meshes go to extra ROOT nodes without a transform: glTF ignores the
// transform of a skinned mesh node (as asekit does) and the validator warns
// when such a node is not a root or has one.
void Builder::skins() {
  for (std::size_t si = 0; si < scene_.skins.size(); ++si) {
    const Skin& sk = scene_.skins[si];
    if (sk.mesh < 0 || static_cast<std::size_t>(sk.mesh) >= scene_.meshes.size() || sk.joints.empty() ||
        sk.offsets.size() != sk.joints.size())
      continue;
    std::int32_t owner = kNone;
    for (std::size_t i = 0; i < scene_.nodes.size() && owner == kNone; ++i)
      if (scene_.nodes[i].mesh == sk.mesh) owner = static_cast<std::int32_t>(i);
    const auto top = [&](std::int32_t i) {
      for (int guard = 0; guard < 100000 && scene_.nodes[static_cast<std::size_t>(i)].parent != kNone; ++guard)
        i = scene_.nodes[static_cast<std::size_t>(i)].parent;
      return i;
    };
    std::int32_t root = kNone;
    bool common = true;
    for (std::int32_t j : sk.joints) {
      if (j == kNone) continue;
      const std::int32_t t = top(j);
      if (root == kNone) root = t;
      common = common && t == root;
    }
    std::vector<int> joints;
    std::vector<Mat4> ibm(sk.offsets);
    for (std::size_t k = 0; k < sk.joints.size(); ++k) {
      if (sk.joints[k] != kNone) {
        // A chained joint's exact world is its ".unstretch" node's.
        joints.push_back(tip(sk.joints[k]));
        continue;
      }
      // The rest joint: a node whose world is the identity at every time (its
      // vertices stay at rest, as asekit's kNone joint keeps them). glTF wants
      // one common root for the joints, so the joints' root and the rest joint
      // become the children of an identity root node added for that.
      Json rest = {{"name", "asekit.rest_joint"}, {"extras", {{"asekit", {{"role", "rest_joint"}}}}}};
      if (root != kNone) {
        nodes_.push_back(std::move(rest));
        const int rest_index = static_cast<int>(nodes_.size() - 1);
        nodes_[static_cast<std::size_t>(skeleton_root(root))]["children"].push_back(rest_index);
      } else {
        nodes_.push_back(std::move(rest));
        roots_.push_back(static_cast<int>(nodes_.size() - 1));
      }
      joints.push_back(static_cast<int>(nodes_.size() - 1));
    }
    // Other readers (VTK, so f3d) bound and clip a skinned mesh by its
    // un-skinned POSITIONs: where the rest frames are not the bind pose
    // (tiny.x holds a walk frame) those lie away from what is drawn and
    // whole limbs fall outside the clipping range. Moving the vertices by the
    // rest skinning matrix of the most-weighted joint, and its inverse into
    // every inverse bind matrix, keeps the skinning exact and puts the
    // un-skinned mesh where the skinned one is drawn.
    const Mat4 rebind = rest_rebind(sk);
    const Mat4 unbind = glm::inverse(rebind);
    for (Mat4& m : ibm) m = m * unbind;
    Json skin = {{"joints", joints},
                 {"inverseBindMatrices",
                  add_accessor(add_view(ibm.data(), ibm.size() * sizeof(Mat4), 0), kFloat, ibm.size(), "MAT4")}};
    if (common && root != kNone) {
      const auto w = skeleton_root_of_.find(root);
      skin["skeleton"] = w != skeleton_root_of_.end() ? w->second : root;
    }
    if (owner != kNone) skin["name"] = scene_.nodes[static_cast<std::size_t>(owner)].name;
    if (rebind != Mat4(1.f)) {
      Json rb = Json::array();
      for (int c = 0; c < 16; ++c) rb.push_back(num(rebind[c / 4][c % 4]));
      skin["extras"] = {{"asekit", {{"rebind", std::move(rb)}}}};
    }
    skins_.push_back(std::move(skin));
    const bool moved = rebind != Mat4(1.f);
    const int k = moved ? mesh(sk.mesh, false, true, &rebind, -2 - static_cast<int>(si)) : mesh(sk.mesh, false, true);
    if (k < 0) continue;
    Json node = {{"name", (owner != kNone ? scene_.nodes[static_cast<std::size_t>(owner)].name : std::string("mesh")) +
                              ".skinned"},
                 {"mesh", k},
                 {"skin", skins_.size() - 1},
                 {"extras", {{"asekit", {{"source_node", owner}, {"role", "skinned_mesh"}}}}}};
    nodes_.push_back(std::move(node));
    roots_.push_back(static_cast<int>(nodes_.size() - 1));
  }
}

}  // namespace asekit::gltf::export_detail
