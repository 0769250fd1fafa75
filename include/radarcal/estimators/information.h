// Fisher information of a least-squares problem reduced onto a few parameter
// blocks. With whitened residuals r(x) and Jacobian J, the information is H =
// J^T J. Split the unknowns into nuisance n (the trajectory knots) and interest
// i (the radar biases, ...): the information left for i once n is estimated too
// is the Schur complement S = H_ii - H_in H_nn^-1 H_ni, and S^-1 is the
// covariance of i. H_nn is sparse and banded (knots couple only to neighbours),
// so it is factored sparsely.
#ifndef RADARCAL_ESTIMATORS_INFORMATION_H_
#define RADARCAL_ESTIMATORS_INFORMATION_H_

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace radarcal {

struct MarginalInformation {
  Eigen::MatrixXd information;  // S, interest x interest, in the order given
  Eigen::MatrixXd covariance;   // S^-1; NaN when S is singular
  bool singular = false;
  // Smallest eigenvalue of the correlation-scaled S (1 = independent, ~0 = a
  // direction the data do not determine).
  double min_scaled_eigenvalue = 0.0;
};

// Evaluates the Jacobian of `residual_blocks` (without loss functions) at the
// problem's current values and reduces J^T J onto `interest` (scalar or small
// blocks), eliminating `nuisance`. Every block must be non-constant in
// `problem`.
bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     MarginalInformation* result);

// The information of `residual_blocks` reduced onto every variable block that
// is not a nuisance (for the batch problem: the knots are the nuisance), with
// each block's marginal sigma.
class ReducedInformation {
 public:
  // Splits `variable_blocks` (in order) by `is_nuisance` and marginalises;
  // false when a cost function fails to evaluate.
  bool Compute(ceres::Problem* problem,
               const std::vector<ceres::ResidualBlockId>& residual_blocks,
               const std::vector<double*>& variable_blocks,
               const std::function<bool(const double*)>& is_nuisance);

  // 1-sigma of a scalar block of interest; NaN when it is not one, or the
  // information is singular.
  double Sigma(const double* block) const;

  const MarginalInformation& marginal() const { return marginal_; }
  const std::vector<double*>& interest() const { return interest_; }

 private:
  std::vector<double*> interest_;
  MarginalInformation marginal_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_INFORMATION_H_
