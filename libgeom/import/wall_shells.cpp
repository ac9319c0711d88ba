#include "libgeom/import/wall_shells.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <sstream>
#include <stdexcept>

namespace gisim::geom {

namespace {

Eigen::Vector3d vertex(const TriSurface& s, int i) { return s.vertices.row(i).transpose(); }

Eigen::Vector3d face_normal(const TriSurface& s, long f) {
  const Eigen::Vector3d a = vertex(s, s.faces(f, 0)), b = vertex(s, s.faces(f, 1)), c = vertex(s, s.faces(f, 2));
  return (b - a).cross(c - a);
}

/// Best-fit plane of a loop (least squares through its vertices), normal oriented out of the
/// cavity: away from the faces along the loop (a J-shaped cavity's centroid may lie on
/// either side of an end's plane).
WallEnd fit_end(const TriSurface& cavity, const std::vector<int>& loop, const std::string& source) {
  WallEnd end;
  end.loop = loop;
  for (int i : loop) end.origin += vertex(cavity, i);
  end.origin /= static_cast<double>(loop.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double size = 0;
  for (int i : loop) {
    const Eigen::Vector3d d = vertex(cavity, i) - end.origin;
    scatter += d * d.transpose();
    size = std::max(size, d.norm());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  end.outward_normal = eig.eigenvectors().col(0);
  std::vector<char> on_loop(static_cast<std::size_t>(cavity.vertices.rows()), 0);
  for (int i : loop) on_loop[i] = 1;
  double side = 0;
  for (long f = 0; f < cavity.faces.rows(); ++f) {
    int touching = 0;
    for (int k = 0; k < 3; ++k) touching += on_loop[cavity.faces(f, k)];
    if (touching == 0 || touching == 3) continue;
    for (int k = 0; k < 3; ++k)
      if (!on_loop[cavity.faces(f, k)])
        side += (vertex(cavity, cavity.faces(f, k)) - end.origin).dot(end.outward_normal);
  }
  if (side > 0) end.outward_normal = -end.outward_normal;
  for (int i : loop) {
    const double off = std::abs((vertex(cavity, i) - end.origin).dot(end.outward_normal));
    if (off > 1e-6 * size) {
      std::ostringstream m;
      m << source << ": an end of the cavity surface is not flat (a loop vertex lies " << off
        << " m off the loop's plane; allowed 1e-6 of its radius " << size << " m): clip the ends first";
      throw std::runtime_error(m.str());
    }
  }
  return end;
}

}  // namespace

WallShells grow_wall_shells(const CavitySurface& cavity, double cm_thickness, double lm_thickness,
                            const std::string& source, int normal_smoothing) {
  const TriSurface& s = cavity.surface;
  const long n = s.vertices.rows();
  WallShells out;
  out.cm_thickness = cm_thickness;
  out.lm_thickness = lm_thickness;
  out.cavity = s;
  for (const auto& loop : cavity.ends) out.ends.push_back(fit_end(s, loop, source));

  // Angle-weighted vertex normals: unlike area weights they do not lean toward a vertex's
  // larger faces, which a segmentation's irregular facets would turn into a ripple.
  Points3 normals = Points3::Zero(n, 3);
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n));
  for (long f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d nf = face_normal(s, f).normalized();
    for (int k = 0; k < 3; ++k) {
      const int i = s.faces(f, k), j = s.faces(f, (k + 1) % 3), l = s.faces(f, (k + 2) % 3);
      const Eigen::Vector3d e1 = (vertex(s, j) - vertex(s, i)).normalized(),
                            e2 = (vertex(s, l) - vertex(s, i)).normalized();
      normals.row(i) += std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * nf.transpose();
      neighbours[i].push_back(j);
      neighbours[j].push_back(i);
    }
  }
  // Every shell must end in its end's plane, so there the normals lie in it; the turn from the
  // surface's own normal is spread over a band inward of each end (four wall thicknesses along
  // the surface: a J-shaped cavity's body may come as close to an end's plane in space), so
  // neighbouring vertices' offsets do not shear the layer's prisms into each other where the
  // surface meets the end's plane obliquely.
  const double band = 4 * (cm_thickness + lm_thickness);
  std::vector<std::vector<double>> from_end;  // per end: distance along the edges from its loop [m]
  for (const auto& end : out.ends) {
    std::vector<double> dist(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (int i : end.loop) dist[i] = 0, queue.push({0.0, i});
    while (!queue.empty()) {
      const auto [d, i] = queue.top();
      queue.pop();
      if (d > dist[i] || d > band) continue;
      for (int j : neighbours[i]) {
        const double dj = d + (vertex(s, j) - vertex(s, i)).norm();
        if (dj < dist[j]) dist[j] = dj, queue.push({dj, j});
      }
    }
    from_end.push_back(std::move(dist));
  }
  auto constrain = [&](Points3& field) {
    for (long i = 0; i < n; ++i) {
      Eigen::Vector3d v = field.row(i).transpose();
      for (std::size_t e = 0; e < out.ends.size(); ++e) {
        if (from_end[e][i] >= band) continue;
        const double w = from_end[e][i] / band;
        v -= (1 - w) * v.dot(out.ends[e].outward_normal) * out.ends[e].outward_normal;
      }
      field.row(i) = v.normalized().transpose();
    }
  };
  constrain(normals);
  for (int pass = 0; pass < normal_smoothing; ++pass) {
    Points3 smoothed = normals;
    for (long i = 0; i < n; ++i)
      for (int j : neighbours[i]) smoothed.row(i) += normals.row(j);
    normals = smoothed;
    constrain(normals);
  }

  // A vertex moved by t along a normal at angle theta to a face's normal lands t cos(theta) from
  // that face's plane: lengthening by the mean 1 / cos keeps the layer's normal thickness.
  Eigen::VectorXd cos_sum = Eigen::VectorXd::Zero(n), count = Eigen::VectorXd::Zero(n);
  for (long f = 0; f < s.faces.rows(); ++f) {
    const Eigen::Vector3d nf = face_normal(s, f).normalized();
    for (int k = 0; k < 3; ++k) {
      const int i = s.faces(f, k);
      cos_sum(i) += nf.dot(normals.row(i).transpose());
      count(i) += 1;
    }
  }
  Eigen::VectorXd stretch(n);
  for (long i = 0; i < n; ++i) stretch(i) = 1.0 / std::clamp(cos_sum(i) / std::max(count(i), 1.0), 0.7, 1.0);
  out.interface = s;
  out.outer = s;
  for (long i = 0; i < n; ++i) {
    out.interface.vertices.row(i) += cm_thickness * stretch(i) * normals.row(i);
    out.outer.vertices.row(i) += (cm_thickness + lm_thickness) * stretch(i) * normals.row(i);
  }
  for (const TriSurface* shell : {&out.interface, &out.outer})
    for (long f = 0; f < s.faces.rows(); ++f)
      if (face_normal(*shell, f).dot(face_normal(s, f)) <= 0) {
        const Eigen::Vector3d c = (vertex(s, s.faces(f, 0)) + vertex(s, s.faces(f, 1)) + vertex(s, s.faces(f, 2))) / 3;
        std::ostringstream m;
        m << source << ": the wall offset by " << (shell == &out.interface ? cm_thickness : cm_thickness + lm_thickness)
          << " m folds over near (" << c.x() << ", " << c.y() << ", " << c.z()
          << ") m: the cavity surface bends there more tightly than the wall is thick; smooth the surface or thin "
             "the wall";
        throw std::runtime_error(m.str());
      }
  return out;
}

Triangles end_ring(const std::vector<int>& loop, int inner_offset, int outer_offset, const Points3& nodes,
                   const Eigen::Vector3d& normal) {
  const int m = static_cast<int>(loop.size());
  Triangles t(2 * m, 3);
  for (int i = 0; i < m; ++i) {
    const int a = inner_offset + loop[i], b = inner_offset + loop[(i + 1) % m];
    const int c = outer_offset + loop[(i + 1) % m], d = outer_offset + loop[i];
    // The diagonal through the quad's lowest-numbered node: the split the layer's prisms use
    // (build_discrete_wall), so these triangles are faces of its tets.
    const int lowest = std::min({a, b, c, d});
    if (lowest == a || lowest == c)
      t.row(2 * i) << a, b, c, t.row(2 * i + 1) << a, c, d;
    else
      t.row(2 * i) << a, b, d, t.row(2 * i + 1) << b, c, d;
  }
  for (long f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d p0 = nodes.row(t(f, 0)), p1 = nodes.row(t(f, 1)), p2 = nodes.row(t(f, 2));
    if ((p1 - p0).cross(p2 - p0).dot(normal) < 0) std::swap(t(f, 1), t(f, 2));
  }
  return t;
}

Disc end_disc(const std::vector<int>& loop, const Points3& nodes, const Eigen::Vector3d& normal, double edge_length) {
  const int m = static_cast<int>(loop.size());
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
  for (int i : loop) centre += nodes.row(i).transpose();
  centre /= m;
  for (int i : loop) radius += (nodes.row(i).transpose() - centre).norm() / m;
  const int rings = std::max(1, static_cast<int>(std::lround(radius / edge_length)));
  // Ring r (r = rings: the loop itself) is the loop scaled by r / rings about the centre; its
  // vertex count shrinks with its perimeter so the triangles stay near edge_length.
  std::vector<std::vector<int>> ring_ids(static_cast<std::size_t>(rings) + 1);
  std::vector<Eigen::Vector3d> added;
  const long base = nodes.rows();
  auto loop_point = [&](double u) {  // u in [0, m): along the loop, linear between vertices
    const int i = static_cast<int>(std::floor(u)) % m;
    const double w = u - std::floor(u);
    return ((1 - w) * nodes.row(loop[i]) + w * nodes.row(loop[(i + 1) % m])).transpose().eval();
  };
  ring_ids[rings] = std::vector<int>(loop.begin(), loop.end());
  for (int r = rings - 1; r >= 1; --r) {
    const double scale = static_cast<double>(r) / rings;
    const int count = std::max(6, static_cast<int>(std::lround(m * scale)));
    for (int k = 0; k < count; ++k) {
      ring_ids[r].push_back(static_cast<int>(base + added.size()));
      added.push_back(centre + scale * (loop_point(m * static_cast<double>(k) / count) - centre));
    }
  }
  ring_ids[0] = {static_cast<int>(base + added.size())};
  added.push_back(centre);
  Disc disc;
  disc.interior.resize(static_cast<long>(added.size()), 3);
  for (std::size_t i = 0; i < added.size(); ++i) disc.interior.row(static_cast<long>(i)) = added[i].transpose();
  auto point = [&](int id) -> Eigen::Vector3d {
    return id < base ? nodes.row(id).transpose().eval() : disc.interior.row(id - base).transpose().eval();
  };
  std::vector<std::array<int, 3>> faces;
  for (int r = 0; r < rings; ++r) {
    const auto& in = ring_ids[r];
    const auto& out = ring_ids[r + 1];
    if (in.size() == 1) {
      for (std::size_t k = 0; k < out.size(); ++k) faces.push_back({in[0], out[k], out[(k + 1) % out.size()]});
      continue;
    }
    // Merge the two rings by their fractional position around the loop (both start at loop[0]'s
    // direction and run the same way): advance on whichever ring's next vertex comes first.
    std::size_t i = 0, o = 0;
    const double ni = static_cast<double>(in.size()), no = static_cast<double>(out.size());
    while (i < in.size() || o < out.size()) {
      const bool step_out = i == in.size() || (o < out.size() && (o + 1) / no <= (i + 1) / ni);
      if (step_out) {
        faces.push_back({in[i % in.size()], out[o], out[(o + 1) % out.size()]});
        ++o;
      } else {
        faces.push_back({in[i], out[o % out.size()], in[(i + 1) % in.size()]});
        ++i;
      }
    }
  }
  disc.faces.resize(static_cast<long>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    auto [a, b, c] = faces[f];
    if ((point(b) - point(a)).cross(point(c) - point(a)).dot(normal) < 0) std::swap(b, c);
    disc.faces.row(static_cast<long>(f)) << a, b, c;
  }
  return disc;
}

}  // namespace gisim::geom
