// TermSink and TermSource over a ceres::Problem, and the plain TermList.
#include "radarcal/estimators/terms.h"

namespace radarcal {

void ProblemTerms::AddParameterBlock(double* block, int size) {
  problem_->AddParameterBlock(block, size);
}

void ProblemTerms::SetParameterBlockConstant(double* block) {
  problem_->SetParameterBlockConstant(block);
}

void ProblemTerms::SetParameterLowerBound(double* block, int index,
                                          double bound) {
  problem_->SetParameterLowerBound(block, index, bound);
}

ceres::ResidualBlockId ProblemTerms::AddResidualBlock(ceres::CostFunction* cost,
                                                      ceres::LossFunction* loss,
                                                      double* const* blocks,
                                                      int num_blocks) {
  return problem_->AddResidualBlock(cost, loss, blocks, num_blocks);
}

int ProblemTerms::TangentSize(const double* block) const {
  return problem_->ParameterBlockTangentSize(block);
}

void ProblemTerms::ParameterBlocks(ceres::ResidualBlockId id,
                                   std::vector<double*>* blocks) const {
  problem_->GetParameterBlocksForResidualBlock(id, blocks);
}

const ceres::CostFunction* ProblemTerms::Cost(ceres::ResidualBlockId id) const {
  return problem_->GetCostFunctionForResidualBlock(id);
}

const ceres::LossFunction* ProblemTerms::Loss(ceres::ResidualBlockId id) const {
  return problem_->GetLossFunctionForResidualBlock(id);
}

void TermList::AddParameterBlock(double* block, int size) {
  sizes_[block] = size;
}

ceres::ResidualBlockId TermList::AddResidualBlock(ceres::CostFunction* cost,
                                                  ceres::LossFunction* loss,
                                                  double* const* blocks,
                                                  int num_blocks) {
  Term& term = terms_.emplace_back();
  term.cost.reset(cost);
  term.loss = loss;
  term.blocks.assign(blocks, blocks + num_blocks);
  return reinterpret_cast<ceres::ResidualBlockId>(&term);
}

const TermList::Term& TermList::Of(ceres::ResidualBlockId id) {
  return *reinterpret_cast<const Term*>(id);
}

int TermList::TangentSize(const double* block) const {
  return sizes_.at(block);
}

void TermList::ParameterBlocks(ceres::ResidualBlockId id,
                               std::vector<double*>* blocks) const {
  *blocks = Of(id).blocks;
}

const ceres::CostFunction* TermList::Cost(ceres::ResidualBlockId id) const {
  return Of(id).cost.get();
}

const ceres::LossFunction* TermList::Loss(ceres::ResidualBlockId id) const {
  return Of(id).loss;
}

}  // namespace radarcal
