// TermSink and TermSource over a ceres::Problem, and the plain TermList.
#include "radarcal/estimators/terms.h"

#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include "radarcal/estimators/grouped_cost.h"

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

void ProblemTerms::ResidualBlocks(
    std::vector<ceres::ResidualBlockId>* ids) const {
  problem_->GetResidualBlocks(ids);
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

bool ProblemTerms::IsConstant(const double* block) const {
  return problem_->IsParameterBlockConstant(block);
}

bool ProblemTerms::HasManifold(const double* block) const {
  return problem_->HasManifold(block);
}

double ProblemTerms::LowerBound(const double* block, int index) const {
  return problem_->GetParameterLowerBound(block, index);
}

double ProblemTerms::UpperBound(const double* block, int index) const {
  return problem_->GetParameterUpperBound(block, index);
}

TermList::~TermList() {
  for (const Term& term : terms_) delete term.cost;
}

void TermList::AddParameterBlock(double* block, int size) {
  sizes_[block] = size;
  calls_.push_back({Call::kParameter, block, size, 0.0});
}

void TermList::SetParameterBlockConstant(double* block) {
  constant_.insert(block);
  calls_.push_back({Call::kConstant, block, 0, 0.0});
}

void TermList::SetParameterLowerBound(double* block, int index, double bound) {
  std::vector<double>& lower = lower_[block];
  if (static_cast<int>(lower.size()) <= index)
    lower.resize(index + 1, -std::numeric_limits<double>::max());
  lower[index] = bound;
  calls_.push_back({Call::kLowerBound, block, index, bound});
}

ceres::ResidualBlockId TermList::AddResidualBlock(ceres::CostFunction* cost,
                                                  ceres::LossFunction* loss,
                                                  double* const* blocks,
                                                  int num_blocks) {
  const int index = static_cast<int>(terms_.size());
  terms_.push_back({cost, loss, static_cast<int>(blocks_.size()), num_blocks});
  blocks_.insert(blocks_.end(), blocks, blocks + num_blocks);
  calls_.push_back({Call::kResidual, nullptr, index, 0.0});
  // A handle, never a pointer: the entry's index plus one (never null).
  return reinterpret_cast<ceres::ResidualBlockId>(
      static_cast<uintptr_t>(index) + 1);
}

void TermList::Reserve(size_t residual_blocks) {
  terms_.reserve(residual_blocks);
  blocks_.reserve(4 * residual_blocks);  // a measurement's: two knots and more
  calls_.reserve(residual_blocks);
}

const TermList::Term& TermList::Of(ceres::ResidualBlockId id) const {
  return terms_[reinterpret_cast<uintptr_t>(id) - 1];
}

void TermList::ResidualBlocks(std::vector<ceres::ResidualBlockId>* ids) const {
  ids->clear();
  for (uintptr_t i = 1; i <= terms_.size(); ++i)
    ids->push_back(reinterpret_cast<ceres::ResidualBlockId>(i));
}

int TermList::TangentSize(const double* block) const {
  const auto it = sizes_.find(block);
  if (it != sizes_.end()) return it->second;
  for (const Term& term : terms_) {
    for (int b = 0; b < term.num_blocks; ++b) {
      if (blocks_[term.first_block + b] == block)
        return term.cost->parameter_block_sizes()[b];
    }
  }
  LOG(FATAL) << "TermList: a parameter block no term names";
  return 0;
}

void TermList::ParameterBlocks(ceres::ResidualBlockId id,
                               std::vector<double*>* blocks) const {
  const Term& term = Of(id);
  const auto first = blocks_.begin() + term.first_block;
  blocks->assign(first, first + term.num_blocks);
}

const ceres::CostFunction* TermList::Cost(ceres::ResidualBlockId id) const {
  return Of(id).cost;
}

const ceres::LossFunction* TermList::Loss(ceres::ResidualBlockId id) const {
  return Of(id).loss;
}

bool TermList::IsConstant(const double* block) const {
  return constant_.count(block) != 0;
}

double TermList::LowerBound(const double* block, int index) const {
  const auto it = lower_.find(block);
  return it == lower_.end() || index >= static_cast<int>(it->second.size())
             ? -std::numeric_limits<double>::max()
             : it->second[index];
}

double TermList::UpperBound(const double*, int) const {
  return std::numeric_limits<double>::max();
}

void TermList::Replay(TermSink* sink) const {
  for (const Call& call : calls_) {
    if (call.kind != Call::kResidual) {
      ReplayParameterCall(call, sink);
      continue;
    }
    ReplayTerm(call.index, sink);
  }
}

void TermList::ReplayTerm(int t, TermSink* sink) const {
  const Term& term = terms_[t];
  sink->AddResidualBlock(term.cost, term.loss,
                         blocks_.data() + term.first_block, term.num_blocks);
}

void TermList::ReplayParameterCall(const Call& call, TermSink* sink) {
  switch (call.kind) {
    case Call::kParameter:
      sink->AddParameterBlock(call.block, call.index);
      break;
    case Call::kConstant:
      sink->SetParameterBlockConstant(call.block);
      break;
    case Call::kLowerBound:
      sink->SetParameterLowerBound(call.block, call.index, call.bound);
      break;
    case Call::kResidual:
      LOG(FATAL) << "TermList: a residual call is not a parameter call";
  }
}

std::vector<std::vector<int>> TermList::GroupByKnots(
    const std::function<bool(const double*)>& is_knot,
    std::vector<int>* group) const {
  // The groups by their first knot, each with its knots.
  std::unordered_map<const double*, std::vector<int>> groups_at;
  std::vector<std::vector<const double*>> group_knots;
  std::vector<std::vector<int>> members;
  std::vector<const double*> knots;
  group->assign(terms_.size(), -1);
  for (size_t t = 0; t < terms_.size(); ++t) {
    const Term& term = terms_[t];
    if (term.num_blocks > GroupedCost::kMaxMemberBlocks) continue;
    knots.clear();
    for (int b = 0; b < term.num_blocks; ++b) {
      const double* block = blocks_[term.first_block + b];
      if (is_knot(block)) knots.push_back(block);
    }
    if (knots.empty()) continue;
    std::vector<int>& candidates = groups_at[knots.front()];
    int g = -1;
    for (int c : candidates) {
      if (group_knots[c] == knots) g = c;
    }
    if (g < 0) {
      g = static_cast<int>(members.size());
      candidates.push_back(g);
      group_knots.push_back(knots);
      members.emplace_back();
    }
    members[g].push_back(static_cast<int>(t));
    (*group)[t] = g;
  }
  // A group over more variable blocks than GroupedCost::kMaxGroupBlocks
  // (many radars on the same knots) costs Ceres more in its zero-padded
  // Jacobian and J^T J than it saves in bookkeeping: its terms go in alone.
  std::vector<const double*> in_group;
  for (std::vector<int>& m : members) {
    in_group.clear();
    for (int t : m) {
      const Term& term = terms_[t];
      for (int b = 0; b < term.num_blocks; ++b) {
        const double* block = blocks_[term.first_block + b];
        if (!IsConstant(block)) in_group.push_back(block);
      }
    }
    std::sort(in_group.begin(), in_group.end());
    const auto distinct = static_cast<int>(
        std::unique(in_group.begin(), in_group.end()) - in_group.begin());
    if (distinct <= GroupedCost::kMaxGroupBlocks) continue;
    for (int t : m) (*group)[t] = -1;
    m.clear();
  }
  return members;
}

std::unique_ptr<GroupedCost> TermList::Group(
    const std::vector<int>& members, std::vector<double*>* blocks) const {
  auto cost = std::make_unique<GroupedCost>();
  std::vector<int> sizes;
  blocks->clear();
  std::array<int, GroupedCost::kMaxMemberBlocks> indices;
  for (int t : members) {
    const Term& term = terms_[t];
    for (int b = 0; b < term.num_blocks; ++b) {
      double* block = blocks_[term.first_block + b];
      const auto it = std::find(blocks->begin(), blocks->end(), block);
      indices[b] = static_cast<int>(it - blocks->begin());
      if (it == blocks->end()) {
        blocks->push_back(block);
        sizes.push_back(term.cost->parameter_block_sizes()[b]);
      }
    }
    cost->AddMember(term.cost, term.loss, indices.data(), term.num_blocks);
  }
  cost->SetBlockSizes(sizes);
  return cost;
}

void TermList::ReplayGrouped(
    TermSink* sink, const std::function<bool(const double*)>& is_knot,
    std::vector<std::unique_ptr<ceres::CostFunction>>* grouped) const {
  std::vector<int> group;
  const std::vector<std::vector<int>> members = GroupByKnots(is_knot, &group);
  std::vector<char> added(members.size(), 0);
  std::vector<double*> blocks;
  for (const Call& call : calls_) {
    if (call.kind != Call::kResidual) {
      ReplayParameterCall(call, sink);
      continue;
    }
    const int g = group[call.index];
    if (g < 0 || members[g].size() == 1) {
      ReplayTerm(call.index, sink);
      continue;
    }
    if (added[g]) continue;  // a group goes in at its first member's call
    added[g] = 1;
    std::unique_ptr<GroupedCost> cost = Group(members[g], &blocks);
    sink->AddResidualBlock(cost.get(), nullptr, blocks);
    grouped->push_back(std::move(cost));
  }
}

ceres::Problem::Options ReplayedProblemOptions() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.disable_all_safety_checks = true;
  return options;
}

}  // namespace radarcal
