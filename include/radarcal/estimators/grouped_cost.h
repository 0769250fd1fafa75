// Residual blocks that share their knots, evaluated as one residual block for
// Ceres (issue 18, Part A): Ceres's cost per residual block is mostly its
// bookkeeping, and a knot interval's measurements are many small blocks.
// Each member keeps its own cost function and loss; the group applies the
// loss inside, as Ceres's corrector does per block (rho' J^T J, plus
// 2 rho'' J^T r r^T J where rho'' > 0), so that the gradient and the
// Gauss-Newton matrix are exactly those of the members. One extra residual,
// with a zero Jacobian, carries the rest of the cost (sum of rho minus the
// corrected residuals' squares: never negative where rho(0) = 0 and rho is
// concave in s, rho(s) >= s rho'(s), as every loss of the batch is), so that
// the cost is the members' too. Internal: not installed.
#ifndef RADARCAL_ESTIMATORS_GROUPED_COST_H_
#define RADARCAL_ESTIMATORS_GROUPED_COST_H_

#include <ceres/ceres.h>

#include <vector>

namespace radarcal {

class GroupedCost final : public ceres::CostFunction {
 public:
  // The most parameter blocks a member may have.
  static constexpr int kMaxMemberBlocks = 16;
  // The most variable parameter blocks a group may span. Wider groups (many
  // radars on the same knots) cost Ceres more in their zero-padded Jacobian
  // and J^T J than they save: measured, a knot interval seen by all 32 radars
  // of bench's scale case took 1.6 s grouped against 1.2 s block by block,
  // while grouping saves 10% of the paper flight's instructions (4 radars,
  // 7 blocks) and 8% of stress_8radar's (11 blocks).
  static constexpr int kMaxGroupBlocks = 16;

  // A member over the group's parameter blocks `blocks` (indices into the
  // group's list, one per parameter of `cost`); neither `cost` nor `loss`
  // (may be null) is owned. Members are added before the group's parameter
  // blocks are declared (SetBlockSizes).
  void AddMember(const ceres::CostFunction* cost,
                 const ceres::LossFunction* loss, const int* blocks,
                 int num_blocks);
  // The group's parameter block sizes; the residuals are the members' in
  // order, then the one carrying the rest of the cost.
  void SetBlockSizes(const std::vector<int>& sizes);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  struct Member {
    const ceres::CostFunction* cost;
    const ceres::LossFunction* loss;
    int first_block;  // into blocks_
    int num_blocks;
    int first_row;
  };
  std::vector<Member> members_;
  std::vector<int> blocks_;
  int rows_ = 0;  // the members'
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_GROUPED_COST_H_
