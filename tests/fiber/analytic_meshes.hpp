#pragma once
// Test shapes with known fiber fields, built with the Gmsh C++ API: a thick straight tube and a
// quarter torus, each with an inner circular-muscle layer "CM" and an outer longitudinal layer
// "LM", the surfaces stomach-geom names ("cavity", "CM_LM_interface", "outer", plus "end_caps"),
// a matching planes.json (14 planes) and a guide-curve file. Files are cached in `dir`.

#include <string>

namespace gisim::fiber::test {

struct WallShape {
  double inner_radius = 0.020;       // cavity [m]
  double interface_radius = 0.0235;  // CM / LM [m]
  double outer_radius = 0.027;       // [m]
  double mesh_size = 0.0025;         // [m]
};

struct TubeShape : WallShape {
  double length = 0.10;  // along +z from z = 0 [m]
};

struct TorusShape : WallShape {
  double major_radius = 0.10;         // centerline circle about the z axis, in the x-y plane [m]
  double sweep = 1.5707963267948966;  // from the +x axis toward +y [rad]
};

struct MeshFiles {
  std::string mesh, planes, guide_curves;
};

/// Meshes a tube (with_lm = false: only CM gets a physical group) and writes its files under dir.
MeshFiles tube_files(const std::string& dir, const TubeShape& shape, bool with_lm = true);
/// Meshes a quarter torus and writes its files under dir.
MeshFiles torus_files(const std::string& dir, const TorusShape& shape);

/// 14 planes normal to the tube axis at z = L k / 15, k = 1..14.
double tube_plane_z(const TubeShape& shape, int k);

/// Writes a guide-curve file of `count` curves at equally spaced angles starting at
/// `first_angle_deg`, each through arc fractions 0.02 and 0.98 and planes 1..14.
void write_guide_curves(const std::string& path, int count, double first_angle_deg, double spacing_deg);

/// The default fiber parameters of the repository (data/fibers.json).
std::string default_params();
/// Folder for this test binary's files (created).
std::string work_dir();

}  // namespace gisim::fiber::test
