// The ParaView files read back with VTK's own XML readers (what ParaView uses).
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "libsolver/case/case.hpp"
#include "libsolver/io/csv_table.hpp"
#include "libsolver/run/simulation.hpp"

using namespace gisim;
using namespace gisim::solver;
namespace fs = std::filesystem;

TEST(Output, FieldsSurfaceAndSliceReadBackInVtk) {
  const nlohmann::json j = nlohmann::json::parse(R"({
    "grid": {"cells": [16, 16, 16], "lower": [0, 0, 0], "upper": [0.01, 0.01, 0.01]},
    "fluids": {"inside": {"density": 1500, "viscosity": 3e-3}, "outside": {"density": 1000, "viscosity": 1e-3}},
    "initial": {"shape": {"type": "sphere", "center": [0.005, 0.005, 0.005], "radius": 0.003}},
    "time": {"end": 1.0, "dt_max": 0.001, "max_steps": 2},
    "output": {"png_slice": {"axis": "z", "field": "density"}}
  })");
  const Case c = parse_case(j, "case.json");
  const fs::path dir = fs::temp_directory_path() / ("gisim_test_output_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions options;
  options.output_directory = dir.string();
  options.quiet = true;
  run_case(c, options);

  vtkNew<vtkXMLImageDataReader> fields;
  fields->SetFileName((dir / "fields_000000.vti").c_str());
  fields->Update();
  vtkImageData* image = fields->GetOutput();
  ASSERT_EQ(image->GetNumberOfCells(), 16 * 16 * 16);
  for (const char* name : {"velocity", "pressure", "density", "viscosity", "level_set", "vorticity_magnitude"})
    EXPECT_NE(image->GetCellData()->GetArray(name), nullptr) << name;
  double range[2];
  image->GetCellData()->GetArray("density")->GetRange(range);
  EXPECT_DOUBLE_EQ(range[0], 1000.0);
  EXPECT_DOUBLE_EQ(range[1], 1500.0);

  vtkNew<vtkXMLPolyDataReader> surface;
  surface->SetFileName((dir / "surface_000000.vtp").c_str());
  surface->Update();
  vtkPolyData* poly = surface->GetOutput();
  ASSERT_GT(poly->GetNumberOfCells(), 100);
  double worst = 0;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    worst = std::max(worst, std::abs(std::hypot(x[0] - 0.005, x[1] - 0.005, x[2] - 0.005) - 0.003));
  }
  EXPECT_LT(worst, 0.1 * c.flow.grid.h);  // the zero contour of the exact sphere distance

  vtkNew<vtkPNGReader> png;
  png->SetFileName((dir / "slice_000000.png").c_str());
  png->Update();
  int dims[3];
  png->GetOutput()->GetDimensions(dims);
  EXPECT_EQ(dims[0], 512);
  EXPECT_EQ(dims[1], 512);

  std::ifstream pvd(dir / "fields.pvd");
  const std::string text((std::istreambuf_iterator<char>(pvd)), {});
  EXPECT_NE(text.find("file=\"fields_000002.vti\""), std::string::npos) << text;
  fs::remove_all(dir);
}

// A restarted run's CSV keeps the header and the complete rows up to the restart step; a last
// row cut short when the run was killed (no newline) never survives, whatever its step.
TEST(Output, CsvTableRestartDropsLaterAndPartialRows) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "gisim_csv_table_test.csv";
  std::ofstream(path) << "step,value_m\n0,1.5\n1,2.5\n2,3.5\n3,4.";
  long step = 7;
  CsvTable table(path.string(), {{"step", "", [&](std::ostream& o) { o << step; }},
                                 {"value_m", "m", [](std::ostream& o) { o << 0.25; }}});
  EXPECT_EQ(table.header(), "step,value_m");
  table.open(true, 5);
  table.write_row();
  table.flush();
  std::ifstream in(path);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text, "step,value_m\n0,1.5\n1,2.5\n2,3.5\n7,0.25\n");

  CsvTable again(path.string(), table.columns());
  again.open(true, 1);
  again.flush();
  std::ifstream in2(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in2), std::istreambuf_iterator<char>()),
            "step,value_m\n0,1.5\n1,2.5\n");
  // A fresh run writes only the header.
  CsvTable fresh(path.string(), table.columns());
  fresh.open(false, 0);
  fresh.flush();
  std::ifstream in3(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in3), std::istreambuf_iterator<char>()), "step,value_m\n");
  // A table with another column (a newer gisim restarting an older run's folder) refuses to
  // append its rows under the old header, and leaves the file as it was.
  CsvTable wider(path.string(),
                 {table.columns()[0], table.columns()[1], {"extra", "", [](std::ostream& o) { o << 1; }}});
  try {
    wider.open(true, 0);
    FAIL() << "appended under another header";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("its header (2 columns) is not the one this run writes (3 columns"),
              std::string::npos)
        << e.what();
  }
  std::ifstream in4(path);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in4), std::istreambuf_iterator<char>()), "step,value_m\n");
  std::filesystem::remove(path);
}

// output.vtk_compression: each choice names its compressor in the file header (what zlib-only
// readers such as meshio look for) and reads back to the same values in VTK.
TEST(Output, EveryCompressionReadsBackToTheSameFields) {
  const fs::path root = fs::temp_directory_path() / ("gisim_test_compression_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::vector<double> pressure_sums;
  for (const auto& [name, header] : std::vector<std::pair<std::string, std::string>>{
           {"zlib", "vtkZLibDataCompressor"}, {"lz4", "vtkLZ4DataCompressor"}, {"none", ""}}) {
    nlohmann::json j = nlohmann::json::parse(R"({
      "grid": {"cells": [12, 12, 12], "lower": [0, 0, 0], "upper": [0.01, 0.01, 0.01]},
      "fluids": {"inside": {"density": 1500, "viscosity": 3e-3}, "outside": {"density": 1000, "viscosity": 1e-3}},
      "initial": {"shape": {"type": "sphere", "center": [0.005, 0.005, 0.005], "radius": 0.003}},
      "time": {"end": 1.0, "dt_max": 0.001, "max_steps": 1}
    })");
    j["output"]["vtk_compression"] = name;
    const Case c = parse_case(j, "case.json");
    EXPECT_EQ(geom::to_string(c.output.vtk_compression), name);
    RunOptions options;
    options.output_directory = (root / name).string();
    options.quiet = true;
    run_case(c, options);
    for (const char* file : {"fields_000000.vti", "surface_000000.vtp"}) {
      std::ifstream in(root / name / file, std::ios::binary);
      std::string head(512, '\0');
      in.read(head.data(), std::streamsize(head.size()));
      if (header.empty())
        EXPECT_EQ(head.find("compressor="), std::string::npos) << name << " " << file;
      else
        EXPECT_NE(head.find("compressor=\"" + header + "\""), std::string::npos) << name << " " << file;
    }
    vtkNew<vtkXMLImageDataReader> fields;
    fields->SetFileName((root / name / "fields_000001.vti").c_str());
    fields->Update();
    vtkDataArray* p = fields->GetOutput()->GetCellData()->GetArray("pressure");
    ASSERT_NE(p, nullptr) << name;
    double sum = 0;
    for (vtkIdType i = 0; i < p->GetNumberOfTuples(); ++i) sum += std::abs(p->GetComponent(i, 0));
    pressure_sums.push_back(sum);
  }
  EXPECT_GT(pressure_sums[0], 0);
  EXPECT_EQ(pressure_sums[0], pressure_sums[1]);  // lossless: the same doubles
  EXPECT_EQ(pressure_sums[0], pressure_sums[2]);
  fs::remove_all(root);
}
