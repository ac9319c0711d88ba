// Offscreen pictures of a run, checked pixel by pixel: a synthetic run folder (a slab-shaped
// wall with two known lambda halves, a fluid box with a known speed ramp, a spherical
// interface) is drawn with fixed views, and the PNGs are read back: their size, the colours
// where the wall, slice and interface project (through the same camera), the background
// elsewhere, the clip, the wall section and the scale bar's length in pixels.
#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "libgeom/core/json_reader.hpp"
#include "libsolver/io/vtk_output.hpp"
#include "libsolver/render/frame_renderer.hpp"
#include "libsolver/render/headless_display.hpp"
#include "libsolver/render/movie.hpp"
#include "libsolver/render/run_frames.hpp"
#include "libsolver/render/run_render.hpp"
#include "libsolver/structure/structure_output.hpp"

namespace fs = std::filesystem;
using namespace gisim;
using namespace gisim::solver::render;

namespace {

// One display for the whole binary: starting Xvfb per test would cost a second each.
class DisplayEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { display_ = std::make_unique<HeadlessDisplay>(); }
  void TearDown() override { display_.reset(); }

 private:
  std::unique_ptr<HeadlessDisplay> display_;
};
const auto* const kDisplay = ::testing::AddGlobalTestEnvironment(new DisplayEnvironment);

// The slab [-2, 2] x [-0.5, 0.5] x [-1.5, 1.5] cm in 5 mm cubes of six tets each.
constexpr double kHalfX = 0.02, kHalfY = 0.005, kHalfZ = 0.015, kCube = 0.005;

geom::TetMesh slab_mesh() {
  const int nx = 8, ny = 2, nz = 6;
  geom::TetMesh m;
  m.nodes.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.nodes.row(id(i, j, k)) << -kHalfX + i * kCube, -kHalfY + j * kCube, -kHalfZ + k * kCube;
  std::vector<std::array<int, 4>> tets;
  // Kuhn's six tets of a cube along its main diagonal, oriented positively.
  static const int paths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& path : paths) {
          std::array<int, 3> c{i, j, k};
          std::array<int, 4> t{};
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[std::size_t(path[s])];
            t[std::size_t(s + 1)] = id(c[0], c[1], c[2]);
          }
          const Eigen::RowVector3d a = m.nodes.row(t[0]), b = m.nodes.row(t[1]), cc = m.nodes.row(t[2]),
                                   d = m.nodes.row(t[3]);
          if ((b - a).cross(cc - a).dot(d - a) < 0) std::swap(t[2], t[3]);
          tets.push_back(t);
        }
  m.tets.resize(Eigen::Index(tets.size()), 4);
  for (std::size_t e = 0; e < tets.size(); ++e)
    for (int q = 0; q < 4; ++q) m.tets(Eigen::Index(e), q) = tets[e][std::size_t(q)];
  m.tet_region = Eigen::VectorXi::Zero(m.tets.rows());
  m.region_names = {"CM"};
  return m;
}

// Writes a run folder: `frames` structure frames (lambda 0.5 on the x < 0 half and 1 on the
// other, swapped when `swapped`), fields with speed = (x + 2 cm) / 4 cm over the box
// [-3, 3] x [-1, 1] x [-2, 2] cm, and a sphere interface of radius 6 mm at the origin.
void write_run(const fs::path& dir, int frames, bool swapped) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const geom::TetMesh mesh = slab_mesh();
  const Eigen::Index cells = mesh.tets.rows();
  Eigen::VectorXd lambda(cells), ones = Eigen::VectorXd::Ones(cells);
  for (Eigen::Index e = 0; e < cells; ++e) {
    double cx = 0;
    for (int q = 0; q < 4; ++q) cx += mesh.nodes(mesh.tets(e, q), 0) / 4;
    lambda(e) = (cx < 0) != swapped ? 0.5 : 1.0;
  }
  const Eigen::VectorXi planes = Eigen::VectorXi::Zero(cells);
  const geom::Points3 still = geom::Points3::Zero(mesh.nodes.rows(), 3);
  std::vector<gisim::solver::PvdEntry> walls, surfaces, fields;
  for (int f = 0; f < frames; ++f) {
    const double t = 0.5 * f;
    char name[64];
    std::snprintf(name, sizeof name, "structure_%06d.vtu", f);
    gisim::solver::StructureFrame frame{t, &mesh, &mesh.nodes, &still, &lambda, &ones, &ones, &planes};
    gisim::solver::write_structure_vtu((dir / name).string(), frame, geom::VtkCompression::None);
    walls.push_back({t, name});

    vtkNew<vtkImageData> image;
    const int n[3] = {24, 8, 16};
    const double h = 0.0025;
    image->SetDimensions(n[0] + 1, n[1] + 1, n[2] + 1);
    image->SetOrigin(-0.03, -0.01, -0.02);
    image->SetSpacing(h, h, h);
    vtkNew<vtkDoubleArray> velocity;
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    vtkNew<vtkDoubleArray> density;
    density->SetName("density");
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const double x = -0.03 + (i + 0.5) * h;
          velocity->InsertNextTuple3(0, 0, std::clamp((x + 0.02) / 0.04, 0.0, 1.0));
          density->InsertNextValue(1000);
        }
    image->GetCellData()->AddArray(velocity);
    image->GetCellData()->AddArray(density);
    vtkNew<vtkDoubleArray> time;
    time->SetName("TimeValue");
    time->InsertNextValue(t);
    image->GetFieldData()->AddArray(time);
    std::snprintf(name, sizeof name, "fields_%06d.vti", f);
    vtkNew<vtkXMLImageDataWriter> iw;
    iw->SetInputData(image);
    iw->SetFileName((dir / name).c_str());
    iw->Write();
    fields.push_back({t, name});

    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(0.006);
    sphere->SetThetaResolution(48);
    sphere->SetPhiResolution(24);
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputConnection(sphere->GetOutputPort());
    triangles->Update();
    vtkPolyData* poly = triangles->GetOutput();
    poly->GetPointData()->Initialize();  // the run's interface carries no point arrays
    std::snprintf(name, sizeof name, "surface_%06d.vtp", f);
    vtkNew<vtkXMLPolyDataWriter> pw;
    pw->SetInputData(poly);
    pw->SetFileName((dir / name).c_str());
    pw->Write();
    surfaces.push_back({t, name});
  }
  gisim::solver::write_pvd((dir / "structure.pvd").string(), walls);
  gisim::solver::write_pvd((dir / "fields.pvd").string(), fields);
  gisim::solver::write_pvd((dir / "surface.pvd").string(), surfaces);
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::array<int, 3>> rgb;  ///< row 0 at the top, as in the file
  std::array<int, 3> at(int col, int row) const {
    return rgb[std::size_t(row) * std::size_t(width) + std::size_t(col)];
  }
};

Image read_png(const std::string& path) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  Image img;
  img.width = dims[0];
  img.height = dims[1];
  img.rgb.resize(std::size_t(dims[0]) * std::size_t(dims[1]));
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetScalars());
  const int comps = scalars ? scalars->GetNumberOfComponents() : 0;
  for (int row = 0; row < dims[1]; ++row)
    for (int col = 0; col < dims[0]; ++col) {
      // VTK's image rows run bottom-up.
      const vtkIdType p = vtkIdType(dims[1] - 1 - row) * dims[0] + col;
      std::array<int, 3> c{};
      for (int k = 0; k < 3 && k < comps; ++k) c[std::size_t(k)] = scalars->GetValue(p * comps + k);
      img.rgb[std::size_t(row) * std::size_t(dims[0]) + std::size_t(col)] = c;
    }
  return img;
}

// The fraction of pixels in the square of half-size `half` around `centre` that satisfy `test`.
template <class Test>
double fraction(const Image& img, const Eigen::Vector2d& centre, int half, Test test) {
  int yes = 0, all = 0;
  for (int row = int(centre.y()) - half; row <= int(centre.y()) + half; ++row)
    for (int col = int(centre.x()) - half; col <= int(centre.x()) + half; ++col) {
      if (row < 0 || col < 0 || row >= img.height || col >= img.width) continue;
      ++all;
      yes += test(img.at(col, row));
    }
  return all ? double(yes) / all : 0;
}

bool dark_red(const std::array<int, 3>& c) { return c[0] > 70 && c[0] > 2 * c[1] && c[0] > 1.5 * c[2]; }
bool pale_blue(const std::array<int, 3>& c) { return c[2] > c[0] + 10 && c[1] > 120 && c[2] < 252; }
bool white(const std::array<int, 3>& c) { return c[0] > 250 && c[1] > 250 && c[2] > 250; }

ViewSpec front_view(const std::string& name) {
  ViewSpec v;
  v.name = name;
  v.width = 400;
  v.height = 300;
  v.camera.direction = Eigen::Vector3d(0, -1, 0);
  v.camera.view_up = Eigen::Vector3d(0, 0, 1);
  v.wall.range = {0.5, 1.0};
  v.scale_bar = 0.01;
  return v;
}

RenderResult render(const fs::path& run, const std::vector<ViewSpec>& views, std::vector<double> times,
                    bool movie = false) {
  RenderOptions o;
  o.run_dir = run.string();
  o.out_dir = (run / "render").string();
  o.views = views;
  o.times = std::move(times);
  o.movie = movie;
  o.gif_width = 200;
  core::Progress quiet("test", 0, true);
  return render_run(o, quiet);
}

// The view as render_run resolved it (render.json), to project points through its camera.
ViewSpec resolved_from_summary(const RenderResult& r, std::size_t view, const ViewSpec& spec) {
  const nlohmann::json j = core::load_json(r.summary_path);
  const auto& c = j["views"][view]["camera"];
  ViewSpec v = spec;
  v.camera.fit = false;
  for (int k = 0; k < 3; ++k) {
    v.camera.position[k] = c["position"][std::size_t(k)];
    v.camera.focal_point[k] = c["focal_point"][std::size_t(k)];
    v.camera.view_up[k] = c["view_up"][std::size_t(k)];
  }
  v.camera.parallel_scale = c["parallel_scale"];
  return v;
}

fs::path scratch(const std::string& name) { return fs::temp_directory_path() / ("gisim_render_" + name); }

}  // namespace

TEST(Render, WallColoursLandWhereTheWallProjects) {
  const fs::path run = scratch("wall");
  write_run(run, 1, false);
  const ViewSpec spec = front_view("front");
  const RenderResult r = render(run, {spec}, {0.0});
  ASSERT_EQ(r.views.size(), 1u);
  ASSERT_EQ(r.views[0].stills.size(), 1u);
  const Image img = read_png(r.views[0].stills[0]);
  EXPECT_EQ(img.width, 400);
  EXPECT_EQ(img.height, 300);
  const ViewSpec v = resolved_from_summary(r, 0, spec);
  // The centres of the two halves of the slab's front face (y = -0.5 cm, towards the camera).
  const Eigen::Vector2d left = pixel_of(v, {-0.01, -kHalfY, 0}), right = pixel_of(v, {0.01, -kHalfY, 0});
  EXPECT_GT(fraction(img, left, 12, dark_red), 0.95) << "lambda 0.5 should be dark red at " << left.transpose();
  EXPECT_GT(fraction(img, right, 12, pale_blue), 0.95) << "lambda 1 should be pale blue at " << right.transpose();
  EXPECT_LT(fraction(img, right, 12, dark_red), 0.01);
  // Beyond the slab's ends (half a centimetre past them, inside the picture): background.
  EXPECT_GT(fraction(img, pixel_of(v, {0.025, -kHalfY, 0}), 8, white), 0.99);
  EXPECT_GT(fraction(img, pixel_of(v, {-0.025, -kHalfY, 0}), 8, white), 0.99);
  // The fitted camera holds the whole slab: its corners project inside the picture.
  for (const Eigen::Vector3d& corner :
       {Eigen::Vector3d(-kHalfX, -kHalfY, -kHalfZ), Eigen::Vector3d(kHalfX, -kHalfY, kHalfZ)}) {
    const Eigen::Vector2d p = pixel_of(v, corner);
    EXPECT_GT(p.x(), 0);
    EXPECT_LT(p.x(), img.width);
    EXPECT_GT(p.y(), 0);
    EXPECT_LT(p.y(), img.height);
  }

  // The same check on a run whose halves are swapped fails where it passed: it reads the
  // picture, not a constant.
  write_run(run, 1, true);
  const Image wrong = read_png(render(run, {spec}, {0.0}).views[0].stills[0]);
  EXPECT_LT(fraction(wrong, left, 12, dark_red), 0.01);
  EXPECT_GT(fraction(wrong, right, 12, dark_red), 0.95);
}

TEST(Render, ClipRemovesTheHalfOnTheNormalsSide) {
  const fs::path run = scratch("clip");
  write_run(run, 1, false);
  ViewSpec spec = front_view("clipped");
  spec.clip.enabled = true;
  spec.clip.normal = Eigen::Vector3d(1, 0, 0);  // keeps x < 0
  const RenderResult r = render(run, {spec}, {0.0});
  const Image img = read_png(r.views[0].stills[0]);
  const ViewSpec v = resolved_from_summary(r, 0, spec);
  EXPECT_GT(fraction(img, pixel_of(v, {-0.01, -kHalfY, 0}), 12, dark_red), 0.95);
  EXPECT_GT(fraction(img, pixel_of(v, {0.01, -kHalfY, 0}), 12, white), 0.99);
}

TEST(Render, SliceShowsTheSpeedRampAndTheWallSection) {
  const fs::path run = scratch("slice");
  write_run(run, 1, false);
  ViewSpec spec = front_view("slice");
  spec.wall.enabled = false;
  spec.slice.enabled = true;
  spec.slice.axis = 1;
  spec.slice.at_centre = false;
  spec.slice.position = 0.0;
  spec.slice.range = {0.0, 1.0};
  const RenderResult r = render(run, {spec}, {0.0});
  const Image img = read_png(r.views[0].stills[0]);
  const ViewSpec v = resolved_from_summary(r, 0, spec);
  // speed 0 left of x = -2 cm is the map's pale yellow (#ffffcc), 1 right of x = 2 cm its dark
  // blue (#253494); unlit, so exact within the 8-bit rounding.
  auto pale_yellow = [](const std::array<int, 3>& c) { return c[0] > 245 && c[1] > 245 && c[2] > 190 && c[2] < 215; };
  auto dark_blue = [](const std::array<int, 3>& c) {
    return std::abs(c[0] - 0x25) < 8 && std::abs(c[1] - 0x34) < 8 && std::abs(c[2] - 0x94) < 8;
  };
  EXPECT_GT(fraction(img, pixel_of(v, {-0.026, 0, 0.012}), 4, pale_yellow), 0.95);
  EXPECT_GT(fraction(img, pixel_of(v, {0.026, 0, 0.012}), 4, dark_blue), 0.95);
  // The wall's section on y = 0 is the slab's outline: dark pixels along its top edge.
  auto black = [](const std::array<int, 3>& c) { return c[0] < 60 && c[1] < 60 && c[2] < 60; };
  int dark = 0, probes = 0;
  for (double x = -0.018; x <= 0.018; x += 0.002, ++probes)
    dark += fraction(img, pixel_of(v, {x, 0, kHalfZ}), 2, black) > 0;
  EXPECT_EQ(dark, probes);
}

TEST(Render, InterfaceCoversTheSpheresDisk) {
  const fs::path run = scratch("interface");
  write_run(run, 1, false);
  ViewSpec spec = front_view("interface");
  spec.wall.enabled = false;
  spec.interface.enabled = true;
  spec.interface.speed_range = {0.0, 1.0};
  spec.camera.fit = false;
  spec.camera.position = Eigen::Vector3d(0, -1, 0);
  spec.camera.focal_point = Eigen::Vector3d(0, 0, 0);
  spec.camera.parallel_scale = 0.015;  // 300 pixels for 3 cm: 100 pixels per cm
  spec.title = "";
  const RenderResult r = render(run, {spec}, {0.0});
  const Image img = read_png(r.views[0].stills[0]);
  // The disk of radius 6 mm is 60 pixels across in radius; count the non-white pixels within
  // 80 pixels of its centre (away from the annotations).
  const Eigen::Vector2d c = pixel_of(spec, Eigen::Vector3d::Zero());
  int covered = 0;
  for (int row = int(c.y()) - 80; row <= int(c.y()) + 80; ++row)
    for (int col = int(c.x()) - 80; col <= int(c.x()) + 80; ++col) covered += !white(img.at(col, row));
  const double disk = M_PI * 60 * 60;
  EXPECT_NEAR(covered / disk, 1.0, 0.05);
}

TEST(Render, ScaleBarIsAsLongAsItsLabelSays) {
  const fs::path run = scratch("scale");
  write_run(run, 1, false);
  ViewSpec spec = front_view("scale");
  spec.camera.fit = false;
  spec.camera.position = Eigen::Vector3d(0, -1, 0);
  spec.camera.focal_point = Eigen::Vector3d(0, 0, 0);
  spec.camera.parallel_scale = 0.03;  // 50 pixels per cm at a height of 300
  spec.scale_bar = 0.02;              // 100 pixels
  const Image img = read_png(render(run, {spec}, {0.0}).views[0].stills[0]);
  // The bar's row (15% + 2% of the height from the bottom) holds its dark run from 4% of the
  // width.
  const int row = img.height - 1 - int(0.17 * img.height);
  int longest = 0;
  for (int dr = -1; dr <= 1; ++dr) {
    int run_length = 0;
    for (int col = 0; col < img.width / 2; ++col) {
      const auto p = img.at(col, row + dr);
      run_length = p[0] < 80 && p[1] < 80 && p[2] < 80 ? run_length + 1 : 0;
      longest = std::max(longest, run_length);
    }
  }
  EXPECT_NEAR(longest, 100, 3);
}

TEST(Render, MovieIsAnMp4AndAGifOfTheRequestedWidth) {
  const fs::path run = scratch("movie");
  write_run(run, 3, false);
  const RenderResult r = render(run, {front_view("movie")}, {}, true);
  ASSERT_EQ(r.views[0].frames, 3);
  std::ifstream mp4(r.views[0].mp4, std::ios::binary);
  char head[12] = {};
  mp4.read(head, 12);
  EXPECT_EQ(std::string(head + 4, 4), "ftyp");  // an ISO media file
  EXPECT_GT(fs::file_size(r.views[0].mp4), 1000u);
  std::ifstream gif(r.views[0].gif, std::ios::binary);
  unsigned char g[10] = {};
  gif.read(reinterpret_cast<char*>(g), 10);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(g), 6), "GIF89a");
  EXPECT_EQ(g[6] | (g[7] << 8), 200);  // the logical screen width
  EXPECT_EQ(g[8] | (g[9] << 8), 150);  // aspect kept: 400 x 300 -> 200 x 150
  EXPECT_TRUE(fs::is_regular_file(r.views[0].paraview_state));
}

TEST(Views, BadValuesAreRefusedNamingFileFieldAndWhatIsAllowed) {
  const fs::path dir = scratch("views");
  fs::create_directories(dir);
  auto message = [&](const std::string& text) {
    const std::string path = (dir / "views.json").string();
    std::ofstream(path) << text;
    try {
      read_view_file(path);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string field = message(R"({"views": [{"name": "a", "wall": {"field": "colour"}}]})");
  EXPECT_NE(field.find("views.json"), std::string::npos) << field;
  EXPECT_NE(field.find("views[0].wall.field"), std::string::npos) << field;
  EXPECT_NE(field.find("lambda"), std::string::npos) << field;
  EXPECT_NE(message(R"({"views": [{"name": "a", "colour": 1}]})").find("colour"), std::string::npos);
  EXPECT_NE(message(R"({"views": [{"name": "a", "size": [641, 480]}]})").find("even"), std::string::npos);
  EXPECT_NE(message(R"({"views": [{"name": "a/b"}]})").find("views[0].name"), std::string::npos);
  EXPECT_NE(message(R"({"views": [{"name": "a"}, {"name": "a"}]})").find("views[1].name"), std::string::npos);
  EXPECT_NE(message(R"({"views": [{"name": "a", "camera": {"direction": [0, 0, 1], "view_up": [0, 0, 1]}}]})")
                .find("view_up"),
            std::string::npos);
  EXPECT_NE(message(R"({"views": [{"name": "a", "clip": {"origin": "middle"}}]})").find("views[0].clip.origin"),
            std::string::npos);
  EXPECT_NE(message(R"({"views": [{"name": "a", "slice": {"position": "middle"}}]})").find("views[0].slice.position"),
            std::string::npos);
  EXPECT_EQ(message(R"({"views": [{"name": "a", "clip": {"origin": "centre"}, "slice": {"position": 0.01}}]})"),
            "(accepted)");
  EXPECT_EQ(read_view_file(GISIM_DATA_DIR "/views/peristalsis.json").size(), 3u);
}

TEST(RunFrames, ATriangleWithAnIdOutOfRangeIsRefused) {
  const fs::path dir = scratch("bad_vtp");
  fs::create_directories(dir);
  const std::string path = (dir / "surface_000000.vtp").string();
  std::ofstream(path) << R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
  <PolyData>
    <Piece NumberOfPoints="3" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="1">
      <PointData></PointData>
      <CellData></CellData>
      <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0</DataArray></Points>
      <Polys>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 7</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">3</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>
)";
  try {
    read_surface_vtp(path);
    FAIL() << "accepted a triangle with point id 7 of 3 points";
  } catch (const core::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("point id 7"), std::string::npos) << m;
  }
}

TEST(Render, AutomaticRangesAreWidenedToRoundNumbers) {
  SceneExtent e;
  e.scene.extend(Eigen::Vector3d(-1, -1, -1));
  e.scene.extend(Eigen::Vector3d(1, 1, 1));
  e.data_ranges["slice:speed"] = {0.0, 0.2157};
  e.data_ranges["slice:density"] = {1000, 1500};
  e.data_ranges["wall:J"] = {0.9731, 1.0112};
  ViewSpec v;
  v.slice.enabled = true;
  const ViewSpec speed = resolve_view(v, e);
  EXPECT_DOUBLE_EQ(speed.slice.range.lo, 0.0);
  EXPECT_DOUBLE_EQ(speed.slice.range.hi, 0.25);  // five steps of 0.05
  v.slice.field = "density";
  EXPECT_DOUBLE_EQ(resolve_view(v, e).slice.range.lo, 1000);
  EXPECT_DOUBLE_EQ(resolve_view(v, e).slice.range.hi, 1500);
  v.wall.field = "J";
  const ViewSpec j = resolve_view(v, e);
  EXPECT_NEAR(j.wall.range.lo, 0.97, 1e-12);  // five steps of 0.01
  EXPECT_NEAR(j.wall.range.hi, 1.02, 1e-12);
  v.wall.range = {0.5, 1.0};  // given ranges are kept
  EXPECT_DOUBLE_EQ(resolve_view(v, e).wall.range.lo, 0.5);
}

TEST(Render, TranslucentWallLetsTheBackgroundThrough) {
  const fs::path run = scratch("translucent");
  write_run(run, 1, false);
  ViewSpec opaque = front_view("opaque"), translucent = front_view("translucent");
  translucent.wall.opacity = 0.4;
  const RenderResult r = render(run, {opaque, translucent}, {0.0});
  const Image solid = read_png(r.views[0].stills[0]), seen_through = read_png(r.views[1].stills[0]);
  const Eigen::Vector2d left = pixel_of(resolved_from_summary(r, 0, opaque), {-0.01, -kHalfY, 0});
  // Opaque, lambda 0.5 is dark red (#67001f, green 0, plus about 25 of specular light); at
  // opacity 0.4 over its own back face and the white background, 0.6^2 = 36% of white shows:
  // green rises to about 110 of 255.
  auto green_of = [&](const Image& img) { return img.at(int(left.x()), int(left.y()))[1]; };
  EXPECT_LT(green_of(solid), 40);
  EXPECT_GT(green_of(seen_through), 60);
  EXPECT_LT(green_of(seen_through), 130);
  EXPECT_GT(seen_through.at(int(left.x()), int(left.y()))[0], green_of(seen_through) + 40);  // still red
}
