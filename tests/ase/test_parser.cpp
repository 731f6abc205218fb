// Grammar tests for asekit::ase::parse: every keyword family and face-line dialect.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ase_test_util.h"

namespace {

using namespace asekit;
using namespace asekit::ase;
using asekit::test::dump;
using asekit::test::find_diag;

Document parse_ok(std::string_view text, Diagnostics* out = nullptr) {
  Diagnostics d("mem.ase");
  Document doc = parse(text, d);
  EXPECT_FALSE(d.has_errors()) << dump(d);
  if (out != nullptr) *out = d;
  return doc;
}

TEST(AseParser, HeaderCommentScene) {
  const Document doc = parse_ok(
      "*3DSMAX_ASCIIEXPORT\t200\n*COMMENT \"AsciiExport Version  2.00 - Mon Jan 01\"\n"
      "*SCENE {\n\t*SCENE_FILENAME \"a.max\"\n\t*SCENE_FIRSTFRAME 5\n\t*SCENE_LASTFRAME 50\n"
      "\t*SCENE_FRAMESPEED 25\n\t*SCENE_TICKSPERFRAME 192\n\t*SCENE_BACKGROUND_STATIC 0.1 0.2 0.3\n"
      "\t*SCENE_AMBIENT_STATIC 0.4\t0.5\t0.6\n}\n");
  EXPECT_TRUE(doc.has_version);
  EXPECT_EQ(doc.version, 200);
  ASSERT_EQ(doc.comments.size(), 1u);
  EXPECT_EQ(doc.comments[0], "AsciiExport Version  2.00 - Mon Jan 01");
  EXPECT_TRUE(doc.has_scene);
  EXPECT_EQ(doc.scene.filename, "a.max");
  EXPECT_EQ(doc.scene.first_frame, 5);
  EXPECT_EQ(doc.scene.last_frame, 50);
  EXPECT_EQ(doc.scene.frame_speed, 25);
  EXPECT_EQ(doc.scene.ticks_per_frame, 192);
  EXPECT_TRUE(doc.scene.has_first_frame && doc.scene.has_last_frame && doc.scene.has_frame_speed &&
              doc.scene.has_ticks_per_frame);
  EXPECT_FLOAT_EQ(doc.scene.background.z, 0.3f);
  EXPECT_FLOAT_EQ(doc.scene.ambient.y, 0.5f);
  EXPECT_EQ(doc.scene.loc.line, 3u);
  EXPECT_EQ(doc.scene.loc.column, 1u);
}

TEST(AseParser, MaterialsSubmaterialsAndMaps) {
  const Document doc = parse_ok(R"(*MATERIAL_LIST {
	*MATERIAL_COUNT 2
	*MATERIAL 0 {
		*MATERIAL_NAME "Multi"
		*MATERIAL_CLASS "Multi/Sub-Object"
		*MATERIAL_AMBIENT 0.1 0.2 0.3
		*MATERIAL_DIFFUSE 0.4 0.5 0.6
		*MATERIAL_SPECULAR 0.7 0.8 0.9
		*MATERIAL_SHINE 0.25
		*MATERIAL_SHINESTRENGTH 0.05
		*MATERIAL_TRANSPARENCY 0.5
		*MATERIAL_WIRESIZE 2.0
		*MATERIAL_SHADING Blinn
		*MATERIAL_XP_FALLOFF 0.1
		*MATERIAL_SELFILLUM 0.2
		*MATERIAL_FALLOFF In
		*MATERIAL_XP_TYPE Filter
		*MATERIAL_TWOSIDED
		*MATERIAL_SOFTEN
		*MATERIAL_WIRE
		*MATERIAL_WIREUNITS
		*MATERIAL_FACEMAP
		*NUMSUBMTLS 3
		*SUBMATERIAL 0 {
			*MATERIAL_NAME "Sub0"
			*MAP_DIFFUSE {
				*MAP_NAME "Map #1"
				*MAP_CLASS "Bitmap"
				*MAP_SUBNO 1
				*MAP_AMOUNT 0.75
				*BITMAP "\\base\textures\wall.tga"
				*MAP_TYPE Screen
				*UVW_U_OFFSET 0.1
				*UVW_V_OFFSET 0.2
				*UVW_U_TILING 2.0
				*UVW_V_TILING 3.0
				*UVW_ANGLE 0.7854
				*UVW_BLUR 1.5
				*UVW_BLUR_OFFSET 0.01
				*UVW_NOUSE_AMT 1.25
				*UVW_NOISE_SIZE 2.5
				*UVW_NOISE_LEVEL 4
				*UVW_NOISE_PHASE 0.3
				*BITMAP_FILTER Pyramidal
			}
		}
		*SUBMATERIAL 2 {
			*MATERIAL_NAME "Sub2"
			*SUBMATERIAL 0 {
				*MATERIAL_NAME "Deep"
			}
			*MAP_OPACITY {
				*MAP_CLASS "Mask"
				*UVW_NOISE_AMT 0.5
				*MAP_GENERIC {
					*BITMAP "inner.png"
					*MAP_BUMP { *BITMAP "innermost.png" }
				}
			}
		}
	}
	*MATERIAL 1 {
		*MATERIAL_NAME "Plain"
		*MAP_AMBIENT { }  *MAP_SPECULAR { } *MAP_SHINE { } *MAP_SHINESTRENGTH { }
		*MAP_SELFILLUM { } *MAP_FILTERCOLOR { } *MAP_REFLECT { } *MAP_REFRACT { }
	}
}
)");
  EXPECT_EQ(doc.declared_materials, 2);
  ASSERT_EQ(doc.materials.size(), 2u);
  const Material& m = doc.materials[0];
  EXPECT_EQ(m.name, "Multi");
  EXPECT_EQ(m.material_class, "Multi/Sub-Object");
  EXPECT_FLOAT_EQ(m.ambient.z, 0.3f);
  EXPECT_FLOAT_EQ(m.diffuse.x, 0.4f);
  EXPECT_FLOAT_EQ(m.specular.y, 0.8f);
  EXPECT_FLOAT_EQ(m.shine, 0.25f);
  EXPECT_FLOAT_EQ(m.shine_strength, 0.05f);
  EXPECT_FLOAT_EQ(m.transparency, 0.5f);
  EXPECT_FLOAT_EQ(m.wire_size, 2.f);
  EXPECT_EQ(m.shading, "Blinn");
  EXPECT_FLOAT_EQ(m.xp_falloff, 0.1f);
  EXPECT_FLOAT_EQ(m.self_illum, 0.2f);
  EXPECT_EQ(m.falloff, "In");
  EXPECT_EQ(m.xp_type, "Filter");
  EXPECT_TRUE(m.two_sided && m.soften && m.wire && m.wire_units && m.face_map);
  EXPECT_TRUE(m.has_numsubmtls);
  EXPECT_EQ(m.declared_submaterials, 3);
  ASSERT_EQ(m.submaterials.size(), 2u);
  EXPECT_EQ(m.submaterials[0].index, 0);
  EXPECT_EQ(m.submaterials[1].index, 2);  // gaps are kept as written
  const Map& map = m.submaterials[0].maps.at(0);
  EXPECT_EQ(map.kind, MapKind::kDiffuse);
  EXPECT_EQ(map.name, "Map #1");
  EXPECT_EQ(map.map_class, "Bitmap");
  EXPECT_EQ(map.subno, 1);
  EXPECT_FLOAT_EQ(map.amount, 0.75f);
  EXPECT_TRUE(map.has_bitmap);
  EXPECT_EQ(map.bitmap, "\\\\base\\textures\\wall.tga");
  EXPECT_EQ(map.map_type, "Screen");
  EXPECT_FLOAT_EQ(map.u_offset, 0.1f);
  EXPECT_FLOAT_EQ(map.v_offset, 0.2f);
  EXPECT_FLOAT_EQ(map.u_tiling, 2.f);
  EXPECT_FLOAT_EQ(map.v_tiling, 3.f);
  EXPECT_FLOAT_EQ(map.angle, 0.7854f);
  EXPECT_FLOAT_EQ(map.blur, 1.5f);
  EXPECT_FLOAT_EQ(map.blur_offset, 0.01f);
  EXPECT_FLOAT_EQ(map.noise_amount, 1.25f);
  EXPECT_FLOAT_EQ(map.noise_size, 2.5f);
  EXPECT_EQ(map.noise_level, 4);
  EXPECT_FLOAT_EQ(map.noise_phase, 0.3f);
  EXPECT_EQ(map.bitmap_filter, "Pyramidal");
  const Material& sub2 = m.submaterials[1];
  ASSERT_EQ(sub2.submaterials.size(), 1u);
  EXPECT_EQ(sub2.submaterials[0].name, "Deep");
  const Map& mask = sub2.maps.at(0);
  EXPECT_EQ(mask.kind, MapKind::kOpacity);
  EXPECT_FLOAT_EQ(mask.noise_amount, 0.5f);
  ASSERT_EQ(mask.children.size(), 1u);
  EXPECT_EQ(mask.children[0].kind, MapKind::kGeneric);
  EXPECT_EQ(mask.children[0].bitmap, "inner.png");
  ASSERT_EQ(mask.children[0].children.size(), 1u);
  EXPECT_EQ(mask.children[0].children[0].kind, MapKind::kBump);
  EXPECT_EQ(mask.children[0].children[0].bitmap, "innermost.png");
  const Material& plain = doc.materials[1];
  EXPECT_EQ(plain.index, 1);
  ASSERT_EQ(plain.maps.size(), 8u);
  EXPECT_EQ(plain.maps[0].kind, MapKind::kAmbient);
  EXPECT_EQ(plain.maps[7].kind, MapKind::kRefract);
  EXPECT_FALSE(plain.maps[0].has_bitmap);
}

TEST(AseParser, NumberForms) {
  Diagnostics d("n.ase");
  const Document doc = parse(
      "*SCENE { *SCENE_BACKGROUND_STATIC +1.5 1e400 -1e-400\n*SCENE_AMBIENT_STATIC 1e-50 -0.0 3.4e38\n"
      "*SCENE_FRAMESPEED 25.0000\n}\n",
      d);
  EXPECT_FLOAT_EQ(doc.scene.background.x, 1.5f);
  EXPECT_TRUE(std::isinf(doc.scene.background.y));
  EXPECT_EQ(doc.scene.background.z, 0.f);
  EXPECT_EQ(doc.scene.ambient.x, 0.f);
  EXPECT_FLOAT_EQ(doc.scene.ambient.z, 3.4e38f);
  EXPECT_EQ(doc.scene.frame_speed, 25);  // integers written as floats are accepted
  EXPECT_EQ(asekit::test::count_diag(d, "ase.non-finite"), 1u) << dump(d);
  EXPECT_FALSE(d.has_errors()) << dump(d);
}

TEST(AseParser, MapKindNames) {
  EXPECT_STREQ(to_string(MapKind::kDiffuse), "diffuse");
  EXPECT_STREQ(to_string(MapKind::kShineStrength), "shinestrength");
  EXPECT_STREQ(to_string(MapKind::kFilterColor), "filtercolor");
  EXPECT_STREQ(to_string(MapKind::kGeneric), "generic");
}

const char* kGeom = R"(*3DSMAX_ASCIIEXPORT	200
*GEOMOBJECT {
	*NODE_NAME "Box01"
	*NODE_PARENT "Root"
	*NODE_TM {
		*NODE_NAME "Box01"
		*INHERIT_POS 0 0 1
		*INHERIT_ROT 1 0 0
		*INHERIT_SCL 1 1 1
		*TM_ROW0 1.0000	0.0000	0.0000
		*TM_ROW1 0.0000	0.0000	1.0000
		*TM_ROW2 0.0000	-1.0000	0.0000
		*TM_ROW3 10.0	20.0	30.0
		*TM_POS 10.0	20.0	30.0
		*TM_ROTAXIS -1.0000	0.0000	0.0000
		*TM_ROTANGLE 1.5708
		*TM_SCALE 1.0000	2.0000	3.0000
		*TM_SCALEAXIS 0.0000	1.0000	0.0000
		*TM_SCALEAXISANG 0.5
	}
	*MESH {
		*TIMEVALUE 0
		*MESH_NUMVERTEX 3
		*MESH_NUMFACES 1
		*MESH_VERTEX_LIST {
			*MESH_VERTEX    0	-1.0	-2.0	0.0
			*MESH_VERTEX    1	1.0	-2.0	0.0
			*MESH_VERTEX    2	1e-08	2.5E+1	0.0
		}
		*MESH_FACE_LIST {
			*MESH_FACE    0:    A:    0 B:    1 C:    2 AB:    1 BC:    0 CA:    1	 *MESH_SMOOTHING 1,2,32 	*MESH_MTLID 4
		}
		*MESH_NUMTVERTEX 2
		*MESH_TVERTLIST {
			*MESH_TVERT 0	0.0	0.5	0.0
			*MESH_TVERT 1	1.0	0.25	0.0
		}
		*MESH_NUMTVFACES 1
		*MESH_TFACELIST {
			*MESH_TFACE 0	0	1	1
		}
		*MESH_MAPPINGCHANNEL 2 {
			*MESH_NUMTVERTEX 1
			*MESH_TVERTLIST {
				*MESH_TVERT 0	0.3	0.4	0.5
			}
			*MESH_NUMTVFACES 1
			*MESH_TFACELIST {
				*MESH_TFACE 0	0	0	0
			}
		}
		*MESH_NUMCVERTEX 1
		*MESH_CVERTLIST {
			*MESH_VERTCOL 0	1.0	0.5	0.25
		}
		*MESH_NUMCVFACES 1
		*MESH_CFACELIST {
			*MESH_CFACE 0	0	0	0
		}
		*MESH_NORMALS {
			*MESH_FACENORMAL 0	0.0	0.0	1.0
				*MESH_VERTEXNORMAL 0	0.0	0.1	0.9
				*MESH_VERTEXNORMAL 1	0.0	0.2	0.8
				*MESH_VERTEXNORMAL 2	0.0	0.3	0.7
		}
	}
	*PROP_MOTIONBLUR 1
	*PROP_CASTSHADOW 0
	*PROP_RECVSHADOW 0
	*MATERIAL_REF 3
	*WIREFRAME_COLOR 0.1 0.2 0.3
}
)";

TEST(AseParser, GeomObjectEverything) {
  const Document doc = parse_ok(kGeom);
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.kind, ObjectKind::kGeom);
  EXPECT_EQ(o.name, "Box01");
  EXPECT_TRUE(o.has_parent);
  EXPECT_EQ(o.parent, "Root");
  EXPECT_EQ(o.loc.line, 2u);
  ASSERT_EQ(o.tms.size(), 1u);
  const NodeTm& tm = o.tms[0];
  EXPECT_EQ(tm.node_name, "Box01");
  EXPECT_EQ(tm.inherit_pos[2], 1);
  EXPECT_EQ(tm.inherit_rot[0], 1);
  EXPECT_EQ(tm.inherit_scl[1], 1);
  EXPECT_TRUE(tm.has_row[0] && tm.has_row[1] && tm.has_row[2] && tm.has_row[3]);
  EXPECT_FLOAT_EQ(tm.row[2].y, -1.f);
  EXPECT_FLOAT_EQ(tm.row[3].z, 30.f);
  EXPECT_FLOAT_EQ(tm.pos.y, 20.f);
  EXPECT_FLOAT_EQ(tm.rot_axis.x, -1.f);
  EXPECT_FLOAT_EQ(tm.rot_angle, 1.5708f);
  EXPECT_FLOAT_EQ(tm.scale.z, 3.f);
  EXPECT_FLOAT_EQ(tm.scale_axis.y, 1.f);
  EXPECT_FLOAT_EQ(tm.scale_axis_angle, 0.5f);
  EXPECT_FLOAT_EQ(tm.matrix()[3][0], 10.f);
  ASSERT_TRUE(o.mesh.has_value());
  const Mesh& mesh = *o.mesh;
  EXPECT_EQ(mesh.declared_vertices, 3);
  EXPECT_EQ(mesh.declared_faces, 1);
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_FLOAT_EQ(mesh.vertices[2].x, 1e-08f);
  EXPECT_FLOAT_EQ(mesh.vertices[2].y, 25.f);
  EXPECT_EQ(mesh.vertex_index[1], 1u);
  ASSERT_EQ(mesh.faces.size(), 1u);
  const Face& f = mesh.faces[0];
  EXPECT_EQ(f.v[0], 0u);
  EXPECT_EQ(f.v[1], 1u);
  EXPECT_EQ(f.v[2], 2u);
  EXPECT_TRUE(f.has_edges);
  EXPECT_EQ(f.edge_visible, 0b101);
  EXPECT_EQ(f.smoothing, (1u << 0) | (1u << 1) | (1u << 31));
  EXPECT_EQ(f.mtlid, 4);
  EXPECT_EQ(f.loc.line, 31u);
  EXPECT_EQ(f.loc.column, 4u);
  ASSERT_EQ(mesh.channels.size(), 2u);
  EXPECT_EQ(mesh.channels[0].channel, 1);
  EXPECT_EQ(mesh.channels[0].declared_tverts, 2);
  EXPECT_EQ(mesh.channels[0].declared_tfaces, 1);
  ASSERT_EQ(mesh.channels[0].tverts.size(), 2u);
  EXPECT_FLOAT_EQ(mesh.channels[0].tverts[1].y, 0.25f);
  ASSERT_EQ(mesh.channels[0].tfaces.size(), 1u);
  EXPECT_EQ(mesh.channels[0].tfaces[0].v[2], 1u);
  EXPECT_EQ(mesh.channels[1].channel, 2);
  EXPECT_EQ(mesh.channels[1].declared_tverts, 1);
  EXPECT_FLOAT_EQ(mesh.channels[1].tverts.at(0).z, 0.5f);
  EXPECT_EQ(mesh.channels[1].tfaces.size(), 1u);
  EXPECT_EQ(mesh.declared_cverts, 1);
  EXPECT_EQ(mesh.declared_cfaces, 1);
  ASSERT_EQ(mesh.cverts.size(), 1u);
  EXPECT_FLOAT_EQ(mesh.cverts[0].z, 0.25f);
  EXPECT_EQ(mesh.cfaces.size(), 1u);
  EXPECT_TRUE(mesh.has_normals);
  ASSERT_EQ(mesh.normals.size(), 1u);
  EXPECT_EQ(mesh.normals[0].corner_count, 3);
  EXPECT_EQ(mesh.normals[0].corner_vertex[2], 2u);
  EXPECT_FLOAT_EQ(mesh.normals[0].corner[1].z, 0.8f);
  EXPECT_FLOAT_EQ(mesh.normals[0].normal.z, 1.f);
  EXPECT_EQ(o.prop_motionblur, 1);
  EXPECT_EQ(o.prop_castshadow, 0);
  EXPECT_EQ(o.prop_recvshadow, 0);
  EXPECT_EQ(o.material_ref, 3);
  ASSERT_TRUE(o.wireframe_color.has_value());
  EXPECT_FLOAT_EQ(o.wireframe_color->y, 0.2f);
}

Face one_face(const std::string& line) {
  const std::string text = "*GEOMOBJECT {\n*MESH {\n*MESH_NUMFACES 1\n*MESH_FACE_LIST {\n" + line + "\n}\n}\n}\n";
  const Document doc = parse_ok(text);
  EXPECT_EQ(doc.objects.at(0).mesh->faces.size(), 1u) << line;
  return doc.objects.at(0).mesh->faces.at(0);
}

TEST(AseParser, FaceDialects) {
  // 3ds Max, padded
  Face f = one_face("\t\t\t*MESH_FACE    7:    A:    3 B:    1 C:    2 AB:    1 BC:    1 CA:    0\t *MESH_SMOOTHING 2 \t*MESH_MTLID 1");
  EXPECT_EQ(f.index, 7u);
  EXPECT_EQ(f.v[0], 3u);
  EXPECT_EQ(f.edge_visible, 0b011);
  EXPECT_EQ(f.smoothing, 2u);
  EXPECT_EQ(f.mtlid, 1);
  // tab separated, no edges, empty smoothing
  f = one_face("*MESH_FACE\t0:\tA:\t4\tB:\t5\tC:\t6\t*MESH_SMOOTHING \t*MESH_MTLID 2");
  EXPECT_EQ(f.v[2], 6u);
  EXPECT_FALSE(f.has_edges);
  EXPECT_EQ(f.smoothing, 0u);
  EXPECT_EQ(f.mtlid, 2);
  // no smoothing, no mtlid
  f = one_face("*MESH_FACE 0: A: 1 B: 2 C: 3");
  EXPECT_EQ(f.v[1], 2u);
  EXPECT_EQ(f.mtlid, 0);
  // comma list with a trailing comma
  f = one_face("*MESH_FACE 0: A: 1 B: 2 C: 3 AB: 0 BC: 0 CA: 0 *MESH_SMOOTHING 1,2,5, *MESH_MTLID 0");
  EXPECT_EQ(f.smoothing, 0b10011u);
  EXPECT_TRUE(f.has_edges);
  EXPECT_EQ(f.edge_visible, 0);
  // the lecture's listing: "AB:" with no value
  f = one_face("*MESH_FACE 0: A: 0 B: 1 C: 2 AB:");
  EXPECT_TRUE(f.has_edges);
  EXPECT_EQ(f.edge_visible, 0);
  // glued labels and a separate ':'
  f = one_face("*MESH_FACE 3 : A:9 B:8 C:7 AB:1 BC:1 CA:1");
  EXPECT_EQ(f.index, 3u);
  EXPECT_EQ(f.v[0], 9u);
  EXPECT_EQ(f.v[2], 7u);
  EXPECT_EQ(f.edge_visible, 0b111);
  // smoothing on its own line, CRLF
  f = one_face("*MESH_FACE 0: A: 1 B: 2 C: 3\r\n*MESH_SMOOTHING 3\r\n*MESH_MTLID 5\r");
  EXPECT_EQ(f.smoothing, 4u);
  EXPECT_EQ(f.mtlid, 5);
}

TEST(AseParser, HelperShapeCameraLightGroups) {
  const Document doc = parse_ok(R"(*GROUP "Outer" {
	*HELPEROBJECT {
		*NODE_NAME "Outer"
		*HELPER_CLASS "Dummy"
		*NODE_TM { *NODE_NAME "Outer" }
		*BOUNDINGBOX_MIN -1.0 -2.0 -3.0
		*BOUNDINGBOX_MAX 1.0 2.0 3.0
	}
	*GROUP "Inner" {
		*SHAPEOBJECT {
			*NODE_NAME "Line01"
			*SHAPE_LINECOUNT 1
			*SHAPE_LINE 0 {
				*SHAPE_VERTEXCOUNT 3
				*SHAPE_VERTEX_KNOT 0 0.0 0.0 0.0
				*SHAPE_VERTEX_INTERP 1 1.0 0.0 0.0
				*SHAPE_VERTEX_KNOT 2 1.0 1.0 0.0
				*SHAPE_CLOSED
			}
		}
	}
	*CAMERAOBJECT {
		*NODE_NAME "Camera01"
		*CAMERA_TYPE Target
		*NODE_TM { *NODE_NAME "Camera01" }
		*NODE_TM { *NODE_NAME "Camera01.Target" *TM_ROW3 1 2 3 }
		*CAMERA_SETTINGS {
			*TIMEVALUE 0
			*CAMERA_NEAR 1.0
			*CAMERA_FAR 500.0
			*CAMERA_FOV 0.6
			*CAMERA_TDIST 100.0
		}
		*CAMERA_ANIMATION {
			*CAMERA_SETTINGS { *TIMEVALUE 160 *CAMERA_FOV 0.7 }
			*CAMERA_SETTINGS { *TIMEVALUE 320 *CAMERA_FOV 0.8 }
		}
		*TM_ANIMATION { *NODE_NAME "Camera01" }
		*TM_ANIMATION { *NODE_NAME "Camera01.Target" }
	}
}
*LIGHTOBJECT {
	*NODE_NAME "Omni01"
	*LIGHT_TYPE Omni
	*LIGHT_SHADOWS Mapped
	*LIGHT_USELIGHT 0
	*LIGHT_SPOTSHAPE Rect
	*LIGHT_USEGLOBAL 1
	*LIGHT_ABSMAPBIAS 1
	*LIGHT_OVERSHOOT 1
	*LIGHT_SETTINGS {
		*TIMEVALUE 0
		*LIGHT_COLOR 1.0 0.5 0.25
		*LIGHT_INTENS 2.0
		*LIGHT_ASPECT 1.5
		*LIGHT_HOTSPOT 30.0
		*LIGHT_FALLOFF 40.0
		*LIGHT_TDIST 240.0
		*LIGHT_MAPBIAS 1.0
		*LIGHT_MAPRANGE 4.0
		*LIGHT_MAPSIZE 512
		*LIGHT_RAYBIAS 0.2
	}
	*LIGHT_ANIMATION {
		*LIGHT_SETTINGS { *TIMEVALUE 160 *LIGHT_INTENS 3.0 }
	}
}
)");
  ASSERT_EQ(doc.objects.size(), 4u);
  const Object& h = doc.objects[0];
  EXPECT_EQ(h.kind, ObjectKind::kHelper);
  EXPECT_EQ(h.groups, (std::vector<std::string>{"Outer"}));
  EXPECT_EQ(h.helper_class, "Dummy");
  ASSERT_TRUE(h.bbox_min && h.bbox_max);
  EXPECT_FLOAT_EQ(h.bbox_min->z, -3.f);
  EXPECT_FLOAT_EQ(h.bbox_max->y, 2.f);
  const Object& s = doc.objects[1];
  EXPECT_EQ(s.kind, ObjectKind::kShape);
  EXPECT_EQ(s.groups, (std::vector<std::string>{"Outer", "Inner"}));
  EXPECT_EQ(s.declared_lines, 1);
  ASSERT_EQ(s.lines.size(), 1u);
  EXPECT_TRUE(s.lines[0].closed);
  EXPECT_EQ(s.lines[0].declared_vertices, 3);
  ASSERT_EQ(s.lines[0].points.size(), 3u);
  EXPECT_EQ(s.lines[0].is_knot, (std::vector<bool>{true, false, true}));
  EXPECT_FLOAT_EQ(s.lines[0].points[2].y, 1.f);
  const Object& c = doc.objects[2];
  EXPECT_EQ(c.kind, ObjectKind::kCamera);
  EXPECT_EQ(c.groups, (std::vector<std::string>{"Outer"}));
  EXPECT_EQ(c.camera_type, "Target");
  ASSERT_EQ(c.tms.size(), 2u);
  EXPECT_EQ(c.tms[1].node_name, "Camera01.Target");
  EXPECT_FLOAT_EQ(c.tms[1].row[3].z, 3.f);
  ASSERT_EQ(c.camera.size(), 3u);
  EXPECT_FLOAT_EQ(c.camera[0].near_clip, 1.f);
  EXPECT_FLOAT_EQ(c.camera[0].far_clip, 500.f);
  EXPECT_FLOAT_EQ(c.camera[0].fov, 0.6f);
  EXPECT_FLOAT_EQ(c.camera[0].target_distance, 100.f);
  EXPECT_EQ(c.camera[2].timevalue, 320);
  EXPECT_FLOAT_EQ(c.camera[2].fov, 0.8f);
  ASSERT_EQ(c.tm_animations.size(), 2u);
  EXPECT_EQ(c.tm_animations[1].node_name, "Camera01.Target");
  const Object& l = doc.objects[3];
  EXPECT_EQ(l.kind, ObjectKind::kLight);
  EXPECT_TRUE(l.groups.empty());
  EXPECT_EQ(l.light_type, "Omni");
  EXPECT_EQ(l.light_shadows, "Mapped");
  EXPECT_FALSE(l.light_use);
  EXPECT_EQ(l.light_spotshape, "Rect");
  EXPECT_TRUE(l.light_use_global && l.light_abs_map_bias && l.light_overshoot);
  ASSERT_EQ(l.light.size(), 2u);
  const LightSettings& ls = l.light[0];
  EXPECT_FLOAT_EQ(ls.color.y, 0.5f);
  EXPECT_FLOAT_EQ(ls.intensity, 2.f);
  EXPECT_FLOAT_EQ(ls.aspect, 1.5f);
  EXPECT_FLOAT_EQ(ls.hotspot, 30.f);
  EXPECT_FLOAT_EQ(ls.falloff, 40.f);
  EXPECT_FLOAT_EQ(ls.target_distance, 240.f);
  EXPECT_FLOAT_EQ(ls.map_bias, 1.f);
  EXPECT_FLOAT_EQ(ls.map_range, 4.f);
  EXPECT_EQ(ls.map_size, 512);
  EXPECT_FLOAT_EQ(ls.ray_bias, 0.2f);
  EXPECT_EQ(l.light[1].timevalue, 160);
  EXPECT_FLOAT_EQ(l.light[1].intensity, 3.f);
}

TEST(AseParser, TmAnimationAllTrackKinds) {
  const Document doc = parse_ok(R"(*GEOMOBJECT {
	*NODE_NAME "A"
	*TM_ANIMATION {
		*NODE_NAME "A"
		*CONTROL_POS_TRACK {
			*CONTROL_POS_SAMPLE 0	1.0	2.0	3.0
			*CONTROL_POS_SAMPLE 160	4.0	5.0	6.0
		}
		*CONTROL_ROT_TRACK {
			*CONTROL_ROT_SAMPLE 160	0.0	0.0	1.0	0.5
		}
		*CONTROL_SCALE_TRACK {
			*CONTROL_SCALE_SAMPLE 0 1 1 1 0 0 1 0
		}
		*CONTROL_POS_LINEAR { *CONTROL_POS_KEY 0 1 2 3 }
		*CONTROL_ROT_LINEAR { *CONTROL_ROT_KEY 0 0 0 1 0.25 }
		*CONTROL_SCALE_LINEAR { *CONTROL_SCALE_KEY 0 2 2 2 0 0 1 0 }
		*CONTROL_POS_TCB { *CONTROL_TCB_POS_KEY 0 1 2 3 25 25 25 0 0 }
		*CONTROL_ROT_TCB {
			*CONTROL_TCB_ROT_KEY 0	0.7106	0.4975	0.4975	1.9060	0.0000	0.0000	0.0000	0.0000	0.0000
			*CONTROL_TCB_ROT_KEY 3200	-0.0000	1.0000	0.0000	0.5061	0.0000	0.0000	0.0000	0.0000	0.0000
		}
		*CONTROL_SCALE_TCB { *CONTROL_TCB_SCALE_KEY 0 1 1 1 0 0 1 0 25 25 25 0 0 }
		*CONTROL_POS_BEZIER {
			*CONTROL_BEZIER_POS_KEY 3200	-13.5164	13.6461	191.4953	0.0000	0.0000	0.0000	0.0000	0.0000	0.0000	15
		}
		*CONTROL_SCALE_BEZIER {
			*CONTROL_BEZIER_SCALE_KEY 3200	0.3362	0.3362	0.2954 0.0000	0.0000	1.0000	0.7854	0.0000	0.0000	0.0000	0.0000	0.0000	0.0000	15
		}
	}
}
)");
  const auto& tr = doc.objects.at(0).tm_animations.at(0).tracks;
  ASSERT_EQ(tr.size(), 11u);
  struct Want {
    Channel ch;
    Controller ctl;
    std::uint8_t stride;
    std::size_t keys;
  };
  const Want want[] = {
      {Channel::kPosition, Controller::kSampled, 3, 2}, {Channel::kRotation, Controller::kSampled, 4, 1},
      {Channel::kScale, Controller::kSampled, 7, 1},    {Channel::kPosition, Controller::kLinear, 3, 1},
      {Channel::kRotation, Controller::kLinear, 4, 1},  {Channel::kScale, Controller::kLinear, 7, 1},
      {Channel::kPosition, Controller::kTcb, 8, 1},     {Channel::kRotation, Controller::kTcb, 9, 2},
      {Channel::kScale, Controller::kTcb, 12, 1},       {Channel::kPosition, Controller::kBezier, 10, 1},
      {Channel::kScale, Controller::kBezier, 14, 1},
  };
  for (std::size_t i = 0; i < tr.size(); ++i) {
    SCOPED_TRACE(tr[i].block);
    EXPECT_EQ(tr[i].channel, want[i].ch);
    EXPECT_EQ(tr[i].controller, want[i].ctl);
    EXPECT_EQ(tr[i].stride, want[i].stride);
    EXPECT_EQ(tr[i].key_count(), want[i].keys);
    EXPECT_EQ(tr[i].values.size(), tr[i].key_count() * tr[i].stride);
    EXPECT_EQ(tr[i].key_locs.size(), tr[i].key_count());
  }
  EXPECT_EQ(tr[0].block, "CONTROL_POS_TRACK");
  EXPECT_EQ(tr[0].ticks[1], 160);
  EXPECT_FLOAT_EQ(tr[0].key(1)[2], 6.f);
  EXPECT_EQ(tr[7].ticks[1], 3200);
  EXPECT_FLOAT_EQ(tr[7].key(1)[3], 0.5061f);
  EXPECT_FLOAT_EQ(tr[9].key(0)[9], 15.f);
  EXPECT_FLOAT_EQ(tr[10].key(0)[6], 0.7854f);
  EXPECT_FLOAT_EQ(tr[10].key(0)[13], 15.f);
  EXPECT_EQ(tr[0].key_locs[1].line, 7u);
}

TEST(AseParser, MeshAnimation) {
  const Document doc = parse_ok(R"(*GEOMOBJECT {
	*NODE_NAME "Morph"
	*MESH { *TIMEVALUE 0 *MESH_NUMVERTEX 1 *MESH_VERTEX_LIST {
		*MESH_VERTEX 0 0 0 0
	} }
	*MESH_ANIMATION {
		*MESH {
			*TIMEVALUE 160
			*MESH_NUMVERTEX 1
			*MESH_VERTEX_LIST {
				*MESH_VERTEX 0 1 1 1
			}
		}
		*MESH {
			*TIMEVALUE 320
			*MESH_NUMVERTEX 1
			*MESH_VERTEX_LIST {
				*MESH_VERTEX 0 2 2 2
			}
		}
	}
}
)");
  const Object& o = doc.objects.at(0);
  ASSERT_TRUE(o.mesh);
  ASSERT_EQ(o.mesh_animation.size(), 2u);
  EXPECT_EQ(o.mesh_animation[1].timevalue, 320);
  EXPECT_FLOAT_EQ(o.mesh_animation[1].vertices.at(0).y, 2.f);
}

TEST(AseParser, LooksLikeAse) {
  EXPECT_TRUE(looks_like_ase("*3DSMAX_ASCIIEXPORT\t200\n"));
  EXPECT_TRUE(looks_like_ase("\xEF\xBB\xBF*3DSMAX_ASCIIEXPORT 200"));
  EXPECT_TRUE(looks_like_ase("\n  *COMMENT \"x\"\n*GEOMOBJECT {"));
  std::string le = "\xFF\xFE", be = "\xFE\xFF";
  for (char c : std::string_view("*3DSMAX_ASCIIEXPORT\t200\r\n")) {
    le += c;
    le += '\0';
    be += '\0';
    be += c;
  }
  EXPECT_TRUE(looks_like_ase(le));
  EXPECT_TRUE(looks_like_ase(be));
  EXPECT_FALSE(looks_like_ase("xof 0302txt 0064"));
  EXPECT_FALSE(looks_like_ase(""));
  EXPECT_FALSE(looks_like_ase("*HELLO world"));
  EXPECT_FALSE(looks_like_ase("solid cube\n*GEOMOBJECT"));
}

TEST(AseParser, ProgressIsMonotonicAndEndsAtSize) {
  std::string text = "*3DSMAX_ASCIIEXPORT 200\n*GEOMOBJECT {\n*MESH {\n*MESH_VERTEX_LIST {\n";
  while (text.size() < 3'500'000) text += "*MESH_VERTEX 0 1.0 2.0 3.0\n";
  text += "}\n}\n}\n";
  struct State {
    std::vector<std::size_t> calls;
  } st;
  Diagnostics d("big.ase");
  parse(
      text, d, {}, [](void* u, std::size_t off) { static_cast<State*>(u)->calls.push_back(off); }, &st);
  ASSERT_GE(st.calls.size(), 3u);
  for (std::size_t i = 1; i < st.calls.size(); ++i) EXPECT_GE(st.calls[i], st.calls[i - 1]);
  EXPECT_EQ(st.calls.back(), text.size());
}

TEST(AseParser, MaxListEntriesCapsStorage) {
  std::string text = "*GEOMOBJECT {\n*MESH {\n*MESH_VERTEX_LIST {\n";
  for (int i = 0; i < 100; ++i) text += "*MESH_VERTEX 0 1.0 2.0 3.0\n";
  text += "}\n}\n}\n";
  Diagnostics d("cap.ase");
  ParseOptions opt;
  opt.max_list_entries = 10;
  const Document doc = parse(text, d, opt);
  EXPECT_EQ(doc.objects.at(0).mesh->vertices.size(), 10u);
  EXPECT_NE(find_diag(d, "ase.list-limit"), nullptr);
}

TEST(AseParser, ReentrantAndDocumentOwnsItsStrings) {
  Document doc;
  {
    std::string text = "*GEOMOBJECT { *NODE_NAME \"Owned\" }";
    Diagnostics d;
    doc = parse(text, d);
    text.assign(text.size(), 'x');
  }
  EXPECT_EQ(doc.objects.at(0).name, "Owned");
}

}  // namespace

namespace {

// The same text with every space and tab turned into a vertical tab: a blank
// to the lexer, but outside the exporter's shape, so every line goes through
// the token path. Columns stay the same (one byte for one byte).
std::string token_path_only(std::string s) {
  for (char& c : s) {
    if (c == ' ' || c == '\t') c = '\v';
  }
  return s;
}

void expect_same_loc(const SourceLoc& a, const SourceLoc& b) {
  EXPECT_EQ(a.line, b.line);
  EXPECT_EQ(a.column, b.column);
}

void expect_same_mesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i], b.vertices[i]) << i;
    EXPECT_EQ(a.vertex_index[i], b.vertex_index[i]) << i;
  }
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (std::size_t i = 0; i < a.faces.size(); ++i) {
    const Face& f = a.faces[i];
    const Face& g = b.faces[i];
    EXPECT_EQ(f.index, g.index);
    EXPECT_EQ(f.v[0], g.v[0]);
    EXPECT_EQ(f.v[1], g.v[1]);
    EXPECT_EQ(f.v[2], g.v[2]);
    EXPECT_EQ(f.edge_visible, g.edge_visible) << i;
    EXPECT_EQ(f.has_edges, g.has_edges) << i;
    EXPECT_EQ(f.smoothing, g.smoothing) << i;
    EXPECT_EQ(f.mtlid, g.mtlid) << i;
    expect_same_loc(f.loc, g.loc);
  }
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    ASSERT_EQ(a.channels[c].tverts.size(), b.channels[c].tverts.size());
    for (std::size_t i = 0; i < a.channels[c].tverts.size(); ++i) EXPECT_EQ(a.channels[c].tverts[i], b.channels[c].tverts[i]);
    ASSERT_EQ(a.channels[c].tfaces.size(), b.channels[c].tfaces.size());
    for (std::size_t i = 0; i < a.channels[c].tfaces.size(); ++i) {
      EXPECT_EQ(a.channels[c].tfaces[i].v[2], b.channels[c].tfaces[i].v[2]);
      expect_same_loc(a.channels[c].tfaces[i].loc, b.channels[c].tfaces[i].loc);
    }
  }
  ASSERT_EQ(a.cverts.size(), b.cverts.size());
  for (std::size_t i = 0; i < a.cverts.size(); ++i) EXPECT_EQ(a.cverts[i], b.cverts[i]);
  ASSERT_EQ(a.cfaces.size(), b.cfaces.size());
  for (std::size_t i = 0; i < a.cfaces.size(); ++i) expect_same_loc(a.cfaces[i].loc, b.cfaces[i].loc);
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (std::size_t i = 0; i < a.normals.size(); ++i) {
    const FaceNormals& n = a.normals[i];
    const FaceNormals& m = b.normals[i];
    EXPECT_EQ(n.face, m.face);
    EXPECT_EQ(n.normal, m.normal);
    ASSERT_EQ(n.corner_count, m.corner_count) << i;
    for (int k = 0; k < n.corner_count; ++k) {
      EXPECT_EQ(n.corner_vertex[k], m.corner_vertex[k]);
      EXPECT_EQ(n.corner[k], m.corner[k]);
    }
    expect_same_loc(n.loc, m.loc);
  }
}

void expect_same_parse(const std::string& text) {
  Diagnostics da("mem.ase"), db("mem.ase");
  const Document a = parse(text, da);
  const Document b = parse(token_path_only(text), db);
  EXPECT_EQ(dump(da), dump(db));
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t o = 0; o < a.objects.size(); ++o) {
    ASSERT_EQ(a.objects[o].mesh.has_value(), b.objects[o].mesh.has_value());
    if (a.objects[o].mesh) expect_same_mesh(*a.objects[o].mesh, *b.objects[o].mesh);
    ASSERT_EQ(a.objects[o].tm_animations.size(), b.objects[o].tm_animations.size());
    for (std::size_t t = 0; t < a.objects[o].tm_animations.size(); ++t) {
      const auto& ta = a.objects[o].tm_animations[t].tracks;
      const auto& tb = b.objects[o].tm_animations[t].tracks;
      ASSERT_EQ(ta.size(), tb.size());
      for (std::size_t k = 0; k < ta.size(); ++k) {
        EXPECT_EQ(ta[k].ticks, tb[k].ticks);
        EXPECT_EQ(ta[k].values, tb[k].values);
        ASSERT_EQ(ta[k].key_locs.size(), tb[k].key_locs.size());
        for (std::size_t i = 0; i < ta[k].key_locs.size(); ++i) expect_same_loc(ta[k].key_locs[i], tb[k].key_locs[i]);
      }
    }
  }
}

}  // namespace

// The hot list lines are read straight from the bytes when they have the
// exporter's shape; what that reads must be what the token path reads, line
// for line, also when odd lines are mixed in (the fast path then gives way).
TEST(AseParser, FixedShapeFastPathMatchesTokenPath) {
  const std::string mesh =
      "*GEOMOBJECT {\n\t*MESH {\n\t\t*MESH_NUMVERTEX 4\n\t\t*MESH_NUMFACES 4\n"
      "\t\t*MESH_VERTEX_LIST {\n"
      "\t\t\t*MESH_VERTEX    0\t0.3224\t19.4919\t-36.0913\n"
      "\t\t\t*MESH_VERTEX    1\t1.5e1\t-0.0000\t7\n"          // exponent: token path
      "\t\t\t*MESH_VERTEX 2:\t123456.7\t0.12345678\t-16777216\r\n"  // long numbers, CRLF
      "\t\t\t*MESH_VERTEX    3\t1\t2\t3 extra\n"               // trailing junk is skipped
      "\t\t}\n"
      "\t\t*MESH_FACE_LIST {\n"
      "\t\t\t*MESH_FACE    0:    A:    0 B:    1 C:    2 AB:    1 BC:    1 CA:    0\t *MESH_SMOOTHING 1 \t*MESH_MTLID 3\n"
      "\t\t\t*MESH_FACE 1: A:0 B:1 C:3 *MESH_SMOOTHING 2,5, *MESH_MTLID -1\n"  // glued labels
      "\t\t\t*MESH_FACE 2: C: 2 A: 1 B: 0 CA: 1\n"
      "\t\t\t*MESH_SMOOTHING 4\n"
      "\t\t\t*MESH_MTLID 2\n"
      "\t\t\t*MESH_FACE 3: A: 3 B: 2 C: 1 *MESH_SMOOTHING *MESH_MTLID 0\n"
      "\t\t}\n"
      "\t\t*MESH_NUMTVERTEX 2\n\t\t*MESH_TVERTLIST {\n"
      "\t\t\t*MESH_TVERT 0\t0.5\t0.25\t0.0\n\t\t\t*MESH_TVERT 1\t0.75\t1.0\n\t\t}\n"
      "\t\t*MESH_NUMTVFACES 1\n\t\t*MESH_TFACELIST {\n\t\t\t*MESH_TFACE 0\t0\t1\t1\n\t\t}\n"
      "\t\t*MESH_NUMCVERTEX 1\n\t\t*MESH_CVERTLIST {\n\t\t\t*MESH_VERTCOL 0\t1.0\t0.5\t0.25\n\t\t}\n"
      "\t\t*MESH_NUMCVFACES 1\n\t\t*MESH_CFACELIST {\n\t\t\t*MESH_CFACE 0\t0\t0\t0\n\t\t}\n"
      "\t\t*MESH_NORMALS {\n"
      "\t\t\t*MESH_FACENORMAL 0\t0.0\t0.0\t1.0\n"
      "\t\t\t\t*MESH_VERTEXNORMAL 0\t0.0\t0.0\t1.0\n"
      "\t\t\t\t*MESH_VERTEXNORMAL 1\t0.0\t1e0\t0.0\n"
      "\t\t\t\t*MESH_VERTEXNORMAL 2\t1.0\t0.0\t0.0\n"
      "\t\t\t*MESH_FACENORMAL 1\t0.0\t-1.0\t0.0\n"
      "\t\t\t\t*MESH_VERTEXNORMAL 3\t0.5\t0.5\t0.5\n"
      "\t\t}\n\t}\n"
      "\t*TM_ANIMATION {\n\t\t*NODE_NAME \"n\"\n\t\t*CONTROL_ROT_TRACK {\n"
      "\t\t\t*CONTROL_ROT_SAMPLE 0\t-0.0014\t-0.0015\t1.0000\t1.5410\n"
      "\t\t\t*CONTROL_ROT_SAMPLE 800\t0.9256\t0.0267\t0.3775\t0.0052\n"
      "\t\t\t*CONTROL_ROT_SAMPLE -160\t1\t2\t3\t4 5\n"
      "\t\t\t*CONTROL_ROT_SAMPLE 2400\t1\t2\t3\n"           // short: reported, dropped
      "\t\t\t*CONTROL_ROT_SAMPLE 3200\t0.5\t0.5\t0.5\t0.5\n"
      "\t\t}\n\t}\n}\n";
  expect_same_parse(mesh);
  // Cut anywhere, the two paths still agree (truncation diagnostics included).
  for (std::size_t n = 0; n < mesh.size(); n += 7) expect_same_parse(mesh.substr(0, n));

  Diagnostics d("mem.ase");
  const Document doc = parse(mesh, d);
  ASSERT_EQ(doc.objects.size(), 1u);
  const Mesh& m = *doc.objects[0].mesh;
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.vertices[0], Vec3(0.3224f, 19.4919f, -36.0913f));
  ASSERT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.faces[0].smoothing, 1u);
  EXPECT_EQ(m.faces[0].mtlid, 3);
  EXPECT_EQ(m.faces[0].edge_visible, 3u);
  EXPECT_EQ(m.faces[0].loc.line, 12u);
  EXPECT_EQ(m.faces[0].loc.column, 4u);
  EXPECT_EQ(m.faces[2].smoothing, 8u);
  const Track& tr = doc.objects[0].tm_animations.at(0).tracks.at(0);
  EXPECT_EQ(tr.ticks, (std::vector<std::int32_t>{0, 800, -160, 3200}));
  EXPECT_EQ(tr.key_locs.at(1).line, 49u);
  EXPECT_EQ(tr.key_locs.at(1).column, 4u);
}
