#include "libgeom/io/surface_io.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "libgeom/core/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace gisim::geom {

namespace {

struct ExactPoint {
  double x, y, z;
  bool operator==(const ExactPoint& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct ExactPointHash {
  std::size_t operator()(const ExactPoint& p) const {
    const std::hash<double> h;
    std::size_t seed = h(p.x);
    seed ^= h(p.y) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
    seed ^= h(p.z) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
    return seed;
  }
};

// -0.0 and +0.0 compare equal but hash differently; adding +0.0 turns -0.0 into +0.0.
ExactPoint weld_key(const aiVector3D& v) {
  return {static_cast<double>(v.x) + 0.0, static_cast<double>(v.y) + 0.0, static_cast<double>(v.z) + 0.0};
}

std::string assimp_exporter_id(const std::string& path, const std::string& format) {
  if (format == "stl") return "stlb";
  if (format == "stl-ascii") return "stl";
  if (format == "obj") return "objnomtl";  // "obj" would also write a .mtl file beside it
  if (format == "ply") return "plyb";
  throw std::runtime_error(path + ": unknown surface format '" + format + "'; allowed: stl, stl-ascii, obj, ply");
}

}  // namespace

void validate_surface(const TriSurface& surface, const std::string& source) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(source + ": " + what); };
  const long n = surface.vertices.rows();
  if (surface.faces.rows() == 0) fail("surface has no triangles");
  for (long i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(surface.vertices(i, k))) {
        std::ostringstream s;
        s << "vertex " << i << " has a non-finite coordinate " << surface.vertices(i, k);
        fail(s.str());
      }
  for (long f = 0; f < surface.faces.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = surface.faces(f, k);
      if (v < 0 || v >= n) {
        std::ostringstream s;
        s << "face " << f << " has vertex index " << v << ", allowed 0.." << n - 1;
        fail(s.str());
      }
    }
    const int a = surface.faces(f, 0), b = surface.faces(f, 1), c = surface.faces(f, 2);
    if (a == b || b == c || a == c) {
      std::ostringstream s;
      s << "face " << f << " is degenerate: vertex indices " << a << ", " << b << ", " << c;
      fail(s.str());
    }
  }
}

std::string surface_format_from_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl" || ext == ".obj" || ext == ".ply") return ext.substr(1);
  throw std::runtime_error(path + ": cannot tell the surface format from extension '" + ext +
                           "'; allowed: .stl, .obj, .ply");
}

void write_surface(const std::string& path, const TriSurface& surface, const std::string& format) {
  const std::string exporter_id = assimp_exporter_id(path, format);
  validate_surface(surface, path);
  const long n = surface.vertices.rows();
  const long k = surface.faces.rows();
  if (n > std::numeric_limits<unsigned>::max() || k > std::numeric_limits<unsigned>::max())
    throw std::runtime_error(path + ": surface too large for assimp (32-bit counts)");

  // aiScene's destructor frees everything below, so every part is allocated with new.
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh& mesh = *scene.mMeshes[0];
  mesh.mMaterialIndex = 0;
  mesh.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh.mNumVertices = static_cast<unsigned>(n);
  mesh.mVertices = new aiVector3D[n];
  for (long i = 0; i < n; ++i) {
    const float x = static_cast<float>(surface.vertices(i, 0));
    const float y = static_cast<float>(surface.vertices(i, 1));
    const float z = static_cast<float>(surface.vertices(i, 2));
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw std::runtime_error(path + ": vertex " + std::to_string(i) +
                               " does not fit in 32-bit floats, which all surface formats use");
    mesh.mVertices[i] = aiVector3D(x, y, z);
  }
  mesh.mNumFaces = static_cast<unsigned>(k);
  mesh.mFaces = new aiFace[k];
  for (long f = 0; f < k; ++f) {
    mesh.mFaces[f].mNumIndices = 3;
    mesh.mFaces[f].mIndices = new unsigned[3];
    for (int c = 0; c < 3; ++c) mesh.mFaces[f].mIndices[c] = static_cast<unsigned>(surface.faces(f, c));
  }

  core::write_file_atomically(path, [&](const std::string& temporary) {
    Assimp::Exporter exporter;
    if (exporter.Export(&scene, exporter_id, temporary) != aiReturn_SUCCESS)
      throw std::runtime_error(path + ": cannot write surface: assimp exporter '" + exporter_id +
                               "' failed: " + exporter.GetErrorString());
  });
}

TriSurface read_surface(const std::string& path) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ": " + what); };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail("file does not exist or is not a regular file");
  if (std::filesystem::file_size(path, ec) == 0) fail("file is empty");

  Assimp::Importer importer;
  // ValidateDataStructure runs before the other steps, so a malformed scene is rejected before
  // Triangulate or PreTransformVertices (which applies node transforms) index into it.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (scene == nullptr) fail(std::string("cannot read surface: ") + importer.GetErrorString());
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail("file holds an incomplete scene");
  if (scene->mNumMeshes == 0 || scene->mMeshes == nullptr) fail("file holds no mesh");

  std::vector<int> weld_of;  // merged assimp vertex -> welded vertex
  std::vector<ExactPoint> welded;
  std::unordered_map<ExactPoint, int, ExactPointHash> welded_index;
  std::vector<std::array<int, 3>> faces;
  long vertex_offset = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (mesh == nullptr || (mesh->mNumVertices > 0 && mesh->mVertices == nullptr) ||
        (mesh->mNumFaces > 0 && mesh->mFaces == nullptr))
      fail("mesh " + std::to_string(m) + " is malformed");
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& v = mesh->mVertices[i];
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        std::ostringstream s;
        s << "vertex " << vertex_offset + i << " has a non-finite coordinate (" << v.x << ", " << v.y << ", " << v.z
          << ")";
        fail(s.str());
      }
      const auto [it, inserted] = welded_index.emplace(weld_key(v), static_cast<int>(welded.size()));
      if (inserted) welded.push_back(it->first);
      weld_of.push_back(it->second);
    }
    const long vertex_end = vertex_offset + mesh->mNumVertices;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3 || face.mIndices == nullptr)
        fail("mesh " + std::to_string(m) + " primitive " + std::to_string(f) + " has " +
             std::to_string(face.mNumIndices) + " vertices; only triangles and polygons are allowed");
      std::array<int, 3> tri{};
      for (int c = 0; c < 3; ++c) {
        const long v = vertex_offset + static_cast<long>(face.mIndices[c]);
        if (v >= vertex_end) {
          std::ostringstream s;
          s << "face " << faces.size() << " has vertex index " << v << ", allowed " << vertex_offset << ".."
            << vertex_end - 1;
          fail(s.str());
        }
        tri[c] = weld_of[v];
      }
      faces.push_back(tri);
    }
    vertex_offset = vertex_end;
  }
  if (faces.empty()) fail("file holds no triangles");

  // Compact to the vertices the faces use, in the order of their first welded occurrence.
  std::vector<int> new_index(welded.size(), -1);
  for (const auto& tri : faces)
    for (int v : tri) new_index[v] = 0;
  int used = 0;
  for (int& idx : new_index)
    if (idx == 0) idx = used++;
  TriSurface surface;
  surface.vertices.resize(used, 3);
  for (std::size_t v = 0; v < welded.size(); ++v)
    if (new_index[v] >= 0) surface.vertices.row(new_index[v]) << welded[v].x, welded[v].y, welded[v].z;
  surface.faces.resize(static_cast<long>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int c = 0; c < 3; ++c) surface.faces(static_cast<long>(f), c) = new_index[faces[f][c]];
  validate_surface(surface, path);
  return surface;
}

}  // namespace gisim::geom
