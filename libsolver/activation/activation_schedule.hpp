#pragma once
// Fiber rest-length schedule lambda(t) per activation plane (paper, section 4.1, Table 2).
//
// Laws (one per plane; planes not listed are inactive, lambda = 1):
//  - "inactive":  lambda = 1.
//  - "gaussian":  lambda = 1 - r(t), r = r_max exp(-1/(2 sigma^2) ((t - t_avg)/(t_b - t_a))^2),
//                 t_avg = (t_a + t_b)/2, applied for ALL t (not cut off outside [t_a, t_b]).
//                 The paper says a plane "is active for t_a <= t <= t_b" yet also that "as t
//                 exceeds t_b, r gradually goes back to zero"; a cut-off at t_a and t_b would jump
//                 by r_max e^{-1/8} = 0.88 r_max there, so the time-continuous reading is the
//                 Gaussian everywhere: peak r_max at t_avg, r = r_max e^{-1/8} at t_a and t_b
//                 (sigma = 1), and small tails before t_a (plane 4 of Table 2 starts at
//                 r(0) = 0.044 r_max, lambda(0) = 0.991).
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
  /// sigma: Gaussian width in units of (t_b - t_a) (paper: 1). Throws std::invalid_argument
  /// on a duplicate plane id or parameters out of range.
  ActivationSchedule(std::vector<PlaneActivation> planes, double sigma);

  /// Parses {"format": "gisim-activation", "version": 1, "sigma": 1.0, "planes": [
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
  /// lambda_e(t) for each element's activation plane (M entries, 1 where plane is 0).
  void element_rest_lengths(const Eigen::VectorXi& activation_plane, double t, Eigen::VectorXd& lambda) const;

  const std::vector<PlaneActivation>& planes() const { return planes_; }
  double sigma() const { return sigma_; }

 private:
  const PlaneActivation* find(int plane) const;
  std::vector<PlaneActivation> planes_;
  std::vector<int> index_of_plane_;  ///< plane id -> index into planes_, -1 if absent
  double sigma_ = 1;
};

}  // namespace gisim::solver
