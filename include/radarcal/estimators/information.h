// Fisher information of a least-squares problem reduced onto a few parameter
// blocks, and the sandwich covariance of an M-estimator. With whitened
// residuals r(x), Jacobian J and the loss rho on s = |r|^2 of each block, the
// information is H = sum_i J_i^T W_i J_i, W_i = rho' I + 2 rho'' r r^T (W = I
// without a loss). Split the unknowns into nuisance n (the trajectory knots)
// and interest i (the radar biases, ...): the information left for i once n is
// estimated too is the Schur complement S = H_ii - H_in H_nn^-1 H_ni, and S^-1
// is the model covariance of i. H_nn is banded (knots couple only to
// neighbours), so it is factored as a band (BandMatrix).
//
// The sandwich (Huber-White) covariance S^-1 B S^-1 does not trust the noise
// model: B = sum_c u_c u_c^T sums the outer products of each cluster's score
// on i after eliminating n, u_c = sum_{i in c} (g_i,i - H_in H_nn^-1 g_i,n),
// g_i = rho'_i J_i^T r_i. With clusters of single measurements it accounts for
// the actual residual distribution (heavy tails, clutter, wrong sigmas); with
// clusters over time also for residuals correlated within a cluster.
#ifndef RADARCAL_ESTIMATORS_INFORMATION_H_
#define RADARCAL_ESTIMATORS_INFORMATION_H_

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <functional>
#include <unordered_map>
#include <vector>

#include "radarcal/estimators/terms.h"

namespace radarcal {

struct MarginalInformation {
  Eigen::MatrixXd information;  // S, interest x interest, in the order given
  Eigen::MatrixXd covariance;   // S^-1; NaN when S is singular
  // S^-1 B S^-1; empty unless asked for, NaN when S is singular.
  Eigen::MatrixXd sandwich_covariance;
  int clusters = 0;  // score clusters in B
  // Per nuisance column, its variance with every unknown estimated: the
  // diagonal of (H^-1)_nn = A^-1 + A^-1 H_ni S^-1 H_in A^-1 (A = H_nn), from
  // the entries of A^-1 within the band and the influence H_nn^-1 H_ni
  // already at hand; empty unless asked for, NaN when S is singular.
  Eigen::VectorXd nuisance_variance;
  bool singular = false;
  // Smallest eigenvalue of the correlation-scaled S (1 = independent, ~0 = a
  // direction the data do not determine).
  double min_scaled_eigenvalue = 0.0;
};

struct MarginalOptions {
  // Weight each block by its loss function (W_i above); else W_i = I.
  bool apply_loss = false;
  // Drop a block's curvature term 2 rho'' r r^T where it would make W_i
  // indefinite (as Ceres does): H is then positive definite even when a
  // redescending loss makes the exact Hessian singular, at the price of a
  // model covariance that is an upper bound there.
  bool clamp_curvature = false;
  // Also the sandwich covariance, with one score cluster per distinct value
  // of `clusters` (aligned with the residual blocks; empty: one per block).
  bool sandwich = false;
  std::vector<long> clusters;
  // Also MarginalInformation::nuisance_variance (O(n w^2) for n nuisance
  // columns of bandwidth w).
  bool nuisance_variance = false;
};

// Evaluates the Jacobians of `residual_blocks` at the problem's current values
// and reduces the information onto `interest` (scalar or small blocks),
// eliminating `nuisance`. Every block must be non-constant in `problem`.
bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     const MarginalOptions& options,
                     MarginalInformation* result);

// The same over any source of the terms (a TermList, a ceres::Problem).
bool MarginalizeOnto(const TermSource& terms,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     const MarginalOptions& options,
                     MarginalInformation* result);

// The same without loss weights or sandwich: J^T J reduced.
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
               const std::function<bool(const double*)>& is_nuisance,
               const MarginalOptions& options = MarginalOptions());
  bool Compute(const TermSource& terms,
               const std::vector<ceres::ResidualBlockId>& residual_blocks,
               const std::vector<double*>& variable_blocks,
               const std::function<bool(const double*)>& is_nuisance,
               const MarginalOptions& options = MarginalOptions());

  // 1-sigma of a scalar block of interest from S^-1; NaN when it is not one,
  // or the information is singular.
  double Sigma(const double* block) const;
  // The same from the sandwich covariance (NaN when not computed).
  double SandwichSigma(const double* block) const;
  // 1-sigma of component `i` of a nuisance block, every other unknown
  // estimated too; NaN unless computed (MarginalOptions::nuisance_variance).
  double NuisanceSigma(const double* block, int i) const;
  // The model sigma of `block` were the blocks `known` known exactly: from S
  // with their rows and columns left out (how much they cost `block`).
  double SigmaWithKnown(const double* block,
                        const std::vector<const double*>& known) const;

  const MarginalInformation& marginal() const { return marginal_; }
  const std::vector<double*>& interest() const { return interest_; }

 private:
  double SigmaIn(const Eigen::MatrixXd& covariance, const double* block) const;

  std::vector<double*> interest_;
  // Where each nuisance block's columns start in nuisance_variance.
  std::unordered_map<const double*, int> nuisance_offset_;
  MarginalInformation marginal_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_INFORMATION_H_
