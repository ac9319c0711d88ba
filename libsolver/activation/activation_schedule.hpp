#pragma once
// Fiber rest-length schedule lambda(t) per activation plane (paper, section 4.1, Table 2).
//
// Laws (one per plane; planes not listed are inactive, lambda = 1):
//  - "inactive":  lambda = 1.
//  - "gaussian":  lambda = 1 - r(t), r = r_max exp(-1/(2 sigma^2) ((t - t_avg)/(t_b - t_a))^2),
//                 t_avg = (t_a + t_b)/2 (the paper's formula). The paper says a plane "is active
//                 for t_a <= t <= t_b", that sigma = 1 "ensures that elements near inactive
//                 planes have r ~ 0" and that "as t exceeds t_b, r gradually goes back to zero".
//                 Its formula with sigma = 1 does not do that: r(t_a) = r(t_b) = 0.88 r_max and
//                 r(t_a - 0.5 s) = 0.32 r_max, so four or five planes of Table 2 contract at once.
//                 Two readings, chosen for the whole schedule:
//                   window  (default, what the prose describes): sigma is set so that
//                           r(t_a) = r(t_b) = edge_fraction r_max (default 0.01); r is below that
//                           outside [t_a, t_b], smooth, and peaks at t_avg. With 0.01,
//                           sigma = 1/(2 sqrt(2 ln 100)) = 0.1648 (full width at half maximum
//                           0.39 (t_b - t_a)).
//                   literal (the formula as printed): sigma given (default 1), r applied at all t.
//  - "hold":      the pylorus plane, "permanently active after t_hold": r rises from 0 at t_a
//                 to r_max at t_hold with the C^1 smoothstep 3 s^2 - 2 s^3,
//                 s = (t - t_a)/(t_hold - t_a), and stays at r_max after t_hold (Table 2:
//                 t_a = 0, t_hold = 1.0 s, r_max = 0.2).
//  - "ramp":      an explicit piecewise-linear lambda(t) through (times[i], lambda[i]), held
//                 constant before the first and after the last time (e.g. opening a closed
//                 sphincter by raising its rest length).
// Times in s; r and lambda dimensionless.
#include <Eigen/Core>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "libgeom/core/json_reader.hpp"

namespace gisim::solver {

enum class ActivationLaw { Inactive, Gaussian, Hold, Ramp };

/// How the "gaussian" law's width is read (see above).
enum class GaussianReading { Window, Literal };

struct GaussianWidth {
  GaussianReading reading = GaussianReading::Window;
  double edge_fraction = 0.01;  ///< Window: r(t_a) / r_max, in (0, 0.5]
  double sigma = 1;             ///< Literal: width in units of (t_b - t_a), the paper's sigma
  static GaussianWidth literal(double sigma) { return {GaussianReading::Literal, 0.01, sigma}; }
  static GaussianWidth window(double edge_fraction) { return {GaussianReading::Window, edge_fraction, 1}; }
  /// The sigma of the formula: Literal's sigma, or Window's 1/(2 sqrt(2 ln(1/edge_fraction))).
  double effective_sigma() const;
};
std::string to_string(GaussianReading reading);

struct PlaneActivation {
  int plane = 0;  ///< activation plane id (the .vtu's activation_plane)
  ActivationLaw law = ActivationLaw::Inactive;
  double t_a = 0, t_b = 0;     ///< Gaussian window [s]; Hold uses t_a as ramp start
  double t_hold = 0;           ///< Hold: time from which r = r_max [s]
  double r_max = 0;            ///< peak contraction, lambda_min = 1 - r_max, in [0, 1)
  std::vector<double> times;   ///< Ramp knots [s], strictly increasing
  std::vector<double> lambda;  ///< Ramp values, each in (0, 10]
};

class ActivationSchedule {
 public:
  ActivationSchedule() = default;
  /// width: how the Gaussian law is read. Throws std::invalid_argument on a duplicate plane id
  /// or parameters out of range.
  ActivationSchedule(std::vector<PlaneActivation> planes, GaussianWidth width);

  /// Parses {"format": "gisim-activation", "version": 1, "reading": "window",
  ///   "edge_fraction": 0.01 (window only) | "sigma": 1.0 (literal only), "planes": [
  ///   {"plane": 4, "law": "gaussian", "t_a": 1.0, "t_b": 1.5, "r_max": 0.2},
  ///   {"plane": 12, "law": "hold", "t_a": 0.0, "t_hold": 1.0, "r_max": 0.2},
  ///   {"plane": 13, "law": "ramp", "times": [0, 1], "lambda": [0.8, 1.0]},
  ///   {"plane": 1, "law": "inactive"}]} (the object `root` reads: a whole file or a case's
  /// "activation"). Unknown keys, missing or out-of-range values, duplicate planes throw
  /// core::InputError "FILE: field 'a.b' = VALUE: what is allowed".
  static ActivationSchedule from_json(core::JsonReader root);
  static ActivationSchedule load(const std::string& path);
  /// The schedule in the format from_json reads.
  nlohmann::json to_json() const;

  /// Contraction r(t) of plane id (0 for planes without a law, and for plane 0).
  double contraction(int plane, double t) const;
  /// Fiber rest length lambda(t) = 1 - r(t) (Ramp: the ramp's value) of plane id.
  double rest_length(int plane, double t) const;
  /// d lambda / dt [1/s] of plane id (Ramp: the slope of the segment holding t, 0 outside).
  double rest_length_rate(int plane, double t) const;
  /// lambda_e(t) for each element's activation plane (M entries, 1 where plane is 0).
  void element_rest_lengths(const Eigen::VectorXi& activation_plane, double t, Eigen::VectorXd& lambda) const;
  /// d lambda_e / dt [1/s] for each element's activation plane (M entries, 0 where plane is 0).
  void element_rest_length_rates(const Eigen::VectorXi& activation_plane, double t, Eigen::VectorXd& rate) const;

  const std::vector<PlaneActivation>& planes() const { return planes_; }
  const GaussianWidth& width() const { return width_; }
  /// The Gaussian law's sigma in use (width().effective_sigma()).
  double sigma() const { return sigma_; }

 private:
  const PlaneActivation* find(int plane) const;
  /// One value per plane id of `value(plane)`, then a lookup per element.
  template <class PerPlane>
  void per_element(const Eigen::VectorXi& activation_plane, double empty, PerPlane value, Eigen::VectorXd& out) const;

  std::vector<PlaneActivation> planes_;
  std::vector<int> index_of_plane_;  ///< plane id -> index into planes_, -1 if absent
  GaussianWidth width_;
  double sigma_ = width_.effective_sigma();
};

}  // namespace gisim::solver
