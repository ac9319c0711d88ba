#pragma once
// Tube-like test surfaces with closed-form geometry, for the centerline and section fits of an
// imported cavity (libgeom/import) and for tests that offset such a cavity into walls and mesh
// it. All lengths in metres.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "libgeom/io/surface_io.hpp"

namespace gisim::geom::testing {

/// An ellipsoid bent along a circular arc: the centerline is an arc of radius `radius` turning
/// by `angle` in the plane y = 0, starting at the origin heading down (-z) and turning toward
/// +x (centre of curvature (radius, 0, 0)), so the fundus end is up as in the parametric model.
/// The sections normal to the arc are ellipses centred on it with semi-axes
/// a(xi) = semi_a sqrt(1 - xi^2) in the bend plane (along outward(s), away from the centre of
/// curvature) and b(xi) = semi_b sqrt(1 - xi^2) along y, where xi = 2 s_full / (radius angle) - 1
/// runs from -1 to 1 over the whole arc. The tube keeps xi in [-xi0, xi0] (both ends open, flat
/// elliptical loops normal to the arc); a closed end keeps the ellipsoid's pole instead (xi = -1
/// or 1), meshed as one apex vertex. The tube's own arc length s runs from its fundus end.
/// Needs semi_a / radius < 1, else the sections overlap on the inside of the bend.
struct BentEllipsoidTube {
  double radius = 0.12;  // R: the centerline arc's radius [m]
  double angle = 1.5;    // Theta: the angle the arc turns [rad]
  double semi_a = 0.04;  // A: in-bend-plane semi-axis at xi = 0 [m]
  double semi_b = 0.03;  // B: out-of-plane semi-axis at xi = 0 [m]
  double xi0 = 0.9;      // |xi| at an open end, in (0, 1)
  bool closed_fundus = false, closed_far_end = false;
  /// Mesh: `rings` rings of `segments` vertices, plus one apex vertex per closed end. The rings
  /// are equally spaced in the ellipsoid's polar angle theta (xi = -cos theta), which keeps the
  /// spacing along a closed end's dome even.
  int rings = 120, segments = 96;
  /// Makes the mesh non-uniform without changing the surface, so that a method that depends on
  /// the vertex distribution shows: angular_grading g in [0, 1) places ring vertex j at section
  /// angle phi = t + g sin t, t = 2 pi j / segments (denser toward the inside of the bend, phi =
  /// pi); axial_skew k in [0, 1) moves ring vertices along the tube by a fraction
  /// k sin(pi tau) cos(phi) / pi of the polar-angle range at ring parameter tau in [0, 1] (the
  /// outside of the bend runs ahead mid-tube, the inside lags; ends unchanged).
  double angular_grading = 0, axial_skew = 0;

  double full_arc_length() const { return radius * angle; }
  double xi_begin() const { return closed_fundus ? -1.0 : -xi0; }
  double xi_end() const { return closed_far_end ? 1.0 : xi0; }
  /// Arc length of the full arc before the tube's fundus end [m].
  double s_offset() const { return 0.5 * (1.0 + xi_begin()) * full_arc_length(); }
  /// The centerline's length from the fundus end's centre (loop centroid or apex) to the far
  /// end's [m].
  double length() const { return 0.5 * (xi_end() - xi_begin()) * full_arc_length(); }

  double xi(double s) const { return 2.0 * (s + s_offset()) / full_arc_length() - 1.0; }
  double a(double s) const { return semi_a * std::sqrt(std::max(0.0, 1.0 - xi(s) * xi(s))); }
  double b(double s) const { return semi_b * std::sqrt(std::max(0.0, 1.0 - xi(s) * xi(s))); }
  Eigen::Vector3d bend_centre() const { return {radius, 0.0, 0.0}; }
  Eigen::Vector3d center(double s) const { return bend_centre() + radius * outward(s); }
  Eigen::Vector3d tangent(double s) const {
    const double t = (s + s_offset()) / radius;
    return {std::sin(t), 0.0, -std::cos(t)};
  }
  /// Unit vector in the bend plane, normal to the arc, away from the centre of curvature.
  Eigen::Vector3d outward(double s) const {
    const double t = (s + s_offset()) / radius;
    return {-std::cos(t), 0.0, -std::sin(t)};
  }
  /// The surface point at tube arc length s and section angle phi (0 = outward, pi/2 = +y).
  Eigen::Vector3d point(double s, double phi) const {
    return center(s) + a(s) * std::cos(phi) * outward(s) + b(s) * std::sin(phi) * Eigen::Vector3d::UnitY();
  }

  /// Tube arc length s of the arc point nearest p (p's angle about the bend centre) [m].
  double arc_length_at(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - bend_centre();
    return radius * std::atan2(-d.z(), -d.x()) - s_offset();
  }
  /// Distance from p to the arc's circle [m].
  double distance_to_arc(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - bend_centre();
    return std::hypot(std::hypot(d.x(), d.z()) - radius, d.y());
  }
  /// The volume enclosed with open ends closed by their flat loops: sections centred on the
  /// arc have no first moment about it, so the volume is the integral of pi a b along it [m^3].
  double volume() const {
    const double x0 = xi_begin(), x1 = xi_end();
    return 3.14159265358979323846 * semi_a * semi_b * 0.5 * full_arc_length() *
           ((x1 - x0) - (x1 * x1 * x1 - x0 * x0 * x0) / 3.0);
  }
};

/// Vertex index of ring `ring` (0-based from the fundus end), vertex j, in bent_ellipsoid_surface.
inline int bent_ellipsoid_vertex(const BentEllipsoidTube& t, int ring, int j) {
  return (t.closed_fundus ? 1 : 0) + ring * t.segments + (j % t.segments);
}

/// The tube's triangles, outward oriented: rings * segments vertices plus one per closed end
/// (vertex 0 is the fundus apex when closed_fundus, then the rings from the fundus end as
/// bent_ellipsoid_vertex numbers them, last the far apex when closed_far_end), 2 (rings - 1)
/// segments faces plus segments per closed end. Throws std::invalid_argument on parameters
/// that make no tube.
inline TriSurface bent_ellipsoid_surface(const BentEllipsoidTube& t) {
  if (!(t.rings >= 2 && t.segments >= 3 && t.xi0 > 0 && t.xi0 < 1 && t.semi_a < t.radius))
    throw std::invalid_argument("bent_ellipsoid_surface: bad parameters");
  const double kPi = 3.14159265358979323846;
  const int stations = t.rings + (t.closed_fundus ? 1 : 0) + (t.closed_far_end ? 1 : 0);
  const double theta0 = std::acos(-t.xi_begin()), theta1 = std::acos(-t.xi_end());
  const auto s_of_theta = [&](double theta) {
    return 0.5 * (1.0 - std::cos(theta)) * t.full_arc_length() - t.s_offset();
  };
  TriSurface surface;
  surface.vertices.resize(t.rings * t.segments + stations - t.rings, 3);
  int next = 0;
  if (t.closed_fundus) surface.vertices.row(next++) = t.center(0.0).transpose();
  for (int ring = 0; ring < t.rings; ++ring) {
    const double tau = double(ring + (t.closed_fundus ? 1 : 0)) / (stations - 1);
    for (int j = 0; j < t.segments; ++j) {
      const double u = 2.0 * kPi * j / t.segments, phi = u + t.angular_grading * std::sin(u);
      const double tau_skewed = tau + t.axial_skew * std::sin(kPi * tau) * std::cos(phi) / kPi;
      surface.vertices.row(next++) = t.point(s_of_theta(theta0 + tau_skewed * (theta1 - theta0)), phi).transpose();
    }
  }
  if (t.closed_far_end) surface.vertices.row(next) = t.center(t.length()).transpose();

  // Along a ring (j) and along the tube (ring) make d(phi) x d(s) the outward normal.
  std::vector<Eigen::Vector3i> faces;
  for (int ring = 0; ring + 1 < t.rings; ++ring)
    for (int j = 0; j < t.segments; ++j) {
      const int v00 = bent_ellipsoid_vertex(t, ring, j), v01 = bent_ellipsoid_vertex(t, ring, j + 1);
      const int v10 = bent_ellipsoid_vertex(t, ring + 1, j), v11 = bent_ellipsoid_vertex(t, ring + 1, j + 1);
      faces.emplace_back(v00, v01, v11);
      faces.emplace_back(v00, v11, v10);
    }
  for (int j = 0; j < t.segments; ++j) {
    if (t.closed_fundus) faces.emplace_back(0, bent_ellipsoid_vertex(t, 0, j + 1), bent_ellipsoid_vertex(t, 0, j));
    if (t.closed_far_end)
      faces.emplace_back(next, bent_ellipsoid_vertex(t, t.rings - 1, j), bent_ellipsoid_vertex(t, t.rings - 1, j + 1));
  }
  surface.faces.resize(static_cast<long>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) surface.faces.row(static_cast<long>(f)) = faces[f].transpose();
  return surface;
}

/// The open ends' loops of bent_ellipsoid_surface (fundus end first), each in ring order.
inline std::vector<std::vector<int>> bent_ellipsoid_end_loops(const BentEllipsoidTube& t) {
  std::vector<std::vector<int>> loops;
  for (int ring : {0, t.rings - 1}) {
    if ((ring == 0 && t.closed_fundus) || (ring > 0 && t.closed_far_end)) continue;
    std::vector<int> loop;
    for (int j = 0; j < t.segments; ++j) loop.push_back(bent_ellipsoid_vertex(t, ring, j));
    loops.push_back(loop);
  }
  return loops;
}

/// The boundary loops of an oriented manifold surface (edges with one face), each as vertex
/// indices in order along it, first vertex not repeated. Throws std::invalid_argument when a
/// boundary vertex starts more than one boundary edge (not a manifold boundary).
inline std::vector<std::vector<int>> boundary_loops(const TriSurface& s) {
  std::map<std::pair<int, int>, int> directed;
  for (long f = 0; f < s.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++directed[{s.faces(f, k), s.faces(f, (k + 1) % 3)}];
  std::map<int, int> next;
  for (const auto& [edge, count] : directed)
    if (!directed.count({edge.second, edge.first}) && !next.emplace(edge.first, edge.second).second)
      throw std::invalid_argument("boundary_loops: vertex " + std::to_string(edge.first) +
                                  " starts two boundary edges");
  std::vector<std::vector<int>> loops;
  while (!next.empty()) {
    std::vector<int> loop{next.begin()->first};
    for (int v = next.begin()->second; v != loop.front(); v = next.at(v)) loop.push_back(v);
    for (int v : loop) next.erase(v);
    loops.push_back(loop);
  }
  return loops;
}

}  // namespace gisim::geom::testing
