#include "libgeom/cad/discrete_wall.hpp"

#include <gmsh.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/mesh/mesher.hpp"
#include "libgeom/mesh/msh_io.hpp"

namespace gisim::geom {

namespace {

/// Signed volume enclosed by triangles (divergence theorem) [m^3]; triangles given as global
/// node indices into `nodes`, each with a sign that orients it outward.
double enclosed_volume(const Points3& nodes, const std::vector<std::pair<const Triangles*, double>>& parts) {
  double v = 0;
  for (const auto& [tris, sign] : parts)
    for (long f = 0; f < tris->rows(); ++f) {
      const Eigen::Vector3d a = nodes.row((*tris)(f, 0)), b = nodes.row((*tris)(f, 1)), c = nodes.row((*tris)(f, 2));
      v += sign * a.dot(b.cross(c)) / 6.0;
    }
  return v;
}

/// The tets of the prisms between a shell (node indices bottom_offset + faces) and its offset
/// (top_offset + faces), three per prism, split by Dompierre et al.'s rule (1999, "How to
/// subdivide pyramids, prisms and hexahedra into tetrahedra"): every quadrilateral side is cut by
/// the diagonal through its lowest-numbered node, which both prisms sharing it agree on, so the
/// tets conform without a mesher; and the layer gets no slivers, which a Delaunay mesher makes
/// between two shells whose nodes sit right above each other.
Tets prism_tets(const Triangles& faces, int bottom_offset, int top_offset) {
  // Prism nodes 0-2 bottom, 3-5 top (3 above 0); each row maps node k to the first slot, keeping
  // the prism's orientation-free symmetry.
  static constexpr int kRotation[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3}, {2, 0, 1, 5, 3, 4},
                                          {3, 5, 4, 0, 2, 1}, {4, 3, 5, 1, 0, 2}, {5, 4, 3, 2, 1, 0}};
  Tets tets(3 * faces.rows(), 4);
  for (long f = 0; f < faces.rows(); ++f) {
    std::array<int, 6> node{};
    for (int k = 0; k < 3; ++k) node[k] = bottom_offset + faces(f, k), node[k + 3] = top_offset + faces(f, k);
    const int lowest = static_cast<int>(std::min_element(node.begin(), node.end()) - node.begin());
    std::array<int, 6> v{};
    for (int k = 0; k < 6; ++k) v[k] = node[kRotation[lowest][k]];
    if (std::min(v[1], v[5]) < std::min(v[2], v[4])) {
      tets.row(3 * f) << v[0], v[1], v[2], v[5];
      tets.row(3 * f + 1) << v[0], v[1], v[5], v[4];
    } else {
      tets.row(3 * f) << v[0], v[1], v[2], v[4];
      tets.row(3 * f + 1) << v[0], v[4], v[2], v[5];
    }
    tets.row(3 * f + 2) << v[0], v[4], v[5], v[3];
  }
  return tets;
}

Triangles shifted(const Triangles& t, int offset) {
  Triangles out = t;
  out.array() += offset;
  return out;
}

}  // namespace

CadModel build_discrete_wall(const WallShells& shells, const std::vector<std::string>& end_names, double disc_edge) {
  if (end_names.size() != shells.ends.size()) throw std::logic_error("build_discrete_wall: one name per end is needed");
  const long n = shells.cavity.vertices.rows();
  // Global nodes: cavity 0..n-1, interface n..2n-1, outer 2n..3n-1, then each disc's interior.
  Points3 nodes(3 * n, 3);
  nodes << shells.cavity.vertices, shells.interface.vertices, shells.outer.vertices;
  std::vector<Disc> discs;
  std::vector<long> disc_base;
  for (const auto& end : shells.ends) {
    discs.push_back(end_disc(end.loop, shells.cavity.vertices, end.outward_normal, disc_edge));
    disc_base.push_back(nodes.rows());
    Points3 grown(nodes.rows() + discs.back().interior.rows(), 3);
    grown << nodes, discs.back().interior;
    nodes = grown;
  }
  // Disc faces index cavity vertices (< n) and then their own interior (>= n): move the latter.
  std::vector<Triangles> disc_faces;
  for (std::size_t e = 0; e < discs.size(); ++e) {
    Triangles t = discs[e].faces;
    for (long f = 0; f < t.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if (t(f, k) >= n) t(f, k) += static_cast<int>(disc_base[e] - n);
    disc_faces.push_back(t);
  }
  const int ni = static_cast<int>(n);
  std::vector<Triangles> cm_rings, lm_rings;
  for (const auto& end : shells.ends) {
    cm_rings.push_back(end_ring(end.loop, 0, ni, nodes, end.outward_normal));
    lm_rings.push_back(end_ring(end.loop, ni, 2 * ni, nodes, end.outward_normal));
  }
  // A prism whose tets disagree in orientation is twisted: the offset there moved one corner
  // past another, which no split mends.
  const std::array<Tets, 2> layer_tets{prism_tets(shells.cavity.faces, 0, ni),
                                       prism_tets(shells.cavity.faces, ni, 2 * ni)};
  for (int layer = 0; layer < 2; ++layer) {
    const Tets& tets = layer_tets[layer];
    const int bottom = layer * ni;
    for (long f = 0; f < shells.cavity.faces.rows(); ++f) {
      int positive = 0;
      for (int k = 0; k < 3; ++k) {
        const auto& t = tets.row(3 * f + k);
        positive += tet_signed_volume(nodes.row(t(0)), nodes.row(t(1)), nodes.row(t(2)), nodes.row(t(3))) > 0;
      }
      if (positive != 0 && positive != 3) {
        const Eigen::Vector3d c = nodes.row(bottom + shells.cavity.faces(f, 0));
        std::ostringstream m;
        m << "the wall's " << (bottom == 0 ? "CM" : "LM") << " layer twists near (" << c.x() << ", " << c.y() << ", "
          << c.z() << ") m: the cavity surface turns there too sharply for the wall's thickness";
        throw std::runtime_error(m.str());
      }
    }
  }
  const Triangles cavity = shells.cavity.faces, interface = shifted(shells.cavity.faces, ni),
                  outer = shifted(shells.cavity.faces, 2 * ni);

  CadModel cad;
  gmsh_call("building the discrete wall model", [&] {
    gmsh::model::add(gmsh_model_name(ModelKind::stomach));
    gmsh::model::setCurrent(gmsh_model_name(ModelKind::stomach));
    auto tags = [](long first, long count) {
      std::vector<std::size_t> t(static_cast<std::size_t>(count));
      for (long i = 0; i < count; ++i) t[i] = static_cast<std::size_t>(first + i + 1);
      return t;
    };
    auto coords = [&](const std::vector<std::size_t>& node_tags) {
      std::vector<double> xyz;
      for (std::size_t t : node_tags)
        for (int c = 0; c < 3; ++c) xyz.push_back(nodes(static_cast<long>(t) - 1, c));
      return xyz;
    };
    std::size_t next_element = 1;
    // Rows of 0-based node indices as Gmsh elements of `type` (2: triangle, 4: tet) in `entity`.
    auto add_elements = [&](int entity, int type, const auto& rows) {
      std::vector<std::size_t> element_tags, node_tags;
      for (long e = 0; e < rows.rows(); ++e) {
        element_tags.push_back(next_element++);
        for (long k = 0; k < rows.cols(); ++k) node_tags.push_back(static_cast<std::size_t>(rows(e, k)) + 1);
      }
      gmsh::model::mesh::addElementsByType(entity, type, element_tags, node_tags);
    };
    auto add_triangles = [&](int surface, const Triangles& t) { add_elements(surface, 2, t); };
    // The loops: each shell's end loop is a closed discrete curve shared by the shell and the rings.
    std::vector<std::array<int, 3>> loop_curves;  // per end: cavity, interface, outer
    std::vector<char> on_curve(static_cast<std::size_t>(3 * n), 0);
    for (const auto& end : shells.ends) {
      std::array<int, 3> curves{};
      for (int layer = 0; layer < 3; ++layer) {
        curves[layer] = gmsh::model::addDiscreteEntity(1);
        std::vector<std::size_t> node_tags, line_tags, line_nodes;
        const std::size_t m = end.loop.size();
        for (std::size_t k = 0; k < m; ++k) {
          const long id = layer * n + end.loop[k];
          node_tags.push_back(static_cast<std::size_t>(id) + 1);
          on_curve[id] = 1;
          line_tags.push_back(next_element++);
          line_nodes.push_back(static_cast<std::size_t>(id) + 1);
          line_nodes.push_back(static_cast<std::size_t>(layer * n + end.loop[(k + 1) % m]) + 1);
        }
        gmsh::model::mesh::addNodes(1, curves[layer], node_tags, coords(node_tags));
        gmsh::model::mesh::addElementsByType(curves[layer], 1, line_tags, line_nodes);
      }
      loop_curves.push_back(curves);
    }
    auto shell_surface = [&](int layer, const Triangles& t) {
      std::vector<int> boundary;
      for (const auto& c : loop_curves) boundary.push_back(c[layer]);
      const int surface = gmsh::model::addDiscreteEntity(2, -1, boundary);
      std::vector<std::size_t> node_tags;
      for (long i = layer * n; i < (layer + 1) * n; ++i)
        if (!on_curve[i]) node_tags.push_back(static_cast<std::size_t>(i) + 1);
      gmsh::model::mesh::addNodes(2, surface, node_tags, coords(node_tags));
      add_triangles(surface, t);
      return surface;
    };
    const int s_cavity = shell_surface(0, cavity), s_interface = shell_surface(1, interface),
              s_outer = shell_surface(2, outer);
    std::vector<int> cm_boundary{s_cavity, s_interface}, lm_boundary{s_interface, s_outer}, caps;
    for (std::size_t e = 0; e < shells.ends.size(); ++e) {
      const int cm_ring = gmsh::model::addDiscreteEntity(2, -1, {loop_curves[e][0], loop_curves[e][1]});
      add_triangles(cm_ring, cm_rings[e]);
      const int lm_ring = gmsh::model::addDiscreteEntity(2, -1, {loop_curves[e][1], loop_curves[e][2]});
      add_triangles(lm_ring, lm_rings[e]);
      const int cap = gmsh::model::addDiscreteEntity(2, -1, {loop_curves[e][0]});
      const std::vector<std::size_t> interior = tags(disc_base[e], discs[e].interior.rows());
      gmsh::model::mesh::addNodes(2, cap, interior, coords(interior));
      add_triangles(cap, disc_faces[e]);
      cm_boundary.push_back(cm_ring);
      lm_boundary.push_back(lm_ring);
      caps.push_back(cap);
      cad.surfaces.push_back({end_names[e], {cm_ring, lm_ring}});
    }
    auto add_tets = [&](int volume, const Tets& t) { add_elements(volume, 4, t); };
    const int cm = gmsh::model::addDiscreteEntity(3, -1, cm_boundary);
    add_tets(cm, layer_tets[0]);
    const int lm = gmsh::model::addDiscreteEntity(3, -1, lm_boundary);
    add_tets(lm, layer_tets[1]);
    cad.regions = {{"CM", {cm}}, {"LM", {lm}}};
    cad.surfaces.insert(cad.surfaces.begin(),
                        {{"cavity", {s_cavity}}, {"CM_LM_interface", {s_interface}}, {"outer", {s_outer}}});
    cad.surfaces.push_back({"cavity_end", caps});
  });

  // Volumes from the triangles, each part oriented out of the body it bounds.
  std::vector<std::pair<const Triangles*, double>> cm_parts{{&cavity, -1.0}, {&interface, 1.0}},
      lm_parts{{&interface, -1.0}, {&outer, 1.0}}, fluid_parts{{&cavity, 1.0}};
  for (std::size_t e = 0; e < shells.ends.size(); ++e) {
    cm_parts.push_back({&cm_rings[e], 1.0});
    lm_parts.push_back({&lm_rings[e], 1.0});
    fluid_parts.push_back({&disc_faces[e], 1.0});
  }
  cad.region_volumes = {enclosed_volume(nodes, cm_parts), enclosed_volume(nodes, lm_parts)};
  cad.cavity_volume = enclosed_volume(nodes, fluid_parts);
  return cad;
}

TetMesh mesh_discrete_wall(const CadModel& cad) {
  gmsh_call("naming the discrete wall's groups", [&] { add_physical_groups(cad); });
  return tet_mesh_of_current_model("gisim imported stomach wall");
}

}  // namespace gisim::geom
