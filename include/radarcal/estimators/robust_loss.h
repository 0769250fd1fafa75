// Robust losses for the batch problem, on the squared norm s of a measurement's
// whitened residual, with scale a (in sigmas):
// clang-format off
//   huber:    rho = s (s <= a^2),  2 a sqrt(s) - a^2       beyond
//   cauchy:   rho = a^2 log(1 + s / a^2)
//   quad_log: rho = s (s <= a^2),  a^2 (1 + log(s / a^2))  beyond
// clang-format on
// quad_log keeps every residual within the scale at full Gaussian weight (like
// Huber, so Ceres takes exact Gauss-Newton steps there) and gives gross
// outliers Cauchy's redescending influence a^2 / r. See README, "Choosing the
// loss".
#ifndef RADARCAL_ESTIMATORS_ROBUST_LOSS_H_
#define RADARCAL_ESTIMATORS_ROBUST_LOSS_H_

#include <ceres/loss_function.h>

#include <memory>
#include <string>

namespace radarcal {

enum class LossKind { kNone, kHuber, kCauchy, kQuadLog };

// "none", "huber", "cauchy", "quad_log" <-> LossKind.
bool ParseLossKind(const std::string& name, LossKind* kind);
const char* LossKindName(LossKind kind);

// The loss of `kind` at `scale` sigmas; null for kNone.
std::unique_ptr<ceres::LossFunction> MakeLoss(LossKind kind, double scale);

// Quadratic core, logarithmic tail (see the file comment). C1 at s = a^2.
class QuadLogLoss : public ceres::LossFunction {
 public:
  explicit QuadLogLoss(double scale) : a2_(scale * scale) {}
  void Evaluate(double s, double rho[3]) const override;

 private:
  const double a2_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_ROBUST_LOSS_H_
