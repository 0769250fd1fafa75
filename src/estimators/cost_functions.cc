// Hand-written Jacobians of the 2D range/azimuth residual (see
// cost_functions.h).
#include "radarcal/estimators/cost_functions.h"

namespace radarcal {

bool RangeAzimuthAnalyticCost::Evaluate(double const* const* parameters,
                                        double* residuals,
                                        double** jacobians) const {
  const double* knot_a = parameters[0];
  const double* knot_b = parameters[1];
  const double height = parameters[2][0];
  const double azimuth_bias = parameters[3][0];
  const double range_bias = parameters[4][0];
  const double time_offset = parameters[5][0];

  const double alpha =
      (s_.stamp_s - time_offset - s_.knot_a_time_s) / s_.knot_interval_s;
  const double east =
      (1.0 - alpha) * knot_a[0] + alpha * knot_b[0] - s_.antenna_enu_m.x();
  const double north =
      (1.0 - alpha) * knot_a[1] + alpha * knot_b[1] - s_.antenna_enu_m.y();
  const double up = height - s_.antenna_enu_m.z();
  const double horizontal2 = east * east + north * north;
  const double slant = std::sqrt(horizontal2 + up * up);
  const double inv_range_sigma = 1.0 / s_.sigma->range_m;
  const double inv_azimuth_sigma = 1.0 / s_.sigma->azimuth_rad;

  residuals[0] = (slant + range_bias - s_.range_m) * inv_range_sigma;
  residuals[1] =
      NormalizeAngle(std::atan2(east, north) + azimuth_bias - s_.azimuth_rad) *
      inv_azimuth_sigma;
  if (jacobians == nullptr) return true;

  // d(range)/d(east, north) and d(azimuth)/d(east, north), whitened.
  const double dr_de = east / slant * inv_range_sigma;
  const double dr_dn = north / slant * inv_range_sigma;
  const double da_de = north / horizontal2 * inv_azimuth_sigma;
  const double da_dn = -east / horizontal2 * inv_azimuth_sigma;
  // Row-major 2 x 2 Jacobian of a knot with interpolation weight w.
  auto knot_jacobian = [&](double w, double* j) {
    j[0] = w * dr_de;
    j[1] = w * dr_dn;
    j[2] = w * da_de;
    j[3] = w * da_dn;
  };
  if (jacobians[0] != nullptr) knot_jacobian(1.0 - alpha, jacobians[0]);
  if (jacobians[1] != nullptr) knot_jacobian(alpha, jacobians[1]);
  if (jacobians[2] != nullptr) {
    jacobians[2][0] = up / slant * inv_range_sigma;
    jacobians[2][1] = 0.0;
  }
  if (jacobians[3] != nullptr) {
    jacobians[3][0] = 0.0;
    jacobians[3][1] = inv_azimuth_sigma;
  }
  if (jacobians[4] != nullptr) {
    jacobians[4][0] = inv_range_sigma;
    jacobians[4][1] = 0.0;
  }
  if (jacobians[5] != nullptr) {
    // d p / d time_offset = -(knot_b - knot_a) / dt.
    const double ve = (knot_b[0] - knot_a[0]) / s_.knot_interval_s;
    const double vn = (knot_b[1] - knot_a[1]) / s_.knot_interval_s;
    jacobians[5][0] = -(dr_de * ve + dr_dn * vn);
    jacobians[5][1] = -(da_de * ve + da_dn * vn);
  }
  return true;
}

}  // namespace radarcal
