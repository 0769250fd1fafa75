// Sparse Schur complement of the (loss-weighted) information onto the blocks of
// interest, and the sandwich covariance. H is accumulated block by block from
// each residual block's own Jacobians: nuisance-nuisance terms as a band, the
// rest densely.
#include "radarcal/estimators/information.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "radarcal/estimators/band_matrix.h"

namespace radarcal {
namespace {

double kNaN() { return std::numeric_limits<double>::quiet_NaN(); }

// Where a parameter block's columns sit in H.
struct Column {
  int offset;
  int size;
};

// The columns of H: the nuisance blocks first, in the order given, then the
// blocks of interest.
struct Layout {
  Layout(ceres::Problem* problem, const std::vector<double*>& nuisance,
         const std::vector<double*>& interest) {
    for (double* block : nuisance) Add(problem, block, &num_nuisance);
    for (double* block : interest) Add(problem, block, &num_interest);
    for (double* block : interest) columns[block].offset += num_nuisance;
  }
  const Column* Find(const double* block) const {
    const auto it = columns.find(block);
    return it == columns.end() ? nullptr : &it->second;
  }

  std::unordered_map<const double*, Column> columns;
  int num_nuisance = 0;
  int num_interest = 0;

 private:
  void Add(ceres::Problem* problem, double* block, int* count) {
    const int size = problem->ParameterBlockTangentSize(block);
    columns[block] = {*count, size};
    *count += size;
  }
};

// One residual block at the current values: its whitened residual r, the
// Jacobians of its variable blocks, and the loss weight W = rho' I + c r r^T
// (c = 2 rho'', dropped where it would make W indefinite, as Ceres does).
class BlockEvaluator {
 public:
  BlockEvaluator(ceres::Problem* problem, const Layout& layout,
                 const MarginalOptions& options)
      : problem_(problem), layout_(layout), options_(options) {}

  bool Evaluate(ceres::ResidualBlockId id) {
    problem_->GetParameterBlocksForResidualBlock(id, &blocks_);
    const ceres::CostFunction* cost =
        problem_->GetCostFunctionForResidualBlock(id);
    rows_ = cost->num_residuals();
    residual_.resize(rows_);
    if (jacobians_.size() < blocks_.size()) jacobians_.resize(blocks_.size());
    pointers_.assign(blocks_.size(), nullptr);
    columns.assign(blocks_.size(), nullptr);
    for (size_t b = 0; b < blocks_.size(); ++b) {
      columns[b] = layout_.Find(blocks_[b]);
      if (columns[b] == nullptr) continue;  // held fixed
      jacobians_[b].resize(rows_ * columns[b]->size);
      pointers_[b] = jacobians_[b].data();
    }
    // The cost function directly (no block has a manifold): this is
    // EvaluateResidualBlock without its per-call overhead.
    if (!cost->Evaluate(blocks_.data(), residual_.data(), pointers_.data()))
      return false;
    Weigh(problem_->GetLossFunctionForResidualBlock(id));
    jtr_.resize(blocks_.size());
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (columns[b] == nullptr) continue;
      jtr_[b].assign(columns[b]->size, 0.0);
      for (int i = 0; i < columns[b]->size; ++i) {
        for (int r = 0; r < rows_; ++r)
          jtr_[b][i] += pointers_[b][r * columns[b]->size + i] * residual_[r];
      }
    }
    return true;
  }

  // (J_a^T W J_b)(i, j) for the a-th and b-th parameter blocks.
  double Information(size_t a, int i, size_t b, int j) const {
    const int na = columns[a]->size, nb = columns[b]->size;
    double h = 0.0;
    for (int r = 0; r < rows_; ++r)
      h += pointers_[a][r * na + i] * pointers_[b][r * nb + j];
    return rho1_ * h + c_ * jtr_[a][i] * jtr_[b][j];
  }

  // The score rho' J_a^T r, entry i.
  double Score(size_t a, int i) const { return rho1_ * jtr_[a][i]; }

  // Per parameter block: its columns, null when held fixed.
  std::vector<const Column*> columns;

 private:
  void Weigh(const ceres::LossFunction* loss) {
    rho1_ = 1.0;
    c_ = 0.0;
    if (!options_.apply_loss || loss == nullptr) return;
    double s = 0.0;
    for (double r : residual_) s += r * r;
    double rho[3];
    loss->Evaluate(s, rho);
    rho1_ = rho[1];
    c_ = 2.0 * rho[2];
    if (options_.clamp_curvature && rho[1] + 2.0 * rho[2] * s <= 0.0) c_ = 0.0;
  }

  ceres::Problem* problem_;
  const Layout& layout_;
  const MarginalOptions& options_;
  int rows_ = 0;
  std::vector<double*> blocks_;
  std::vector<double> residual_;
  std::vector<std::vector<double>> jacobians_;  // row-major
  std::vector<double*> pointers_;
  std::vector<std::vector<double>> jtr_;  // J_b^T r per block
  double rho1_ = 1.0, c_ = 0.0;
};

// The widest span of nuisance columns that one residual block couples.
int Bandwidth(ceres::Problem* problem,
              const std::vector<ceres::ResidualBlockId>& residual_blocks,
              const Layout& layout) {
  int bandwidth = 0;
  std::vector<double*> blocks;
  for (ceres::ResidualBlockId id : residual_blocks) {
    problem->GetParameterBlocksForResidualBlock(id, &blocks);
    int low = layout.num_nuisance, high = -1;
    for (double* block : blocks) {
      const Column* c = layout.Find(block);
      if (c == nullptr || c->offset >= layout.num_nuisance) continue;
      low = std::min(low, c->offset);
      high = std::max(high, c->offset + c->size - 1);
    }
    bandwidth = std::max(bandwidth, high - low);
  }
  return bandwidth;
}

// H in parts. H_nn is kept as a band below the diagonal: column c holds rows
// c .. c + bandwidth. The nuisance blocks come in the order given (the knots
// in time order), so the band is narrow and its memory grows with the
// unknowns, not with the measurements.
struct InformationParts {
  InformationParts(const Layout& layout, int bandwidth)
      : num_nuisance(layout.num_nuisance),
        band_rows(bandwidth + 1),
        h_nn_band(static_cast<size_t>(num_nuisance) * band_rows, 0.0),
        h_ni(Eigen::MatrixXd::Zero(num_nuisance, layout.num_interest)),
        h_ii(Eigen::MatrixXd::Zero(layout.num_interest, layout.num_interest)) {}

  // Adds one evaluated block: the lower triangle of H_nn (all the
  // factorisation reads), H_ni and H_ii; H_in is H_ni transposed.
  void Add(const BlockEvaluator& e) {
    for (size_t a = 0; a < e.columns.size(); ++a) {
      if (e.columns[a] == nullptr) continue;
      for (size_t b = 0; b < e.columns.size(); ++b) {
        if (e.columns[b] == nullptr) continue;
        for (int i = 0; i < e.columns[a]->size; ++i) {
          for (int j = 0; j < e.columns[b]->size; ++j) {
            const int row = e.columns[a]->offset + i;
            const int col = e.columns[b]->offset + j;
            if (Kept(row, col)) Add(row, col, e.Information(a, i, b, j));
          }
        }
      }
    }
  }

  // H_nn as a sparse lower triangle; frees the band.
  Eigen::SparseMatrix<double> TakeNuisance() {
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
    return h_nn;
  }

  const int num_nuisance;
  const int band_rows;
  std::vector<double> h_nn_band;
  Eigen::MatrixXd h_ni;
  Eigen::MatrixXd h_ii;

 private:
  // Not kept: the upper triangle of H_nn and H_in.
  bool Kept(int row, int col) const {
    return col >= num_nuisance || (row < num_nuisance && col <= row);
  }

  void Add(int row, int col, double h) {
    const bool nuisance_row = row < num_nuisance,
               nuisance_col = col < num_nuisance;
    if (nuisance_row && nuisance_col) {
      h_nn_band[static_cast<size_t>(col) * band_rows + (row - col)] += h;
    } else if (nuisance_row) {
      h_ni(row, col - num_nuisance) += h;
    } else if (!nuisance_col) {
      h_ii(row - num_nuisance, col - num_nuisance) += h;
    }
  }
};

// Knots are in time order, so H_nn is banded and factors without fill-in as
// is.
using BandFactor =
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                          Eigen::NaturalOrdering<int>>;

Eigen::MatrixXd NaNMatrix(int n) {
  return Eigen::MatrixXd::Constant(n, n, kNaN());
}

// S^-1 and the conditioning of S in correlation scale (D^-1/2 S D^-1/2 has a
// unit diagonal).
void Invert(const Eigen::MatrixXd& s, MarginalInformation* result) {
  const int n = static_cast<int>(s.rows());
  result->information = s;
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
  result->covariance =
      result->singular
          ? NaNMatrix(n)
          : Eigen::MatrixXd(s.ldlt().solve(Eigen::MatrixXd::Identity(n, n)));
}

// The diagonal of H_nn^-1 from the band (BandMatrix::InverseBand, Takahashi's
// recurrence); false when H_nn is not positive definite.
bool BandInverseDiagonal(const InformationParts& parts,
                         Eigen::VectorXd* diagonal) {
  const int n = parts.num_nuisance, w = parts.band_rows - 1;
  BandMatrix band(n, w);
  for (int col = 0; col < n; ++col) {
    for (int d = 0; d <= w && col + d < n; ++d) {
      band.at(col + d, col) =
          parts.h_nn_band[static_cast<size_t>(col) * parts.band_rows + d];
    }
  }
  if (!band.Factor()) return false;
  const BandMatrix inverse = band.InverseBand();
  diagonal->resize(n);
  for (int i = 0; i < n; ++i) (*diagonal)(i) = inverse.at(i, i);
  return true;
}

// Every residual block's score rho' J^T r on its variable columns, kept from
// the information pass for the sandwich's meat (no second evaluation).
struct BlockScores {
  void Add(const BlockEvaluator& e) {
    for (size_t a = 0; a < e.columns.size(); ++a) {
      const Column* c = e.columns[a];
      if (c == nullptr) continue;
      for (int i = 0; i < c->size; ++i) {
        column.push_back(c->offset + i);
        value.push_back(e.Score(a, i));
      }
    }
    end.push_back(static_cast<int>(column.size()));
  }

  std::vector<int> end;  // one past each block's last entry
  std::vector<int> column;
  std::vector<double> value;
};

// B = sum_c u_c u_c^T (see the header), with `influence` = H_nn^-1 H_ni, and
// the small-sample factor G / (G - 1) of G clusters.
void SandwichMeat(const BlockScores& scores, const MarginalOptions& options,
                  const Layout& layout, const Eigen::MatrixXd& influence,
                  Eigen::MatrixXd* meat, int* num_clusters) {
  const std::vector<long>& clusters = options.clusters;
  const int p = layout.num_interest, nn = layout.num_nuisance;
  std::unordered_map<long, int> index;
  std::vector<Eigen::VectorXd> sums;
  Eigen::VectorXd u(p);
  int entry = 0;
  for (size_t k = 0; k < scores.end.size(); ++k) {
    u.setZero();
    for (; entry < scores.end[k]; ++entry) {
      const int column = scores.column[entry];
      const double g = scores.value[entry];
      if (column < nn) {
        u -= g * influence.row(column).transpose();
      } else {
        u(column - nn) += g;
      }
    }
    const long key = clusters.empty() ? static_cast<long>(k) : clusters[k];
    const auto [it, added] =
        index.try_emplace(key, static_cast<int>(sums.size()));
    if (added) sums.push_back(Eigen::VectorXd::Zero(p));
    sums[it->second] += u;
  }
  *meat = Eigen::MatrixXd::Zero(p, p);
  for (const Eigen::VectorXd& s : sums) *meat += s * s.transpose();
  *num_clusters = static_cast<int>(sums.size());
  if (*num_clusters > 1) *meat *= *num_clusters / (*num_clusters - 1.0);
}

}  // namespace

bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     const MarginalOptions& options,
                     MarginalInformation* result) {
  *result = MarginalInformation();
  const Layout layout(problem, nuisance, interest);
  const int p = layout.num_interest;
  InformationParts parts(layout, Bandwidth(problem, residual_blocks, layout));
  BlockEvaluator evaluator(problem, layout, options);
  BlockScores scores;
  for (ceres::ResidualBlockId id : residual_blocks) {
    if (!evaluator.Evaluate(id)) return false;
    parts.Add(evaluator);
    if (options.sandwich) scores.Add(evaluator);
  }
  Eigen::MatrixXd s = parts.h_ii;
  Eigen::MatrixXd influence(layout.num_nuisance, p);  // H_nn^-1 H_ni
  Eigen::VectorXd band_inverse_diagonal;              // diag(H_nn^-1)
  if (options.nuisance_variance &&
      !BandInverseDiagonal(parts, &band_inverse_diagonal)) {
    band_inverse_diagonal.setConstant(layout.num_nuisance, kNaN());
  }
  if (layout.num_nuisance > 0) {
    BandFactor ldlt(parts.TakeNuisance());
    if (ldlt.info() != Eigen::Success ||
        (ldlt.vectorD().array() <= 0.0).any()) {
      result->singular = true;
      result->information = s;
      result->covariance = NaNMatrix(p);
      if (options.sandwich) result->sandwich_covariance = NaNMatrix(p);
      return true;
    }
    influence = ldlt.solve(parts.h_ni);
    s -= parts.h_ni.transpose() * influence;
  }
  s = 0.5 * (s + s.transpose());
  Invert(s, result);
  if (options.nuisance_variance) {
    // The diagonal of A^-1 + influence S^-1 influence^T.
    result->nuisance_variance =
        band_inverse_diagonal + (influence * result->covariance)
                                    .cwiseProduct(influence)
                                    .rowwise()
                                    .sum();
  }
  if (!options.sandwich) return true;
  if (result->singular) {
    result->sandwich_covariance = NaNMatrix(p);
    return true;
  }
  Eigen::MatrixXd meat;
  SandwichMeat(scores, options, layout, influence, &meat, &result->clusters);
  result->sandwich_covariance = result->covariance * meat * result->covariance;
  return true;
}

bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     MarginalInformation* result) {
  return MarginalizeOnto(problem, residual_blocks, nuisance, interest,
                         MarginalOptions(), result);
}

bool ReducedInformation::Compute(
    ceres::Problem* problem,
    const std::vector<ceres::ResidualBlockId>& residual_blocks,
    const std::vector<double*>& variable_blocks,
    const std::function<bool(const double*)>& is_nuisance,
    const MarginalOptions& options) {
  std::vector<double*> nuisance;
  interest_.clear();
  nuisance_offset_.clear();
  int offset = 0;  // the nuisance columns, in Layout's order
  for (double* block : variable_blocks) {
    if (!is_nuisance(block)) {
      interest_.push_back(block);
      continue;
    }
    nuisance.push_back(block);
    nuisance_offset_[block] = offset;
    offset += problem->ParameterBlockTangentSize(block);
  }
  return MarginalizeOnto(problem, residual_blocks, nuisance, interest_, options,
                         &marginal_);
}

double ReducedInformation::NuisanceSigma(const double* block, int i) const {
  const Eigen::VectorXd& variance = marginal_.nuisance_variance;
  const auto it = nuisance_offset_.find(block);
  if (it == nuisance_offset_.end() || it->second + i >= variance.size())
    return kNaN();
  const double v = variance(it->second + i);
  return v > 0.0 ? std::sqrt(v) : kNaN();
}

double ReducedInformation::SigmaIn(const Eigen::MatrixXd& covariance,
                                   const double* block) const {
  const auto it = std::find(interest_.begin(), interest_.end(), block);
  if (it == interest_.end() || covariance.size() == 0) return kNaN();
  const int i = static_cast<int>(it - interest_.begin());
  const double variance = covariance(i, i);
  return variance > 0.0 ? std::sqrt(variance) : kNaN();
}

double ReducedInformation::Sigma(const double* block) const {
  return SigmaIn(marginal_.covariance, block);
}

double ReducedInformation::SandwichSigma(const double* block) const {
  return SigmaIn(marginal_.sandwich_covariance, block);
}

double ReducedInformation::SigmaWithKnown(
    const double* block, const std::vector<const double*>& known) const {
  const Eigen::MatrixXd& s = marginal_.information;
  std::vector<int> keep;
  int target = -1;
  for (size_t i = 0; i < interest_.size(); ++i) {
    if (std::find(known.begin(), known.end(), interest_[i]) != known.end())
      continue;
    if (interest_[i] == block) target = static_cast<int>(keep.size());
    keep.push_back(static_cast<int>(i));
  }
  if (target < 0 || s.rows() != static_cast<int>(interest_.size()))
    return kNaN();
  Eigen::MatrixXd kept(keep.size(), keep.size());
  for (size_t a = 0; a < keep.size(); ++a) {
    for (size_t b = 0; b < keep.size(); ++b) kept(a, b) = s(keep[a], keep[b]);
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(kept);
  if (ldlt.info() != Eigen::Success) return kNaN();
  Eigen::VectorXd e = Eigen::VectorXd::Zero(keep.size());
  e(target) = 1.0;
  const double variance = ldlt.solve(e)(target);
  return variance > 0.0 ? std::sqrt(variance) : kNaN();
}

}  // namespace radarcal
