// Residual blocks evaluated as one, each with its loss applied inside.
#include "radarcal/estimators/grouped_cost.h"

#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace radarcal {
namespace {

// One residual block's loss applied to its residuals r (n rows) and the
// Jacobians `jacobians` (row-major, sizes[b] columns, null where not asked
// for), as Ceres's corrector applies it: with s = |r|^2 and rho(s), J <-
// sqrt(rho') (J - (alpha / s) r r^T J) and r <- sqrt(rho') / (1 - alpha) r,
// alpha = 1 - sqrt(1 + 2 s rho'' / rho') where rho'' > 0, else alpha = 0.
// Returns rho(s).
double ApplyLoss(const ceres::LossFunction& loss, int n, double* r,
                 double* const* jacobians, const int* sizes, int num_blocks) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += r[i] * r[i];
  double rho[3];
  loss.Evaluate(s, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  double residual_scaling = sqrt_rho1;
  double alpha_over_s = 0.0;
  if (s != 0.0 && rho[2] > 0.0) {
    const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * s * rho[2] / rho[1]);
    residual_scaling = sqrt_rho1 / (1.0 - alpha);
    alpha_over_s = alpha / s;
  }
  for (int b = 0; jacobians != nullptr && b < num_blocks; ++b) {
    double* j = jacobians[b];
    if (j == nullptr) continue;
    const int cols = sizes[b];
    if (alpha_over_s == 0.0) {
      for (int k = 0; k < n * cols; ++k) j[k] *= sqrt_rho1;
      continue;
    }
    for (int c = 0; c < cols; ++c) {
      double rtj = 0.0;
      for (int i = 0; i < n; ++i) rtj += j[i * cols + c] * r[i];
      for (int i = 0; i < n; ++i)
        j[i * cols + c] =
            sqrt_rho1 * (j[i * cols + c] - alpha_over_s * r[i] * rtj);
    }
  }
  for (int i = 0; i < n; ++i) r[i] *= residual_scaling;
  return rho[0];
}

}  // namespace

void GroupedCost::AddMember(const ceres::CostFunction* cost,
                            const ceres::LossFunction* loss, const int* blocks,
                            int num_blocks) {
  CHECK_LE(num_blocks, kMaxMemberBlocks);
  members_.push_back(
      {cost, loss, static_cast<int>(blocks_.size()), num_blocks, rows_});
  blocks_.insert(blocks_.end(), blocks, blocks + num_blocks);
  rows_ += cost->num_residuals();
}

void GroupedCost::SetBlockSizes(const std::vector<int>& sizes) {
  *mutable_parameter_block_sizes() = sizes;
  set_num_residuals(rows_ + 1);
}

bool GroupedCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const std::vector<int>& sizes = parameter_block_sizes();
  const int rows = num_residuals();
  if (jacobians != nullptr) {
    for (size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] != nullptr)
        std::fill(jacobians[b], jacobians[b] + rows * sizes[b], 0.0);
    }
  }
  std::array<const double*, kMaxMemberBlocks> values;
  std::array<double*, kMaxMemberBlocks> member_jacobians;
  std::array<int, kMaxMemberBlocks> member_sizes;
  double cost = 0.0, corrected = 0.0;  // sum of rho; of |r~|^2
  for (const Member& m : members_) {
    const int* blocks = blocks_.data() + m.first_block;
    for (int p = 0; p < m.num_blocks; ++p) {
      const int b = blocks[p];
      values[p] = parameters[b];
      member_sizes[p] = sizes[b];
      // The member's rows of the group's Jacobian: contiguous, row-major.
      member_jacobians[p] =
          jacobians == nullptr || jacobians[b] == nullptr
              ? nullptr
              : jacobians[b] + static_cast<size_t>(m.first_row) * sizes[b];
    }
    double* r = residuals + m.first_row;
    double** j = jacobians == nullptr ? nullptr : member_jacobians.data();
    if (!m.cost->Evaluate(values.data(), r, j)) return false;
    const int n = m.cost->num_residuals();
    if (m.loss == nullptr) {
      for (int i = 0; i < n; ++i) cost += r[i] * r[i];
    } else {
      cost += ApplyLoss(*m.loss, n, r, j, member_sizes.data(), m.num_blocks);
    }
    for (int i = 0; i < n; ++i) corrected += r[i] * r[i];
  }
  residuals[rows - 1] = std::sqrt(std::max(0.0, cost - corrected));
  return true;
}

}  // namespace radarcal
