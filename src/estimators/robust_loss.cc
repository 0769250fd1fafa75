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
  // (1 - e) exp(-s / 2) + e k = (1 - e) exp(-s / 2) (1 + C exp(s / 2)) with
  // C = e k / (1 - e).
  log_c_ = clutter_share > 0.0 ? std::log(clutter_share * clutter_level) -
                                     std::log1p(-clutter_share)
                               : -std::numeric_limits<double>::infinity();
  offset_ = Log1pExp(log_c_);
}

// log(1 + exp(t)) without overflow.
double MixtureLoss::Log1pExp(double t) {
  return t > kLinearTail ? t + std::log1p(std::exp(-t))
                         : std::log1p(std::exp(t));
}

void MixtureLoss::Evaluate(double s, double rho[3]) const {
  // rho = -2 log(density) + 2 log(density at 0) = s + 2 log(1 + C) -
  // 2 log(1 + C exp(s / 2)); rho' is the inlier probability 1 / (1 + C
  // exp(s / 2)).
  const double t = log_c_ + 0.5 * s;
  const double e = std::exp(t);
  const double gamma = 1.0 / (1.0 + e);
  // Beyond the crossover s - 2 t = -2 log C exactly (no cancellation); below
  // it log(1 + e^t) is Log1pExp(t) with e^t taken once.
  rho[0] = t > kLinearTail
               ? -2.0 * (log_c_ + std::log1p(std::exp(-t)) - offset_)
               : s - 2.0 * (std::log1p(e) - offset_);
  rho[1] = gamma;
  rho[2] = -0.5 * gamma * (1.0 - gamma);
}

double MixtureLoss::InlierProbability(double s) const {
  return 1.0 / (1.0 + std::exp(log_c_ + 0.5 * s));
}

}  // namespace radarcal
