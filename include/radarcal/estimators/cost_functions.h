// Residuals of the batch calibration problem (and of its Cramer-Rao bound), one
// small functor per kind, whitened inside by the measurement's sigma (STYLE.md
// 2-3).
//
// A measurement stamped `stamp_s` by a radar whose clock runs `time_offset`
// ahead was taken at t = stamp_s - time_offset. The drone position at t is
// interpolated between the two bracketing trajectory knots a and b = a + 1,
// alpha = (t - t_a) / dt:
//   p(t) = (1 - alpha) knot_a + alpha knot_b.
// Against the radar's antenna position q:
//   range     = |p - q| + range_bias                     (slant range)
//   azimuth   = atan2(p_e - q_e, p_n - q_n) + azimuth_bias
//   elevation = atan2(p_u - q_u, |p_en - q_en|)
// Each residual is (model - measured) / sigma, angles wrapped first.
#ifndef RADARCAL_ESTIMATORS_COST_FUNCTIONS_H_
#define RADARCAL_ESTIMATORS_COST_FUNCTIONS_H_

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "radarcal/core/azimuth_model.h"
#include "radarcal/estimators/noise_sigmas.h"

namespace radarcal {

// Wraps an angle to [-pi, pi); safe for ceres::Jet (the derivative passes
// unchanged).
template <typename T>
T NormalizeAngle(const T& angle_rad) {
  const T two_pi(2.0 * M_PI);
  return angle_rad - two_pi * ceres::floor((angle_rad + T(M_PI)) / two_pi);
}

// Where one measurement sits on the knot grid and what it reported.
struct MeasurementSample {
  Eigen::Vector3d antenna_enu_m;
  double stamp_s;        // time as stamped by the radar
  double knot_a_time_s;  // time of knot a
  double knot_interval_s;
  double range_m;
  double azimuth_rad;
  double elevation_rad;  // NaN: not measured
  // The radar's sigmas, read at every evaluation: a fit that refines them
  // changes them in place, and its problem follows without a rebuild.
  const NoiseSigmas* sigma;
};

// 2D knots (east, north) with the drone height as one shared block.
// Parameter blocks: knot_a[2], knot_b[2], height[1], azimuth_bias[1],
// range_bias[1], time_offset[1]. Residuals: [range, azimuth], whitened.
class RangeAzimuthError {
 public:
  explicit RangeAzimuthError(const MeasurementSample& s) : s_(s) {}

  template <typename T>
  bool operator()(const T* const knot_a, const T* const knot_b,
                  const T* const height, const T* const azimuth_bias,
                  const T* const range_bias, const T* const time_offset,
                  T* residual) const {
    const T alpha = (T(s_.stamp_s) - time_offset[0] - T(s_.knot_a_time_s)) /
                    T(s_.knot_interval_s);
    const T east = (T(1.0) - alpha) * knot_a[0] + alpha * knot_b[0] -
                   T(s_.antenna_enu_m.x());
    const T north = (T(1.0) - alpha) * knot_a[1] + alpha * knot_b[1] -
                    T(s_.antenna_enu_m.y());
    const T up = height[0] - T(s_.antenna_enu_m.z());
    const T range =
        ceres::sqrt(east * east + north * north + up * up) + range_bias[0];
    residual[0] = (range - T(s_.range_m)) / T(s_.sigma->range_m);
    residual[1] = NormalizeAngle(ceres::atan2(east, north) + azimuth_bias[0] -
                                 T(s_.azimuth_rad)) /
                  T(s_.sigma->azimuth_rad);
    return true;
  }

  static ceres::CostFunction* Create(const MeasurementSample& s) {
    return new ceres::AutoDiffCostFunction<RangeAzimuthError, 2, 2, 2, 1, 1, 1,
                                           1>(new RangeAzimuthError(s));
  }

 private:
  const MeasurementSample s_;
};

// The same model as RangeAzimuthError with hand-written Jacobians; it computes
// only the Jacobians Ceres asks for (none for constant blocks). Checked against
// the autodiff functor in tests; `radarcal bench --suite=derivatives` measures
// both.
class RangeAzimuthAnalyticCost
    : public ceres::SizedCostFunction<2, 2, 2, 1, 1, 1, 1> {
 public:
  explicit RangeAzimuthAnalyticCost(const MeasurementSample& s) : s_(s) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const MeasurementSample s_;
};

// 3D knots (east, north, up), for networks where radars measure elevation.
// Parameter blocks: knot_a[3], knot_b[3], azimuth_bias[1], range_bias[1],
// time_offset[1]. Residuals: [range, azimuth, elevation], whitened; the
// elevation residual is 0 for a row without elevation (a 2D radar in a 3D
// network).
class RangeAzimuthElevationError {
 public:
  explicit RangeAzimuthElevationError(const MeasurementSample& s) : s_(s) {}

  template <typename T>
  bool operator()(const T* const knot_a, const T* const knot_b,
                  const T* const azimuth_bias, const T* const range_bias,
                  const T* const time_offset, T* residual) const {
    const T alpha = (T(s_.stamp_s) - time_offset[0] - T(s_.knot_a_time_s)) /
                    T(s_.knot_interval_s);
    T d[3];
    for (int k = 0; k < 3; ++k) {
      d[k] = (T(1.0) - alpha) * knot_a[k] + alpha * knot_b[k] -
             T(s_.antenna_enu_m[k]);
    }
    const T horizontal = ceres::sqrt(d[0] * d[0] + d[1] * d[1]);
    const T range =
        ceres::sqrt(horizontal * horizontal + d[2] * d[2]) + range_bias[0];
    residual[0] = (range - T(s_.range_m)) / T(s_.sigma->range_m);
    residual[1] = NormalizeAngle(ceres::atan2(d[0], d[1]) + azimuth_bias[0] -
                                 T(s_.azimuth_rad)) /
                  T(s_.sigma->azimuth_rad);
    if (std::isnan(s_.elevation_rad)) {
      residual[2] = T(0.0);
    } else {
      residual[2] =
          NormalizeAngle(ceres::atan2(d[2], horizontal) - T(s_.elevation_rad)) /
          T(s_.sigma->elevation_rad);
    }
    return true;
  }

  static ceres::CostFunction* Create(const MeasurementSample& s) {
    return new ceres::AutoDiffCostFunction<RangeAzimuthElevationError, 3, 3, 3,
                                           1, 1, 1>(
        new RangeAzimuthElevationError(s));
  }

 private:
  const MeasurementSample s_;
};

// The measurement model with azimuth error terms beyond the constant bias
// (core/azimuth_model.h, BatchModel::azimuth_terms):
//   azimuth   = az'(d) + azimuth_bias + sum_k c_k f_k(bearing, slant),
//   elevation = el'(d),
// d the line of sight, bearing and slant the geometric ones (the slant
// without the range bias), az' and el' its azimuth and elevation in the
// antenna frame (TiltedAzimuthElevation with the tilt terms; the bearing and
// elevation of d without them); range as above. Used only when a term is
// estimated, so the constant model keeps its own functors. Parameter blocks:
// knot_a[D], knot_b[D], height[1] (D = 2 only), azimuth_bias[1],
// range_bias[1], time_offset[1], then one block [1] per term in `terms`.
// Residuals: [range, azimuth] (D = 2) or [range, azimuth, elevation] (D = 3).
class AzimuthModelError {
 public:
  AzimuthModelError(const MeasurementSample& s, int knot_dim,
                    const std::vector<int>& terms)
      : s_(s), knot_dim_(knot_dim), terms_(terms) {}

  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    const int dim = knot_dim_;
    const int scalars = dim == 2 ? 3 : 2;  // first scalar block
    const T* const azimuth_bias = p[scalars];
    const T alpha = (T(s_.stamp_s) - p[scalars + 2][0] - T(s_.knot_a_time_s)) /
                    T(s_.knot_interval_s);
    T d[3];
    for (int k = 0; k < 3; ++k) {
      const T at =
          k < dim ? (T(1.0) - alpha) * p[0][k] + alpha * p[1][k] : p[2][0];
      d[k] = at - T(s_.antenna_enu_m[k]);
    }
    const T horizontal = ceres::sqrt(d[0] * d[0] + d[1] * d[1]);
    const T slant = ceres::sqrt(horizontal * horizontal + d[2] * d[2]);
    residual[0] =
        (slant + p[scalars + 1][0] - T(s_.range_m)) / T(s_.sigma->range_m);
    const T bearing = ceres::atan2(d[0], d[1]);
    T tilt[2] = {T(0.0), T(0.0)};  // east, north
    bool tilted = false;
    T azimuth = azimuth_bias[0];
    for (size_t t = 0; t < terms_.size(); ++t) {
      const T& c = p[scalars + 3 + t][0];
      if (IsTiltTerm(terms_[t])) {
        tilt[terms_[t] == kTiltEast ? 0 : 1] = c;
        tilted = true;
      } else {
        azimuth += c * AzimuthTermBasis(terms_[t], bearing, slant);
      }
    }
    T elevation = ceres::atan2(d[2], horizontal);
    T antenna_azimuth = bearing;
    if (tilted)
      TiltedAzimuthElevation(tilt[0], tilt[1], d, &antenna_azimuth, &elevation);
    residual[1] =
        NormalizeAngle(antenna_azimuth + azimuth - T(s_.azimuth_rad)) /
        T(s_.sigma->azimuth_rad);
    if (dim == 3) {
      residual[2] = std::isnan(s_.elevation_rad)
                        ? T(0.0)
                        : NormalizeAngle(elevation - T(s_.elevation_rad)) /
                              T(s_.sigma->elevation_rad);
    }
    return true;
  }

  static ceres::CostFunction* Create(const MeasurementSample& s, int knot_dim,
                                     const std::vector<int>& terms) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<AzimuthModelError, 8>(
        new AzimuthModelError(s, knot_dim, terms));
    cost->AddParameterBlock(knot_dim);
    cost->AddParameterBlock(knot_dim);
    for (int b = 0;
         b < (knot_dim == 2 ? 4 : 3) + static_cast<int>(terms.size()); ++b) {
      cost->AddParameterBlock(1);
    }
    cost->SetNumResiduals(knot_dim == 2 ? 2 : 3);
    return cost;
  }

 private:
  const MeasurementSample s_;
  const int knot_dim_;
  const std::vector<int> terms_;
};

// Motion prior over three consecutive knots: the mean acceleration over one
// knot interval, (knot_prev - 2 knot + knot_next) / dt^2, is zero-mean with
// sigma accel_sigma_mps2 per axis. It bridges coverage gaps and one-radar
// stretches. Parameter blocks: knot_prev[kDim], knot[kDim], knot_next[kDim].
// Residual: kCount, the axes kFirst .. kFirst + kCount - 1 (all by default;
// a height profile's horizontal axes are <3, 0, 2>, its vertical axis
// VerticalMotionPriorError).
template <int kDim, int kFirst = 0, int kCount = kDim>
class MotionPriorError {
  static_assert(kFirst >= 0 && kCount > 0 && kFirst + kCount <= kDim);

 public:
  MotionPriorError(double knot_interval_s, double accel_sigma_mps2)
      : scale_(1.0 / (knot_interval_s * knot_interval_s * accel_sigma_mps2)) {}

  template <typename T>
  bool operator()(const T* const knot_prev, const T* const knot,
                  const T* const knot_next, T* residual) const {
    for (int i = 0; i < kCount; ++i) {
      const int k = kFirst + i;
      residual[i] =
          (knot_prev[k] - T(2.0) * knot[k] + knot_next[k]) * T(scale_);
    }
    return true;
  }

  static ceres::CostFunction* Create(double knot_interval_s,
                                     double accel_sigma_mps2) {
    return new ceres::AutoDiffCostFunction<MotionPriorError, kCount, kDim, kDim,
                                           kDim>(
        new MotionPriorError(knot_interval_s, accel_sigma_mps2));
  }

 private:
  const double scale_;  // 1 / (dt^2 sigma_a)
};

// The vertical motion prior of a height profile (BatchModel::height_profile):
// the same second difference on the up coordinate of three consecutive 3D
// knots, with sigma vertical_motion_sigma_mps2. Residual: 1.
using VerticalMotionPriorError = MotionPriorError<3, 2, 1>;

// Gaussian prior on one knot's height (a height profile's up coordinate):
// residual = (knot[2] - mean) / sigma. Parameter block: knot[3].
class KnotHeightPriorError {
 public:
  KnotHeightPriorError(double mean_m, double sigma_m)
      : mean_m_(mean_m), sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* const knot, T* residual) const {
    residual[0] = (knot[2] - T(mean_m_)) / T(sigma_m_);
    return true;
  }

  static ceres::CostFunction* Create(double mean_m, double sigma_m) {
    return new ceres::AutoDiffCostFunction<KnotHeightPriorError, 1, 3>(
        new KnotHeightPriorError(mean_m, sigma_m));
  }

 private:
  const double mean_m_;
  const double sigma_m_;
};

// Holds the mean clock offset of the radars at zero. Only differences between
// the radars' clocks are observable: an offset common to all of them shifts the
// whole track in time. Without this the solver creeps along that direction,
// pinned only by the weak per-radar priors. Parameter blocks: time_offset[1] of
// each radar. Residual: mean(time_offset) / sigma_s.
class MeanClockOffsetError : public ceres::CostFunction {
 public:
  MeanClockOffsetError(int num_radars, double sigma_s)
      : scale_(1.0 / (num_radars * sigma_s)) {
    set_num_residuals(1);
    for (int r = 0; r < num_radars; ++r)
      mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = static_cast<int>(parameter_block_sizes().size());
    residuals[0] = 0.0;
    for (int r = 0; r < n; ++r) residuals[0] += parameters[r][0] * scale_;
    if (jacobians != nullptr) {
      for (int r = 0; r < n; ++r) {
        if (jacobians[r] != nullptr) jacobians[r][0] = scale_;
      }
    }
    return true;
  }

 private:
  const double scale_;  // 1 / (n sigma)
};

// Gaussian prior on a scalar nuisance (range bias, clock offset, drone height):
// residual = (x - mean) / sigma. Parameter block: x[1].
class ScalarPriorError {
 public:
  ScalarPriorError(double mean, double sigma) : mean_(mean), sigma_(sigma) {}

  template <typename T>
  bool operator()(const T* const x, T* residual) const {
    residual[0] = (x[0] - T(mean_)) / T(sigma_);
    return true;
  }

  static ceres::CostFunction* Create(double mean, double sigma) {
    return new ceres::AutoDiffCostFunction<ScalarPriorError, 1, 1>(
        new ScalarPriorError(mean, sigma));
  }

 private:
  const double mean_;
  const double sigma_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_COST_FUNCTIONS_H_
