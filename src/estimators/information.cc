// Banded Schur complement of the (loss-weighted) information onto the blocks
// of interest, and the sandwich covariance. H is accumulated block by block
// from each residual block's own Jacobians, each pair of its columns once:
// nuisance-nuisance terms as a band, the rest densely.
#include "radarcal/estimators/information.h"

#include <Eigen/Dense>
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
  Layout(const TermSource& terms, const std::vector<double*>& nuisance,
         const std::vector<double*>& interest) {
    for (double* block : nuisance) Add(terms, block, &num_nuisance);
    for (double* block : interest) Add(terms, block, &num_interest);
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
  void Add(const TermSource& terms, double* block, int* count) {
    const int size = terms.TangentSize(block);
    columns[block] = {*count, size};
    *count += size;
  }
};

// One residual block at the current values: its whitened residual r, the
// Jacobians of its variable blocks, and the loss weight W = rho' I + c r r^T
// (c = 2 rho'', dropped where it would make W indefinite, as Ceres does).
// The block's variable columns are flattened in the order of its parameter
// blocks: column k is H's column global[k], J's column k is at jt + k rows.
class BlockEvaluator {
 public:
  BlockEvaluator(const TermSource& terms, const Layout& layout,
                 const MarginalOptions& options)
      : terms_(terms), layout_(layout), options_(options) {}

  bool Evaluate(ceres::ResidualBlockId id) {
    terms_.ParameterBlocks(id, &blocks_);
    const ceres::CostFunction* cost = terms_.Cost(id);
    rows_ = cost->num_residuals();
    residual_.resize(rows_);
    pointers_.assign(blocks_.size(), nullptr);
    sizes_.assign(blocks_.size(), 0);
    global.clear();
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const Column* c = layout_.Find(blocks_[b]);
      if (c == nullptr) continue;  // held fixed
      sizes_[b] = c->size;
      for (int i = 0; i < c->size; ++i) global.push_back(c->offset + i);
    }
    const int n = static_cast<int>(global.size());
    jacobian_.resize(static_cast<size_t>(rows_) * n);
    for (size_t b = 0, start = 0; b < blocks_.size(); ++b) {
      if (sizes_[b] == 0) continue;
      pointers_[b] = jacobian_.data() + start;
      start += static_cast<size_t>(rows_) * sizes_[b];
    }
    // The cost function directly (no block has a manifold): this is
    // EvaluateResidualBlock without its per-call overhead.
    if (!cost->Evaluate(blocks_.data(), residual_.data(), pointers_.data()))
      return false;
    Weigh(terms_.Loss(id));
    Transpose();
    return true;
  }

  // (J^T W J)(k, l) for the block's columns k and l.
  double Information(int k, int l) const {
    const double* jk = jt_.data() + static_cast<size_t>(k) * rows_;
    const double* jl = jt_.data() + static_cast<size_t>(l) * rows_;
    double h = 0.0;
    for (int r = 0; r < rows_; ++r) h += jk[r] * jl[r];
    return rho1_ * h + c_ * jtr_[k] * jtr_[l];
  }

  // The score rho' J^T r, entry k.
  double Score(int k) const { return rho1_ * jtr_[k]; }

  // H's column of each of the block's variable columns.
  std::vector<int> global;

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

  // J^T by columns, and J^T r.
  void Transpose() {
    const int n = static_cast<int>(global.size());
    jt_.resize(static_cast<size_t>(rows_) * n);
    jtr_.assign(n, 0.0);
    int k = 0;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const int size = sizes_[b];
      for (int i = 0; i < size; ++i, ++k) {
        for (int r = 0; r < rows_; ++r) {
          const double j = pointers_[b][r * size + i];
          jt_[static_cast<size_t>(k) * rows_ + r] = j;
          jtr_[k] += j * residual_[r];
        }
      }
    }
  }

  const TermSource& terms_;
  const Layout& layout_;
  const MarginalOptions& options_;
  int rows_ = 0;
  std::vector<double*> blocks_;
  std::vector<int> sizes_;  // per parameter block, 0 when held fixed
  std::vector<double> residual_;
  std::vector<double> jacobian_;  // each variable block's, row-major
  std::vector<double*> pointers_;
  std::vector<double> jt_;   // J^T, column k at k rows
  std::vector<double> jtr_;  // J^T r
  double rho1_ = 1.0, c_ = 0.0;
};

// The widest span of nuisance columns that one residual block couples.
int Bandwidth(const TermSource& terms,
              const std::vector<ceres::ResidualBlockId>& residual_blocks,
              const Layout& layout) {
  int bandwidth = 0;
  std::vector<double*> blocks;
  for (ceres::ResidualBlockId id : residual_blocks) {
    terms.ParameterBlocks(id, &blocks);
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

// H in parts: H_nn as a band (BandMatrix: knots couple only to their
// neighbours, and the nuisance blocks come in the order given, the knots in
// time order, so the band is narrow and its memory grows with the unknowns,
// not with the measurements), H_ni and H_ii dense.
struct InformationParts {
  InformationParts(int nuisance, int interest, int bandwidth)
      : num_nuisance(nuisance),
        h_nn(nuisance, bandwidth),
        h_ni(Eigen::MatrixXd::Zero(nuisance, interest)),
        h_ii(Eigen::MatrixXd::Zero(interest, interest)) {}

  // Adds one evaluated block: each pair of its columns once, into the lower
  // triangle of H_nn (all the factorisation reads), H_ni and H_ii (both
  // triangles); H_in is H_ni transposed. With `scores`, the outer product of
  // the block's score instead of its information (the sandwich's moments).
  void Add(const BlockEvaluator& e, bool scores = false) {
    const int n = static_cast<int>(e.global.size()), nn = num_nuisance;
    for (int k = 0; k < n; ++k) {
      for (int l = 0; l <= k; ++l) {
        const int row = std::max(e.global[k], e.global[l]);
        const int col = std::min(e.global[k], e.global[l]);
        const double h = scores ? e.Score(k) * e.Score(l) : e.Information(k, l);
        if (row < nn) {
          h_nn.at(row, col) += h;
        } else if (col < nn) {
          h_ni(col, row - nn) += h;
        } else {
          h_ii(row - nn, col - nn) += h;
          if (row != col) h_ii(col - nn, row - nn) += h;
        }
      }
    }
  }

  const int num_nuisance;
  BandMatrix h_nn;
  Eigen::MatrixXd h_ni;
  Eigen::MatrixXd h_ii;
};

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

// The diagonal of H_nn^-1 from its Cholesky factor (BandMatrix::InverseBand,
// Takahashi's recurrence).
Eigen::VectorXd BandInverseDiagonal(const BandMatrix& factor) {
  const BandMatrix inverse = factor.InverseBand();
  Eigen::VectorXd diagonal(factor.size());
  for (int i = 0; i < factor.size(); ++i) diagonal(i) = inverse.at(i, i);
  return diagonal;
}

// Every residual block's score rho' J^T r on its variable columns, kept from
// the information pass for the sandwich's meat (no second evaluation).
struct BlockScores {
  void Add(const BlockEvaluator& e) {
    for (size_t k = 0; k < e.global.size(); ++k) {
      column.push_back(e.global[k]);
      value.push_back(e.Score(static_cast<int>(k)));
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
                  const Layout& layout, const BandMatrix::Columns& influence,
                  Eigen::MatrixXd* meat, int* num_clusters) {
  const std::vector<long>& clusters = options.clusters;
  const int p = layout.num_interest, nn = layout.num_nuisance;
  std::unordered_map<long, int> index;
  std::vector<double> sums;  // cluster c's sum at c p
  std::vector<double> u(p);
  int entry = 0, last_cluster = -1;
  long last_key = 0;
  for (size_t k = 0; k < scores.end.size(); ++k) {
    std::fill(u.begin(), u.end(), 0.0);
    for (; entry < scores.end[k]; ++entry) {
      const int column = scores.column[entry];
      const double g = scores.value[entry];
      if (column < nn) {
        const double* row = influence.data() + static_cast<size_t>(column) * p;
        for (int i = 0; i < p; ++i) u[i] -= g * row[i];
      } else {
        u[column - nn] += g;
      }
    }
    const long key = clusters.empty() ? static_cast<long>(k) : clusters[k];
    if (last_cluster < 0 || key != last_key) {  // runs of a cluster: no lookup
      const auto [it, added] =
          index.try_emplace(key, static_cast<int>(sums.size() / p));
      if (added) sums.resize(sums.size() + p, 0.0);
      last_cluster = it->second;
      last_key = key;
    }
    double* sum = sums.data() + static_cast<size_t>(last_cluster) * p;
    for (int i = 0; i < p; ++i) sum[i] += u[i];
  }
  const int count = p > 0 ? static_cast<int>(sums.size() / p) : 0;
  const Eigen::Map<const Eigen::MatrixXd> all(sums.data(), p, count);
  *meat = Eigen::MatrixXd::Zero(p, p);
  meat->selfadjointView<Eigen::Lower>().rankUpdate(all);
  *meat = meat->selfadjointView<Eigen::Lower>();
  *num_clusters = count;
  if (*num_clusters > 1) *meat *= *num_clusters / (*num_clusters - 1.0);
}

// B with one cluster per block, from the scores' moments (`moments`: their
// outer products summed as H is, N = sum g_n g_n^T banded, C = sum g_n g_i^T,
// E = sum g_i g_i^T): u = g_i - F^T g_n with F = H_nn^-1 H_ni gives
// B = E - F^T C - C^T F + F^T N F, in O(knots) rather than O(blocks) products
// of the interest's size.
Eigen::MatrixXd SandwichMeatFromMoments(const InformationParts& moments,
                                        const BandMatrix::Columns& influence,
                                        int blocks) {
  Eigen::MatrixXd meat = moments.h_ii;
  if (moments.num_nuisance > 0) {
    const Eigen::MatrixXd f = influence;
    const Eigen::MatrixXd fc = f.transpose() * moments.h_ni;
    const Eigen::MatrixXd nf = moments.h_nn.Multiply(influence);
    meat += f.transpose() * nf - fc - fc.transpose();
  }
  meat = 0.5 * (meat + meat.transpose());
  if (blocks > 1) meat *= blocks / (blocks - 1.0);
  return meat;
}

}  // namespace

bool MarginalizeOnto(const TermSource& terms,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     const MarginalOptions& options,
                     MarginalInformation* result) {
  *result = MarginalInformation();
  const Layout layout(terms, nuisance, interest);
  const int p = layout.num_interest;
  const int bandwidth = Bandwidth(terms, residual_blocks, layout);
  InformationParts parts(layout.num_nuisance, p, bandwidth);
  BlockEvaluator evaluator(terms, layout, options);
  // One cluster per block: the sandwich from its scores' moments; else each
  // block's scores kept for its cluster's sum.
  const bool per_block = options.sandwich && options.clusters.empty();
  InformationParts moments(per_block ? layout.num_nuisance : 0,
                           per_block ? p : 0, per_block ? bandwidth : 0);
  BlockScores scores;
  for (ceres::ResidualBlockId id : residual_blocks) {
    if (!evaluator.Evaluate(id)) return false;
    parts.Add(evaluator);
    if (per_block) {
      moments.Add(evaluator, /*scores=*/true);
    } else if (options.sandwich) {
      scores.Add(evaluator);
    }
  }
  Eigen::MatrixXd s = parts.h_ii;
  Eigen::MatrixXd influence(layout.num_nuisance, p);           // H_nn^-1 H_ni
  BandMatrix::Columns influence_rows(layout.num_nuisance, p);  // the same
  Eigen::VectorXd band_inverse_diagonal;                       // diag(H_nn^-1)
  if (layout.num_nuisance > 0) {
    BandMatrix& factor = parts.h_nn;  // factored in place
    if (!factor.Factor()) {
      result->singular = true;
      result->information = s;
      result->covariance = NaNMatrix(p);
      if (options.sandwich) result->sandwich_covariance = NaNMatrix(p);
      return true;
    }
    influence_rows = parts.h_ni;
    factor.Solve(&influence_rows);
    influence = influence_rows;
    s -= parts.h_ni.transpose() * influence;
    if (options.nuisance_variance)
      band_inverse_diagonal = BandInverseDiagonal(factor);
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
  if (per_block) {
    result->clusters = static_cast<int>(residual_blocks.size());
    meat = SandwichMeatFromMoments(moments, influence_rows, result->clusters);
  } else {
    SandwichMeat(scores, options, layout, influence_rows, &meat,
                 &result->clusters);
  }
  result->sandwich_covariance = result->covariance * meat * result->covariance;
  return true;
}

bool MarginalizeOnto(ceres::Problem* problem,
                     const std::vector<ceres::ResidualBlockId>& residual_blocks,
                     const std::vector<double*>& nuisance,
                     const std::vector<double*>& interest,
                     const MarginalOptions& options,
                     MarginalInformation* result) {
  return MarginalizeOnto(ProblemTerms(problem), residual_blocks, nuisance,
                         interest, options, result);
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
  return Compute(ProblemTerms(problem), residual_blocks, variable_blocks,
                 is_nuisance, options);
}

bool ReducedInformation::Compute(
    const TermSource& terms,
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
    offset += terms.TangentSize(block);
  }
  return MarginalizeOnto(terms, residual_blocks, nuisance, interest_, options,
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
