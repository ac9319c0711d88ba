#pragma once
// The CGAL AABB tree over polyline segments that the centerline projector and the guide-curve
// search share. Included by libfiber .cpp files only: CGAL stays out of the public headers.
// Closest-point queries on segments are well conditioned, so plain doubles suffice.

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

namespace gisim::fiber::segment_tree {

using Kernel = CGAL::Simple_cartesian<double>;
using Segment = Kernel::Segment_3;
using Primitive = CGAL::AABB_segment_primitive<Kernel, std::vector<Segment>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

}  // namespace gisim::fiber::segment_tree
