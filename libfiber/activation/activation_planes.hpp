#pragma once
// Activation bands: the solver contracts all elements of an active plane uniformly (Acharya et
// al., Example 1), so every element records the one plane whose band it lies in.

#include <Eigen/Core>
#include <vector>

#include "libgeom/io/planes_file.hpp"

namespace gisim::fiber {

struct ActivationBands {
  Eigen::VectorXi plane;             // M: 1-based plane index, 0 = none
  Eigen::VectorXd distance;          // M: signed distance to that plane along its normal [m], 0 if none
  std::vector<long> plane_elements;  // N planes: elements owned by each plane
  long elements_in_two_bands = 0;    // elements inside the bands of two or more planes
  int overlap_element = -1;          // one such element (for messages), -1 if none
  int overlap_planes[2] = {0, 0};    // two planes whose bands hold it
};

/// Band membership of the listed elements (others get plane 0).
/// An element is in the band of plane k when |(c - origin_k) . normal_k| <= band_half_width and
/// its in-plane position lies inside the section ellipse grown by section_margin:
/// (u / (a + margin))^2 + (v / (b + margin))^2 <= 1, so a plane does not claim far parts of the
/// stomach that its infinite extension happens to cut (the fundus behind an antral plane).
/// The element is assigned to the nearest such plane; overlaps are counted, not resolved silently.
/// Inputs: centroids M x 3 [m], elements, planes, band_half_width [m], section_margin [m].
ActivationBands assign_activation_planes(const geom::Points3& centroids, const std::vector<int>& elements,
                                         const std::vector<geom::SectionPlane>& planes, double band_half_width,
                                         double section_margin);

}  // namespace gisim::fiber
