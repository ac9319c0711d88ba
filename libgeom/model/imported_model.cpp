// build_imported_model: the stomach-geom job on a segmented cavity surface (stomach_model.hpp).

#include <gmsh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "libgeom/cad/discrete_wall.hpp"
#include "libgeom/checks/surface_checks.hpp"
#include "libgeom/import/tube_centerline.hpp"
#include "libgeom/import/wall_shells.hpp"
#include "libgeom/io/surface_io.hpp"
#include "libgeom/model/stomach_model.hpp"

namespace gisim::geom {

namespace {

/// The centerline's point and unit tangent at arc length s.
struct CenterlinePoint {
  Eigen::Vector3d point, tangent;
};
CenterlinePoint centerline_point(const Centerline& c, double s) {
  CenterlinePoint p;
  centerline_at(c, s, p.point, p.tangent);
  return p;
}

Eigen::Vector3d loop_centroid(const TriSurface& s, const std::vector<int>& loop) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : loop) c += s.vertices.row(i).transpose();
  return c / static_cast<double>(loop.size());
}

/// How far along the centerline, from its end at arc length s_end inward (direction -t at the
/// duodenal end, +t at the fundus end), a ragged end rim reaches: the cut must lie beyond it.
double rim_depth(const TriSurface& s, const std::vector<int>& loop, const Eigen::Vector3d& end_point,
                 const Eigen::Vector3d& inward) {
  double depth = 0;
  for (int i : loop) depth = std::max(depth, (s.vertices.row(i).transpose() - end_point).dot(inward));
  return depth;
}

/// The cavity (outward oriented) with its ends closed by fans about their centroids: the fluid
/// volume a surface open at its ends holds [m^3].
double capped_volume(const CavitySurface& c) {
  const TriSurface& s = c.surface;
  double v = 0;
  for (long f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d a = s.vertices.row(s.faces(f, 0)), b = s.vertices.row(s.faces(f, 1)),
                          d = s.vertices.row(s.faces(f, 2));
    v += a.dot(b.cross(d)) / 6.0;
  }
  // repair_cavity_surface orders each end loop so that its fan (loop[k], loop[k+1], centroid)
  // faces out of the cavity.
  for (const auto& loop : c.ends) {
    const Eigen::Vector3d m = loop_centroid(s, loop);
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Eigen::Vector3d a = s.vertices.row(loop[k]), b = s.vertices.row(loop[(k + 1) % loop.size()]);
      v += a.dot(b.cross(m)) / 6.0;
    }
  }
  return v;
}

}  // namespace

StomachModel build_imported_model(const GmshSession&, const GeometryParams& params, const ImportOptions& import,
                                  const ModelOptions& options, core::Progress& progress) {
  if (options.kind != ModelKind::stomach)
    throw std::runtime_error(import.cavity_surface +
                             ": only the stomach model can be grown from a cavity surface (--model stomach)");
  StomachModel model(params, options.kind);
  ImportSummary summary;
  summary.source = import.cavity_surface;
  summary.scale = import.scale;
  const std::string& src = import.cavity_surface;
  const double h = params.mesh.size;

  progress.begin("cavity surface: repair, ends, remeshing, centerline");
  TriSurface raw = read_surface(src);
  raw.vertices *= import.scale;
  const double diagonal = (raw.vertices.colwise().maxCoeff() - raw.vertices.colwise().minCoeff()).norm();
  if (!(diagonal >= 0.03 && diagonal <= 1.0)) {
    std::ostringstream m;
    m << src << ": the surface's bounding box diagonal is " << diagonal << " m after scaling by " << import.scale
      << "; a stomach spans 0.03 to 1 m (a surface in millimetres needs --surface-scale 0.001)";
    throw std::runtime_error(m.str());
  }
  SurfaceRepairOptions repair_options;
  repair_options.max_hole_diameter = import.max_hole_diameter;
  CavitySurface cavity = repair_cavity_surface(raw, src, repair_options);
  summary.repair = cavity.log;

  // Cut each open end flat, normal to the centerline, just inside its rim; a closed duodenal end
  // (a segmentation that stops at the pylorus' far side) is cut open near its tip.
  TubeEnds ends{cavity.ends, import.fundus_hint};
  const Centerline first = tube_centerline(cavity.surface, ends, src);
  const double length = first.length;
  const Eigen::Vector3d start = first.points.row(0).transpose(),
                        finish = first.points.row(first.points.rows() - 1).transpose();
  int fundus_loop = -1, duodenal_loop = -1;
  for (int e = 0; e < static_cast<int>(cavity.ends.size()); ++e) {
    const Eigen::Vector3d c = loop_centroid(cavity.surface, cavity.ends[e]);
    ((c - start).norm() < (c - finish).norm() ? fundus_loop : duodenal_loop) = e;
  }
  double s_duodenal = 0.97 * length;
  if (duodenal_loop >= 0)
    s_duodenal =
        length -
        rim_depth(cavity.surface, cavity.ends[duodenal_loop], finish, -centerline_point(first, length).tangent) - h;
  double s_fundus = 0;
  if (fundus_loop >= 0)
    s_fundus = rim_depth(cavity.surface, cavity.ends[fundus_loop], start, centerline_point(first, 0).tangent) + h;
  if (s_duodenal - s_fundus < 0.5 * length) {
    std::ostringstream m;
    m << src << ": the surface's open ends are too ragged to cut flat: after cutting beyond their rims only "
      << s_duodenal - s_fundus << " m of its " << length << " m centerline would remain";
    throw std::runtime_error(m.str());
  }
  const CenterlinePoint duodenal_cut = centerline_point(first, s_duodenal);
  cavity = clip_cavity_end(cavity, duodenal_cut.point, duodenal_cut.tangent, src);
  summary.clipped_ends.push_back("duodenal_end");
  if (fundus_loop >= 0) {
    const CenterlinePoint fundus_cut = centerline_point(first, s_fundus);
    cavity = clip_cavity_end(cavity, fundus_cut.point, -fundus_cut.tangent, src);
    summary.clipped_ends.insert(summary.clipped_ends.begin(), "fundus_end");
  }
  progress.update(1, 3, "remeshing to " + std::to_string(h) + " m");
  const CavitySurface as_given = cavity;
  cavity = remesh_cavity_surface(cavity, h);
  summary.vertices = cavity.surface.vertices.rows();
  summary.faces = cavity.surface.faces.rows();
  progress.update(2, 3, "centerline and planes");
  const Centerline centerline = tube_centerline(cavity.surface, {cavity.ends, start}, src);
  summary.centerline_length = centerline.length;

  // The planes at the parametric model's fractions of the centerline; the last one, at the cut
  // itself, is fitted half an element inside it, where the section is still the surface's.
  // Their frames are not the fitted ellipses' axes, which turn at random where a section is
  // nearly round: like the parametric model's, the first axis points toward the greater
  // curvature, in the centerline's bend plane and away from the inside of its bend (the side of
  // the centerline's mean point), so that fiber-assign's guide-curve angles mean the same on
  // every plane. The semi-axes are the fitted ellipse's half-widths along those axes.
  PlanesFile& planes = model.planes;
  planes.model = to_string(options.kind);
  planes.centerline = centerline;
  const BendPlane bend = centerline_bend_plane(centerline);
  const Eigen::Vector3d mean = centerline.points.colwise().mean().transpose();
  double outside = 0;
  for (long i = 0; i < centerline.points.rows(); ++i)
    outside += (centerline.points.row(i).transpose() - mean)
                   .dot(bend.normal.cross(centerline.tangents.row(i).transpose()).normalized());
  const double greater_sign = outside >= 0 ? 1.0 : -1.0;
  const std::vector<double> fractions = plane_fractions(model.layout);
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    const double s = std::min(fractions[k] * centerline.length, centerline.length - 0.5 * h);
    const FittedSection fit = fit_section(cavity.surface, centerline, s, src);
    SectionPlane plane = fit.plane;
    plane.index = static_cast<int>(k) + 1;
    plane.name = model.layout.planes()[k].name;
    plane.major_axis = greater_sign * bend.normal.cross(plane.normal).normalized();
    plane.minor_axis = plane.normal.cross(plane.major_axis);
    // Second moments of the fitted ellipse: (A / 4) (a^2 m m^T + b^2 n n^T); the half-width along
    // a unit e is 2 sqrt(e^T M e / A).
    const Eigen::Vector3d m = fit.plane.major_axis, n = fit.plane.minor_axis;
    auto half_width = [&](const Eigen::Vector3d& e) {
      return std::sqrt(std::pow(fit.plane.semi_major * m.dot(e), 2) + std::pow(fit.plane.semi_minor * n.dot(e), 2));
    };
    plane.semi_major = half_width(plane.major_axis);
    plane.semi_minor = half_width(plane.minor_axis);
    plane.cm_thickness = params.stomach.cm_thickness;
    plane.lm_thickness = params.stomach.lm_thickness;
    summary.max_centroid_offset = std::max(summary.max_centroid_offset, fit.centroid_offset);
    planes.planes.push_back(plane);
  }
  summary.bend_plane_offset = bend.max_offset;
  progress.update(3, 3, "surface ready", true);

  progress.begin("wall shells and tetrahedral mesh (Gmsh, discrete)");
  const WallShells shells = grow_wall_shells(cavity, params.stomach.cm_thickness, params.stomach.lm_thickness, src);
  model.cad = build_discrete_wall(shells, summary.clipped_ends, h);
  model.mesh = mesh_discrete_wall(model.cad);

  progress.begin("surface checks (CGAL)");
  const TetMesh& mesh = model.mesh;
  std::vector<CapPlane> caps;
  for (const auto& end : shells.ends) caps.push_back({end.origin, end.outward_normal});
  for (int r = 0; r < static_cast<int>(mesh.region_names.size()); ++r)
    model.surfaces.emplace_back(mesh.region_names[r], region_boundary(mesh, r));
  model.surfaces.emplace_back("cavity", fluid_boundary(mesh, {"cavity"}, {"cavity_end"}, caps));
  for (const auto& [name, surface] : model.surfaces) {
    require_closed_outward(surface, name + " surface of the mesh grown from " + src);
    model.checks.push_back({name, check_surface(surface)});
  }

  progress.begin("measurements and element quality");
  const int pylorus = params.stomach.pylorus_plane;
  model.measured = true;
  model.measurements = measure_imported_mesh(mesh, planes, pylorus, caps, 3, 10);
  // The design figures are the surface's as given (repaired and cut, before remeshing), so that
  // design against measured shows what remeshing and meshing changed.
  Table1Figures& d = model.design;
  TetMesh given;
  given.nodes = as_given.surface.vertices;
  given.tris = as_given.surface.faces;
  given.tri_surface = Eigen::VectorXi::Zero(given.tris.rows());
  given.surface_names = {"cavity"};
  measure_bend_curvatures(given, planes, pylorus, d);
  d.cavity_volume = capped_volume(as_given);
  d.widest_diameter = 0;
  for (const auto& p : planes.planes)
    if (p.index <= pylorus) d.widest_diameter = std::max(d.widest_diameter, 2 * p.semi_major);
  d.pyloric_diameter = planes.planes.at(pylorus - 1).semi_major + planes.planes.at(pylorus - 1).semi_minor;
  d.cm_thickness = params.stomach.cm_thickness;
  d.lm_thickness = params.stomach.lm_thickness;
  model.quality = mesh_quality(mesh);
  model.imported = summary;
  progress.end();
  return model;
}

}  // namespace gisim::geom
