#include "libfiber/io/fiber_output.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <filesystem>
#include <stdexcept>

#include "libgeom/io/vtk_xml_file.hpp"

namespace gisim::fiber {

namespace {

nlohmann::json stats_json(const AngleStats& s) {
  return {{"count", s.count}, {"mean_deg", s.mean}, {"p95_deg", s.p95}, {"max_deg", s.max}};
}

void write_polydata(const std::string& path, vtkPolyData* data) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(data);
  geom::write_vtk_xml_atomically(writer, path, geom::VtkCompression::ZLib);
}

}  // namespace

nlohmann::json fiber_report(const FiberField& field, const geom::PlanesFile& planes, const FiberParams& params) {
  nlohmann::json j;
  j["format"] = "gisim-fiber-report";
  j["version"] = 1;
  j["units"] = {{"length", "m"}, {"angle", "deg"}};
  j["model"] = planes.model;
  j["elements"] = field.fiber.rows();
  j["layers"] = nlohmann::json::array();
  for (const LayerQuality& q : field.quality) {
    nlohmann::json l = {{"name", q.name},
                        {"fiber", to_string(q.kind)},
                        {"elements", q.elements},
                        {"with_fiber", q.with_fiber},
                        {"unit_error_max", q.unit_error_max},
                        {"fallbacks", q.fallbacks}};
    if (q.kind == FiberKind::circular) l["deviation_from_perpendicular_to_axis"] = stats_json(q.axis_deviation);
    if (q.kind == FiberKind::longitudinal) l["angle_to_axis"] = stats_json(q.axis_deviation);
    if (q.axis_in_wall_angle.count > 0) l["angle_to_axis_in_wall_plane"] = stats_json(q.axis_in_wall_angle);
    if (q.wall_normal_deviation.count > 0)
      l["deviation_from_perpendicular_to_wall_normal"] = stats_json(q.wall_normal_deviation);
    if (q.kind != FiberKind::none) l["neighbour_angle"] = stats_json(q.neighbour_angle);
    j["layers"].push_back(l);
  }
  nlohmann::json planes_json = nlohmann::json::array();
  long assigned = 0;
  for (std::size_t k = 0; k < planes.planes.size(); ++k) {
    planes_json.push_back({{"index", planes.planes[k].index},
                           {"name", planes.planes[k].name},
                           {"elements", field.activation.plane_elements[k]}});
    assigned += field.activation.plane_elements[k];
  }
  j["activation"] = {{"band_half_width", params.activation.band_half_width},
                     {"section_margin", params.activation.section_margin},
                     {"layers", params.activation.layers},
                     {"elements_in_a_band", assigned},
                     {"elements_in_two_bands", field.activation.elements_in_two_bands},
                     {"planes", planes_json}};
  if (!field.guide_curves.empty()) {
    nlohmann::json curves = nlohmann::json::array();
    for (const GuideCurve& c : field.guide_curves)
      curves.push_back({{"name", c.name}, {"length", c.length}, {"samples", c.samples.rows()}});
    j["guide_curves"] = {{"curves", curves},
                         {"max_element_distance", field.max_guide_curve_distance},
                         {"max_element_distance_allowed", field.guide_curve_limits.max_element_distance},
                         {"max_control_point_offset_allowed", field.guide_curve_limits.max_control_point_offset},
                         {"model_length", field.guide_curve_limits.model_length},
                         {"model_length_plane", field.guide_curve_limits.widest_plane}};
  }
  return j;
}

void write_fiber_lines(const std::string& path, const FiberField& field, const geom::TetMesh& mesh,
                       double glyph_length) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkIntArray> kind, layer;
  kind->SetName("fiber_kind");
  layer->SetName("layer");
  for (long e = 0; e < field.fiber.rows(); ++e) {
    if (field.fiber_kind(e) == 0) continue;
    const Eigen::Vector3d c = field.centroids.row(e).transpose();
    const Eigen::Vector3d h = 0.5 * glyph_length * field.fiber.row(e).transpose();
    const Eigen::Vector3d from = c - h, to = c + h;
    const vtkIdType a = points->InsertNextPoint(from.data());
    const vtkIdType b = points->InsertNextPoint(to.data());
    const vtkIdType ids[2] = {a, b};
    lines->InsertNextCell(2, ids);
    kind->InsertNextValue(field.fiber_kind(e));
    layer->InsertNextValue(mesh.tet_region(e));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(lines);
  data->GetCellData()->AddArray(kind);
  data->GetCellData()->AddArray(layer);
  write_polydata(path, data);
}

void write_guide_curves(const std::string& path, const std::vector<GuideCurve>& curves) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkDoubleArray> tangent;
  tangent->SetName("tangent");
  tangent->SetNumberOfComponents(3);
  vtkNew<vtkIntArray> curve_id;
  curve_id->SetName("curve");
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const GuideCurve& g = curves[c];
    lines->InsertNextCell(static_cast<int>(g.samples.rows()));
    for (long i = 0; i < g.samples.rows(); ++i) {
      const Eigen::Vector3d p = g.samples.row(i).transpose(), t = g.tangents.row(i).transpose();
      lines->InsertCellPoint(points->InsertNextPoint(p.data()));
      tangent->InsertNextTuple(t.data());
    }
    curve_id->InsertNextValue(static_cast<int>(c));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(lines);
  data->GetPointData()->AddArray(tangent);
  data->GetCellData()->AddArray(curve_id);
  write_polydata(path, data);
}

}  // namespace gisim::fiber
