#include "libfiber/geometry/centerline_projector.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <vector>

#include "libfiber/geometry/segment_tree.hpp"

namespace gisim::fiber {

using namespace segment_tree;

struct CenterlineProjector::Impl {
  const geom::Centerline& centerline;
  std::vector<Segment> segments;
  Tree tree;
  explicit Impl(const geom::Centerline& c) : centerline(c) {
    for (long i = 0; i + 1 < c.points.rows(); ++i)
      segments.emplace_back(Kernel::Point_3(c.points(i, 0), c.points(i, 1), c.points(i, 2)),
                            Kernel::Point_3(c.points(i + 1, 0), c.points(i + 1, 1), c.points(i + 1, 2)));
    tree.insert(segments.begin(), segments.end());
    tree.build();
    tree.accelerate_distance_queries();
  }
  CenterlinePoint on_segment(long i, double t) const {
    CenterlinePoint out;
    out.s = (1 - t) * centerline.s(i) + t * centerline.s(i + 1);
    out.point = ((1 - t) * centerline.points.row(i) + t * centerline.points.row(i + 1)).transpose();
    out.tangent = ((1 - t) * centerline.tangents.row(i) + t * centerline.tangents.row(i + 1)).transpose().normalized();
    return out;
  }
};

CenterlineProjector::CenterlineProjector(const geom::Centerline& centerline)
    : impl_(std::make_unique<Impl>(centerline)) {}
CenterlineProjector::~CenterlineProjector() = default;

CenterlinePoint CenterlineProjector::project(const Eigen::Vector3d& p) const {
  const auto hit = impl_->tree.closest_point_and_primitive(Kernel::Point_3(p(0), p(1), p(2)));
  const long i = hit.second - impl_->segments.cbegin();
  const Eigen::Vector3d a = impl_->centerline.points.row(i).transpose();
  const Eigen::Vector3d b = impl_->centerline.points.row(i + 1).transpose();
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return impl_->on_segment(i, t);
}

CenterlinePoint CenterlineProjector::at(double s) const {
  const Eigen::VectorXd& arc = impl_->centerline.s;
  s = std::clamp(s, arc(0), arc(arc.size() - 1));
  const long i =
      std::min<long>(std::upper_bound(arc.data(), arc.data() + arc.size(), s) - arc.data() - 1, arc.size() - 2);
  return impl_->on_segment(i, (s - arc(i)) / (arc(i + 1) - arc(i)));
}

void section_axes_at(const geom::PlanesFile& planes, double s, const Eigen::Vector3d& tangent, Eigen::Vector3d& major,
                     Eigen::Vector3d& minor) {
  const auto& p = planes.planes;
  Eigen::Vector3d m;
  if (s <= p.front().arc_length) {
    m = p.front().major_axis;
  } else if (s >= p.back().arc_length) {
    m = p.back().major_axis;
  } else {
    std::size_t k = 0;
    while (p[k + 1].arc_length < s) ++k;
    const double t = (s - p[k].arc_length) / (p[k + 1].arc_length - p[k].arc_length);
    m = (1 - t) * p[k].major_axis + t * p[k + 1].major_axis;
  }
  major = (m - m.dot(tangent) * tangent).normalized();
  minor = tangent.cross(major);
}

}  // namespace gisim::fiber
