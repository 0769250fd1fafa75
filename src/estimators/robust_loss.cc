// Loss selection and the quadratic-core, log-tail loss.
#include "radarcal/estimators/robust_loss.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace radarcal {

bool ParseLossKind(const std::string& name, LossKind* kind) {
  if (name == "none") {
    *kind = LossKind::kNone;
  } else if (name == "huber") {
    *kind = LossKind::kHuber;
  } else if (name == "cauchy") {
    *kind = LossKind::kCauchy;
  } else if (name == "quad_log") {
    *kind = LossKind::kQuadLog;
  } else if (name == "mixture") {
    *kind = LossKind::kMixture;
  } else {
    return false;
  }
  return true;
}

const char* LossKindName(LossKind kind) {
  switch (kind) {
    case LossKind::kNone:
      return "none";
    case LossKind::kHuber:
      return "huber";
    case LossKind::kCauchy:
      return "cauchy";
    case LossKind::kQuadLog:
      return "quad_log";
    case LossKind::kMixture:
      return "mixture";
  }
  return "none";
}

std::unique_ptr<ceres::LossFunction> MakeLoss(LossKind kind, double scale) {
  switch (kind) {
    case LossKind::kNone:
      return nullptr;
    case LossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case LossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case LossKind::kQuadLog:
    case LossKind::kMixture:
      return std::make_unique<QuadLogLoss>(scale);
  }
  return nullptr;
}

void QuadLogLoss::Evaluate(double s, double rho[3]) const {
  if (s <= a2_) {
    rho[0] = s;
    rho[1] = 1.0;
    rho[2] = 0.0;
    return;
  }
  rho[0] = a2_ * (1.0 + std::log(s / a2_));
  rho[1] = a2_ / s;
  rho[2] = -a2_ / (s * s);
}

void MixtureLoss::Set(double clutter_share, double clutter_level) {
  log_inlier_ = std::log1p(-clutter_share);
  log_clutter_ = clutter_share > 0.0 ? std::log(clutter_share * clutter_level)
                                     : -std::numeric_limits<double>::infinity();
  double unused;
  log_density_at_zero_ = 0.0;
  log_density_at_zero_ = LogDensity(0.0, &unused);
}

// log((1 - e) exp(-s / 2) + e k) - (its value at 0), without underflow.
double MixtureLoss::LogDensity(double s, double* inlier_probability) const {
  const double a = log_inlier_ - 0.5 * s, b = log_clutter_;
  const double m = std::max(a, b);
  const double log_sum = m + std::log(std::exp(a - m) + std::exp(b - m));
  *inlier_probability = std::exp(a - log_sum);
  return log_sum - log_density_at_zero_;
}

void MixtureLoss::Evaluate(double s, double rho[3]) const {
  double gamma;
  rho[0] = -2.0 * LogDensity(s, &gamma);
  rho[1] = gamma;  // d/ds of -2 log(...)
  rho[2] = -0.5 * gamma * (1.0 - gamma);
}

double MixtureLoss::InlierProbability(double s) const {
  double gamma;
  LogDensity(s, &gamma);
  return gamma;
}

}  // namespace radarcal
