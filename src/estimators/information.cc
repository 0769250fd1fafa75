// Sparse Schur complement of J^T J onto the blocks of interest.
#include "radarcal/estimators/information.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>

namespace radarcal {

bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     MarginalInformation* result) {
  *result = MarginalInformation();
  ceres::Problem::EvaluateOptions options;
  options.residual_blocks = residual_blocks;
  options.parameter_blocks = nuisance;
  options.parameter_blocks.insert(options.parameter_blocks.end(),
                                  interest.begin(), interest.end());
  options.apply_loss_function = false;
  ceres::CRSMatrix crs;
  if (!problem->Evaluate(options, nullptr, nullptr, nullptr, &crs))
    return false;

  int num_nuisance = 0;
  for (double* block : nuisance)
    num_nuisance += problem->ParameterBlockTangentSize(block);
  const int num_interest = crs.num_cols - num_nuisance;

  // J in Eigen's sparse format (row-major view of the CRS arrays), H = J^T J.
  Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> jacobian(
      crs.num_rows, crs.num_cols, static_cast<int>(crs.values.size()),
      crs.rows.data(), crs.cols.data(), crs.values.data());
  const Eigen::SparseMatrix<double> j = jacobian;
  const Eigen::SparseMatrix<double> h = (j.transpose() * j).pruned();
  const Eigen::SparseMatrix<double> h_nn =
      h.topLeftCorner(num_nuisance, num_nuisance);
  const Eigen::MatrixXd h_ni = h.topRightCorner(num_nuisance, num_interest);
  const Eigen::MatrixXd h_ii = h.bottomRightCorner(num_interest, num_interest);

  Eigen::MatrixXd s = h_ii;
  if (num_nuisance > 0) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h_nn);
    if (ldlt.info() != Eigen::Success) {
      result->singular = true;
      result->covariance =
          Eigen::MatrixXd::Constant(num_interest, num_interest, std::nan(""));
      return true;
    }
    s -= h_ni.transpose() * ldlt.solve(h_ni);
  }
  s = 0.5 * (s + s.transpose());
  result->information = s;

  // Conditioning in correlation scale: D^-1/2 S D^-1/2 has unit diagonal.
  const Eigen::VectorXd d = s.diagonal();
  bool positive_diagonal = (d.array() > 0.0).all();
  if (positive_diagonal) {
    const Eigen::VectorXd inv_sqrt = d.array().rsqrt();
    const Eigen::MatrixXd scaled =
        inv_sqrt.asDiagonal() * s * inv_sqrt.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
    result->min_scaled_eigenvalue = eigen.eigenvalues()(0);
  }
  result->singular =
      !positive_diagonal || result->min_scaled_eigenvalue < 1e-10;
  if (result->singular) {
    result->covariance =
        Eigen::MatrixXd::Constant(num_interest, num_interest, std::nan(""));
  } else {
    result->covariance =
        s.ldlt().solve(Eigen::MatrixXd::Identity(num_interest, num_interest));
  }
  return true;
}

}  // namespace radarcal
