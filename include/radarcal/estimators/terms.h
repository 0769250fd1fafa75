// A least-squares problem's terms, written and read without tying the writer
// or the reader to ceres::Problem: BuildBatchProblem writes to a TermSink,
// MarginalizeOnto and the banded solver read a TermSource. A ceres::Problem is
// both (ProblemTerms); so is a TermList, which keeps the terms in flat arrays
// and so skips a Problem's bookkeeping where Ceres does not solve (the
// Cramer-Rao bound at the truth, the banded solver, the classification and
// the uncertainty); where Ceres solves, it is replayed into a Problem, each
// knot interval's residual blocks grouped into one (ReplayGrouped). Internal:
// not installed.
#ifndef RADARCAL_ESTIMATORS_TERMS_H_
#define RADARCAL_ESTIMATORS_TERMS_H_

#include <ceres/ceres.h>

#include <functional>
#include <initializer_list>
#include <memory>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace radarcal {

class GroupedCost;  // estimators/grouped_cost.h

// What a problem's builder does with it.
class TermSink {
 public:
  virtual ~TermSink() = default;
  virtual void AddParameterBlock(double* block, int size) = 0;
  virtual void SetParameterBlockConstant(double* block) = 0;
  virtual void SetParameterLowerBound(double* block, int index,
                                      double bound) = 0;
  // Takes ownership of `cost`, not of `loss` (may be null).
  virtual ceres::ResidualBlockId AddResidualBlock(ceres::CostFunction* cost,
                                                  ceres::LossFunction* loss,
                                                  double* const* blocks,
                                                  int num_blocks) = 0;
  ceres::ResidualBlockId AddResidualBlock(
      ceres::CostFunction* cost, ceres::LossFunction* loss,
      std::initializer_list<double*> blocks) {
    return AddResidualBlock(cost, loss, blocks.begin(),
                            static_cast<int>(blocks.size()));
  }
  ceres::ResidualBlockId AddResidualBlock(ceres::CostFunction* cost,
                                          ceres::LossFunction* loss,
                                          const std::vector<double*>& blocks) {
    return AddResidualBlock(cost, loss, blocks.data(),
                            static_cast<int>(blocks.size()));
  }
};

// What an evaluation or a solve of the terms reads: the residual blocks in the
// order they were added, each one's parameter blocks, cost function and loss,
// and each parameter block's size, constancy, manifold and bounds.
class TermSource {
 public:
  virtual ~TermSource() = default;
  virtual void ResidualBlocks(
      std::vector<ceres::ResidualBlockId>* ids) const = 0;
  virtual int TangentSize(const double* block) const = 0;
  virtual void ParameterBlocks(ceres::ResidualBlockId id,
                               std::vector<double*>* blocks) const = 0;
  virtual const ceres::CostFunction* Cost(ceres::ResidualBlockId id) const = 0;
  virtual const ceres::LossFunction* Loss(ceres::ResidualBlockId id) const = 0;
  virtual bool IsConstant(const double* block) const = 0;
  virtual bool HasManifold(const double* block) const = 0;
  // -/+ std::numeric_limits<double>::max() where unbounded, as Ceres's.
  virtual double LowerBound(const double* block, int index) const = 0;
  virtual double UpperBound(const double* block, int index) const = 0;
};

// A ceres::Problem as a sink and a source (its cost functions owned as its
// options say).
class ProblemTerms : public TermSink, public TermSource {
 public:
  explicit ProblemTerms(ceres::Problem* problem) : problem_(problem) {}
  void AddParameterBlock(double* block, int size) override;
  void SetParameterBlockConstant(double* block) override;
  void SetParameterLowerBound(double* block, int index, double bound) override;
  using TermSink::AddResidualBlock;
  ceres::ResidualBlockId AddResidualBlock(ceres::CostFunction* cost,
                                          ceres::LossFunction* loss,
                                          double* const* blocks,
                                          int num_blocks) override;
  void ResidualBlocks(std::vector<ceres::ResidualBlockId>* ids) const override;
  int TangentSize(const double* block) const override;
  void ParameterBlocks(ceres::ResidualBlockId id,
                       std::vector<double*>* blocks) const override;
  const ceres::CostFunction* Cost(ceres::ResidualBlockId id) const override;
  const ceres::LossFunction* Loss(ceres::ResidualBlockId id) const override;
  bool IsConstant(const double* block) const override;
  bool HasManifold(const double* block) const override;
  double LowerBound(const double* block, int index) const override;
  double UpperBound(const double* block, int index) const override;

 private:
  ceres::Problem* problem_;
};

// The terms alone: cost functions (owned), losses (not owned), parameter
// blocks with their constancy and lower bounds (no upper bounds, no manifolds:
// BuildBatchProblem sets neither), in flat arrays. A block's size is the one
// AddParameterBlock gave it, as BuildBatchProblem does for every block it
// estimates; else, as a ceres::Problem takes it, the size the first residual
// block over it declares (looked up then: a scan). Its ids are handles to its
// own entries, valid while it lives: they are never dereferenced as Ceres
// residual blocks, and no Problem accepts them.
class TermList : public TermSink, public TermSource {
 public:
  TermList() = default;
  TermList(const TermList&) = delete;
  TermList& operator=(const TermList&) = delete;
  ~TermList() override;

  void AddParameterBlock(double* block, int size) override;
  void SetParameterBlockConstant(double* block) override;
  void SetParameterLowerBound(double* block, int index, double bound) override;
  using TermSink::AddResidualBlock;
  ceres::ResidualBlockId AddResidualBlock(ceres::CostFunction* cost,
                                          ceres::LossFunction* loss,
                                          double* const* blocks,
                                          int num_blocks) override;
  void ResidualBlocks(std::vector<ceres::ResidualBlockId>* ids) const override;
  int TangentSize(const double* block) const override;
  void ParameterBlocks(ceres::ResidualBlockId id,
                       std::vector<double*>* blocks) const override;
  const ceres::CostFunction* Cost(ceres::ResidualBlockId id) const override;
  const ceres::LossFunction* Loss(ceres::ResidualBlockId id) const override;
  bool IsConstant(const double* block) const override;
  bool HasManifold(const double*) const override { return false; }
  double LowerBound(const double* block, int index) const override;
  double UpperBound(const double*, int) const override;

  int NumResidualBlocks() const { return static_cast<int>(terms_.size()); }
  // Room for about this many residual blocks (their parameter blocks and
  // calls), so that a large build allocates once.
  void Reserve(size_t residual_blocks);
  // Every call this list took, in the order it took them, into `sink` (the
  // cost functions stay this list's: a ceres::Problem must not own them).
  // A Problem built so is the one BuildBatchProblem would have built.
  void Replay(TermSink* sink) const;
  // As Replay, but the residual blocks over the same knots (`is_knot`, in the
  // same order) go in as one GroupedCost each, kept in `*grouped`; a block
  // over no knots, alone on its knots, or on knots whose blocks span more than
  // GroupedCost::kMaxGroupBlocks variable blocks goes in as it is. The
  // Problem so built has the cost, gradient and Gauss-Newton matrix of the
  // one Replay builds, to rounding, in far fewer residual blocks (issue 18,
  // Part A).
  void ReplayGrouped(
      TermSink* sink, const std::function<bool(const double*)>& is_knot,
      std::vector<std::unique_ptr<ceres::CostFunction>>* grouped) const;

 private:
  struct Term {
    ceres::CostFunction* cost;
    ceres::LossFunction* loss;
    int first_block;  // into blocks_
    int num_blocks;
  };
  struct Call {  // one sink call, for Replay
    enum Kind { kParameter, kConstant, kLowerBound, kResidual } kind;
    double* block;  // kResidual: unused
    int index;      // size, bound index or term
    double bound;
  };
  const Term& Of(ceres::ResidualBlockId id) const;
  static void ReplayParameterCall(const Call& call, TermSink* sink);
  void ReplayTerm(int term, TermSink* sink) const;
  // The groups ReplayGrouped makes (each its terms' indices, in order), and
  // each term's group (-1: none).
  std::vector<std::vector<int>> GroupByKnots(
      const std::function<bool(const double*)>& is_knot,
      std::vector<int>* group) const;
  // One group's cost, and its parameter blocks into `blocks`.
  std::unique_ptr<GroupedCost> Group(const std::vector<int>& members,
                                     std::vector<double*>* blocks) const;
  std::vector<Term> terms_;
  std::vector<double*> blocks_;
  std::vector<Call> calls_;
  std::unordered_map<const double*, int> sizes_;
  std::unordered_set<const double*> constant_;
  std::unordered_map<const double*, std::vector<double>> lower_;
};

// Problem options for a Problem replayed from a TermList: it owns neither the
// cost functions nor the losses, and skips Ceres's per-block checks.
ceres::Problem::Options ReplayedProblemOptions();

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_TERMS_H_
