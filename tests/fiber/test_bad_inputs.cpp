// fiber-assign on a table of bad inputs, one row per kind of mistake, in the parameter file,
// the guide-curve file and the planes file: each gives exit status 1, the one-line
// "FILE: field 'a.b' = VALUE: allowed" message and nothing written.
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "../bad_inputs.hpp"
#include "analytic_meshes.hpp"

namespace gisim::fiber::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = work_dir() + "/bad_" + name;
  std::ofstream(p) << text;
  return p;
}

std::string write_edited(const std::string& from, const std::string& name, const std::function<void(json&)>& edit) {
  json j = read_json(from);
  edit(j);
  return write_text(name, j.dump(1));
}

enum class Input { params, guide_curves, planes };

struct Row {
  std::string name;
  Input input;
  std::function<std::string(const MeshFiles&)> write;  ///< writes the bad file, returns its path
  std::string path;                                    ///< field path ("" : file-level error)
  std::string allowed;  ///< part of the message's allowed part (file-level: a regex of the rest)
};

}  // namespace

TEST(BadInputs, FiberAssignGivesOneLineFieldErrorsExitCode1AndWritesNothing) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  const std::string params = default_params();
  const std::vector<Row> rows = {
      {"params: unknown key", Input::params,
       [&](const MeshFiles&) {
         return write_edited(params, "params_key.json", [](json& j) { j["layers"]["CM"]["colour"] = "red"; });
       },
       "layers.CM.colour", "unknown key; allowed here: fiber, method, surfaces"},
      {"params: wrong type", Input::params,
       [&](const MeshFiles&) {
         return write_edited(params, "params_type.json", [](json& j) { j["activation"]["band_half_width"] = "wide"; });
       },
       "activation.band_half_width", "must be a number in (0, 1] m"},
      {"params: out of range", Input::params,
       [&](const MeshFiles&) {
         return write_edited(params, "params_range.json", [](json& j) { j["activation"]["section_margin"] = -0.001; });
       },
       "activation.section_margin", "allowed [0, 1] m"},
      {"params: missing required", Input::params,
       [&](const MeshFiles&) {
         return write_edited(params, "params_missing.json", [](json& j) { j["guide_curves"].erase("surface"); });
       },
       "guide_curves.surface", "required: a non-empty string"},
      {"params: unknown method", Input::params,
       [&](const MeshFiles&) {
         return write_edited(params, "params_method.json", [](json& j) { j["layers"]["CM"]["method"] = "magic"; });
       },
       "layers.CM.method", "one of: plane_projection, guide_curves, esophagus_axis"},
      {"params: duplicate key", Input::params,
       [&](const MeshFiles&) {
         return write_text("params_dup.json",
                           gisim::test::with_leading_member(read_json(params).dump(), R"("version": 1)"));
       },
       "version", "repeats a key of this object"},
      {"params: 1e400", Input::params,
       [&](const MeshFiles&) {
         json j = read_json(params);
         j["activation"].erase("band_half_width");
         std::string text = j.dump();
         const std::string at = "\"activation\":{";
         text.insert(text.find(at) + at.size(), "\"band_half_width\": 1e400, ");
         return write_text("params_huge.json", text);
       },
       "activation.band_half_width", "within the range of a double"},
      {"guide curves: angle out of range", Input::guide_curves,
       [](const MeshFiles& m) {
         return write_edited(m.guide_curves, "curves_angle.json",
                             [](json& j) { j["curves"][0]["control_points"][1]["angle_deg"] = 1000; });
       },
       "curves[0].control_points[1].angle_deg", "allowed [-360, 360] deg"},
      {"guide curves: plane of the wrong type", Input::guide_curves,
       [](const MeshFiles& m) {
         return write_edited(m.guide_curves, "curves_plane.json",
                             [](json& j) { j["curves"][1]["control_points"][2]["plane"] = 2.5; });
       },
       "curves[1].control_points[2].plane", "must be an integer in [1, 1000]"},
      {"guide curves: too few curves", Input::guide_curves,
       [](const MeshFiles& m) {
         return write_edited(m.guide_curves, "curves_few.json",
                             [](json& j) { j["curves"] = json::array({j["curves"][0]}); });
       },
       "curves", "must be an array of 2 or more entries"},
      {"planes: zero normal", Input::planes,
       [](const MeshFiles& m) {
         return write_edited(m.planes, "planes_zero.json", [](json& j) { j["planes"][0]["normal"] = {0, 0, 0}; });
       },
       "planes[0].normal", "must be a unit vector"},
      {"planes: overflowing normal", Input::planes,
       [](const MeshFiles& m) {
         return write_edited(m.planes, "planes_overflow.json", [](json& j) {
           j["planes"][3]["normal"] = {1e300, 1e300, 0};
         });
       },
       "planes[3].normal", "must be a unit vector"},
      {"planes: missing semi-axis", Input::planes,
       [](const MeshFiles& m) {
         return write_edited(m.planes, "planes_semi.json", [](json& j) { j["planes"][5].erase("semi_minor"); });
       },
       "planes[5].semi_minor", "required: a number in (0, 1000] m"},
      {"planes: wrong format", Input::planes,
       [](const MeshFiles& m) {
         return write_edited(m.planes, "planes_format.json", [](json& j) { j["format"] = "gisim-plane"; });
       },
       "format", "one of: gisim-planes"},
      {"planes: esophagus block of a stomach model", Input::planes,
       [](const MeshFiles& m) {
         return write_edited(m.planes, "planes_esophagus.json", [](json& j) { j["esophagus"] = json::object(); });
       },
       "esophagus", "allowed only when model is"},
  };
  for (const Row& row : rows) {
    MeshFiles in = f;
    std::string params_path = params;
    const std::string bad = row.write(f);
    if (row.input == Input::params) params_path = bad;
    if (row.input == Input::guide_curves) in.guide_curves = bad;
    if (row.input == Input::planes) in.planes = bad;
    const std::string out = work_dir() + "/bad_out";
    fs::remove_all(out);
    const gisim::test::ToolRun r = gisim::test::run_tool(
        std::string(GISIM_TOOLS_DIR) + "/fiber-assign --quiet --mesh " + in.mesh + " --planes " + in.planes +
            " --params " + params_path + " --guide-curves " + in.guide_curves + " --out " + out,
        work_dir() + "/bad.stderr");
    gisim::test::expect_field_error(r, row.name, bad, row.path, row.allowed);
    EXPECT_FALSE(fs::exists(out)) << row.name;
  }
}

TEST(BadInputs, FiberAssignGivesOneLineFileErrors) {
  const MeshFiles f = tube_files(work_dir(), TubeShape{});
  const std::string folder = work_dir() + "/bad_folder.json";
  fs::create_directories(folder);
  const std::string missing = work_dir() + "/bad_missing.json";
  fs::remove_all(missing);
  const std::string broken = write_text("broken.json", R"({"format": "gisim-fiber-params", )");
  auto run = [&](const std::string& params, const std::string& planes) {
    return gisim::test::run_tool(std::string(GISIM_TOOLS_DIR) + "/fiber-assign --quiet --mesh " + f.mesh +
                                     " --planes " + planes + " --params " + params + " --guide-curves " +
                                     f.guide_curves + " --out " + work_dir() + "/bad_out",
                                 work_dir() + "/bad.stderr");
  };
  gisim::test::expect_file_error(run(folder, f.planes), "params folder", folder, "is a folder, not a JSON file");
  gisim::test::expect_file_error(run(broken, f.planes), "params invalid", broken, "invalid JSON: .+");
  gisim::test::expect_file_error(run(default_params(), folder), "planes folder", folder,
                                 "is a folder, not a JSON file");
  gisim::test::expect_file_error(run(default_params(), missing), "planes missing", missing, "cannot open the file");
}

}  // namespace gisim::fiber::test
