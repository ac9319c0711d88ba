// The ParaView state of a view, read back as XML (no ParaView needed): the numbers that place
// the camera, the clip and the slice, the colour ranges, the files and the time must be the
// view's own, to the last bit, and layers the view does not draw must be absent.
#include <gtest/gtest.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "libsolver/render/paraview_state.hpp"

#include "libsolver/render/colour_maps.hpp"

namespace gisim::solver::render {
namespace {

namespace fs = std::filesystem;

/// A state file read back: its proxies by id, as ParaView's loader sees them.
class ParsedState {
 public:
  explicit ParsedState(const std::string& path) {
    root_.TakeReference(vtkXMLUtilities::ReadElementFromFile(path.c_str()));
    if (!root_) throw std::runtime_error(path + ": not XML");
    vtkXMLDataElement* sms = root_->FindNestedElementWithName("ServerManagerState");
    if (!sms) throw std::runtime_error(path + ": no ServerManagerState");
    for (int i = 0; i < sms->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement* e = sms->GetNestedElement(i);
      if (std::string(e->GetName()) == "Proxy") proxies_[std::stoi(e->GetAttribute("id"))] = e;
      if (std::string(e->GetName()) == "ProxyCollection")
        for (int j = 0; j < e->GetNumberOfNestedElements(); ++j)
          ids_[{e->GetAttribute("name"), e->GetNestedElement(j)->GetAttribute("name")}] =
              std::stoi(e->GetNestedElement(j)->GetAttribute("id"));
    }
  }

  std::vector<vtkXMLDataElement*> of_type(const std::string& type) const {
    std::vector<vtkXMLDataElement*> out;
    for (const auto& [id, e] : proxies_)
      if (type == e->GetAttribute("type")) out.push_back(e);
    return out;
  }
  /// The one proxy of `type`; fails the test when there is not exactly one.
  vtkXMLDataElement* one(const std::string& type) const {
    auto all = of_type(type);
    EXPECT_EQ(all.size(), 1u) << type;
    return all.empty() ? nullptr : all[0];
  }
  vtkXMLDataElement* proxy(int id) const {
    auto it = proxies_.find(id);
    EXPECT_NE(it, proxies_.end()) << "proxy " << id << " referenced but absent";
    return it == proxies_.end() ? nullptr : it->second;
  }
  /// The proxy registered as `name` in `collection` ("sources", "representations", ...).
  vtkXMLDataElement* named(const std::string& collection, const std::string& name) const {
    auto it = ids_.find({collection, name});
    if (it != ids_.end()) return proxy(it->second);
    ADD_FAILURE() << "no proxy registered as '" << name << "' in " << collection;
    return nullptr;
  }
  vtkXMLDataElement* source(const std::string& name) const { return named("sources", name); }
  vtkXMLDataElement* rep(const std::string& name) const { return named("representations", name); }

  static vtkXMLDataElement* property(vtkXMLDataElement* proxy, const std::string& name) {
    if (!proxy) return nullptr;
    for (int i = 0; i < proxy->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement* p = proxy->GetNestedElement(i);
      if (std::string(p->GetName()) == "Property" && name == p->GetAttribute("name")) return p;
    }
    ADD_FAILURE() << proxy->GetAttribute("type") << " has no property " << name;
    return nullptr;
  }
  static std::vector<std::string> values(vtkXMLDataElement* proxy, const std::string& name) {
    std::vector<std::string> out;
    if (vtkXMLDataElement* p = property(proxy, name))
      for (int i = 0; i < p->GetNumberOfNestedElements(); ++i)
        if (std::string(p->GetNestedElement(i)->GetName()) == "Element") {
          const char* value = p->GetNestedElement(i)->GetAttribute("value");  // null when value=""
          out.push_back(value ? value : "");
        }
    return out;
  }
  static std::vector<double> numbers(vtkXMLDataElement* proxy, const std::string& name) {
    std::vector<double> out;
    for (const std::string& v : values(proxy, name)) out.push_back(std::stod(v));
    return out;
  }
  /// The first proxy a property refers to.
  vtkXMLDataElement* target(vtkXMLDataElement* proxy, const std::string& name) const {
    vtkXMLDataElement* p = property(proxy, name);
    vtkXMLDataElement* ref = p ? p->FindNestedElementWithName("Proxy") : nullptr;
    EXPECT_NE(ref, nullptr) << name << " refers to no proxy";
    return ref ? this->proxy(std::stoi(ref->GetAttribute("value"))) : nullptr;
  }

 private:
  vtkSmartPointer<vtkXMLDataElement> root_;
  std::map<int, vtkXMLDataElement*> proxies_;
  std::map<std::pair<std::string, std::string>, int> ids_;
};

std::vector<double> xyz(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// A resolved view with clip and slice, its numbers chosen to need all 17 digits.
ViewSpec clipped_view_with_slice() {
  ViewSpec v;
  v.name = "front_clipped";
  v.width = 1000;
  v.height = 700;
  v.title = "Wall & flow <t = 1.25 s>";
  v.camera.fit = false;
  v.camera.position = {0.012345678901234567, -0.43210987654321, 0.0701};
  v.camera.focal_point = {0.012345678901234567, 0.0031415926535897933, 0.0701};
  v.camera.view_up = {0, 0, 1};
  v.camera.parallel_scale = 0.098765432109876543;
  v.clip.enabled = true;
  v.clip.normal = {0, -1, 0};
  v.clip.origin_at_centre = false;
  v.clip.origin = {0.012345678901234567, 0.0031415926535897933, 0.0701};
  v.wall.field = "lambda";
  v.wall.range = {0.81, 1.2300000000000002};
  v.wall.opacity = 0.85;
  v.slice.enabled = true;
  v.slice.axis = 1;
  v.slice.at_centre = false;
  v.slice.position = 0.0031415926535897933;
  v.slice.field = "speed";
  v.slice.range = {0, 0.037};
  return v;
}

class ParaviewState : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gisim_pvsm_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // An '&' in the run folder's name must survive the XML.
    files_.structure_pvd = (dir_ / "run & co" / "structure.pvd").string();
    files_.surface_pvd = (dir_ / "run & co" / "surface.pvd").string();
    files_.fields_pvd = (dir_ / "run & co" / "fields.pvd").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string state_path() const { return (dir_ / "view.pvsm").string(); }

  fs::path dir_;
  RunSeriesFiles files_;
};

TEST_F(ParaviewState, CameraAndClipOfTheViewAreWritten) {
  const ViewSpec v = clipped_view_with_slice();
  write_paraview_state(state_path(), files_, v, 1.25);
  EXPECT_FALSE(fs::exists(state_path() + ".tmp"));
  const ParsedState s(state_path());

  vtkXMLDataElement* view = s.one("RenderView");
  EXPECT_EQ(s.numbers(view, "CameraPosition"), xyz(v.camera.position));
  EXPECT_EQ(s.numbers(view, "CameraFocalPoint"), xyz(v.camera.focal_point));
  EXPECT_EQ(s.numbers(view, "CameraViewUp"), xyz(v.camera.view_up));
  EXPECT_EQ(s.numbers(view, "CameraParallelScale"), std::vector<double>{v.camera.parallel_scale});
  EXPECT_EQ(s.values(view, "CameraParallelProjection"), std::vector<std::string>{"1"});
  EXPECT_EQ(s.values(view, "ViewSize"), (std::vector<std::string>{"1000", "700"}));
  EXPECT_EQ(s.numbers(view, "Background"), (std::vector<double>{1, 1, 1}));
  EXPECT_EQ(s.values(view, "UseColorPaletteForBackground"), std::vector<std::string>{"0"});

  // ParaView's Clip with Invert on keeps the negative side of the plane: the side -normal.
  vtkXMLDataElement* clip = s.one("Clip");
  EXPECT_EQ(s.target(clip, "Input"), s.source("structure.pvd"));
  EXPECT_EQ(s.values(clip, "Invert"), std::vector<std::string>{"1"});
  vtkXMLDataElement* plane = s.target(clip, "ClipFunction");
  ASSERT_NE(plane, nullptr);
  EXPECT_STREQ(plane->GetAttribute("type"), "Plane");
  EXPECT_EQ(s.numbers(plane, "Origin"), xyz(v.clip.origin));
  EXPECT_EQ(s.numbers(plane, "Normal"), xyz(v.clip.normal));
  // The wall shown is the clip's output.
  EXPECT_EQ(s.target(s.rep("wall"), "Input"), clip);
}

TEST_F(ParaviewState, RangesFilesAndTimeOfTheViewAreWritten) {
  const ViewSpec v = clipped_view_with_slice();
  const double time = 1.2500000000000002;
  write_paraview_state(state_path(), files_, v, time);
  const ParsedState s(state_path());

  std::vector<std::string> names;
  for (vtkXMLDataElement* r : s.of_type("PVDReader")) names.push_back(s.values(r, "FileName").at(0));
  EXPECT_EQ(names, (std::vector<std::string>{files_.structure_pvd, files_.surface_pvd, files_.fields_pvd}));

  EXPECT_EQ(s.numbers(s.one("RenderView"), "ViewTime"), std::vector<double>{time});
  EXPECT_EQ(s.numbers(s.one("TimeKeeper"), "Time"), std::vector<double>{time});
  EXPECT_EQ(s.numbers(s.one("AnimationScene"), "AnimationTime"), std::vector<double>{time});

  // Wall: cell lambda over the view's range, never rescaled by ParaView.
  vtkXMLDataElement* wall = s.rep("wall");
  EXPECT_EQ(s.values(wall, "ColorArrayName"), (std::vector<std::string>{"", "", "", "1", "lambda"}));
  EXPECT_EQ(s.numbers(wall, "Opacity"), std::vector<double>{v.wall.opacity});
  vtkXMLDataElement* lut = s.target(wall, "LookupTable");
  const std::vector<double> rgb = s.numbers(lut, "RGBPoints");
  // The map of our own pictures: its stops spread over the range, the same colours.
  const auto stops = colour_map("wall", "lambda");
  ASSERT_EQ(rgb.size(), 4 * stops.size());
  EXPECT_EQ(rgb[0], v.wall.range.lo);
  EXPECT_EQ(rgb[rgb.size() - 4], v.wall.range.hi);
  for (std::size_t k = 0; k < stops.size(); ++k) {
    EXPECT_NEAR(rgb[4 * k], v.wall.range.lo + stops[k].at * (v.wall.range.hi - v.wall.range.lo), 1e-15);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(rgb[4 * k + 1 + c], stops[k].rgb[c]);
  }
  EXPECT_EQ(s.values(lut, "ColorSpace"), std::vector<std::string>{"0"});
  EXPECT_EQ(s.values(lut, "AutomaticRescaleRangeMode"), std::vector<std::string>{"-1"});
  bool wall_bar = false;
  for (vtkXMLDataElement* bar : s.of_type("ScalarBarWidgetRepresentation"))
    if (s.target(bar, "LookupTable") == lut) {
      wall_bar = true;
      EXPECT_EQ(s.values(bar, "Title"), std::vector<std::string>{field_label("lambda")});
      EXPECT_EQ(s.values(bar, "Visibility"), std::vector<std::string>{"1"});
    }
  EXPECT_TRUE(wall_bar) << "the wall's colour map has no colour bar";

  // Slice: the fields cut normal to y at the position, coloured by |cell velocity|.
  vtkXMLDataElement* slice_rep = s.rep("slice");
  vtkXMLDataElement* cut = s.target(slice_rep, "Input");
  ASSERT_NE(cut, nullptr);
  EXPECT_STREQ(cut->GetAttribute("type"), "Cut");
  EXPECT_EQ(s.target(cut, "Input"), s.source("fields.pvd"));
  vtkXMLDataElement* plane = s.target(cut, "CutFunction");
  EXPECT_EQ(s.numbers(plane, "Normal"), (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(s.numbers(plane, "Origin").at(1), v.slice.position);
  EXPECT_EQ(s.values(slice_rep, "ColorArrayName"), (std::vector<std::string>{"", "", "", "1", "velocity"}));
  vtkXMLDataElement* slice_lut = s.target(slice_rep, "LookupTable");
  EXPECT_NE(slice_lut, lut) << "the slice's range needs its own colour map";
  EXPECT_EQ(s.numbers(slice_lut, "RGBPoints").at(0), v.slice.range.lo);
  EXPECT_EQ(s.numbers(slice_lut, "RGBPoints").end()[-4], v.slice.range.hi);
  EXPECT_EQ(s.values(slice_lut, "VectorMode"), std::vector<std::string>{"0"});  // Magnitude

  // The wall's section on the same plane, black.
  vtkXMLDataElement* section = s.target(s.rep("wall section"), "Input");
  EXPECT_EQ(s.target(section, "Input"), s.source("structure.pvd"));
  EXPECT_EQ(s.numbers(s.target(section, "CutFunction"), "Origin").at(1), v.slice.position);
  EXPECT_EQ(s.numbers(s.rep("wall section"), "DiffuseColor"), (std::vector<double>{0, 0, 0}));

  EXPECT_EQ(s.values(s.one("TextSource"), "Text"), std::vector<std::string>{v.title});
}

TEST_F(ParaviewState, AViewWithoutSliceOrClipHasNoSliceOrClipProxy) {
  ViewSpec v = clipped_view_with_slice();
  v.slice.enabled = false;
  v.clip.enabled = false;
  v.wall.field = "speed";
  write_paraview_state(state_path(), files_, v, 0.5);
  const ParsedState s(state_path());
  EXPECT_TRUE(s.of_type("Cut").empty());
  EXPECT_TRUE(s.of_type("Clip").empty());
  vtkXMLDataElement* wall = s.rep("wall");
  EXPECT_EQ(s.target(wall, "Input"), s.source("structure.pvd"));
  EXPECT_EQ(s.values(wall, "ColorArrayName"), (std::vector<std::string>{"", "", "", "0", "velocity"}));
  EXPECT_EQ(s.of_type("ScalarBarWidgetRepresentation").size(), 1u);
}

TEST_F(ParaviewState, AbsentSeriesAreNotOpened) {
  ViewSpec v = clipped_view_with_slice();
  v.interface.enabled = true;
  v.interface.speed_range = {0, 0.02};
  files_.fields_pvd.clear();  // a run without fluid output: no slice, no resampled interface
  write_paraview_state(state_path(), files_, v, 0.5);
  const ParsedState s(state_path());
  EXPECT_EQ(s.of_type("PVDReader").size(), 2u);
  EXPECT_TRUE(s.of_type("Cut").empty());
  EXPECT_TRUE(s.of_type("ResampleWithDataset").empty());
  EXPECT_EQ(s.target(s.rep("interface"), "Input"), s.source("surface.pvd"));
}

TEST_F(ParaviewState, InterfaceIsColouredByTheFluidVelocityResampledOntoIt) {
  ViewSpec v = clipped_view_with_slice();
  v.interface.enabled = true;
  v.interface.speed_range = {0.001, 0.02};
  write_paraview_state(state_path(), files_, v, 0.5);
  const ParsedState s(state_path());
  vtkXMLDataElement* resample = s.one("ResampleWithDataset");
  EXPECT_EQ(s.target(resample, "SourceDataArrays"), s.source("fields.pvd"));
  EXPECT_EQ(s.target(resample, "DestinationMesh"), s.source("surface.pvd"));
  vtkXMLDataElement* rep = s.rep("interface");
  EXPECT_EQ(s.target(rep, "Input"), resample);
  EXPECT_EQ(s.values(rep, "ColorArrayName"), (std::vector<std::string>{"", "", "", "0", "velocity"}));
  EXPECT_EQ(s.numbers(s.target(rep, "LookupTable"), "RGBPoints").at(0), 0.001);
  EXPECT_EQ(s.numbers(s.target(rep, "LookupTable"), "RGBPoints").end()[-4], 0.02);
}

TEST_F(ParaviewState, UnresolvedViewOrUnwritablePathThrows) {
  ViewSpec v = clipped_view_with_slice();
  const std::string bad = (dir_ / "no such folder" / "view.pvsm").string();
  try {
    write_paraview_state(bad, files_, v, 0);
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  v.camera.fit = true;
  EXPECT_THROW(write_paraview_state(state_path(), files_, v, 0), std::invalid_argument);
  v = clipped_view_with_slice();
  v.slice.range = {};
  EXPECT_THROW(write_paraview_state(state_path(), files_, v, 0), std::invalid_argument);
  EXPECT_FALSE(fs::exists(state_path()));
}

}  // namespace
}  // namespace gisim::solver::render
