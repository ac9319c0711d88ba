#include "libsolver/activation/activation_schedule.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "libfiber/io/fiber_mesh_file.hpp"

namespace gisim::solver {

namespace {

void check_plane(const PlaneActivation& p) {
  const std::string who = "activation plane " + std::to_string(p.plane) + ": ";
  if (p.plane < 1 || p.plane > fiber::kMaxActivationPlane)
    throw std::invalid_argument(who + "id outside 1.." + std::to_string(fiber::kMaxActivationPlane));
  switch (p.law) {
    case ActivationLaw::Inactive:
      break;
    case ActivationLaw::Gaussian:
      if (!(p.t_b > p.t_a)) throw std::invalid_argument(who + "needs t_b > t_a");
      if (!(p.r_max >= 0 && p.r_max < 1)) throw std::invalid_argument(who + "needs 0 <= r_max < 1");
      break;
    case ActivationLaw::Hold:
      if (!(p.t_hold > p.t_a)) throw std::invalid_argument(who + "needs t_hold > t_a");
      if (!(p.r_max >= 0 && p.r_max < 1)) throw std::invalid_argument(who + "needs 0 <= r_max < 1");
      break;
    case ActivationLaw::Ramp:
      if (p.times.empty() || p.times.size() != p.lambda.size())
        throw std::invalid_argument(who + "ramp needs as many lambda values as times (at least one)");
      for (std::size_t i = 0; i < p.times.size(); ++i) {
        if (!std::isfinite(p.times[i]) || (i > 0 && !(p.times[i] > p.times[i - 1])))
          throw std::invalid_argument(who + "ramp times must be finite and strictly increasing");
        if (!(p.lambda[i] > 0 && p.lambda[i] <= 10))
          throw std::invalid_argument(who + "ramp lambda must lie in (0, 10]");
      }
      break;
  }
}

// The knot interval [T[k], T[k+1]) holding t, for T.front() < t < T.back().
std::size_t ramp_segment(const std::vector<double>& T, double t) {
  return static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin()) - 1;
}

}  // namespace

double GaussianWidth::effective_sigma() const {
  if (reading == GaussianReading::Literal) return sigma;
  return 1 / (2 * std::sqrt(2 * std::log(1 / edge_fraction)));
}

std::string to_string(GaussianReading reading) { return reading == GaussianReading::Window ? "window" : "literal"; }

ActivationSchedule::ActivationSchedule(std::vector<PlaneActivation> planes, GaussianWidth width)
    : planes_(std::move(planes)),
      index_of_plane_(fiber::kMaxActivationPlane + 1, -1),
      width_(width),
      sigma_(width.effective_sigma()) {
  if (width.reading == GaussianReading::Window && !(width.edge_fraction > 0 && width.edge_fraction <= 0.5))
    throw std::invalid_argument("activation schedule: edge_fraction must lie in (0, 0.5]");
  if (!(sigma_ > 0 && std::isfinite(sigma_)))
    throw std::invalid_argument("activation schedule: sigma must be positive");
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    check_plane(planes_[i]);
    int& slot = index_of_plane_[static_cast<std::size_t>(planes_[i].plane)];
    if (slot >= 0)
      throw std::invalid_argument("activation plane " + std::to_string(planes_[i].plane) + " listed twice");
    slot = static_cast<int>(i);
  }
}

ActivationSchedule ActivationSchedule::from_json(core::JsonReader root) {
  using core::between;
  root.choice("format", {"gisim-activation"});
  root.integer("version", 1, 1, 1);
  GaussianWidth width;
  if (root.choice("reading", "window", {"window", "literal"}) == "literal") {
    width.reading = GaussianReading::Literal;
    width.sigma = root.number("sigma", width.sigma, between(1e-3, 1e3));
  } else {
    width.edge_fraction = root.number("edge_fraction", width.edge_fraction, between(1e-12, 0.5));
  }
  std::vector<PlaneActivation> planes;
  for (core::JsonReader& f : root.objects("planes", 0, fiber::kMaxActivationPlane)) {
    PlaneActivation p;
    p.plane = int(f.integer("plane", 1, fiber::kMaxActivationPlane));
    const std::string law = f.choice("law", {"inactive", "gaussian", "hold", "ramp"});
    if (law == "gaussian") {
      p.law = ActivationLaw::Gaussian;
      p.t_a = f.number("t_a", between(-1e6, 1e6, "s"));
      p.t_b = f.number("t_b", between(-1e6, 1e6, "s"));
      p.r_max = f.number("r_max", between(0, 0.999));
      if (!(p.t_b > p.t_a)) f.fail("t_b", "must be greater than t_a");
    } else if (law == "hold") {
      p.law = ActivationLaw::Hold;
      p.t_a = f.number("t_a", between(-1e6, 1e6, "s"));
      p.t_hold = f.number("t_hold", between(-1e6, 1e6, "s"));
      p.r_max = f.number("r_max", between(0, 0.999));
      if (!(p.t_hold > p.t_a)) f.fail("t_hold", "must be greater than t_a");
    } else if (law == "ramp") {
      p.law = ActivationLaw::Ramp;
      p.times = f.numbers("times", 0, between(-1e6, 1e6, "s"));
      p.lambda = f.numbers("lambda", 0, between(1e-3, 10));
      if (p.times.size() > 10000) f.fail("times", "must have at most 10000 entries");
      if (p.times.size() != p.lambda.size()) f.fail("lambda", "must have as many entries as times");
      for (std::size_t k = 1; k < p.times.size(); ++k)
        if (!(p.times[k] > p.times[k - 1])) f.fail("times", "must be strictly increasing");
    }
    f.finish();
    for (const auto& q : planes)
      if (q.plane == p.plane) f.fail("plane", "is listed twice");
    planes.push_back(std::move(p));
  }
  root.finish();
  return ActivationSchedule(std::move(planes), width);
}

ActivationSchedule ActivationSchedule::load(const std::string& path) {
  const nlohmann::json j = core::load_json(path);
  return from_json(core::JsonReader(j, path));
}

nlohmann::json ActivationSchedule::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const PlaneActivation& p : planes_) {
    nlohmann::json e{{"plane", p.plane}};
    switch (p.law) {
      case ActivationLaw::Inactive:
        e["law"] = "inactive";
        break;
      case ActivationLaw::Gaussian:
        e.update({{"law", "gaussian"}, {"t_a", p.t_a}, {"t_b", p.t_b}, {"r_max", p.r_max}});
        break;
      case ActivationLaw::Hold:
        e.update({{"law", "hold"}, {"t_a", p.t_a}, {"t_hold", p.t_hold}, {"r_max", p.r_max}});
        break;
      case ActivationLaw::Ramp:
        e.update({{"law", "ramp"}, {"times", p.times}, {"lambda", p.lambda}});
        break;
    }
    list.push_back(e);
  }
  nlohmann::json j{{"format", "gisim-activation"}, {"version", 1}, {"reading", to_string(width_.reading)}};
  if (width_.reading == GaussianReading::Literal)
    j["sigma"] = width_.sigma;
  else
    j["edge_fraction"] = width_.edge_fraction;
  j["planes"] = list;
  return j;
}

const PlaneActivation* ActivationSchedule::find(int plane) const {
  if (plane < 1 || plane >= static_cast<int>(index_of_plane_.size())) return nullptr;
  const int i = index_of_plane_[static_cast<std::size_t>(plane)];
  return i < 0 ? nullptr : &planes_[static_cast<std::size_t>(i)];
}

double ActivationSchedule::contraction(int plane, double t) const {
  const PlaneActivation* p = find(plane);
  if (!p) return 0;
  switch (p->law) {
    case ActivationLaw::Inactive:
      return 0;
    case ActivationLaw::Gaussian: {
      const double z = (t - 0.5 * (p->t_a + p->t_b)) / (p->t_b - p->t_a);
      return p->r_max * std::exp(-z * z / (2 * sigma_ * sigma_));
    }
    case ActivationLaw::Hold: {
      const double s = std::clamp((t - p->t_a) / (p->t_hold - p->t_a), 0.0, 1.0);
      return p->r_max * s * s * (3 - 2 * s);
    }
    case ActivationLaw::Ramp:
      return 1 - rest_length(plane, t);
  }
  return 0;
}

double ActivationSchedule::rest_length(int plane, double t) const {
  const PlaneActivation* p = find(plane);
  if (!p) return 1;
  if (p->law != ActivationLaw::Ramp) return 1 - contraction(plane, t);
  const auto& T = p->times;
  if (t <= T.front()) return p->lambda.front();
  if (t >= T.back()) return p->lambda.back();
  const std::size_t k = ramp_segment(T, t);
  const double w = (t - T[k]) / (T[k + 1] - T[k]);
  return (1 - w) * p->lambda[k] + w * p->lambda[k + 1];
}

double ActivationSchedule::rest_length_rate(int plane, double t) const {
  const PlaneActivation* p = find(plane);
  if (!p) return 0;
  switch (p->law) {
    case ActivationLaw::Inactive:
      return 0;
    case ActivationLaw::Gaussian: {
      const double width = p->t_b - p->t_a;
      const double z = (t - 0.5 * (p->t_a + p->t_b)) / width;
      return contraction(plane, t) * z / (sigma_ * sigma_ * width);  // -dr/dt
    }
    case ActivationLaw::Hold: {
      const double span = p->t_hold - p->t_a;
      const double s = (t - p->t_a) / span;
      if (s <= 0 || s >= 1) return 0;
      return -p->r_max * 6 * s * (1 - s) / span;
    }
    case ActivationLaw::Ramp: {
      const auto& T = p->times;
      if (t <= T.front() || t >= T.back()) return 0;
      const std::size_t k = ramp_segment(T, t);
      return (p->lambda[k + 1] - p->lambda[k]) / (T[k + 1] - T[k]);
    }
  }
  return 0;
}

template <class PerPlane>
void ActivationSchedule::per_element(const Eigen::VectorXi& activation_plane, double empty, PerPlane value,
                                     Eigen::VectorXd& out) const {
  // One value per plane, then a lookup per element: the schedule costs O(planes), not O(M), and
  // allocates nothing (it runs every step).
  std::array<double, fiber::kMaxActivationPlane + 1> by_plane;
  by_plane.fill(empty);
  for (const auto& p : planes_) by_plane[static_cast<std::size_t>(p.plane)] = value(p.plane);
  out.resize(activation_plane.size());
  for (Eigen::Index e = 0; e < activation_plane.size(); ++e) {
    const int plane = activation_plane(e);
    if (plane < 0 || plane >= static_cast<int>(by_plane.size()))
      throw std::invalid_argument("element_rest_lengths: element " + std::to_string(e) + " has activation plane " +
                                  std::to_string(plane));
    out(e) = by_plane[static_cast<std::size_t>(plane)];
  }
}

void ActivationSchedule::element_rest_lengths(const Eigen::VectorXi& activation_plane, double t,
                                              Eigen::VectorXd& lambda) const {
  per_element(
      activation_plane, 1.0, [&](int plane) { return rest_length(plane, t); }, lambda);
}

void ActivationSchedule::element_rest_length_rates(const Eigen::VectorXi& activation_plane, double t,
                                                   Eigen::VectorXd& rate) const {
  per_element(
      activation_plane, 0.0, [&](int plane) { return rest_length_rate(plane, t); }, rate);
}

}  // namespace gisim::solver
