// Loss selection and the quadratic-core, log-tail loss.
#include "radarcal/estimators/robust_loss.h"

#include <cmath>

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

}  // namespace radarcal
