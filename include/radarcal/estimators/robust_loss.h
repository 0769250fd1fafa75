// Robust losses for the batch problem, on the squared norm s of a measurement's
// whitened residual, with scale a (in sigmas):
// clang-format off
//   huber:    rho = s (s <= a^2),  2 a sqrt(s) - a^2       beyond
//   cauchy:   rho = a^2 log(1 + s / a^2)
//   quad_log: rho = s (s <= a^2),  a^2 (1 + log(s / a^2))  beyond
//   mixture:  rho = -2 log((1 - e) exp(-s / 2) + e k) + const  (MixtureLoss)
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

enum class LossKind { kNone, kHuber, kCauchy, kQuadLog, kMixture };

// "none", "huber", "cauchy", "quad_log", "mixture" <-> LossKind.
bool ParseLossKind(const std::string& name, LossKind* kind);
const char* LossKindName(LossKind kind);

// The loss of `kind` at `scale` sigmas; null for kNone. kMixture starts as
// quad_log: its per-radar MixtureLoss is fitted after a first solve.
std::unique_ptr<ceres::LossFunction> MakeLoss(LossKind kind, double scale);

// Quadratic core, logarithmic tail (see the file comment). C1 at s = a^2.
class QuadLogLoss : public ceres::LossFunction {
 public:
  explicit QuadLogLoss(double scale) : a2_(scale * scale) {}
  void Evaluate(double s, double rho[3]) const override;

 private:
  const double a2_;
};

// The negative log-likelihood (times 2, 0 at s = 0) of a measurement whose
// whitened residual is an inlier, N(0, I), with probability 1 - e, and clutter
// of density k relative to the inlier's normalisation constant (k = clutter
// density x (2 pi)^(d/2) prod sigma) otherwise. Its weight rho' is the
// posterior probability that the measurement is an inlier: minimising it is
// the maximum-likelihood fit of the mixture (for fixed e, k).
// With e = 0 it is least squares.
class MixtureLoss : public ceres::LossFunction {
 public:
  MixtureLoss() { Set(0.0, 1.0); }
  // clutter_share e in [0, 1), clutter_level k > 0.
  void Set(double clutter_share, double clutter_level);
  void Evaluate(double s, double rho[3]) const override;
  // The posterior probability that a measurement at s is an inlier.
  double InlierProbability(double s) const;

 private:
  static constexpr double kLinearTail = 30.0;
  static double Log1pExp(double t);

  double log_c_ = 0.0;   // log(e k / (1 - e)), -inf for e = 0
  double offset_ = 0.0;  // log(1 + e k / (1 - e))
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_ROBUST_LOSS_H_
