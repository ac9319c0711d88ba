#include "libgeom/import/tube_centerline.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <unsupported/Eigen/Splines>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace gisim::geom {

namespace {

// The centerline's least-squares spline has one knot interval per this many fitted points (the
// level centroids and the two ends): enough freedom to follow a stomach's bends at 80 levels,
// few enough that the centroids' mesh-scale scatter is averaged out.
constexpr int kPointsPerInterval = 5;
// Parameter intervals of the table that turns the spline's parameter into arc length.
constexpr int kArcTableIntervals = 20000;
// Centerline samples: about this far apart, at least kMinIntervals intervals (the planes file's).
constexpr double kSampleSpacing = 0.001;
constexpr int kMinIntervals = 200;
// A closed end's apex settles in a few steps (apex_step); this many at most.
constexpr int kApexSteps = 10;
/// Passes that refit the centerline through the centroids of sections normal to it, and the
/// fraction of its length at each end where no section is cut (a closed dome's tip is too small).
constexpr int kSectionPasses = 2;
constexpr double kSectionMargin = 0.03;
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d vertex(const TriSurface& s, int v) { return s.vertices.row(v).transpose(); }

// The surface's undirected edges and the faces on either side: what curves are traced across.
struct Topology {
  std::vector<std::array<int, 2>> edge_vertices;
  std::vector<std::array<int, 2>> edge_faces;  // second is -1 on a boundary edge
  std::vector<std::array<int, 3>> face_edges;
};

Topology build_topology(const TriSurface& s, const std::string& source) {
  Topology t;
  std::unordered_map<std::uint64_t, int> index;
  t.face_edges.resize(static_cast<std::size_t>(s.faces.rows()));
  for (int f = 0; f < s.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = std::min(s.faces(f, k), s.faces(f, (k + 1) % 3)),
                b = std::max(s.faces(f, k), s.faces(f, (k + 1) % 3));
      const std::uint64_t key = (std::uint64_t(a) << 32) | std::uint64_t(b);
      auto [it, added] = index.emplace(key, static_cast<int>(t.edge_vertices.size()));
      if (added) {
        t.edge_vertices.push_back({a, b});
        t.edge_faces.push_back({f, -1});
      } else if (t.edge_faces[it->second][1] < 0) {
        t.edge_faces[it->second][1] = f;
      } else {
        std::ostringstream m;
        m << source << ": edge (" << a << ", " << b << ") has more than two faces; a tube's surface is a manifold";
        throw std::runtime_error(m.str());
      }
      t.face_edges[f][k] = it->second;
    }
  return t;
}

// The harmonic field needs every vertex connected to both ends.
void require_connected(const TriSurface& s, const std::string& source) {
  std::vector<int> parent(static_cast<std::size_t>(s.vertices.rows()));
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  const auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int f = 0; f < s.faces.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[root(s.faces(f, k))] = root(s.faces(f, 0));
  long pieces = 0;
  for (std::size_t v = 0; v < parent.size(); ++v) pieces += root(static_cast<int>(v)) == static_cast<int>(v);
  if (pieces > 1) {
    std::ostringstream m;
    m << source << ": the surface is in " << pieces
      << " pieces (counting vertices in no face); a tube's surface is connected";
    throw std::runtime_error(m.str());
  }
}

struct Curve {
  std::vector<Eigen::Vector3d> points;
  bool closed = false;
};

// Where the piecewise-linear vertex field f crosses `value`: one point per crossed edge, joined
// through the faces into closed loops and open curves (those end on boundary edges). A vertex
// with f >= value counts as above, so every face is crossed on 0 or 2 edges.
std::vector<Curve> level_curves(const TriSurface& s, const Topology& t, const Eigen::VectorXd& f, double value) {
  const std::size_t edges = t.edge_vertices.size();
  std::vector<char> crossed(edges), used(edges, 0);
  for (std::size_t e = 0; e < edges; ++e)
    crossed[e] = (f(t.edge_vertices[e][0]) >= value) != (f(t.edge_vertices[e][1]) >= value);
  const auto point = [&](int e) {
    const int a = t.edge_vertices[e][0], b = t.edge_vertices[e][1];
    return Eigen::Vector3d(vertex(s, a) + (value - f(a)) / (f(b) - f(a)) * (vertex(s, b) - vertex(s, a)));
  };
  const auto other_crossed = [&](int face, int e) {
    for (int k = 0; k < 3; ++k)
      if (t.face_edges[face][k] != e && crossed[t.face_edges[face][k]]) return t.face_edges[face][k];
    return -1;
  };
  const auto other_face = [&](int e, int face) {
    return t.edge_faces[e][0] == face ? t.edge_faces[e][1] : t.edge_faces[e][0];
  };
  const auto trace = [&](int start, int face) {
    Curve c;
    c.points.push_back(point(start));
    used[start] = 1;
    for (int e = start; face >= 0;) {
      const int next = other_crossed(face, e);
      if (next == start) {
        c.closed = true;
        break;
      }
      c.points.push_back(point(next));
      used[next] = 1;
      face = other_face(next, face);
      e = next;
    }
    return c;
  };
  std::vector<Curve> curves;
  // Open curves first, from their boundary ends, so that what is left is closed loops.
  for (std::size_t e = 0; e < edges; ++e)
    if (crossed[e] && !used[e] && t.edge_faces[e][1] < 0) curves.push_back(trace(int(e), t.edge_faces[e][0]));
  for (std::size_t e = 0; e < edges; ++e)
    if (crossed[e] && !used[e]) curves.push_back(trace(int(e), t.edge_faces[e][0]));
  return curves;
}

// A closed loop's enclosed region, by the fan of triangles about the loop's vertex mean, so a
// loop sampled unevenly still gives the region's centroid. `normal` follows the loop's
// direction (right-hand rule); `area` is the fan's area projected on it.
struct LoopRegion {
  Eigen::Vector3d centroid, normal;
  double area = 0;
};

LoopRegion loop_region(const std::vector<Eigen::Vector3d>& loop) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : loop) mean += p;
  mean /= double(loop.size());
  std::vector<Eigen::Vector3d> fan(loop.size());
  Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    fan[i] = 0.5 * (loop[i] - mean).cross(loop[(i + 1) % loop.size()] - mean);
    vector_area += fan[i];
  }
  LoopRegion r;
  r.normal = vector_area.normalized();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double w = fan[i].dot(r.normal);
    r.area += w;
    moment += w * (mean + loop[i] + loop[(i + 1) % loop.size()]) / 3.0;
  }
  r.centroid = moment / r.area;
  return r;
}

// The P1 finite-element solution of -Laplace(u) = `load` on the surface (cotangent weights: the
// stiffness matrix of the linear hat functions, so the field does not depend on how evenly the
// surface is meshed; lumped mass), u = `fixed` where that is not NaN, natural (no-flux)
// elsewhere on the boundary.
Eigen::VectorXd surface_poisson(const TriSurface& s, const Eigen::VectorXd& fixed, double load,
                                const std::string& source) {
  const auto n = static_cast<int>(s.vertices.rows());
  Eigen::VectorXd u = fixed;
  std::vector<int> unknown(static_cast<std::size_t>(n), -1);
  int unknowns = 0;
  for (int v = 0; v < n; ++v)
    if (std::isnan(u(v))) unknown[v] = unknowns++;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  for (int f = 0; f < s.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      // The corner at vertex o weights the opposite edge (i, j) by cot(angle at o) / 2 and
      // takes a third of the face's area.
      const int o = s.faces(f, k), i = s.faces(f, (k + 1) % 3), j = s.faces(f, (k + 2) % 3);
      const Eigen::Vector3d e1 = vertex(s, i) - vertex(s, o), e2 = vertex(s, j) - vertex(s, o);
      const double twice_area = e1.cross(e2).norm(), w = 0.5 * e1.dot(e2) / twice_area;
      if (unknown[o] >= 0) rhs(unknown[o]) += load * twice_area / 6;
      for (const auto& [p, q] : {std::pair{i, j}, std::pair{j, i}}) {
        if (unknown[p] < 0) continue;
        entries.emplace_back(unknown[p], unknown[p], w);
        if (unknown[q] >= 0)
          entries.emplace_back(unknown[p], unknown[q], -w);
        else
          rhs(unknown[p]) += w * u(q);
      }
    }
  Eigen::SparseMatrix<double> K(unknowns, unknowns);
  K.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(K);
  Eigen::VectorXd x;
  if (solver.info() == Eigen::Success) x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
    throw std::runtime_error(source + ": the Laplace equation on the surface cannot be solved (degenerate faces?)");
  for (int v = 0; v < n; ++v)
    if (unknown[v] >= 0) u(v) = x(unknown[v]);
  return u;
}

Eigen::VectorXd fixed_on(const TriSurface& s, const std::vector<int>& zero, const std::vector<int>& one = {}) {
  Eigen::VectorXd u = Eigen::VectorXd::Constant(s.vertices.rows(), std::numeric_limits<double>::quiet_NaN());
  for (int v : zero) u(v) = 0;
  for (int v : one) u(v) = 1;
  return u;
}

// The vertex where the torsion-like field (-Laplace(phi) = 1, phi = 0 on `sources`) peaks: the
// far end of a tube from the sources. A smooth field rather than an edge-path distance, which
// zig-zags along the mesh's edges; on a bent closed end both peak on the outer side of the bend
// (it is longer), hence apex_step.
int torsion_peak(const TriSurface& s, const std::vector<int>& sources, const std::string& source) {
  Eigen::Index peak = 0;
  surface_poisson(s, fixed_on(s, sources), 1.0, source).maxCoeff(&peak);
  return static_cast<int>(peak);
}

// One end of the tube: the vertices the field is fixed on, the centerline's end point and, for
// a loop, the loop's normal, along which the centerline leaves it.
struct End {
  std::vector<int> vertices;
  Eigen::Vector3d point;
  std::optional<Eigen::Vector3d> normal;
};

End loop_end(const TriSurface& s, const std::vector<int>& loop) {
  std::vector<Eigen::Vector3d> points;
  for (int v : loop) points.push_back(vertex(s, v));
  const LoopRegion r = loop_region(points);
  return {loop, r.centroid, r.normal};
}

End vertex_end(const TriSurface& s, int v) { return {{v}, vertex(s, v), std::nullopt}; }

// The least-squares clamped cubic B-spline through the first and last of the ordered `points`
// (kept exactly), leaving an end along its given direction when there is one, resampled by
// arc length.
Centerline fit_centerline(const std::vector<Eigen::Vector3d>& points, const std::optional<Eigen::Vector3d>& start_dir,
                          const std::optional<Eigen::Vector3d>& end_dir, const std::string& source) {
  using Spline = Eigen::Spline<double, 3>;
  const int K = static_cast<int>(points.size());
  Eigen::VectorXd t(K);  // chord-length parameters in [0, 1]
  t(0) = 0;
  for (int k = 1; k < K; ++k) t(k) = t(k - 1) + (points[k] - points[k - 1]).norm();
  t /= t(K - 1);
  const int intervals = std::max(1, K / kPointsPerInterval), m = intervals + 3;
  // Interior knots at quantiles of the parameters, so every interval holds data.
  Spline::KnotVectorType knots(m + 4);
  for (int i = 0; i < 4; ++i) {
    knots(i) = 0;
    knots(m + i) = 1;
  }
  for (int i = 1; i < intervals; ++i) {
    const double q = double(i) * (K - 1) / intervals;
    const int k = static_cast<int>(q);
    knots(3 + i) = t(k) + (q - k) * (t(k + 1) - t(k));
  }
  // Control point j = offset_j + map_j x over the unknowns x: the end points are fixed; the
  // second and second-to-last are the ends moved along their direction by an unknown length,
  // or free when the end has no direction; the others are free.
  std::vector<Eigen::Vector3d> offset(m, Eigen::Vector3d::Zero());
  std::vector<std::vector<std::pair<int, Eigen::Vector3d>>> map(m);
  int unknowns = 0;
  const auto free_point = [&](int j) {
    for (int c = 0; c < 3; ++c) map[j].emplace_back(unknowns++, Eigen::Vector3d::Unit(c));
  };
  offset[0] = points.front();
  offset[m - 1] = points.back();
  int start_length = -1, end_length = -1;
  if (start_dir) {
    offset[1] = points.front();
    start_length = unknowns;
    map[1].emplace_back(unknowns++, *start_dir);
  } else {
    free_point(1);
  }
  for (int j = 2; j < m - 2; ++j) free_point(j);
  if (end_dir) {
    offset[m - 2] = points.back();
    end_length = unknowns;
    map[m - 2].emplace_back(unknowns++, -*end_dir);
  } else {
    free_point(m - 2);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * K, unknowns);
  Eigen::VectorXd b(3 * K);
  for (int k = 0; k < K; ++k) {
    const auto span = Spline::Span(t(k), 3, knots);
    const auto basis = Spline::BasisFunctions(t(k), 3, knots);
    Eigen::Vector3d rest = points[k];
    for (int r = 0; r <= 3; ++r) {
      const auto j = static_cast<int>(span - 3 + r);
      rest -= basis(r) * offset[j];
      for (const auto& [x, dir] : map[j]) A.block<3, 1>(3 * k, x) += basis(r) * dir;
    }
    b.segment<3>(3 * k) = rest;
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  if ((start_length >= 0 && !(x(start_length) > 0)) || (end_length >= 0 && !(x(end_length) > 0)))
    throw std::runtime_error(source +
                             ": the centerline would leave an end loop backwards; the loop is not across the tube");
  Spline::ControlPointVectorType ctrls(3, m);
  for (int j = 0; j < m; ++j) {
    Eigen::Vector3d p = offset[j];
    for (const auto& [i, dir] : map[j]) p += x(i) * dir;
    ctrls.col(j) = p;
  }
  const Spline spline(knots, ctrls);

  // Arc length by Simpson's rule on small parameter intervals, inverted by interpolation.
  const auto speed = [&](double u) { return spline.derivatives(u, 1).col(1).matrix().norm(); };
  std::vector<double> s_table(kArcTableIntervals + 1, 0.0);
  for (int i = 1; i <= kArcTableIntervals; ++i) {
    const double u0 = double(i - 1) / kArcTableIntervals, u1 = double(i) / kArcTableIntervals;
    s_table[i] = s_table[i - 1] + (u1 - u0) / 6 * (speed(u0) + 4 * speed(0.5 * (u0 + u1)) + speed(u1));
  }
  Centerline c;
  c.length = s_table.back();
  const int n = std::max(kMinIntervals, static_cast<int>(std::ceil(c.length / kSampleSpacing)));
  c.s.resize(n + 1);
  c.points.resize(n + 1, 3);
  c.tangents.resize(n + 1, 3);
  for (int i = 0; i <= n; ++i) {
    const double s = c.length * i / n;
    const auto it = std::upper_bound(s_table.begin(), s_table.end(), s);
    const auto hi = std::clamp<std::ptrdiff_t>(it - s_table.begin(), 1, kArcTableIntervals);
    const double w = (s - s_table[hi - 1]) / (s_table[hi] - s_table[hi - 1]);
    const double u = std::clamp((hi - 1 + w) / kArcTableIntervals, 0.0, 1.0);
    const Eigen::Matrix<double, 3, 2> d = spline.derivatives(u, 1);
    c.s(i) = s;
    c.points.row(i) = d.col(0).transpose();
    c.tangents.row(i) = d.col(1).normalized().transpose();
  }
  return c;
}

// Point and unit tangent of a sampled centerline at arc length s, linear between samples.
// The closed level loops of the field u at values k / (levels + 1), k = 1..levels, from 0 toward
// 1; refuses naming `source` when one is not a single closed loop.
std::vector<LoopRegion> level_loops(const TriSurface& s, const Topology& t, const Eigen::VectorXd& u, int levels,
                                    const std::string& source) {
  std::vector<LoopRegion> loops;
  for (int k = 1; k <= levels; ++k) {
    const double value = double(k) / (levels + 1);
    const std::vector<Curve> curves = level_curves(s, t, u, value);
    if (curves.size() != 1 || !curves.front().closed) {
      long open = std::count_if(curves.begin(), curves.end(), [](const Curve& c) { return !c.closed; });
      std::ostringstream m;
      m << source << ": not a tube: the harmonic field's level curve " << value << " between its ends is "
        << curves.size() - open << " closed loop(s) and " << open
        << " open curve(s), where a tube has one closed loop (a branch, a handle or an opening other than the ends)";
      throw std::runtime_error(m.str());
    }
    loops.push_back(loop_region(curves.front().points));
  }
  return loops;
}

// Where segment a-b crosses triangle (p0, p1, p2), if it does (Moller-Trumbore).
bool segment_crosses(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p0,
                     const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, Eigen::Vector3d& hit) {
  const Eigen::Vector3d d = b - a, e1 = p1 - p0, e2 = p2 - p0, p = d.cross(e2);
  const double det = e1.dot(p);
  if (det == 0) return false;
  const Eigen::Vector3d r = a - p0, q = r.cross(e1);
  const double u = r.dot(p) / det, v = d.dot(q) / det, t = e2.dot(q) / det;
  if (u < 0 || v < 0 || u + v > 1 || t < 0 || t > 1) return false;
  hit = a + t * d;
  return true;
}

// One step toward a closed end's apex, the point where the tube's axis leaves through it: with
// the field 0 at `apex` and 1 on `other`, fit a quadratic to the centroids of the level loops
// from the first one as far from the apex (along the centroids) as it is wide, over one more
// such width, and follow it back to where it leaves through the surface; the nearest vertex
// there is the next apex. Loops that far in are set by the tube more than by the apex, so a
// misplaced apex moves toward the axis; the quadratic follows the axis' bend, which a straight
// continuation would miss. Returns `apex` when there are too few loops to fit or no crossing.
int apex_step(const TriSurface& s, const Topology& t, int apex, const std::vector<int>& other, int levels,
              const std::string& source) {
  const Eigen::VectorXd u = surface_poisson(s, fixed_on(s, {apex}, other), 0.0, source);
  const std::vector<LoopRegion> loops = level_loops(s, t, u, levels, source);
  const auto width = [&](std::size_t l) { return std::sqrt(loops[l].area / kPi); };
  std::size_t first = 0;
  for (double along = (loops[0].centroid - vertex(s, apex)).norm(); first + 1 < loops.size() && along < width(first);
       ++first)
    along += (loops[first + 1].centroid - loops[first].centroid).norm();
  std::vector<double> sigma{0};
  for (std::size_t l = first; l + 1 < loops.size() && sigma.back() < width(first); ++l)
    sigma.push_back(sigma.back() + (loops[l + 1].centroid - loops[l].centroid).norm());
  if (sigma.size() < 3) return apex;
  Eigen::MatrixXd basis(sigma.size(), 3), centroids(sigma.size(), 3);
  for (std::size_t i = 0; i < sigma.size(); ++i) {
    basis.row(i) << 1, sigma[i], sigma[i] * sigma[i];
    centroids.row(i) = loops[first + i].centroid.transpose();
  }
  const Eigen::MatrixXd c = basis.colPivHouseholderQr().solve(centroids);
  const auto curve = [&](double q) {
    return Eigen::Vector3d((c.row(0) + q * c.row(1) + q * q * c.row(2)).transpose());
  };
  // Faces on the apex' side of the first loop: where the curve may leave.
  const double value = double(first + 1) / (levels + 1);
  std::vector<int> cap;
  for (int f = 0; f < s.faces.rows(); ++f)
    if (u(s.faces(f, 0)) < value || u(s.faces(f, 1)) < value || u(s.faces(f, 2)) < value) cap.push_back(f);
  const double step = width(first) / 50;
  for (double q = 0; q > -3 * width(first); q -= step)
    for (int f : cap) {
      Eigen::Vector3d hit;
      if (!segment_crosses(curve(q), curve(q - step), vertex(s, s.faces(f, 0)), vertex(s, s.faces(f, 1)),
                           vertex(s, s.faces(f, 2)), hit))
        continue;
      int nearest = s.faces(f, 0);
      for (int k = 1; k < 3; ++k)
        if ((vertex(s, s.faces(f, k)) - hit).norm() < (vertex(s, nearest) - hit).norm()) nearest = s.faces(f, k);
      return nearest;
    }
  return apex;
}

}  // namespace

void centerline_at(const Centerline& c, double s, Eigen::Vector3d& point, Eigen::Vector3d& tangent) {
  const auto it = std::upper_bound(c.s.data(), c.s.data() + c.s.size(), s);
  const auto i = std::clamp<Eigen::Index>(it - c.s.data() - 1, 0, c.s.size() - 2);
  const double w = std::clamp((s - c.s(i)) / (c.s(i + 1) - c.s(i)), 0.0, 1.0);
  point = (1 - w) * c.points.row(i).transpose() + w * c.points.row(i + 1).transpose();
  tangent = ((1 - w) * c.tangents.row(i) + w * c.tangents.row(i + 1)).transpose().normalized();
}

Centerline tube_centerline(const TriSurface& surface, const TubeEnds& ends, const std::string& source, int levels) {
  validate_surface(surface, source);
  if (levels < 1) throw std::runtime_error(source + ": the centerline needs at least one level curve");
  if (ends.loops.size() > 2) {
    std::ostringstream m;
    m << source << ": " << ends.loops.size() << " end loops; a tube has at most 2";
    throw std::runtime_error(m.str());
  }
  for (std::size_t l = 0; l < ends.loops.size(); ++l) {
    const auto& loop = ends.loops[l];
    const bool in_range =
        std::all_of(loop.begin(), loop.end(), [&](int v) { return v >= 0 && v < surface.vertices.rows(); });
    if (loop.size() < 3 || !in_range) {
      std::ostringstream m;
      m << source << ": end loop " << l << " needs at least 3 vertex indices in 0.." << surface.vertices.rows() - 1;
      throw std::runtime_error(m.str());
    }
  }
  const Topology topology = build_topology(surface, source);
  require_connected(surface, source);

  std::array<End, 2> end;
  if (ends.loops.size() == 2) {
    end = {loop_end(surface, ends.loops[0]), loop_end(surface, ends.loops[1])};
  } else if (ends.loops.size() == 1) {
    end = {loop_end(surface, ends.loops[0]), vertex_end(surface, torsion_peak(surface, ends.loops[0], source))};
  } else {
    // Closed at both ends: the field from any vertex peaks at one end, and from there at the other.
    const int a = torsion_peak(surface, {0}, source);
    end = {vertex_end(surface, a), vertex_end(surface, torsion_peak(surface, {a}, source))};
  }
  // A closed end's apex, from the torsion peak (off its pole on a bent end), steps to where the
  // tube's axis leaves through it, until it stays put.
  for (int step = 0; step < kApexSteps; ++step) {
    bool moved = false;
    for (int e = 0; e < 2; ++e) {
      if (end[e].normal) continue;
      const int next = apex_step(surface, topology, end[e].vertices.front(), end[1 - e].vertices, levels, source);
      moved = moved || next != end[e].vertices.front();
      end[e] = vertex_end(surface, next);
    }
    if (!moved) break;
  }
  const bool second_is_fundus =
      ends.fundus_hint.allFinite() ? (end[1].point - ends.fundus_hint).norm() < (end[0].point - ends.fundus_hint).norm()
                                   : end[1].point.z() > end[0].point.z();
  if (second_is_fundus) std::swap(end[0], end[1]);

  const Eigen::VectorXd u = surface_poisson(surface, fixed_on(surface, end[0].vertices, end[1].vertices), 0.0, source);
  std::vector<Eigen::Vector3d> points{end[0].point};
  for (const LoopRegion& loop : level_loops(surface, topology, u, levels, source)) points.push_back(loop.centroid);
  points.push_back(end[1].point);
  // The centerline leaves a flat end loop along its normal, so that the section there is the
  // loop itself; orient the normals with the direction of travel.
  auto& start_dir = end[0].normal;
  auto& end_dir = end[1].normal;
  if (start_dir && start_dir->dot(points[1] - points[0]) < 0) *start_dir = -*start_dir;
  if (end_dir && end_dir->dot(points.back() - points[points.size() - 2]) < 0) *end_dir = -*end_dir;
  // The level curves lean where the tube narrows as it bends, which pulls their centroids toward
  // the outside of the bend; sections normal to a centerline do not lean, so the centroids of
  // the sections normal to the first fit, fitted again, are closer to the axis. Sections closer
  // to a closed end's apex than their own radius cut obliquely across its dome and are left
  // out: the spline runs from the apex to the first full section.
  Centerline centerline = fit_centerline(points, start_dir, end_dir, source);
  for (int pass = 0; pass < kSectionPasses; ++pass) {
    std::vector<Eigen::Vector3d> refined{points.front()};
    const double length = centerline.length;
    for (int i = 1; i <= levels; ++i) {
      const double s = length * (kSectionMargin + (1 - 2 * kSectionMargin) * i / (levels + 1));
      const LoopRegion section = loop_region(fit_section(surface, centerline, s, source).loop);
      const double radius = std::sqrt(section.area / kPi);
      if ((!start_dir && s < radius) || (!end_dir && length - s < radius)) continue;
      refined.push_back(section.centroid);
    }
    refined.push_back(points.back());
    centerline = fit_centerline(refined, start_dir, end_dir, source);
  }
  return centerline;
}

FittedSection fit_section(const TriSurface& surface, const Centerline& centerline, double s, const std::string& source,
                          const Eigen::Vector3d* previous_major) {
  const double L = centerline.length;
  if (centerline.s.size() < 2 || !(s >= -1e-9 * L && s <= L * (1 + 1e-9))) {
    std::ostringstream m;
    m << source << ": section at s = " << s << " m is outside the centerline (0.." << L << " m)";
    throw std::runtime_error(m.str());
  }
  // A plane exactly at an end would run through the end loop's vertices (the centerline leaves
  // a flat end along its normal); a plane a hair inside cuts the tube just next to the loop.
  const double s_cut = std::clamp(s, 1e-6 * L, L * (1 - 1e-6));
  Eigen::Vector3d origin, normal;
  centerline_at(centerline, s_cut, origin, normal);

  Eigen::VectorXd height(surface.vertices.rows());
  for (Eigen::Index v = 0; v < height.size(); ++v) height(v) = (vertex(surface, int(v)) - origin).dot(normal);
  const std::vector<Curve> curves = level_curves(surface, build_topology(surface, source), height, 0.0);
  const Curve* section = nullptr;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& c : curves) {
    if (!c.closed) continue;
    const double d = (loop_region(c.points).centroid - origin).norm();
    if (d < nearest) {
      nearest = d;
      section = &c;
    }
  }
  if (!section) {
    std::ostringstream m;
    m << source << ": the plane normal to the centerline at s = " << s << " m cuts the surface in no closed loop";
    throw std::runtime_error(m.str());
  }

  // Area, centroid and second moments of the section polygon in an in-plane frame (Green's
  // theorem, coordinates about the first point for accuracy); orientation-free via the sign.
  const Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
  const std::vector<Eigen::Vector3d>& loop = section->points;
  std::vector<Eigen::Vector2d> q;
  for (const auto& p : loop) q.emplace_back((p - loop.front()).dot(e1), (p - loop.front()).dot(e2));
  double area = 0, perimeter = 0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Eigen::Vector2d& a = q[i];
    const Eigen::Vector2d& b = q[(i + 1) % q.size()];
    const double cross = a.x() * b.y() - b.x() * a.y();
    perimeter += (b - a).norm();
    area += cross / 2;
    first += (a + b) * cross / 6;
    second(0, 0) += (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) * cross / 12;
    second(1, 1) += (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) * cross / 12;
    second(0, 1) += (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y()) * cross / 24;
  }
  if (area < 0) {
    area = -area;
    first = -first;
    second = -second;
  }
  second(1, 0) = second(0, 1);
  const Eigen::Vector2d c = first / area;
  // About the centroid an ellipse's second-moment tensor is (A / 4) diag(a^2, b^2).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(second - area * c * c.transpose());

  FittedSection out;
  out.area = area;
  out.perimeter = perimeter;
  out.loop = loop;
  SectionPlane& plane = out.plane;
  plane.arc_length = s;
  plane.origin = origin;
  plane.normal = normal;
  plane.semi_major = std::sqrt(4 * std::max(eig.eigenvalues()(1), 0.0) / area);
  plane.semi_minor = std::sqrt(4 * std::max(eig.eigenvalues()(0), 0.0) / area);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  plane.major_axis = (major.x() * e1 + major.y() * e2).normalized();
  out.centroid_offset = (loop.front() + c.x() * e1 + c.y() * e2 - origin).norm();

  // The major axis points away from the centre of curvature (the curvature vector dT/ds points
  // toward it) where the bend is clear: where it makes the section's outer side at least 1%
  // longer than its centre (a kappa |cos| > 0.01). On straighter stretches the sign follows
  // previous_major; without one, the curvature's sign however small. The curvature is the
  // tangent's turn over the section's width (s +- semi_major), so that how the centerline
  // leaves an end loop does not decide the section there.
  const double h = std::max(L / double(centerline.s.size() - 1), plane.semi_major);
  Eigen::Vector3d p_lo, t_lo, p_hi, t_hi;
  const double s_lo = std::max(0.0, s_cut - h), s_hi = std::min(L, s_cut + h);
  centerline_at(centerline, s_lo, p_lo, t_lo);
  centerline_at(centerline, s_hi, p_hi, t_hi);
  const double toward_centre = (t_hi - t_lo).dot(plane.major_axis) / (s_hi - s_lo);
  if (plane.semi_major * std::abs(toward_centre) > 0.01 || !previous_major) {
    if (toward_centre > 0) plane.major_axis = -plane.major_axis;
  } else if (plane.major_axis.dot(*previous_major) < 0) {
    plane.major_axis = -plane.major_axis;
  }
  plane.minor_axis = plane.normal.cross(plane.major_axis);
  return out;
}

std::vector<double> plane_fractions(const StomachLayout& layout) {
  std::vector<double> fractions;
  for (const auto& p : layout.planes()) fractions.push_back(p.arc_length / layout.total_length());
  return fractions;
}

}  // namespace gisim::geom
