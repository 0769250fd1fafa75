// A least-squares problem's terms, written and read without tying the writer
// or the reader to ceres::Problem: BuildBatchProblem writes to a TermSink,
// MarginalizeOnto reads a TermSource. A ceres::Problem is both (ProblemTerms);
// so is a TermList, which keeps only the terms and so skips a Problem's
// bookkeeping where nothing is solved (the Cramer-Rao bound at the truth, built
// once per study run). Internal: not installed.
#ifndef RADARCAL_ESTIMATORS_TERMS_H_
#define RADARCAL_ESTIMATORS_TERMS_H_

#include <ceres/ceres.h>

#include <deque>
#include <initializer_list>
#include <memory>
#include <unordered_map>
#include <vector>

namespace radarcal {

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

// What an evaluation of the terms reads: each residual block's parameter
// blocks, cost function and loss, and each parameter block's size.
class TermSource {
 public:
  virtual ~TermSource() = default;
  virtual int TangentSize(const double* block) const = 0;
  virtual void ParameterBlocks(ceres::ResidualBlockId id,
                               std::vector<double*>* blocks) const = 0;
  virtual const ceres::CostFunction* Cost(ceres::ResidualBlockId id) const = 0;
  virtual const ceres::LossFunction* Loss(ceres::ResidualBlockId id) const = 0;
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
  int TangentSize(const double* block) const override;
  void ParameterBlocks(ceres::ResidualBlockId id,
                       std::vector<double*>* blocks) const override;
  const ceres::CostFunction* Cost(ceres::ResidualBlockId id) const override;
  const ceres::LossFunction* Loss(ceres::ResidualBlockId id) const override;

 private:
  ceres::Problem* problem_;
};

// The terms alone: cost functions (owned), losses (not owned) and parameter
// blocks, for evaluation only (constancy and bounds are not kept; a block's
// size is known once AddParameterBlock has named it, as BuildBatchProblem
// does for every block it estimates). Its ids
// are handles to its own entries, valid while it lives: they are never
// dereferenced as Ceres residual blocks, and no Problem accepts them.
class TermList : public TermSink, public TermSource {
 public:
  void AddParameterBlock(double* block, int size) override;
  void SetParameterBlockConstant(double*) override {}
  void SetParameterLowerBound(double*, int, double) override {}
  using TermSink::AddResidualBlock;
  ceres::ResidualBlockId AddResidualBlock(ceres::CostFunction* cost,
                                          ceres::LossFunction* loss,
                                          double* const* blocks,
                                          int num_blocks) override;
  int TangentSize(const double* block) const override;
  void ParameterBlocks(ceres::ResidualBlockId id,
                       std::vector<double*>* blocks) const override;
  const ceres::CostFunction* Cost(ceres::ResidualBlockId id) const override;
  const ceres::LossFunction* Loss(ceres::ResidualBlockId id) const override;

 private:
  struct Term {
    std::unique_ptr<ceres::CostFunction> cost;
    const ceres::LossFunction* loss;
    std::vector<double*> blocks;
  };
  static const Term& Of(ceres::ResidualBlockId id);
  std::deque<Term> terms_;  // stable addresses: the ids
  std::unordered_map<const double*, int> sizes_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_TERMS_H_
