#include "libgeom/mesh/msh_io.hpp"

#include <gmsh.h>

#include <filesystem>
#include <stdexcept>
#include <unordered_map>

#include "libgeom/cad/gmsh_session.hpp"
#include "libgeom/mesh/msh_precheck.hpp"

namespace gisim::geom {

namespace {

struct NamedGroup {
  std::string name;
  std::vector<int> entities;
};

std::vector<NamedGroup> named_groups(int dim) {
  std::vector<NamedGroup> groups;
  gmsh::vectorpair dim_tags;
  gmsh::model::getPhysicalGroups(dim_tags, dim);
  for (const auto& [d, tag] : dim_tags) {
    NamedGroup g;
    gmsh::model::getPhysicalName(d, tag, g.name);
    if (g.name.empty()) g.name = "group_" + std::to_string(tag);
    gmsh::model::getEntitiesForPhysicalGroup(d, tag, g.entities);
    groups.push_back(std::move(g));
  }
  return groups;
}

}  // namespace

TetMesh read_msh(const std::string& path) {
  std::error_code ec;  // an over-long name or a symlink loop is an answer, not an exception
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(
        path + ": mesh file does not exist or is not a regular file" +
        (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : std::string()));
  precheck_msh(path);  // Gmsh's parser crashes on some malformed files without an error
  GmshSession session(0);
  gmsh_call(path, [&] { gmsh::open(path); });
  return tet_mesh_of_current_model(path);
}

TetMesh tet_mesh_of_current_model(const std::string& source) {
  TetMesh mesh;
  gmsh_call(source, [&] {
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
    if (coords.size() != 3 * node_tags.size())
      throw std::runtime_error(source + ": node coordinate count does not match node count");
    std::unordered_map<std::size_t, int> index_of_tag;
    index_of_tag.reserve(node_tags.size());
    mesh.nodes.resize(static_cast<long>(node_tags.size()), 3);
    for (std::size_t i = 0; i < node_tags.size(); ++i) {
      index_of_tag[node_tags[i]] = static_cast<int>(i);
      for (int k = 0; k < 3; ++k) mesh.nodes(static_cast<long>(i), k) = coords[3 * i + k];
    }
    auto node_index = [&](std::size_t tag) {
      auto it = index_of_tag.find(tag);
      if (it == index_of_tag.end())
        throw std::runtime_error(source + ": element references unknown node tag " + std::to_string(tag));
      return it->second;
    };

    const auto volumes = named_groups(3);
    if (volumes.empty()) throw std::runtime_error(source + ": no named 3D physical groups (mesh regions)");
    std::vector<std::array<int, 4>> tets;
    std::vector<int> tet_region;
    std::unordered_map<std::size_t, bool> seen_tet;
    for (std::size_t r = 0; r < volumes.size(); ++r) {
      mesh.region_names.push_back(volumes[r].name);
      for (int entity : volumes[r].entities) {
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> tags, nodes;
        gmsh::model::mesh::getElements(types, tags, nodes, 3, entity);
        for (std::size_t t = 0; t < types.size(); ++t) {
          if (types[t] != 4)
            throw std::runtime_error(source + ": region '" + volumes[r].name + "' holds element type " +
                                     std::to_string(types[t]) + "; only linear tetrahedra (4) are allowed");
          for (std::size_t e = 0; e < tags[t].size(); ++e) {
            if (seen_tet.count(tags[t][e])) continue;  // an entity in two groups: first name wins
            seen_tet[tags[t][e]] = true;
            std::array<int, 4> tet{};
            for (int k = 0; k < 4; ++k) tet[k] = node_index(nodes[t][4 * e + k]);
            tets.push_back(tet);
            tet_region.push_back(static_cast<int>(r));
          }
        }
      }
    }

    const auto surfaces = named_groups(2);
    std::vector<std::array<int, 3>> tris;
    std::vector<int> tri_surface;
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
      mesh.surface_names.push_back(surfaces[s].name);
      for (int entity : surfaces[s].entities) {
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> tags, nodes;
        gmsh::model::mesh::getElements(types, tags, nodes, 2, entity);
        for (std::size_t t = 0; t < types.size(); ++t) {
          if (types[t] != 2) continue;
          for (std::size_t e = 0; e < tags[t].size(); ++e) {
            tris.push_back(
                {node_index(nodes[t][3 * e]), node_index(nodes[t][3 * e + 1]), node_index(nodes[t][3 * e + 2])});
            tri_surface.push_back(static_cast<int>(s));
          }
        }
      }
    }

    mesh.tets.resize(static_cast<long>(tets.size()), 4);
    mesh.tet_region.resize(static_cast<long>(tets.size()));
    for (std::size_t e = 0; e < tets.size(); ++e) {
      for (int k = 0; k < 4; ++k) mesh.tets(static_cast<long>(e), k) = tets[e][k];
      mesh.tet_region(static_cast<long>(e)) = tet_region[e];
    }
    mesh.tris.resize(static_cast<long>(tris.size()), 3);
    mesh.tri_surface.resize(static_cast<long>(tris.size()));
    for (std::size_t t = 0; t < tris.size(); ++t) {
      for (int k = 0; k < 3; ++k) mesh.tris(static_cast<long>(t), k) = tris[t][k];
      mesh.tri_surface(static_cast<long>(t)) = tri_surface[t];
    }
  });
  validate_tet_mesh(mesh, source);
  orient_tets(mesh, source);
  return mesh;
}

}  // namespace gisim::geom
