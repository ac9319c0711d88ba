#include "libsolver/monitor/section_monitor.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace gisim::solver {

namespace {

Eigen::Vector3d vec3(const nlohmann::json& p, const char* key, const std::string& where) {
  if (!p.contains(key) || !p[key].is_array() || p[key].size() != 3) throw std::runtime_error(where + "." + key + ": must be 3 numbers");
  Eigen::Vector3d v;
  for (int d = 0; d < 3; ++d) {
    if (!p[key][d].is_number() || !std::isfinite(p[key][d].get<double>())) throw std::runtime_error(where + "." + key + ": must be 3 finite numbers");
    v[d] = p[key][d].get<double>();
  }
  return v;
}

double positive(const nlohmann::json& p, const char* key, const std::string& where) {
  if (!p.contains(key) || !p[key].is_number() || !(p[key].get<double>() > 0) || !std::isfinite(p[key].get<double>()))
    throw std::runtime_error(where + "." + key + " = " + (p.contains(key) ? p[key].dump() : std::string("(missing)")) + ": must be a positive number [m]");
  return p[key].get<double>();
}

}  // namespace

std::vector<SectionPlaneSpec> read_section_planes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the planes file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": invalid JSON: " + e.what());
  }
  if (!j.contains("planes") || !j["planes"].is_array() || j["planes"].empty())
    throw std::runtime_error(path + ": field 'planes' must be a non-empty array (a stomach-geom planes.json)");
  std::vector<SectionPlaneSpec> out;
  for (std::size_t i = 0; i < j["planes"].size(); ++i) {
    const auto& p = j["planes"][i];
    const std::string where = path + ": planes[" + std::to_string(i) + "]";
    SectionPlaneSpec s;
    if (!p.contains("index") || !p["index"].is_number_integer() || p["index"].get<int>() < 1)
      throw std::runtime_error(where + ".index: must be a positive integer");
    s.index = p["index"].get<int>();
    s.origin = vec3(p, "origin", where);
    s.normal = vec3(p, "normal", where);
    s.major_axis = vec3(p, "major_axis", where);
    s.minor_axis = vec3(p, "minor_axis", where);
    for (Eigen::Vector3d* v : {&s.normal, &s.major_axis, &s.minor_axis}) {
      if (v->norm() < 1e-12) throw std::runtime_error(where + ": normal and axes must be non-zero");
      v->normalize();
    }
    s.semi_major = positive(p, "semi_major", where);
    s.semi_minor = positive(p, "semi_minor", where);
    out.push_back(s);
  }
  return out;
}

SectionMonitor::SectionMonitor(std::vector<SectionPlaneSpec> planes, std::vector<std::array<int, 3>> wall,
                               const geom::Points3& reference, double h, double reach)
    : wall_(std::move(wall)), spacing_(0.5 * h), reach_(reach) {
  for (const SectionPlaneSpec& p : planes) {
    cut(reference, p);
    if (!segments_.empty()) planes_.push_back(p);
  }
}

void SectionMonitor::cut(const geom::Points3& x, const SectionPlaneSpec& pl) {
  const double radius = reach_ * std::max(pl.semi_major, pl.semi_minor);
  segments_.clear();
  std::array<Eigen::Vector3d, 2> piece;
  for (const auto& t : wall_) {
    const Eigen::Vector3d v0 = x.row(t[0]).transpose(), v1 = x.row(t[1]).transpose(), v2 = x.row(t[2]).transpose();
    if (!geom::triangle_plane_cut(v0, v1, v2, pl.origin, pl.normal, piece)) continue;
    const Eigen::Vector3d mid = 0.5 * (piece[0] + piece[1]) - pl.origin;
    if (mid.norm() > radius) continue;
    const Eigen::Vector3d wall_normal = (v1 - v0).cross(v2 - v0);
    if ((piece[1] - piece[0]).dot(pl.normal.cross(wall_normal)) < 0) std::swap(piece[0], piece[1]);
    const Eigen::Vector3d a = piece[0] - pl.origin, b = piece[1] - pl.origin;
    segments_.push_back({a.dot(pl.major_axis), a.dot(pl.minor_axis), b.dot(pl.major_axis), b.dot(pl.minor_axis)});
  }
}

void SectionMonitor::measure(const geom::Points3& x, const FaceField& u, const MacInteraction& interaction,
                             std::vector<SectionMeasure>& out) {
  out.assign(planes_.size(), SectionMeasure{});
  for (std::size_t p = 0; p < planes_.size(); ++p) {
    const SectionPlaneSpec& pl = planes_[p];
    const double radius = reach_ * std::max(pl.semi_major, pl.semi_minor);
    // 1. Cut the wall: segments in plane coordinates (s along major, t along minor), each
    // directed along normal x wall normal so that every lumen loop runs the same way round.
    cut(x, pl);
    if (segments_.empty()) continue;
    double twice_area = 0;
    for (const auto& s : segments_) twice_area += s[0] * s[3] - s[2] * s[1];
    out[p].area = 0.5 * std::abs(twice_area);

    // 2. Velocity samples on a lattice inside the lumen: per row t, the crossings of the
    // segments sorted along s; points between odd and even crossings are inside.
    const int half = int(std::ceil(radius / spacing_));
    Eigen::Index count = 0;
    samples_.resize((2 * half + 1) * (2 * half + 1), 3);
    for (int row = -half; row <= half; ++row) {
      const double tr = (row + 0.5 * (row >= 0 ? 1 : -1) * 1e-7) * spacing_;  // off the lattice line
      crossings_.clear();
      for (const auto& s : segments_)
        if ((s[1] < tr) != (s[3] < tr)) crossings_.push_back(s[0] + (tr - s[1]) / (s[3] - s[1]) * (s[2] - s[0]));
      std::sort(crossings_.begin(), crossings_.end());
      for (std::size_t c = 0; c + 1 < crossings_.size(); c += 2)
        for (int col = int(std::ceil(crossings_[c] / spacing_)); col * spacing_ <= crossings_[c + 1]; ++col)
          samples_.row(count++) = (pl.origin + col * spacing_ * pl.major_axis + tr * pl.minor_axis).transpose();
    }
    if (count == 0) continue;
    sample_u_.resize(count, 3);
    interaction.interpolate(u, samples_.topRows(count), sample_u_);
    const Eigen::VectorXd axial = sample_u_ * pl.normal;
    out[p].axial_mean = axial.mean();
    out[p].axial_min = axial.minCoeff();
    out[p].axial_max = axial.maxCoeff();
  }
}

}  // namespace gisim::solver
