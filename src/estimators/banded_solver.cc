// Levenberg-Marquardt on the arrowhead: the problem's residual blocks
// evaluated directly into a band (knots), a coupling (knots x border) and a
// dense border, and Ceres 2.1's trust-region loop around a banded Cholesky
// with a Schur complement on the border.
#include "radarcal/estimators/banded_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "radarcal/core/number_text.h"
#include "radarcal/estimators/band_matrix.h"
#include "radarcal/estimators/terms.h"

namespace radarcal {
namespace {

constexpr double kMaxCost = std::numeric_limits<double>::max();

double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Ceres's wording of a stopping test, "<what>: a <= b" (numbers in the C
// locale, whatever the process's).
std::string Reached(const std::string& what, double a, const char* relation,
                    double b) {
  return what + ": " + GeneralText(a, 6) + " " + relation + " " +
         GeneralText(b, 6);
}

// The options SolveBanded implements; `why` names the first one that is not.
bool Supported(const ceres::Solver::Options& o, std::string* why) {
  if (o.minimizer_type != ceres::TRUST_REGION ||
      o.trust_region_strategy_type != ceres::LEVENBERG_MARQUARDT) {
    *why = "the banded solver implements Levenberg-Marquardt only";
  } else if (o.use_nonmonotonic_steps || o.use_inner_iterations) {
    *why = "the banded solver takes monotonic steps, no inner iterations";
  } else if (o.jacobi_scaling) {
    *why = "the banded solver does not implement Jacobi scaling";
  } else {
    return true;
  }
  return false;
}

// H = J^T J (loss-corrected) in three parts, in one array: the knots' band
// A (BandMatrix's layout), their coupling B to the border (knot rows x border
// columns, column-major) and the border C (its lower triangle, column-major).
// x is ordered [knots | border].
class Arrowhead {
 public:
  Arrowhead() = default;
  Arrowhead(int knot_columns, int bandwidth, int border_columns)
      : nk_(knot_columns), w_(bandwidth), nb_(border_columns) {}

  // Every value zero (allocated on first use).
  void SetZero() {
    values_.assign(CouplingStart() + static_cast<size_t>(nk_) * nb_ +
                       static_cast<size_t>(nb_) * nb_,
                   0.0);
  }
  double* values() { return values_.data(); }

  // Where entry (row, col), row >= col in H, lives in values().
  size_t Index(int row, int col) const {
    if (col < nk_) {
      return row < nk_
                 ? static_cast<size_t>(col) * (w_ + 1) + (row - col)
                 : CouplingStart() + static_cast<size_t>(row - nk_) * nk_ + col;
    }
    return CouplingStart() + static_cast<size_t>(nk_) * nb_ +
           static_cast<size_t>(col - nk_) * nb_ + (row - nk_);
  }

  Eigen::VectorXd Diagonal() const {
    Eigen::VectorXd d(nk_ + nb_);
    for (int i = 0; i < nk_ + nb_; ++i) d[i] = values_[Index(i, i)];
    return d;
  }

  Eigen::VectorXd Multiply(const Eigen::VectorXd& x) const {
    BandMatrix::Columns xk = x.head(nk_);
    Eigen::VectorXd y(nk_ + nb_);
    y.head(nk_) =
        Eigen::VectorXd(Band().Multiply(xk)) + Coupling() * x.tail(nb_);
    y.tail(nb_) = Coupling().transpose() * x.head(nk_) +
                  Border().selfadjointView<Eigen::Lower>() * x.tail(nb_);
    return y;
  }

  // (H + diag(d)) x = b by a banded Cholesky L L^T of A + diag(d_k) and a
  // dense Cholesky of the Schur complement on the border, S = C + diag(d_b)
  // - Y^T Y with Y = L^-1 B; false when either is not positive definite.
  bool SolveDamped(const Eigen::VectorXd& d, const Eigen::VectorXd& b,
                   Eigen::VectorXd* x) const {
    BandMatrix a = Band();
    for (int i = 0; i < nk_; ++i) a.at(i, i) += d[i];
    if (!a.Factor()) return false;
    BandMatrix::Columns y(nk_, nb_ + 1);  // L^-1 [B | b_k]
    y.leftCols(nb_) = Coupling();
    y.col(nb_) = b.head(nk_);
    a.SolveLower(&y);
    Eigen::MatrixXd s = Border();
    s.diagonal() += d.tail(nb_);
    s.selfadjointView<Eigen::Lower>().rankUpdate(y.leftCols(nb_).transpose(),
                                                 -1.0);
    const Eigen::VectorXd rb =
        b.tail(nb_) - y.leftCols(nb_).transpose() * y.col(nb_);
    const Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(s);
    if (llt.info() != Eigen::Success) return false;
    x->resize(nk_ + nb_);
    x->tail(nb_) = llt.solve(rb);
    BandMatrix::Columns xk = y.col(nb_) - y.leftCols(nb_) * x->tail(nb_);
    a.SolveUpper(&xk);
    x->head(nk_) = xk;
    return x->allFinite();
  }

 private:
  using ConstMap = Eigen::Map<const Eigen::MatrixXd>;
  size_t CouplingStart() const { return static_cast<size_t>(nk_) * (w_ + 1); }
  BandMatrix Band() const {
    BandMatrix band(nk_, w_);
    std::copy(values_.begin(), values_.begin() + CouplingStart(), band.data());
    return band;
  }
  ConstMap Coupling() const {
    return ConstMap(values_.data() + CouplingStart(), nk_, nb_);
  }
  ConstMap Border() const {
    return ConstMap(
        values_.data() + CouplingStart() + static_cast<size_t>(nk_) * nb_, nb_,
        nb_);
  }

  int nk_ = 0, w_ = 0, nb_ = 0;
  std::vector<double> values_;
};

// The problem as the solver sees it: the variable parameter blocks laid out
// in one state vector, and each residual block with a variable block ready to
// evaluate at any state.
class ArrowheadProblem {
 public:
  bool Init(const TermSource& terms,
            const std::function<bool(const double*)>& is_knot,
            std::string* why);

  int size() const { return knot_columns_ + border_columns_; }
  // Every residual block, on variable blocks or not, and their residuals.
  int num_residual_blocks() const {
    return static_cast<int>(residuals_.size() + fixed_residuals_.size());
  }
  int num_residuals() const { return num_residuals_; }
  bool HasBounds() const {
    for (size_t i = 0; i < lower_.size(); ++i) {
      if (lower_[i] > -std::numeric_limits<double>::max() ||
          upper_[i] < std::numeric_limits<double>::max()) {
        return true;
      }
    }
    return false;
  }
  // The cost of the residual blocks on constant blocks only, at their values.
  double FixedCost();
  // An empty H of this problem's shape.
  Arrowhead Shape() const {
    return Arrowhead(knot_columns_, bandwidth_, border_columns_);
  }
  Eigen::VectorXd UserState() const;
  void WriteUserState(const Eigen::VectorXd& x) const;
  // x clamped to the bounds.
  Eigen::VectorXd Project(const Eigen::VectorXd& x) const;

  // Cost at x; false when a residual is not finite or fails to evaluate.
  bool Cost(const Eigen::VectorXd& x, double* cost);
  // Cost, gradient and H (of Shape()) at x.
  bool Linearise(const Eigen::VectorXd& x, double* cost, Arrowhead* h,
                 Eigen::VectorXd* gradient);

 private:
  struct Block {  // a variable parameter block
    double* user;
    int offset;
    int size;
    bool knot;
  };
  struct Parameter {
    const double* fixed;  // when the block is constant
    int block;            // index into blocks_, -1 when constant
  };
  // A residual block. Its variable columns, in the order of its parameters,
  // are columns_[first_column ..]; each pair (k, l), k >= l, of them adds
  // into H's values at scatter_[first_pair ..] (row by row).
  struct Residual {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    int first;  // into parameters_
    int count;
    int num_columns;
    size_t first_column;
    size_t first_pair;
  };

  bool Layout(const TermSource& terms,
              const std::vector<ceres::ResidualBlockId>& ids,
              const std::function<bool(const double*)>& is_knot,
              std::string* why);
  void AddResidual(const TermSource& terms, ceres::ResidualBlockId id);
  void MakeScatter();
  bool EvaluateResidual(const Residual& r, const double* x, bool jacobians);
  double Weigh(const Residual& r, double* rho1, double* c) const;
  double BlockCost(const Residual& r) const;
  double Accumulate(const Residual& r, double* h, Eigen::VectorXd* gradient);

  std::vector<Block> blocks_;
  std::unordered_map<const double*, int> index_;
  std::vector<Parameter> parameters_;
  std::vector<int> columns_;
  std::vector<uint32_t> scatter_;
  std::vector<Residual> residuals_;
  std::vector<Residual> fixed_residuals_;
  std::vector<double> lower_, upper_;
  int knot_columns_ = 0;
  int border_columns_ = 0;
  int bandwidth_ = 0;
  // Over all residual blocks, their parameter blocks (Layout counts them).
  size_t parameter_uses_ = 0;
  int num_residuals_ = 0;
  // Scratch for one residual block.
  std::vector<double*> blocks_of_residual_;
  std::vector<const double*> values_;
  std::vector<double> residual_;
  std::vector<double> jacobian_;  // each variable parameter's, row-major
  std::vector<double*> jacobian_pointers_;
  std::vector<double> transposed_;  // J^T, column k at k * rows
  std::vector<double> jtr_;         // J^T r
};

constexpr int kConstant = -1;

bool ArrowheadProblem::Layout(const TermSource& terms,
                              const std::vector<ceres::ResidualBlockId>& ids,
                              const std::function<bool(const double*)>& is_knot,
                              std::string* why) {
  std::vector<double*> blocks, knots, border;
  for (ceres::ResidualBlockId id : ids) {
    terms.ParameterBlocks(id, &blocks);
    parameter_uses_ += blocks.size();
    for (double* b : blocks) {
      const auto [it, inserted] = index_.try_emplace(b, kConstant);
      if (!inserted || terms.IsConstant(b)) continue;
      if (terms.HasManifold(b)) {
        *why = "the banded solver does not take manifolds";
        return false;
      }
      (is_knot(b) ? knots : border).push_back(b);
    }
  }
  index_.clear();                         // the constant blocks are not in it
  std::sort(knots.begin(), knots.end());  // in memory, so in time order
  int offset = 0;
  for (const std::vector<double*>* part : {&knots, &border}) {
    for (double* b : *part) {
      const int size = terms.TangentSize(b);  // no manifold
      index_[b] = static_cast<int>(blocks_.size());
      blocks_.push_back({b, offset, size, part == &knots});
      offset += size;
      for (int i = 0; i < size; ++i) {
        lower_.push_back(terms.LowerBound(b, i));
        upper_.push_back(terms.UpperBound(b, i));
      }
    }
    if (part == &knots) knot_columns_ = offset;
  }
  border_columns_ = offset - knot_columns_;
  return true;
}

// Residual blocks on constant blocks only are kept apart: Ceres leaves them
// out of the minimiser's cost (its fixed cost).
void ArrowheadProblem::AddResidual(const TermSource& terms,
                                   ceres::ResidualBlockId id) {
  std::vector<double*>& blocks = blocks_of_residual_;
  terms.ParameterBlocks(id, &blocks);
  Residual r{terms.Cost(id),
             terms.Loss(id),
             static_cast<int>(parameters_.size()),
             static_cast<int>(blocks.size()),
             0,
             columns_.size(),
             0};
  int low = knot_columns_, high = -1;
  for (double* b : blocks) {
    const auto it = index_.find(b);
    const int block = it == index_.end() ? -1 : it->second;
    parameters_.push_back({b, block});
    if (block < 0) continue;
    const Block& v = blocks_[block];
    for (int i = 0; i < v.size; ++i) columns_.push_back(v.offset + i);
    r.num_columns += v.size;
    if (v.knot) {
      low = std::min(low, v.offset);
      high = std::max(high, v.offset + v.size - 1);
    }
  }
  bandwidth_ = std::max(bandwidth_, high - low);
  const size_t rows = r.cost->num_residuals();
  num_residuals_ += static_cast<int>(rows);
  values_.resize(std::max(values_.size(), blocks.size()));
  jacobian_pointers_.resize(values_.size());
  residual_.resize(std::max(residual_.size(), rows));
  jacobian_.resize(std::max(jacobian_.size(), rows * r.num_columns));
  jtr_.resize(std::max<size_t>(jtr_.size(), r.num_columns));
  (r.num_columns > 0 ? residuals_ : fixed_residuals_).push_back(r);
}

double ArrowheadProblem::FixedCost() {
  double cost = 0.0;
  for (const Residual& r : fixed_residuals_)
    if (EvaluateResidual(r, nullptr, false)) cost += BlockCost(r);
  return cost;
}

// Each residual's column pairs to their place in H (once the bandwidth is
// known).
void ArrowheadProblem::MakeScatter() {
  const Arrowhead shape = Shape();
  size_t pairs = 0;
  for (const Residual& r : residuals_)
    pairs += static_cast<size_t>(r.num_columns) * (r.num_columns + 1) / 2;
  scatter_.reserve(pairs);
  for (Residual& r : residuals_) {
    r.first_pair = scatter_.size();
    const int* columns = columns_.data() + r.first_column;
    for (int k = 0; k < r.num_columns; ++k) {
      for (int l = 0; l <= k; ++l) {
        const int row = std::max(columns[k], columns[l]);
        const int col = std::min(columns[k], columns[l]);
        scatter_.push_back(static_cast<uint32_t>(shape.Index(row, col)));
      }
    }
  }
}

bool ArrowheadProblem::Init(const TermSource& terms,
                            const std::function<bool(const double*)>& is_knot,
                            std::string* why) {
  std::vector<ceres::ResidualBlockId> ids;
  terms.ResidualBlocks(&ids);
  if (!Layout(terms, ids, is_knot, why)) return false;
  residuals_.reserve(ids.size());
  parameters_.reserve(parameter_uses_);
  for (ceres::ResidualBlockId id : ids) AddResidual(terms, id);
  if (bandwidth_ > kMaxBandedBandwidth) {
    *why = "a residual couples knots " + std::to_string(bandwidth_) +
           " columns apart (the banded solver takes at most " +
           std::to_string(kMaxBandedBandwidth) + ")";
    return false;
  }
  const Arrowhead shape = Shape();
  if (shape.Index(size() - 1, size() - 1) >= UINT32_MAX) {
    *why = "the problem is too large for the banded solver";
    return false;
  }
  MakeScatter();
  return true;
}

Eigen::VectorXd ArrowheadProblem::UserState() const {
  Eigen::VectorXd x(size());
  for (const Block& b : blocks_)
    for (int i = 0; i < b.size; ++i) x[b.offset + i] = b.user[i];
  return x;
}

void ArrowheadProblem::WriteUserState(const Eigen::VectorXd& x) const {
  for (const Block& b : blocks_)
    for (int i = 0; i < b.size; ++i) b.user[i] = x[b.offset + i];
}

Eigen::VectorXd ArrowheadProblem::Project(const Eigen::VectorXd& x) const {
  Eigen::VectorXd p(x.size());
  for (int i = 0; i < x.size(); ++i)
    p[i] = std::min(std::max(x[i], lower_[i]), upper_[i]);
  return p;
}

// Residuals (and Jacobians) of `r` at state x into the scratch; a block
// held constant reads its own values.
bool ArrowheadProblem::EvaluateResidual(const Residual& r, const double* x,
                                        bool jacobians) {
  const int rows = r.cost->num_residuals();
  double* jacobian = jacobian_.data();
  for (int p = 0; p < r.count; ++p) {
    const Parameter& parameter = parameters_[r.first + p];
    jacobian_pointers_[p] = nullptr;
    if (parameter.block < 0) {
      values_[p] = parameter.fixed;
      continue;
    }
    const Block& b = blocks_[parameter.block];
    values_[p] = x + b.offset;
    jacobian_pointers_[p] = jacobian;
    jacobian += rows * b.size;
  }
  if (!r.cost->Evaluate(values_.data(), residual_.data(),
                        jacobians ? jacobian_pointers_.data() : nullptr)) {
    return false;
  }
  for (int i = 0; i < rows; ++i)
    if (!std::isfinite(residual_[i])) return false;
  if (!jacobians) return true;
  for (int i = 0; i < rows * r.num_columns; ++i)
    if (!std::isfinite(jacobian_[i])) return false;
  return true;
}

double ArrowheadProblem::BlockCost(const Residual& r) const {
  double rho1, c;
  return Weigh(r, &rho1, &c);
}

bool ArrowheadProblem::Cost(const Eigen::VectorXd& x, double* cost) {
  double total = 0.0;
  for (const Residual& r : residuals_) {
    if (!EvaluateResidual(r, x.data(), false)) return false;
    total += BlockCost(r);
  }
  *cost = total;
  return true;
}

// The pairs (k, l), k >= l, of a block's n columns: (J^T W J)(k, l) =
// rho' J_k . J_l + c (J_k . r)(J_l . r), each into h at its scatter index.
// J^T is by columns (column k at jt + k rows); a fixed row count unrolls.
// Fixed sizes (kRows, kN > 0) unroll: the measurement and motion-prior blocks
// of 2D knots have 2 rows and 6 columns.
template <int kRows, int kN = 0>
void AddPairs(const double* jt, int rows, const double* jtr, int num_columns,
              double rho1, double c, const uint32_t* scatter, double* h) {
  const int m = kRows > 0 ? kRows : rows;
  const int n = kN > 0 ? kN : num_columns;
  for (int k = 0; k < n; ++k) {
    const double* jk = jt + k * m;
    const double ck = c * jtr[k];
    for (int l = 0; l <= k; ++l) {
      const double* jl = jt + l * m;
      double v = 0.0;
      for (int row = 0; row < m; ++row) v += jk[row] * jl[row];
      h[*scatter++] += rho1 * v + ck * jtr[l];
    }
  }
}

// The block's cost from its residuals in the scratch, and its weights: with
// the loss rho(s), s = |r|^2, the block adds J^T W J with W = rho' I + c r
// r^T. Ceres's corrected Jacobian sqrt(rho') (I - alpha r r^T / s) J gives
// exactly this, with c = 2 rho'' where rho'' > 0 and c = 0 elsewhere.
double ArrowheadProblem::Weigh(const Residual& r, double* rho1,
                               double* c) const {
  double s = 0.0;
  for (int i = 0; i < r.cost->num_residuals(); ++i)
    s += residual_[i] * residual_[i];
  *rho1 = 1.0;
  *c = 0.0;
  if (r.loss == nullptr) return 0.5 * s;
  double rho[3];
  r.loss->Evaluate(s, rho);
  *rho1 = rho[1];
  if (s > 0.0 && rho[2] > 0.0) *c = 2.0 * rho[2];
  return 0.5 * rho[0];
}

// One evaluated residual block into H and the gradient; returns its cost.
double ArrowheadProblem::Accumulate(const Residual& r, double* h,
                                    Eigen::VectorXd* gradient) {
  const int rows = r.cost->num_residuals();
  const int n = r.num_columns;
  double rho1, c;
  const double cost = Weigh(r, &rho1, &c);
  // J^T by columns of the block, then J^T r.
  transposed_.resize(static_cast<size_t>(rows) * n);
  const double* jacobian = jacobian_.data();
  for (int p = 0, k = 0; p < r.count; ++p) {
    const int block = parameters_[r.first + p].block;
    if (block < 0) continue;
    const int size = blocks_[block].size;
    for (int i = 0; i < size; ++i, ++k)
      for (int row = 0; row < rows; ++row)
        transposed_[k * rows + row] = jacobian[row * size + i];
    jacobian += rows * size;
  }
  const int* columns = columns_.data() + r.first_column;
  for (int k = 0; k < n; ++k) {
    double v = 0.0;
    for (int row = 0; row < rows; ++row)
      v += transposed_[k * rows + row] * residual_[row];
    jtr_[k] = v;
    (*gradient)[columns[k]] += rho1 * v;
  }
  const uint32_t* scatter = scatter_.data() + r.first_pair;
  const double* jt = transposed_.data();
  switch (rows) {
    case 1:
      AddPairs<1>(jt, rows, jtr_.data(), n, rho1, c, scatter, h);
      break;
    case 2:
      if (n == 6) {
        AddPairs<2, 6>(jt, rows, jtr_.data(), n, rho1, c, scatter, h);
      } else {
        AddPairs<2>(jt, rows, jtr_.data(), n, rho1, c, scatter, h);
      }
      break;
    case 3:
      AddPairs<3>(jt, rows, jtr_.data(), n, rho1, c, scatter, h);
      break;
    default:
      AddPairs<0>(jt, rows, jtr_.data(), n, rho1, c, scatter, h);
  }
  return cost;
}

bool ArrowheadProblem::Linearise(const Eigen::VectorXd& x, double* cost,
                                 Arrowhead* h, Eigen::VectorXd* gradient) {
  h->SetZero();
  gradient->setZero(size());
  double total = 0.0;
  for (const Residual& r : residuals_) {
    if (!EvaluateResidual(r, x.data(), true)) return false;
    total += Accumulate(r, h->values(), gradient);
  }
  *cost = total;
  return true;
}

// Ceres 2.1's TrustRegionMinimizer with the LevenbergMarquardtStrategy, for
// the options Supported() admits, step for step (trust_region_minimizer.cc:
// the same order of tests, the same messages).
class Minimizer {
 public:
  Minimizer(const ceres::Solver::Options& options, ArrowheadProblem* problem,
            ceres::Solver::Summary* summary)
      : o_(options), p_(problem), s_(summary) {}

  // The loop, then the least-cost point into the parameter blocks when the
  // solution is usable (as ceres::Solve leaves it).
  void Minimize() {
    Loop();
    if (s_->IsSolutionUsable() && best_x_.size() == p_->size())
      p_->WriteUserState(best_x_);
  }

 private:
  void Loop();
  bool IterationZero();
  bool Relinearise();
  bool FinalizeIterationAndCheckIfMinimizerCanContinue();
  bool Stop(ceres::TerminationType type, const std::string& message) {
    s_->termination_type = type;
    s_->message = message;
    return false;
  }
  void ComputeTrustRegionStep();
  bool HandleInvalidStep();
  bool ToleranceReached();
  void StepRejected() {
    radius_ /= decrease_factor_;
    decrease_factor_ *= 2.0;
  }

  const ceres::Solver::Options& o_;
  ArrowheadProblem* p_;
  ceres::Solver::Summary* s_;
  ceres::IterationSummary it_;
  Arrowhead h_;
  Eigen::VectorXd x_, gradient_, delta_, candidate_x_, diagonal_;
  Eigen::VectorXd best_x_;  // the least cost so far (Ceres's parameters_)
  double fixed_cost_ = 0.0;
  double x_norm_ = 0.0, x_cost_ = kMaxCost, minimum_cost_ = kMaxCost;
  double candidate_cost_ = kMaxCost, model_cost_change_ = 0.0;
  double radius_ = 0.0, decrease_factor_ = 2.0;
  bool reuse_diagonal_ = false;
  int invalid_steps_ = 0;
  double start_ = 0.0, iteration_start_ = 0.0;
};

bool Minimizer::Relinearise() {
  if (!p_->Linearise(x_, &x_cost_, &h_, &gradient_)) {
    return Stop(ceres::FAILURE, "Residual and Jacobian evaluation failed.");
  }
  it_.cost = x_cost_ + fixed_cost_;
  const Eigen::VectorXd projected = x_ - p_->Project(x_ - gradient_);
  it_.gradient_max_norm = projected.lpNorm<Eigen::Infinity>();
  it_.gradient_norm = projected.norm();
  return true;
}

bool Minimizer::IterationZero() {
  it_ = ceres::IterationSummary();
  it_.eta = o_.eta;
  x_ = p_->Project(p_->UserState());
  // As Ceres: the norm is known from the start only with bounds (it projects
  // the start then); without, it is -1 until the first step is taken, so the
  // first step never meets the parameter tolerance.
  x_norm_ = p_->HasBounds() ? x_.norm() : -1.0;
  if (!Relinearise()) return false;
  s_->initial_cost = x_cost_ + fixed_cost_;
  it_.step_is_valid = true;
  it_.step_is_successful = true;
  return true;
}

bool Minimizer::FinalizeIterationAndCheckIfMinimizerCanContinue() {
  if (it_.step_is_successful) {
    ++s_->num_successful_steps;
    if (x_cost_ < minimum_cost_) {
      minimum_cost_ = x_cost_;
      best_x_ = x_;
      if (o_.update_state_every_iteration) p_->WriteUserState(x_);
    }
  } else {
    ++s_->num_unsuccessful_steps;
  }
  it_.trust_region_radius = radius_;
  it_.iteration_time_in_seconds = Now() - iteration_start_;
  it_.cumulative_time_in_seconds = Now() - start_;
  s_->iterations.push_back(it_);
  for (ceres::IterationCallback* callback : o_.callbacks) {
    const ceres::CallbackReturnType status = (*callback)(it_);
    if (status == ceres::SOLVER_TERMINATE_SUCCESSFULLY) {
      return Stop(ceres::USER_SUCCESS,
                  "User callback returned SOLVER_TERMINATE_SUCCESSFULLY.");
    }
    if (status == ceres::SOLVER_ABORT) {
      return Stop(ceres::USER_FAILURE, "User callback returned SOLVER_ABORT.");
    }
  }
  if (Now() - start_ >= o_.max_solver_time_in_seconds) {
    return Stop(ceres::NO_CONVERGENCE,
                Reached("Maximum solver time reached. Total solver time",
                        Now() - start_, ">=", o_.max_solver_time_in_seconds));
  }
  if (it_.iteration >= o_.max_num_iterations) {
    return Stop(ceres::NO_CONVERGENCE,
                "Maximum number of iterations reached. Number of iterations: " +
                    std::to_string(it_.iteration) + ".");
  }
  if (it_.step_is_successful &&
      it_.gradient_max_norm <= o_.gradient_tolerance) {
    return Stop(ceres::CONVERGENCE,
                Reached("Gradient tolerance reached. Gradient max norm",
                        it_.gradient_max_norm, "<=", o_.gradient_tolerance));
  }
  if (it_.trust_region_radius <= o_.min_trust_region_radius) {
    return Stop(
        ceres::CONVERGENCE,
        Reached("Minimum trust region radius reached. Trust region "
                "radius",
                it_.trust_region_radius, "<=", o_.min_trust_region_radius));
  }
  return true;
}

// delta = -(H + diag(H) / radius)^-1 g, the diagonal clamped to
// [min_lm_diagonal, max_lm_diagonal]; the model's cost change
// -g^T delta - delta^T H delta / 2 must be positive for a valid step.
void Minimizer::ComputeTrustRegionStep() {
  const double solve_start = Now();
  it_.step_is_valid = false;
  if (!reuse_diagonal_) {
    diagonal_ =
        h_.Diagonal().cwiseMax(o_.min_lm_diagonal).cwiseMin(o_.max_lm_diagonal);
  }
  reuse_diagonal_ = true;
  Eigen::VectorXd step;
  const bool solved = h_.SolveDamped(diagonal_ / radius_, gradient_, &step);
  it_.step_solver_time_in_seconds = Now() - solve_start;
  it_.linear_solver_iterations = 1;
  if (!solved) return;
  delta_ = -step;
  model_cost_change_ =
      -gradient_.dot(delta_) - 0.5 * delta_.dot(h_.Multiply(delta_));
  it_.step_is_valid = model_cost_change_ > 0.0;
  if (it_.step_is_valid) invalid_steps_ = 0;
}

bool Minimizer::HandleInvalidStep() {
  if (++invalid_steps_ >= o_.max_num_consecutive_invalid_steps) {
    return Stop(ceres::FAILURE,
                "Number of consecutive invalid steps more than "
                "Solver::Options::max_num_consecutive_invalid_steps: " +
                    std::to_string(o_.max_num_consecutive_invalid_steps));
  }
  StepRejected();
  const ceres::IterationSummary& last = s_->iterations.back();
  it_.cost = x_cost_ + fixed_cost_;
  it_.cost_change = 0.0;
  it_.gradient_max_norm = last.gradient_max_norm;
  it_.gradient_norm = last.gradient_norm;
  it_.step_norm = 0.0;
  it_.relative_decrease = 0.0;
  it_.eta = o_.eta;
  return true;
}

// The parameter and the function tolerance, tested on every candidate,
// taken or not (Ceres's order).
bool Minimizer::ToleranceReached() {
  it_.step_norm = (x_ - candidate_x_).norm();
  const double step_tolerance =
      o_.parameter_tolerance * (x_norm_ + o_.parameter_tolerance);
  if (it_.step_norm <= step_tolerance) {
    Stop(ceres::CONVERGENCE,
         Reached("Parameter tolerance reached. Relative step_norm",
                 it_.step_norm / (x_norm_ + o_.parameter_tolerance),
                 "<=", o_.parameter_tolerance));
    return true;
  }
  it_.cost_change = x_cost_ - candidate_cost_;
  if (std::abs(it_.cost_change) <= o_.function_tolerance * x_cost_) {
    Stop(ceres::CONVERGENCE,
         Reached("Function tolerance reached. |cost_change|/cost",
                 std::abs(it_.cost_change) / x_cost_,
                 "<=", o_.function_tolerance));
    return true;
  }
  return false;
}

void Minimizer::Loop() {
  start_ = iteration_start_ = Now();
  s_->termination_type = ceres::NO_CONVERGENCE;
  s_->num_successful_steps = s_->num_unsuccessful_steps = 0;
  radius_ = o_.initial_trust_region_radius;
  fixed_cost_ = p_->FixedCost();
  h_ = p_->Shape();
  if (!IterationZero()) return;
  while (FinalizeIterationAndCheckIfMinimizerCanContinue()) {
    iteration_start_ = Now();
    const double previous_norm = it_.gradient_norm;
    const double previous_max_norm = it_.gradient_max_norm;
    it_ = ceres::IterationSummary();
    it_.iteration = s_->iterations.back().iteration + 1;
    ComputeTrustRegionStep();
    if (!it_.step_is_valid) {
      if (!HandleInvalidStep()) return;
      continue;
    }
    candidate_x_ = p_->Project(x_ + delta_);
    if (!p_->Cost(candidate_x_, &candidate_cost_)) candidate_cost_ = kMaxCost;
    if (ToleranceReached()) return;
    it_.relative_decrease =
        candidate_cost_ >= kMaxCost
            ? std::numeric_limits<double>::lowest()
            : (x_cost_ - candidate_cost_) / model_cost_change_;
    if (it_.relative_decrease > o_.min_relative_decrease) {
      x_ = candidate_x_;
      x_norm_ = x_.norm();
      if (!Relinearise()) return;
      it_.step_is_successful = true;
      radius_ /= std::max(1.0 / 3.0,
                          1.0 - std::pow(2.0 * it_.relative_decrease - 1.0, 3));
      radius_ = std::min(o_.max_trust_region_radius, radius_);
      decrease_factor_ = 2.0;
      reuse_diagonal_ = false;
    } else {
      it_.step_is_successful = false;
      it_.cost = candidate_cost_ + fixed_cost_;
      it_.gradient_norm = previous_norm;
      it_.gradient_max_norm = previous_max_norm;
      StepRejected();
    }
  }
}

}  // namespace

struct BandedSolver::Impl {
  ArrowheadProblem problem;
};

BandedSolver::BandedSolver() = default;
BandedSolver::~BandedSolver() = default;

bool BandedSolver::Init(const TermSource& terms,
                        const std::function<bool(const double*)>& is_knot,
                        std::string* why) {
  impl_ = std::make_unique<Impl>();
  if (impl_->problem.Init(terms, is_knot, why)) return true;
  impl_.reset();
  return false;
}

bool BandedSolver::Init(ceres::Problem* problem,
                        const std::function<bool(const double*)>& is_knot,
                        std::string* why) {
  return Init(ProblemTerms(problem), is_knot, why);
}

bool BandedSolver::Solve(const ceres::Solver::Options& options,
                         ceres::Solver::Summary* summary,
                         std::string* why) const {
  if (impl_ == nullptr) {
    *why = "the banded solver has no problem";
    return false;
  }
  if (!Supported(options, why)) return false;
  ArrowheadProblem& arrowhead = impl_->problem;
  if (arrowhead.HasBounds() &&
      options.max_num_line_search_step_size_iterations > 0) {
    *why =
        "the banded solver does not run Ceres's projected line search on "
        "a problem with bounds (max_num_line_search_step_size_iterations "
        "must be 0)";
    return false;
  }
  const double start = Now();
  *summary = ceres::Solver::Summary();
  summary->minimizer_type = ceres::TRUST_REGION;
  summary->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  summary->num_parameters = summary->num_effective_parameters =
      arrowhead.size();
  summary->num_residual_blocks = arrowhead.num_residual_blocks();
  summary->num_residuals = arrowhead.num_residuals();
  Minimizer minimizer(options, &arrowhead, summary);
  minimizer.Minimize();
  summary->minimizer_time_in_seconds = Now() - start;
  summary->total_time_in_seconds = Now() - start;
  return true;
}

bool SolveBanded(const ceres::Solver::Options& options,
                 const std::function<bool(const double*)>& is_knot,
                 ceres::Problem* problem, ceres::Solver::Summary* summary,
                 std::string* why) {
  BandedSolver solver;
  return solver.Init(problem, is_knot, why) &&
         solver.Solve(options, summary, why);
}

}  // namespace radarcal
