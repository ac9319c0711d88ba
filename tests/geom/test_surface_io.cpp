#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "libgeom/checks/surface_checks.hpp"
#include "libgeom/core/atomic_file.hpp"
#include "libgeom/io/surface_io.hpp"
#include "test_shapes.hpp"

using gisim::geom::check_surface;
using gisim::geom::read_surface;
using gisim::geom::surface_format_from_extension;
using gisim::geom::SurfaceReport;
using gisim::geom::TriSurface;
using gisim::geom::write_surface;
using gisim::geom::testing::icosphere;

namespace fs = std::filesystem;

namespace {

TriSurface rounded_to_float(const TriSurface& s) {
  TriSurface out = s;
  out.vertices = s.vertices.cast<float>().cast<double>();
  return out;
}

// A fresh folder under the system temp directory, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("gisim_surface_io_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(file(name), std::ios::binary) << bytes;
    return file(name);
  }

 private:
  fs::path path_;
};

std::string read_error(const std::string& path) {
  try {
    read_surface(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SurfaceIo, RoundTripOfEachFormatKeepsClosedSurfaceAndVolume) {
  const TempDir dir;
  // Centred away from the origin, so coordinates carry a full float mantissa of position.
  const TriSurface sphere = icosphere(3, 0.05, {0.12, -0.03, 0.27});
  const SurfaceReport exact = check_surface(sphere);
  const SurfaceReport as_float = check_surface(rounded_to_float(sphere));
  const TriSurface expected = rounded_to_float(sphere);
  const std::vector<std::pair<std::string, std::string>> formats = {
      {"stl", ".stl"}, {"stl-ascii", ".stl"}, {"obj", ".obj"}, {"ply", ".ply"}};
  for (const auto& [format, extension] : formats) {
    SCOPED_TRACE(format);
    const std::string path = dir.file("sphere_" + format + extension);
    write_surface(path, sphere, format);
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    const TriSurface back = read_surface(path);
    ASSERT_EQ(back.vertices.rows(), 642);
    ASSERT_EQ(back.faces.rows(), 1280);
    // Every format stores 32-bit floats: each face corner comes back as exactly the float
    // rounding of the written corner, in the same face order and corner order.
    double max_corner_error = 0.0;
    for (long f = 0; f < back.faces.rows(); ++f)
      for (int c = 0; c < 3; ++c)
        max_corner_error = std::max(
            max_corner_error,
            (back.vertices.row(back.faces(f, c)) - expected.vertices.row(expected.faces(f, c))).cwiseAbs().maxCoeff());
    EXPECT_EQ(max_corner_error, 0.0);
    const SurfaceReport rep = check_surface(back);
    EXPECT_TRUE(rep.closed);
    EXPECT_TRUE(rep.outward);
    EXPECT_TRUE(rep.bounds_volume);
    EXPECT_NEAR(rep.enclosed_volume, as_float.enclosed_volume, 1e-12 * exact.enclosed_volume);
    EXPECT_NEAR(rep.area, as_float.area, 1e-12 * exact.area);
    // Float storage itself (relative spacing 6e-8 at these coordinates) bounds the change.
    EXPECT_NEAR(rep.enclosed_volume, exact.enclosed_volume, 1e-6 * exact.enclosed_volume);
    EXPECT_NEAR(rep.area, exact.area, 1e-6 * exact.area);
  }
}

TEST(SurfaceIo, ObjQuadsInTwoObjectsAreTriangulatedAndWelded) {
  const TempDir dir;
  // A 2 cm cube as six quads split over two objects that share the vertex list.
  const std::string path = dir.write("cube.obj",
                                     "v 0 0 0\nv 0.02 0 0\nv 0 0.02 0\nv 0.02 0.02 0\n"
                                     "v 0 0 0.02\nv 0.02 0 0.02\nv 0 0.02 0.02\nv 0.02 0.02 0.02\n"
                                     "o bottom_half\nf 1 3 4 2\nf 1 2 6 5\nf 1 5 7 3\n"
                                     "o top_half\nf 5 6 8 7\nf 3 7 8 4\nf 2 4 8 6\n");
  const TriSurface s = read_surface(path);
  EXPECT_EQ(s.vertices.rows(), 8);
  EXPECT_EQ(s.faces.rows(), 12);
  const SurfaceReport rep = check_surface(s);
  EXPECT_TRUE(rep.closed);
  EXPECT_TRUE(rep.outward);
  const double v = std::pow(static_cast<double>(0.02f), 3);
  EXPECT_NEAR(rep.enclosed_volume, v, 1e-12 * v);
}

TEST(SurfaceIo, UnknownFormatIsRejectedNamingValueAndAllowedOnes) {
  const TempDir dir;
  const std::string path = dir.file("sphere.vtk");
  try {
    write_surface(path, icosphere(0, 0.05, Eigen::Vector3d::Zero()), "vtk");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": unknown surface format 'vtk'; allowed: stl, stl-ascii, obj, ply");
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(SurfaceIo, FailedRenameRemovesTempAndNamesPath) {
  const TempDir dir;
  // A directory in the way makes the final rename fail after the exporter wrote the temp file.
  const std::string path = dir.file("blocked.stl");
  fs::create_directories(fs::path(path) / "occupant");
  try {
    write_surface(path, icosphere(0, 0.05, Eigen::Vector3d::Zero()), "stl");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot rename ", 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(gisim::core::temporary_path(path)));
  EXPECT_TRUE(fs::is_directory(fs::path(path) / "occupant"));
}

TEST(SurfaceIo, InvalidSurfaceIsNotWritten) {
  const TempDir dir;
  const std::string path = dir.file("bad.ply");
  TriSurface s = icosphere(0, 0.05, Eigen::Vector3d::Zero());
  s.faces(3, 2) = 12;
  try {
    write_surface(path, s, "ply");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": face 3 has vertex index 12, allowed 0..11");
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(SurfaceIo, FormatFromExtension) {
  EXPECT_EQ(surface_format_from_extension("out/cavity.STL"), "stl");
  EXPECT_EQ(surface_format_from_extension("a.b/outer.obj"), "obj");
  EXPECT_EQ(surface_format_from_extension("wall.Ply"), "ply");
  EXPECT_THROW(surface_format_from_extension("mesh.vtu"), std::runtime_error);
  EXPECT_THROW(surface_format_from_extension("stl"), std::runtime_error);
}

TEST(SurfaceIo, BadFilesGiveErrorsNamingTheFile) {
  const TempDir dir;
  const std::string missing = dir.file("missing.stl");
  EXPECT_EQ(read_error(missing), missing + ": file does not exist or is not a regular file");

  const std::string empty = dir.write("empty.stl", "");
  EXPECT_EQ(read_error(empty), empty + ": file is empty");

  std::string noise(3000, '\0');
  std::mt19937 rng(7);
  for (char& c : noise) c = static_cast<char>(rng());
  const std::string garbage = dir.write("garbage.stl", noise);
  EXPECT_EQ(read_error(garbage).rfind(garbage + ": cannot read surface: ", 0), 0u) << read_error(garbage);

  const std::string nan_stl = dir.write("nan.stl",
                                        "solid t\nfacet normal 0 0 1\nouter loop\n"
                                        "vertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\n"
                                        "endloop\nendfacet\nendsolid t\n");
  EXPECT_EQ(read_error(nan_stl), nan_stl + ": vertex 2 has a non-finite coordinate (nan, 1, 0)");

  const std::string bad_index = dir.write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  EXPECT_EQ(read_error(bad_index).rfind(bad_index + ": ", 0), 0u) << read_error(bad_index);
  EXPECT_NE(read_error(bad_index).find("index"), std::string::npos) << read_error(bad_index);

  const std::string collapsed = dir.write("collapsed.obj", "v 0 0 0\nv 1 0 0\nv 1 0 0\nf 1 2 3\n");
  EXPECT_EQ(read_error(collapsed), collapsed + ": face 0 is degenerate: vertex indices 0, 1, 1");
}
