#include "libfiber/assign/fiber_assign.hpp"

#include <algorithm>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "libfiber/circular/circular_fibers.hpp"
#include "libfiber/esophagus/esophagus_fibers.hpp"
#include "libfiber/geometry/centerline_projector.hpp"
#include "libfiber/geometry/surface_locator.hpp"
#include "libfiber/geometry/tet_geometry.hpp"
#include "libfiber/longitudinal/longitudinal_fibers.hpp"

namespace gisim::fiber {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Every region must have a rule, and every layer the model needs must be in the mesh.
void check_layers(const FiberInputs& in) {
  const geom::TetMesh& mesh = *in.mesh;
  const FiberParams& params = *in.params;
  for (const auto& name : mesh.region_names)
    if (!params.layers.count(name)) {
      std::vector<std::string> known;
      for (const auto& [k, rule] : params.layers) known.push_back(k);
      throw std::runtime_error(in.mesh_path + ": layer '" + name + "' has no rule in " + in.params_path +
                               " field 'layers'; layers with rules: " + join(known));
    }
  const auto& required = params.required_layers.at(in.planes->model);
  for (const auto& name : required)
    if (mesh.region_index(name) < 0)
      throw std::runtime_error(in.mesh_path + ": layer '" + name + "' is missing; model '" + in.planes->model + "' (" +
                               in.planes_path + ") needs layers " + join(required) + " (" + in.params_path +
                               " field 'required_layers." + in.planes->model +
                               "'); the mesh has: " + join(mesh.region_names));
}

std::vector<int> elements_of_region(const geom::TetMesh& mesh, int region) {
  std::vector<int> out;
  for (long e = 0; e < mesh.tets.rows(); ++e)
    if (mesh.tet_region(e) == region) out.push_back(static_cast<int>(e));
  return out;
}

}  // namespace

FiberField assign_fibers(const FiberInputs& in, const ProgressFn& progress) {
  const geom::TetMesh& mesh = *in.mesh;
  const geom::PlanesFile& planes = *in.planes;
  const FiberParams& params = *in.params;
  const long m = mesh.tets.rows();
  check_layers(in);

  FiberField out;
  progress("centroids and centerline projection of " + std::to_string(m) + " elements");
  out.centroids = tet_centroids(mesh);
  const CenterlineProjector centerline(planes.centerline);
  out.arc_length.resize(m);
  geom::Points3 axes(m, 3), centerline_points(m, 3);
#pragma omp parallel for schedule(static)
  for (long e = 0; e < m; ++e) {
    const CenterlinePoint q = centerline.project(out.centroids.row(e).transpose());
    out.arc_length(e) = q.s;
    axes.row(e) = q.tangent.transpose();
    centerline_points.row(e) = q.point.transpose();
  }

  out.fiber = geom::Points3::Zero(m, 3);
  out.fiber_kind = Eigen::VectorXi::Zero(m);
  geom::Points3 wall_normals = geom::Points3::Zero(m, 3);
  std::vector<FiberKind> layer_kinds(mesh.region_names.size(), FiberKind::none);
  std::vector<long> layer_fallbacks(mesh.region_names.size(), 0);

  for (std::size_t r = 0; r < mesh.region_names.size(); ++r) {
    const std::string& name = mesh.region_names[r];
    const LayerRule& rule = params.layers.at(name);
    layer_kinds[r] = rule.kind;
    if (rule.kind == FiberKind::none) continue;
    // In space order, so each nearest-point search can start from the previous element's answer.
    const std::vector<int> elements = spatial_order(out.centroids, elements_of_region(mesh, static_cast<int>(r)));
    progress(to_string(rule.kind) + " fibers of layer " + name + " (" + std::to_string(elements.size()) + " elements)");
    const std::string who = "layer '" + name + "' in " + in.params_path;
    for (int e : elements) out.fiber_kind(e) = static_cast<int>(rule.kind);

    if (rule.method == FiberMethod::esophagus_axis) {
      if (!planes.esophagus)
        throw std::runtime_error(in.params_path + ": field 'layers." + name +
                                 ".method' = \"esophagus_axis\": needs the 'esophagus' block of the planes file, "
                                 "which " +
                                 in.planes_path + " (model '" + planes.model + "') does not have");
      layer_fallbacks[r] = assign_esophagus_fibers(out.centroids, elements, *planes.esophagus, rule.kind, out.fiber);
      for (int e : elements) axes.row(e) = planes.esophagus->direction.transpose();
      continue;
    }

    const SurfaceLocator wall(mesh.nodes, surface_triangles(mesh, rule.surfaces, in.mesh_path, who));
    if (rule.method == FiberMethod::plane_projection) {
      layer_fallbacks[r] =
          assign_circular_fibers(out.centroids, elements, axes, centerline_points, wall, out.fiber, wall_normals);
      continue;
    }

    // Guide curves: built once, on first use.
    if (out.guide_curves.empty()) {
      if (in.guide_curves == nullptr)
        throw std::runtime_error(in.params_path + ": field 'layers." + name +
                                 ".method' = \"guide_curves\": no guide-curve file was given");
      const GuideCurveParams& gp = params.guide_curves;
      const geom::Triangles guide_surface =
          surface_triangles(mesh, {gp.surface}, in.mesh_path, "guide_curves.surface in " + in.params_path);
      const SurfaceLocator surface(mesh.nodes, guide_surface);
      const SurfaceRayCaster rays(mesh.nodes, guide_surface);
      progress("guide curves: " + std::to_string(in.guide_curves->curves.size()) + " splines on surface " + gp.surface);
      out.guide_curve_limits = guide_curve_limits(gp, planes, in.planes_path, rays, gp.surface);
      out.guide_curves =
          build_guide_curves(*in.guide_curves, planes, in.planes_path, centerline, surface, rays, gp.surface,
                             gp.sample_spacing, out.guide_curve_limits.max_control_point_offset);
    }
    const LongitudinalStats stats =
        assign_longitudinal_fibers(out.centroids, elements, out.guide_curves, wall, out.fiber, wall_normals);
    layer_fallbacks[r] = stats.fallbacks;
    out.max_guide_curve_distance = std::max(out.max_guide_curve_distance, stats.max_curve_distance);
    const GuideCurveLimits& limits = out.guide_curve_limits;
    if (stats.max_curve_distance > limits.max_element_distance) {
      const Eigen::Vector3d c = out.centroids.row(stats.farthest_element).transpose();
      throw std::runtime_error(
          in.guide_curves->path + ": the guide curves do not cover layer '" + name + "': element " +
          std::to_string(stats.farthest_element) + " at (" + num(c(0)) + ", " + num(c(1)) + ", " + num(c(2)) + ") is " +
          num(stats.max_curve_distance) + " m from the nearest curve; allowed " + num(limits.max_element_distance) +
          " m (" + in.params_path + " field 'guide_curves.max_element_distance_factor' = " +
          num(params.guide_curves.max_element_distance_factor) + " x the outer half-width " + num(limits.model_length) +
          " m of the widest plane " + std::to_string(limits.widest_plane) + " of " + in.planes_path + ")");
    }
  }

  progress("activation bands of " + std::to_string(planes.planes.size()) + " planes");
  std::vector<int> activated;
  for (const auto& name : params.activation.layers) {
    const int r = mesh.region_index(name);
    if (r < 0) continue;  // a layer of another model (esophagus layers in a stomach model)
    const std::vector<int> e = elements_of_region(mesh, r);
    activated.insert(activated.end(), e.begin(), e.end());
  }
  out.activation = assign_activation_planes(out.centroids, activated, planes.planes, params.activation.band_half_width,
                                            params.activation.section_margin);
  if (out.activation.elements_in_two_bands > 0)
    throw std::runtime_error(in.params_path +
                             ": field 'activation.band_half_width' = " + num(params.activation.band_half_width) +
                             ": the bands of planes " + std::to_string(out.activation.overlap_planes[0]) + " and " +
                             std::to_string(out.activation.overlap_planes[1]) + " overlap (element " +
                             std::to_string(out.activation.overlap_element) + " and " +
                             std::to_string(out.activation.elements_in_two_bands - 1) +
                             " more in two bands); allowed: a width that keeps every element in at most one band");
  for (std::size_t k = 0; k < planes.planes.size(); ++k)
    if (out.activation.plane_elements[k] == 0)
      throw std::runtime_error(in.planes_path + ": field 'planes[" + std::to_string(k) +
                               "]': the plane owns no element of the activated layers (" +
                               join(params.activation.layers) + ") of " + in.mesh_path +
                               " within activation.band_half_width = " + num(params.activation.band_half_width) +
                               " m; the plane does not cut the mesh");

  progress("fiber quality");
  const FaceNeighbours neighbours = tet_face_neighbours(mesh.tets);
  out.quality = layer_quality(mesh, layer_kinds, out.fiber, axes, wall_normals, neighbours);
  for (std::size_t r = 0; r < out.quality.size(); ++r) out.quality[r].fallbacks = layer_fallbacks[r];
  return out;
}

}  // namespace gisim::fiber
