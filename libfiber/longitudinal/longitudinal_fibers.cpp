#include "libfiber/longitudinal/longitudinal_fibers.hpp"

#include <algorithm>
#include <limits>
#include <list>
#include <stdexcept>

#include "libfiber/geometry/segment_tree.hpp"

namespace gisim::fiber {

using namespace segment_tree;

namespace {

// One AABB tree per curve: the closest point on each curve is one exact query.
struct CurveTree {
  const GuideCurve* curve = nullptr;
  std::vector<Segment> segments;
  Tree tree;
};

struct CurvePoint {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
};

// What one thread remembers of its last exact query on each curve.
struct LastQuery {
  bool valid = false;
  Eigen::Vector3d at;                // where the query was made
  double distance = 0.0;             // distance from `at` to the curve
  Tree::Point_and_primitive_id hit;  // closest point found: the next query's start
};

CurvePoint closest_on(const CurveTree& ct, const Eigen::Vector3d& p, LastQuery& last) {
  const Kernel::Point_3 query(p(0), p(1), p(2));
  last.hit =
      last.valid ? ct.tree.closest_point_and_primitive(query, last.hit) : ct.tree.closest_point_and_primitive(query);
  const long i = last.hit.second - ct.segments.cbegin();
  const Eigen::Vector3d a = ct.curve->samples.row(i).transpose(), b = ct.curve->samples.row(i + 1).transpose();
  const Eigen::Vector3d closest(last.hit.first.x(), last.hit.first.y(), last.hit.first.z());
  const double t = std::clamp((closest - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  CurvePoint out;
  out.distance = (p - closest).norm();
  out.tangent = ((1 - t) * ct.curve->tangents.row(i) + t * ct.curve->tangents.row(i + 1)).transpose().normalized();
  last.valid = true;
  last.at = p;
  last.distance = out.distance;
  return out;
}
}  // namespace

LongitudinalStats assign_longitudinal_fibers(const geom::Points3& centroids, const std::vector<int>& elements,
                                             const std::vector<GuideCurve>& curves, const SurfaceLocator& wall,
                                             geom::Points3& fibers, geom::Points3& wall_normals) {
  if (curves.size() < 2) throw std::runtime_error("assign_longitudinal_fibers: needs at least 2 guide curves");
  std::list<CurveTree> trees;  // a list: trees keep pointers into their own segment vectors
  for (const GuideCurve& c : curves) {
    CurveTree& ct = trees.emplace_back();
    ct.curve = &c;
    for (long i = 0; i + 1 < c.samples.rows(); ++i)
      ct.segments.emplace_back(Kernel::Point_3(c.samples(i, 0), c.samples(i, 1), c.samples(i, 2)),
                               Kernel::Point_3(c.samples(i + 1, 0), c.samples(i + 1, 1), c.samples(i + 1, 2)));
    ct.tree.insert(ct.segments.begin(), ct.segments.end());
    ct.tree.build();
    ct.tree.accelerate_distance_queries();
  }
  std::vector<const CurveTree*> tree_list;
  for (const auto& t : trees) tree_list.push_back(&t);
  const std::size_t nc = tree_list.size();

  LongitudinalStats stats;
  const long n = static_cast<long>(elements.size());
#pragma omp parallel
  {
    LongitudinalStats local;
    SurfaceHit previous;  // the last element's wall hit: a near start for the next search
    // Per-thread scratch, allocated once: the last exact query per curve and the curve order.
    std::vector<LastQuery> last(nc);
    std::vector<std::pair<double, std::size_t>> bound(nc);
#pragma omp for schedule(dynamic, 256) nowait
    for (long i = 0; i < n; ++i) {
      const int e = elements[static_cast<std::size_t>(i)];
      const Eigen::Vector3d c = centroids.row(e).transpose();
      // Distance to a curve is 1-Lipschitz, so d_j(c) >= d_j(x) - |c - x| for the point x of
      // this thread's last exact query on curve j. Curves are queried in order of that lower
      // bound until it exceeds the second-nearest distance found: elements come in mesh order,
      // which is spatially coherent, so most curves are skipped and the result stays exact.
      for (std::size_t j = 0; j < nc; ++j)
        bound[j] = {last[j].valid ? last[j].distance - (c - last[j].at).norm() : 0.0, j};
      std::sort(bound.begin(), bound.end());
      CurvePoint a, b;  // nearest and second nearest
      for (const auto& [lower, j] : bound) {
        if (lower >= b.distance) break;
        const CurvePoint q = closest_on(*tree_list[j], c, last[j]);
        if (q.distance < a.distance) {
          b = a;
          a = q;
        } else if (q.distance < b.distance) {
          b = q;
        }
      }
      if (a.distance > local.max_curve_distance) {
        local.max_curve_distance = a.distance;
        local.farthest_element = e;
      }
      const Eigen::Vector3d tb = a.tangent.dot(b.tangent) < 0 ? Eigen::Vector3d(-b.tangent) : b.tangent;
      const double sum = a.distance + b.distance;
      Eigen::Vector3d f = sum > 0 ? Eigen::Vector3d((b.distance * a.tangent + a.distance * tb) / sum) : a.tangent;
      previous = previous.face < 0 ? wall.closest(c) : wall.closest(c, previous);
      wall_normals.row(e) = previous.face_normal.transpose();
      f -= f.dot(previous.smooth_normal) * previous.smooth_normal;
      if (f.norm() < 1e-6) {
        ++local.fallbacks;
        f = a.tangent;
      }
      fibers.row(e) = f.normalized().transpose();
    }
#pragma omp critical
    {
      stats.fallbacks += local.fallbacks;
      if (local.max_curve_distance > stats.max_curve_distance) {
        stats.max_curve_distance = local.max_curve_distance;
        stats.farthest_element = local.farthest_element;
      }
    }
  }
  return stats;
}

}  // namespace gisim::fiber
