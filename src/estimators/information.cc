// Sparse Schur complement of J^T J onto the blocks of interest. J^T J is
// accumulated block by block from each residual block's own Jacobians:
// nuisance-nuisance terms as sparse triplets, the rest densely.
#include "radarcal/estimators/information.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace radarcal {
namespace {

double kNaN() { return std::numeric_limits<double>::quiet_NaN(); }

// Where a parameter block's columns sit in H.
struct Column {
  int offset;
  int size;
};

}  // namespace

bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     MarginalInformation* result) {
  *result = MarginalInformation();
  std::unordered_map<const double*, Column> columns;
  int num_nuisance = 0, num_interest = 0;
  for (double* block : nuisance) {
    const int size = problem->ParameterBlockTangentSize(block);
    columns[block] = {num_nuisance, size};
    num_nuisance += size;
  }
  for (double* block : interest) {
    const int size = problem->ParameterBlockTangentSize(block);
    columns[block] = {num_nuisance + num_interest, size};
    num_interest += size;
  }

  // H_nn is kept as a band below the diagonal: column c holds rows
  // c .. c + bandwidth. The nuisance blocks come in the order given (the knots
  // in time order), so the band is narrow and its memory grows with the
  // unknowns, not with the measurements.
  int bandwidth = 0;
  {
    std::vector<double*> blocks;
    for (ceres::ResidualBlockId id : residual_blocks) {
      problem->GetParameterBlocksForResidualBlock(id, &blocks);
      int low = num_nuisance, high = -1;
      for (double* block : blocks) {
        const auto it = columns.find(block);
        if (it == columns.end() || it->second.offset >= num_nuisance) continue;
        low = std::min(low, it->second.offset);
        high = std::max(high, it->second.offset + it->second.size - 1);
      }
      bandwidth = std::max(bandwidth, high - low);
    }
  }
  const int band_rows = bandwidth + 1;
  std::vector<double> h_nn_band(static_cast<size_t>(num_nuisance) * band_rows,
                                0.0);
  Eigen::MatrixXd h_ni = Eigen::MatrixXd::Zero(num_nuisance, num_interest);
  Eigen::MatrixXd h_ii = Eigen::MatrixXd::Zero(num_interest, num_interest);

  // Scratch space reused for every residual block (row-major Jacobians).
  std::vector<double*> blocks;
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  std::vector<const Column*> block_columns;
  std::vector<double> residuals;
  for (ceres::ResidualBlockId id : residual_blocks) {
    problem->GetParameterBlocksForResidualBlock(id, &blocks);
    const ceres::CostFunction* cost =
        problem->GetCostFunctionForResidualBlock(id);
    const int rows = cost->num_residuals();
    residuals.resize(rows);
    if (jacobians.size() < blocks.size()) jacobians.resize(blocks.size());
    jacobian_pointers.assign(blocks.size(), nullptr);
    block_columns.assign(blocks.size(), nullptr);
    for (size_t b = 0; b < blocks.size(); ++b) {
      const auto it = columns.find(blocks[b]);
      if (it == columns.end()) continue;  // held fixed
      jacobians[b].resize(rows * it->second.size);
      jacobian_pointers[b] = jacobians[b].data();
      block_columns[b] = &it->second;
    }
    // The cost function directly: no loss is wanted here and no block has a
    // manifold, so this is EvaluateResidualBlock without its per-call overhead.
    if (!cost->Evaluate(blocks.data(), residuals.data(),
                        jacobian_pointers.data())) {
      return false;
    }
    for (size_t a = 0; a < blocks.size(); ++a) {
      if (block_columns[a] == nullptr) continue;
      const Column& ca = *block_columns[a];
      const double* ja = jacobian_pointers[a];
      for (size_t b = 0; b < blocks.size(); ++b) {
        if (block_columns[b] == nullptr) continue;
        const Column& cb = *block_columns[b];
        const double* jb = jacobian_pointers[b];
        for (int i = 0; i < ca.size; ++i) {
          for (int j = 0; j < cb.size; ++j) {
            const int row = ca.offset + i, col = cb.offset + j;
            // Kept: the lower triangle of H_nn (all the factorisation reads),
            // H_ni and H_ii; H_in is H_ni transposed.
            const bool nuisance_row = row < num_nuisance,
                       nuisance_col = col < num_nuisance;
            if ((nuisance_row && nuisance_col && col > row) ||
                (!nuisance_row && nuisance_col)) {
              continue;
            }
            double h = 0.0;  // (J_a^T J_b)(i, j)
            for (int r = 0; r < rows; ++r)
              h += ja[r * ca.size + i] * jb[r * cb.size + j];
            if (nuisance_row && nuisance_col) {
              h_nn_band[static_cast<size_t>(col) * band_rows + (row - col)] +=
                  h;
            } else if (nuisance_row) {
              h_ni(row, col - num_nuisance) += h;
            } else {
              h_ii(row - num_nuisance, col - num_nuisance) += h;
            }
          }
        }
      }
    }
  }

  Eigen::MatrixXd s = h_ii;
  if (num_nuisance > 0) {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(h_nn_band.size());
    for (int col = 0; col < num_nuisance; ++col) {
      for (int d = 0; d < band_rows && col + d < num_nuisance; ++d) {
        const double h = h_nn_band[static_cast<size_t>(col) * band_rows + d];
        if (h != 0.0 || d == 0) entries.emplace_back(col + d, col, h);
      }
    }
    std::vector<double>().swap(h_nn_band);
    Eigen::SparseMatrix<double> h_nn(num_nuisance, num_nuisance);
    h_nn.setFromTriplets(entries.begin(), entries.end());
    std::vector<Eigen::Triplet<double>>().swap(entries);
    // Knots are in time order, so H_nn is banded and factors without fill-in as
    // is.
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                          Eigen::NaturalOrdering<int>>
        ldlt(h_nn);
    if (ldlt.info() != Eigen::Success ||
        (ldlt.vectorD().array() <= 0.0).any()) {
      result->singular = true;
      result->information = s;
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
  const bool positive_diagonal = (d.array() > 0.0).all();
  if (positive_diagonal) {
    const Eigen::VectorXd inv_sqrt = d.array().rsqrt();
    const Eigen::MatrixXd scaled =
        inv_sqrt.asDiagonal() * s * inv_sqrt.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(
        scaled, Eigen::EigenvaluesOnly);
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

bool ReducedInformation::Compute(
    ceres::Problem* problem,
    const std::vector<ceres::ResidualBlockId>& residual_blocks,
    const std::vector<double*>& variable_blocks,
    const std::function<bool(const double*)>& is_nuisance) {
  std::vector<double*> nuisance;
  interest_.clear();
  for (double* block : variable_blocks)
    (is_nuisance(block) ? nuisance : interest_).push_back(block);
  return MarginalizeOnto(problem, residual_blocks, nuisance, interest_,
                         &marginal_);
}

double ReducedInformation::Sigma(const double* block) const {
  const auto it = std::find(interest_.begin(), interest_.end(), block);
  if (it == interest_.end() || marginal_.covariance.size() == 0) return kNaN();
  const int i = static_cast<int>(it - interest_.begin());
  const double variance = marginal_.covariance(i, i);
  return variance > 0.0 ? std::sqrt(variance) : kNaN();
}

}  // namespace radarcal
