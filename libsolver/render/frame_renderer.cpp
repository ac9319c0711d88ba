#include "libsolver/render/frame_renderer.hpp"

#include "libsolver/render/colour_maps.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellDataToPointData.h>
#include <vtkClipPolyData.h>
#include <vtkTrivialProducer.h>
#include <vtkAlgorithmOutput.h>
#include <vtkColorTransferFunction.h>
#include <vtkCutter.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace gisim::solver::render {
namespace {

// The scene's band in the picture, as fractions of its height from the bottom: the title and
// the time above it, the colour bars and the scale bar below.
constexpr double kBandBottom = 0.15, kBandTop = 0.91;

// Round colour-bar ticks for [lo, hi]: the smallest step of 1, 2, 2.5 or 5 times a power of ten
// that covers the range from a multiple of itself in at most six intervals.
struct Ticks {
  double lo = 0, step = 1;
  int intervals = 4;
};

Ticks round_ticks(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span)) return {lo, span > 0 ? span / 4 : 1, 4};
  const double first_decade = std::pow(10.0, std::floor(std::log10(span / 6)));
  for (double decade = first_decade;; decade *= 10)
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      const double step = m * decade, start = std::floor(lo / step + 1e-9) * step;
      const int n = int(std::ceil((hi - start) / step - 1e-9));
      if (n <= 6) return {start, step, std::max(n, 1)};
    }
}

ColourRange round_range(const ColourRange& r) {
  const Ticks t = round_ticks(r.lo, r.hi);
  return {t.lo, t.lo + t.intervals * t.step};
}

vtkSmartPointer<vtkLookupTable> lookup_table(const std::string& layer, const std::string& field, const ColourRange& r) {
  vtkNew<vtkColorTransferFunction> ctf;
  for (const ColourStop& s : colour_map(layer, field)) ctf->AddRGBPoint(s.at, s.rgb[0], s.rgb[1], s.rgb[2]);
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(256);
  for (int i = 0; i < 256; ++i) {
    double rgb[3];
    ctf->GetColor(i / 255.0, rgb);
    lut->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  lut->SetRange(r.lo, r.hi);
  lut->SetBelowRangeColor(lut->GetTableValue(0));
  lut->SetAboveRangeColor(lut->GetTableValue(255));
  lut->UseBelowRangeColorOn();
  lut->UseAboveRangeColorOn();
  return lut;
}

Eigen::Vector3d right_of(const CameraSpec& c) {
  const Eigen::Vector3d look = (c.focal_point - c.position).normalized();
  return look.cross(c.view_up).normalized();
}

Eigen::Vector3d up_of(const CameraSpec& c) {
  const Eigen::Vector3d look = (c.focal_point - c.position).normalized();
  return right_of(c).cross(look).normalized();
}

vtkSmartPointer<vtkPolyData> wall_polydata(const WallView& wall) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(wall.points.rows());
  for (Eigen::Index i = 0; i < wall.points.rows(); ++i)
    points->SetPoint(i, wall.points(i, 0), wall.points(i, 1), wall.points(i, 2));
  vtkNew<vtkCellArray> triangles;
  triangles->AllocateExact(vtkIdType(wall.faces.size()), 3 * vtkIdType(wall.faces.size()));
  vtkNew<vtkDoubleArray> values;
  values->SetName("value");
  values->SetNumberOfValues(vtkIdType(wall.faces.size()));
  for (std::size_t f = 0; f < wall.faces.size(); ++f) {
    const vtkIdType ids[3] = {wall.faces[f].nodes[0], wall.faces[f].nodes[1], wall.faces[f].nodes[2]};
    triangles->InsertNextCell(3, ids);
    values->SetValue(vtkIdType(f), wall.value(Eigen::Index(f)));
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  poly->GetCellData()->SetScalars(values);
  return poly;
}

vtkSmartPointer<vtkPolyData> interface_polydata(const SurfaceMesh& mesh, const FluidFrame* fluid) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.points.rows());
  vtkNew<vtkDoubleArray> speed;
  speed->SetName("speed");
  speed->SetNumberOfValues(mesh.points.rows());
  for (Eigen::Index i = 0; i < mesh.points.rows(); ++i) {
    const Eigen::Vector3d p = mesh.points.row(i).transpose();
    points->SetPoint(i, p.data());
    speed->SetValue(i, fluid ? interpolate_cells(*fluid, fluid->speed, p) : 0.0);
  }
  vtkNew<vtkCellArray> triangles;
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    triangles->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  poly->GetPointData()->SetScalars(speed);
  return poly;
}

// The cell layer of `fluid` through the slice position, as quads at the layer's centre plane.
vtkSmartPointer<vtkPolyData> slice_polydata(const FluidFrame& fluid, const SliceLayer& slice, double& plane_at) {
  const int a = slice.axis, u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;
  const int layer =
      std::clamp(int(std::floor((slice.position - fluid.lower[a]) / fluid.h)), 0, fluid.n[std::size_t(a)] - 1);
  plane_at = fluid.lower[a] + (layer + 0.5) * fluid.h;
  const int nu = fluid.n[std::size_t(u)], nv = fluid.n[std::size_t(v)];
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(nu + 1) * (nv + 1));
  for (int jv = 0; jv <= nv; ++jv)
    for (int iu = 0; iu <= nu; ++iu) {
      Eigen::Vector3d p;
      p[a] = plane_at;
      p[u] = fluid.lower[u] + iu * fluid.h;
      p[v] = fluid.lower[v] + jv * fluid.h;
      points->SetPoint(vtkIdType(jv) * (nu + 1) + iu, p.data());
    }
  const std::vector<double>& values = slice.field == "speed" ? fluid.speed : fluid.field;
  vtkNew<vtkCellArray> quads;
  quads->AllocateExact(vtkIdType(nu) * nv, 4 * vtkIdType(nu) * nv);
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName(slice.field.c_str());
  scalars->SetNumberOfValues(vtkIdType(nu) * nv);
  for (int jv = 0; jv < nv; ++jv)
    for (int iu = 0; iu < nu; ++iu) {
      const vtkIdType c = vtkIdType(jv) * (nu + 1) + iu;
      const vtkIdType ids[4] = {c, c + 1, c + nu + 2, c + nu + 1};
      quads->InsertNextCell(4, ids);
      std::array<int, 3> ijk{};
      ijk[std::size_t(a)] = layer;
      ijk[std::size_t(u)] = iu;
      ijk[std::size_t(v)] = jv;
      scalars->SetValue(vtkIdType(jv) * nu + iu, values[std::size_t(fluid.index(ijk[0], ijk[1], ijk[2]))]);
    }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(quads);
  poly->GetCellData()->SetScalars(scalars);
  return poly;
}

vtkSmartPointer<vtkScalarBarActor> colour_bar(vtkLookupTable* lut, const std::string& title, double x0, double width) {
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetTitle(title.c_str());
  bar->SetOrientationToHorizontal();
  bar->SetPosition(x0, 0.012);
  bar->SetWidth(width);
  bar->SetHeight(0.125);
  // Labels on the round ticks when the range has them (automatic ranges always do).
  const double* range = lut->GetRange();
  const Ticks ticks = round_ticks(range[0], range[1]);
  const bool on_ticks = std::abs(ticks.lo - range[0]) < 1e-9 * ticks.step &&
                        std::abs(ticks.lo + ticks.intervals * ticks.step - range[1]) < 1e-9 * ticks.step;
  bar->SetNumberOfLabels(on_ticks ? ticks.intervals + 1 : 5);
  bar->SetLabelFormat("%g");
  bar->SetBarRatio(0.28);
  bar->SetTextPositionToPrecedeScalarBar();
  bar->UnconstrainedFontSizeOn();
  bar->DrawTickLabelsOn();
  for (vtkTextProperty* t : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
    t->SetColor(0.1, 0.1, 0.1);
    t->ShadowOff();
    t->ItalicOff();
    t->BoldOff();
    t->SetFontFamilyToArial();
  }
  return bar;
}

// A round length near a fifth of the visible width: 1, 2 or 5 times a power of ten.
double round_scale_length(double visible_width) {
  const double target = visible_width / 5, decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= target) return m * decade;
  return decade;
}

std::string length_text(double metres) {
  char b[32];
  if (metres >= 0.01 - 1e-12)
    std::snprintf(b, sizeof b, "%g cm", metres * 100);
  else
    std::snprintf(b, sizeof b, "%g mm", metres * 1000);
  return b;
}

}  // namespace

ViewSpec resolve_view(const ViewSpec& view, const SceneExtent& extent) {
  ViewSpec v = view;
  // A slice spans the fluid box, so the camera holds the box too.
  Eigen::AlignedBox3d box = extent.scene;
  if (view.slice.enabled || box.isEmpty()) box.extend(extent.fluid_box);
  if (box.isEmpty()) throw std::runtime_error("render: the run's frames hold nothing to draw");
  const Eigen::Vector3d centre = box.center();
  auto range_of = [&](const std::string& key, ColourRange given) {
    if (!given.automatic()) return given;
    const auto it = extent.data_ranges.find(key);
    ColourRange r = it == extent.data_ranges.end() ? ColourRange{0, 1} : it->second;
    if (!(r.hi > r.lo)) {
      const double pad = std::max(1e-12 * std::abs(r.lo), 1e-300);
      return ColourRange{r.lo - pad, r.hi + pad};
    }
    return round_range(r);
  };
  v.wall.range = range_of("wall:" + v.wall.field, v.wall.range);
  v.interface.speed_range = range_of("interface:speed", v.interface.speed_range);
  v.slice.range = range_of("slice:" + v.slice.field, v.slice.range);
  if (v.clip.origin_at_centre) {
    v.clip.origin = centre;
    v.clip.origin_at_centre = false;
  }
  if (v.slice.at_centre) {
    v.slice.position = (extent.fluid_box.isEmpty() ? box : extent.fluid_box).center()[v.slice.axis];
    v.slice.at_centre = false;
  }
  if (v.camera.fit) {
    CameraSpec& c = v.camera;
    const double diagonal = box.diagonal().norm();
    c.focal_point = centre;
    c.position = centre + c.direction * 2 * diagonal;
    const Eigen::Vector3d right = right_of(c), up = up_of(c);
    double half_w = 0, half_h = 0;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d d = box.corner(Eigen::AlignedBox3d::CornerType(corner)) - centre;
      half_w = std::max(half_w, std::abs(d.dot(right)));
      half_h = std::max(half_h, std::abs(d.dot(up)));
    }
    const double band = kBandTop - kBandBottom;
    const double metres_per_pixel =
        1.04 * std::max({2 * half_w / v.width, 2 * half_h / (band * v.height), 1e-12}) / c.zoom;
    c.parallel_scale = 0.5 * metres_per_pixel * v.height;
    // The scene's centre at the band's centre, not the picture's.
    const double lift = (0.5 * (kBandBottom + kBandTop) - 0.5) * v.height * metres_per_pixel;
    c.focal_point -= lift * up;
    c.position -= lift * up;
    c.view_up = up;
    c.fit = false;
  }
  return v;
}

Eigen::Vector2d pixel_of(const ViewSpec& v, const Eigen::Vector3d& p) {
  const double metres_per_pixel = 2 * v.camera.parallel_scale / v.height;
  const Eigen::Vector3d d = p - v.camera.focal_point;
  return {0.5 * v.width + d.dot(right_of(v.camera)) / metres_per_pixel,
          0.5 * v.height - d.dot(up_of(v.camera)) / metres_per_pixel};
}

struct FrameRenderer::Impl {
  ViewSpec view;
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkSmartPointer<vtkLookupTable> wall_lut, interface_lut, slice_lut;
  std::vector<vtkSmartPointer<vtkScalarBarActor>> bars;
  vtkNew<vtkTextActor> title, clock, scale_label;
  vtkNew<vtkActor2D> scale_bar;
};

FrameRenderer::FrameRenderer(const ViewSpec& resolved) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.view = resolved;
  if (resolved.camera.fit) throw std::invalid_argument("FrameRenderer: the view must be resolved (resolve_view)");
  m.window->SetOffScreenRendering(1);
  m.window->SetSize(resolved.width, resolved.height);
  m.window->SetMultiSamples(0);
  m.window->SetAlphaBitPlanes(1);
  m.window->AddRenderer(m.renderer);
  m.renderer->SetBackground(1, 1, 1);
  m.renderer->SetUseFXAA(true);
  // Depth peeling only where something is translucent: it multiplies the passes per frame.
  const bool translucent = (resolved.wall.enabled && resolved.wall.opacity < 1) ||
                           (resolved.interface.enabled && resolved.interface.opacity < 1);
  m.renderer->SetUseDepthPeeling(translucent);
  m.renderer->SetMaximumNumberOfPeels(8);
  m.renderer->SetOcclusionRatio(0.0);

  vtkCamera* cam = m.renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetPosition(resolved.camera.position.data());
  cam->SetFocalPoint(resolved.camera.focal_point.data());
  cam->SetViewUp(resolved.camera.view_up.data());
  cam->SetParallelScale(resolved.camera.parallel_scale);

  // Text scales with the picture so a 600-pixel thumbnail and a 2400-pixel print read alike.
  const int font = std::max(10, int(std::lround(resolved.height * 0.026)));
  auto style = [&](vtkTextProperty* t, int size) {
    t->SetColor(0.1, 0.1, 0.1);
    t->SetFontSize(size);
    t->SetFontFamilyToArial();
    t->ShadowOff();
  };
  m.title->SetInput(resolved.title.c_str());
  style(m.title->GetTextProperty(), font + 2);
  m.title->GetTextProperty()->SetJustificationToCentered();
  m.title->GetTextProperty()->SetVerticalJustificationToTop();
  m.title->SetDisplayPosition(resolved.width / 2, resolved.height - int(0.015 * resolved.height));
  style(m.clock->GetTextProperty(), font);
  m.clock->GetTextProperty()->SetVerticalJustificationToTop();
  m.clock->SetDisplayPosition(int(0.02 * resolved.width), resolved.height - int(0.06 * resolved.height));

  std::vector<std::pair<vtkLookupTable*, std::string>> coloured;
  if (resolved.wall.enabled) {
    m.wall_lut = lookup_table("wall", resolved.wall.field, resolved.wall.range);
    coloured.emplace_back(m.wall_lut, "wall: " + field_label(resolved.wall.field));
  }
  if (resolved.slice.enabled) {
    m.slice_lut = lookup_table("slice", resolved.slice.field, resolved.slice.range);
    coloured.emplace_back(m.slice_lut, "fluid: " + field_label(resolved.slice.field));
  }
  if (resolved.interface.enabled) {
    m.interface_lut = lookup_table("interface", "speed", resolved.interface.speed_range);
    coloured.emplace_back(m.interface_lut, "interface: " + field_label("speed"));
  }
  // At most two bars side by side below the band; a third layer would crowd the picture.
  const std::size_t shown = std::min<std::size_t>(coloured.size(), 2);
  for (std::size_t i = 0; i < shown; ++i) {
    const double width = shown == 1 ? 0.46 : 0.40, x0 = shown == 1 ? 0.5 - width / 2 : 0.06 + 0.5 * double(i);
    auto bar = colour_bar(coloured[i].first, coloured[i].second, x0, width);
    bar->GetTitleTextProperty()->SetFontSize(font);
    bar->GetLabelTextProperty()->SetFontSize(font - 2);
    m.bars.push_back(bar);
  }

  // The scale bar: a horizontal line of a round length at the band's lower left.
  const double metres_per_pixel = 2 * resolved.camera.parallel_scale / resolved.height;
  const double length =
      resolved.scale_bar > 0 ? resolved.scale_bar : round_scale_length(resolved.width * metres_per_pixel);
  const double pixels = length / metres_per_pixel, x0 = 0.04 * resolved.width,
               y0 = (kBandBottom + 0.02) * resolved.height;
  vtkNew<vtkPoints> ends;
  ends->InsertNextPoint(x0, y0, 0);
  ends->InsertNextPoint(x0 + pixels, y0, 0);
  ends->InsertNextPoint(x0, y0 - 0.008 * resolved.height, 0);
  ends->InsertNextPoint(x0, y0 + 0.008 * resolved.height, 0);
  ends->InsertNextPoint(x0 + pixels, y0 - 0.008 * resolved.height, 0);
  ends->InsertNextPoint(x0 + pixels, y0 + 0.008 * resolved.height, 0);
  vtkNew<vtkCellArray> lines;
  for (vtkIdType pair : {0, 2, 4}) {
    const vtkIdType ids[2] = {pair, pair + 1};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkPolyData> bar_poly;
  bar_poly->SetPoints(ends);
  bar_poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper2D> bar_mapper;
  bar_mapper->SetInputData(bar_poly);
  m.scale_bar->SetMapper(bar_mapper);
  m.scale_bar->GetProperty()->SetColor(0.1, 0.1, 0.1);
  m.scale_bar->GetProperty()->SetLineWidth(std::max(2.0, resolved.height / 400.0));
  m.scale_label->SetInput(length_text(length).c_str());
  style(m.scale_label->GetTextProperty(), font);
  m.scale_label->GetTextProperty()->SetJustificationToCentered();
  m.scale_label->SetDisplayPosition(int(x0 + pixels / 2), int(y0 + 0.012 * resolved.height));
}

FrameRenderer::~FrameRenderer() = default;

void FrameRenderer::render(const FrameData& data, const std::string& png_path) {
  Impl& m = *impl_;
  const ViewSpec& v = m.view;
  m.renderer->RemoveAllViewProps();
  // Props of the last frame go with RemoveAllViewProps; the pipelines below are built anew so
  // no frame sees another's data.
  auto add_surface = [&](vtkPolyData* poly, vtkLookupTable* lut, bool cell_scalars, double opacity) {
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(poly);
    normals->SetFeatureAngle(60);
    normals->ConsistencyOff();
    normals->AutoOrientNormalsOff();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(normals->GetOutputPort());
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
    if (cell_scalars)
      mapper->SetScalarModeToUseCellData();
    else
      mapper->SetScalarModeToUsePointData();
    mapper->InterpolateScalarsBeforeMappingOn();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetOpacity(opacity);
    actor->GetProperty()->SetAmbient(0.15);
    actor->GetProperty()->SetDiffuse(0.75);
    actor->GetProperty()->SetSpecular(0.1);
    actor->GetProperty()->SetSpecularPower(30);
    actor->GetProperty()->BackfaceCullingOff();
    m.renderer->AddActor(actor);
  };
  auto add_wall = [&](vtkAlgorithmOutput* port) {
    if (!v.wall.smooth) {
      port->GetProducer()->Update();
      add_surface(vtkPolyData::SafeDownCast(port->GetProducer()->GetOutputDataObject(port->GetIndex())), m.wall_lut,
                  true, v.wall.opacity);
      return;
    }
    vtkNew<vtkCellDataToPointData> to_points;
    to_points->SetInputConnection(port);
    to_points->PassCellDataOff();
    to_points->Update();
    add_surface(vtkPolyData::SafeDownCast(to_points->GetOutput()), m.wall_lut, false, v.wall.opacity);
  };
  double slice_at = 0;
  const double metres_per_pixel = 2 * v.camera.parallel_scale / v.height;
  const Eigen::Vector3d towards_camera = (v.camera.position - v.camera.focal_point).normalized();
  std::vector<vtkSmartPointer<vtkPolyData>> walls;
  for (const WallView* wall : data.walls) walls.push_back(wall_polydata(*wall));
  if (v.wall.enabled)
    for (auto& wall : walls) {
      if (v.clip.enabled) {
        vtkNew<vtkPlane> plane;
        plane->SetOrigin(v.clip.origin.data());
        plane->SetNormal(v.clip.normal.data());
        vtkNew<vtkClipPolyData> clip;
        clip->SetInputData(wall);
        clip->SetClipFunction(plane);
        clip->InsideOutOn();  // keeps n . (x - origin) < 0, the side away from the normal
        clip->Update();
        add_wall(clip->GetOutputPort());
      } else {
        vtkNew<vtkTrivialProducer> source;
        source->SetOutput(wall);
        add_wall(source->GetOutputPort());
      }
    }
  if (v.interface.enabled && data.interface && !data.interface->triangles.empty())
    add_surface(interface_polydata(*data.interface, data.fluid), m.interface_lut, false, v.interface.opacity);
  if (v.slice.enabled && data.fluid) {
    auto slice = slice_polydata(*data.fluid, v.slice, slice_at);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(slice);
    mapper->SetLookupTable(m.slice_lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->SetScalarModeToUseCellData();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->LightingOff();
    m.renderer->AddActor(actor);
    if (v.slice.wall_section) {
      Eigen::Vector3d normal = Eigen::Vector3d::Zero(), origin = Eigen::Vector3d::Zero();
      normal[v.slice.axis] = 1;
      origin[v.slice.axis] = slice_at;
      for (auto& wall : walls) {
        vtkNew<vtkPlane> plane;
        plane->SetOrigin(origin.data());
        plane->SetNormal(normal.data());
        vtkNew<vtkCutter> cut;
        cut->SetInputData(wall);
        cut->SetCutFunction(plane);
        vtkNew<vtkPolyDataMapper> lines;
        lines->SetInputConnection(cut->GetOutputPort());
        lines->ScalarVisibilityOff();
        vtkNew<vtkActor> section;
        section->SetMapper(lines);
        section->GetProperty()->SetColor(0.05, 0.05, 0.05);
        section->GetProperty()->SetLineWidth(std::max(2.0, v.height / 450.0));
        section->GetProperty()->LightingOff();
        // Two pixels towards the camera, so the section is drawn over the slice it lies in.
        Eigen::Vector3d lift = 2 * metres_per_pixel * towards_camera;
        section->SetPosition(lift.data());
        m.renderer->AddActor(section);
      }
    }
  }
  char clock[64];
  std::snprintf(clock, sizeof clock, "t = %.3f s", data.time);
  m.clock->SetInput(clock);
  m.renderer->AddActor2D(m.clock);
  if (!v.title.empty()) m.renderer->AddActor2D(m.title);
  for (auto& bar : m.bars) m.renderer->AddActor2D(bar);
  m.renderer->AddActor2D(m.scale_bar);
  m.renderer->AddActor2D(m.scale_label);
  m.renderer->ResetCameraClippingRange();
  m.window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(m.window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  const std::string tmp = png_path + ".tmp";
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(tmp.c_str());
  writer->Write();
  std::error_code ec;
  if (writer->GetErrorCode() != 0 || !std::filesystem::is_regular_file(tmp, ec)) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(png_path + ": cannot write the picture");
  }
  std::filesystem::rename(tmp, png_path);
}

}  // namespace gisim::solver::render
