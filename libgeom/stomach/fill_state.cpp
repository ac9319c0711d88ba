#include "libgeom/stomach/fill_state.hpp"

#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "libgeom/core/json_reader.hpp"
#include "libgeom/curves/planar_curve.hpp"
#include "libgeom/stomach/stomach_layout.hpp"

namespace gisim::geom {

namespace {

// The reader's ranges (geometry_params.cpp): a mapped stomach must still be one it would accept.
constexpr double kMinSemiAxis = 1e-3, kMaxSemiAxis = 0.2;     // [m]
constexpr double kMinThickness = 1e-4, kMaxThickness = 0.02;  // [m]

std::string num(double x, int digits = 6) {
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return s.str();
}

double scaled_by(double factor, double distensibility) { return 1 + (factor - 1) * distensibility; }

/// The factors x a mapping allows, gathered from linear conditions (x - 1) c >= r, each with the reason that
/// gives the bound it sets.
struct FactorRange {
  double lo = 0, hi = HUGE_VAL;
  std::string lo_reason, hi_reason;

  void require(double c, double r, const std::string& reason) {
    const double bound = c == 0 ? (r > 0 ? HUGE_VAL : 0) : 1 + r / c;  // c == 0: always or never met
    if (c >= 0 && bound > lo) {
      lo = bound;
      lo_reason = reason;
    }
    if (c < 0 && bound < hi) {
      hi = bound;
      hi_reason = reason;
    }
  }
};

struct Distended {
  StomachParams params;
  double centerline_factor = 1;
};

/// The stomach at lateral factor `lambda` with the wall as given; `given_length` is the given centerline's [m].
Distended distend(const StomachParams& given, double given_length, double lambda) {
  Distended out{given, 1};
  StomachParams& p = out.params;
  const double axial = std::pow(lambda, given.fill_axial_exponent);
  std::vector<double> s{0.0};  // arc length of each plane from plane 1 after the fill [m]
  for (std::size_t k = 0; k + 1 < given.sections.size(); ++k) {
    const SectionParams &a = given.sections[k], &b = given.sections[k + 1];
    const double segment = (b.position - a.position) * given_length;
    s.push_back(s.back() + segment * scaled_by(axial, 0.5 * (a.distensibility + b.distensibility)));
  }
  out.centerline_factor = s.back() / given_length;
  for (std::size_t k = 0; k < p.sections.size(); ++k) {
    SectionParams& sec = p.sections[k];
    const double f = scaled_by(lambda, sec.distensibility);
    sec.semi_major *= f;
    sec.semi_minor *= f;
    sec.position = k + 1 == p.sections.size() ? 1.0 : s[k] / s.back();
  }
  // A similarity about the first point keeps the centerline's shape and scales its arc length exactly.
  const Eigen::Vector2d first = given.centerline_xz.front();
  for (auto& xz : p.centerline_xz) xz = first + out.centerline_factor * (xz - first);
  p.fundus_cap_depth *= scaled_by(axial, given.sections.front().distensibility);
  return out;
}

/// `p` with the CM and LM of each section scaled by 1 + (w - 1) d; the stomach-wide thicknesses (the defaults
/// of the fully distensible wall, which the esophagus junction on the dome also uses) by w.
StomachParams with_wall_factor(const StomachParams& p, double w) {
  StomachParams q = p;
  q.cm_thickness *= w;
  q.lm_thickness *= w;
  for (auto& sec : q.sections) {
    const double f = scaled_by(w, sec.distensibility);
    sec.cm_thickness *= f;
    sec.lm_thickness *= f;
  }
  return q;
}

bool overlap_free(const StomachParams& p) {
  try {
    StomachLayout(p, "");
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

/// The x in [lo, hi] where the increasing f reaches `target` (f(lo) <= target <= f(hi)), to a relative 1e-12 in f:
/// regula falsi with the Illinois step, since every f here builds a layout and is smooth in x.
double solve_increasing(const std::function<double(double)>& f, double target, double lo, double hi) {
  double f_lo = f(lo) - target, f_hi = f(hi) - target;
  int last_side = 0;
  for (int it = 0; it < 100; ++it) {
    if (std::abs(f_lo) <= 1e-12 * std::abs(target)) return lo;
    if (std::abs(f_hi) <= 1e-12 * std::abs(target)) return hi;
    const double x = hi - f_hi * (hi - lo) / (f_hi - f_lo), fx = f(x) - target;
    if ((fx < 0) == (f_lo < 0)) {
      lo = x;
      f_lo = fx;
      if (last_side == -1) f_hi *= 0.5;
      last_side = -1;
    } else {
      hi = x;
      f_hi = fx;
      if (last_side == 1) f_lo *= 0.5;
      last_side = 1;
    }
  }
  return std::abs(f_lo) < std::abs(f_hi) ? lo : hi;
}

/// Moves `end` toward `inside` (overlap free) until the stomach at that factor is overlap free too.
double overlap_free_end(const std::function<bool(double)>& ok, double inside, double end) {
  if (ok(end)) return end;
  for (int it = 0; it < 60 && std::abs(end - inside) > 1e-4 * inside; ++it) {
    const double mid = 0.5 * (inside + end);
    (ok(mid) ? inside : end) = mid;
  }
  return inside;
}

/// The lateral factors the sections' sizes allow: every semi-axis within the reader's range, and no section between
/// plane 2 and the pylorus narrower than the pylorus (the sphincter stays the narrowest passage of the stomach).
FactorRange lateral_range(const StomachParams& given) {
  FactorRange range;
  const std::size_t pylorus = static_cast<std::size_t>(given.pylorus_plane) - 1;
  const SectionParams& p = given.sections[pylorus];
  for (std::size_t k = 0; k < given.sections.size(); ++k) {
    const SectionParams& sec = given.sections[k];
    const double d = sec.distensibility;
    const std::string name = "section '" + sec.name + "'";
    range.require(d * sec.semi_minor, kMinSemiAxis - sec.semi_minor, name + " would become narrower than 1 mm");
    range.require(-d * sec.semi_major, sec.semi_major - kMaxSemiAxis, name + " would become wider than 0.2 m");
    if (k == 0 || k >= pylorus) continue;
    const std::string narrower = name + " would become narrower than the pylorus";
    range.require(d * sec.semi_major - p.distensibility * p.semi_major, p.semi_major - sec.semi_major, narrower);
    range.require(d * sec.semi_minor - p.distensibility * p.semi_minor, p.semi_minor - sec.semi_minor, narrower);
  }
  return range;
}

[[noreturn]] void unreachable(const std::string& source, double volume, const std::string& allowed) {
  throw core::InputError(core::field_message(source, "stomach.fill_volume", volume, allowed));
}

/// The wall factor that keeps the design wall volume of `given` on the distended stomach `filled`.
double conserving_wall_factor(const StomachParams& given, const StomachParams& filled, const std::string& source) {
  const double target = design_wall_volume(StomachLayout(given, source));
  auto wall_volume = [&](double w) { return design_wall_volume(StomachLayout(with_wall_factor(filled, w), source)); };
  FactorRange range;
  auto thickness_within_range = [&](double t, double d) {
    range.require(d * t, kMinThickness - t, "");
    range.require(-d * t, t - kMaxThickness, "");
  };
  thickness_within_range(filled.cm_thickness, 1);
  thickness_within_range(filled.lm_thickness, 1);
  for (const auto& sec : filled.sections) {
    thickness_within_range(sec.cm_thickness, sec.distensibility);
    thickness_within_range(sec.lm_thickness, sec.distensibility);
  }
  auto refuse = [&](const std::string& why) {
    throw core::InputError(core::field_message(source, "stomach.fill_wall", "conserve_volume",
                                               "at stomach.fill_volume = " + num(given.fill_volume) + " m^3 " + why +
                                                   "; allowed: \"constant\" at this volume"));
  };
  // A thinner wall only makes overlap on the inner bend less likely, so the bracket grows outward from w = 1 and
  // every factor it holds is one the layout accepts.
  double lo = 1, hi = 1;
  if (wall_volume(1) > target) {
    while (wall_volume(lo) > target) {
      if (lo <= range.lo) refuse("the wall would have to thin below 0.1 mm");
      hi = lo;
      lo = std::max(range.lo, 0.5 * lo);
    }
  } else {
    while (wall_volume(hi) < target) {
      lo = hi;
      hi = std::min(range.hi, 1.25 * hi);
      if (lo >= range.hi) refuse("the wall would have to thicken beyond 20 mm");
      if (!overlap_free(with_wall_factor(filled, hi)))
        refuse("the wall conserving its volume (x" + num(hi, 3) +
               ") would make the sections overlap on the inner bend");
    }
  }
  return solve_increasing(wall_volume, target, lo, hi);
}

}  // namespace

FilledStomach fill_stomach(const StomachParams& given, const std::string& source) {
  if (given.fill_volume == 0) return {given, FillState{}};
  const double target = given.fill_volume;
  bool distensible = false;
  for (const auto& sec : given.sections) distensible = distensible || sec.distensibility > 0;
  const double given_volume = design_cavity_volume(StomachLayout(given, source));
  if (!distensible)
    unreachable(source, target,
                "no section is distensible (every stomach.sections[i].distensibility is 0), so only the given " +
                    num(given_volume, 4) + " m^3 is reachable; allowed: 0 (the sections as given)");

  const double given_length = PlanarCurve(given.centerline_xz).length();
  auto at = [&](double lambda) { return distend(given, given_length, lambda).params; };
  FactorRange range = lateral_range(given);
  if (!(range.lo < range.hi))
    unreachable(source, target,
                "no lateral factor suits these sections: below " + num(range.lo, 4) + " " + range.lo_reason +
                    ", above " + num(range.hi, 4) + " " + range.hi_reason + "; allowed: 0 (the sections as given)");
  // The bend's overlap check is searched from a factor the sections allow; the layout's own error if it overlaps.
  const double inside = std::min(std::max(1.0, range.lo), range.hi);
  (void)StomachLayout(at(inside), source);
  const std::string overlap = "the sections would overlap on the centerline's inner bend";
  auto ok = [&](double lambda) { return overlap_free(at(lambda)); };
  const double lo = overlap_free_end(ok, inside, range.lo), hi = overlap_free_end(ok, inside, range.hi);
  if (lo != range.lo) range.require(1, lo - 1, overlap);
  if (hi != range.hi) range.require(-1, 1 - hi, overlap);
  auto volume = [&](double lambda) { return design_cavity_volume(StomachLayout(at(lambda), source)); };
  const double v_lo = volume(range.lo), v_hi = volume(range.hi);
  if (!(target >= v_lo && target <= v_hi))
    unreachable(source, target,
                "allowed 0 (the sections as given) or " + num(v_lo, 3) + " to " + num(v_hi, 3) + " m^3 (" +
                    num(1e3 * v_lo, 3) + " to " + num(1e3 * v_hi, 3) + " L) for these sections: a smaller volume " +
                    "needs a lateral factor below " + num(range.lo, 4) + ", where " + range.lo_reason +
                    ", a larger one above " + num(range.hi, 4) + ", where " + range.hi_reason);

  FilledStomach out;
  FillState& state = out.state;
  state.requested_volume = target;
  state.given_volume = given_volume;
  state.lateral_factor = solve_increasing(volume, target, range.lo, range.hi);
  state.axial_factor = std::pow(state.lateral_factor, given.fill_axial_exponent);
  const Distended filled = distend(given, given_length, state.lateral_factor);
  state.centerline_factor = filled.centerline_factor;
  out.params = filled.params;
  if (given.fill_wall == FillWall::conserve_volume) {
    state.wall_factor = conserving_wall_factor(given, out.params, source);
    out.params = with_wall_factor(out.params, state.wall_factor);
  }
  const StomachLayout layout(out.params, source);
  state.design_volume = design_cavity_volume(layout);
  state.given_wall_volume = design_wall_volume(StomachLayout(given, source));
  state.wall_volume = design_wall_volume(layout);
  return out;
}

}  // namespace gisim::geom
