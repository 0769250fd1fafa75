// Levenberg-Marquardt on the arrowhead structure of the batch problem
// (--solver=banded). The unknowns split into the trajectory knots, in time
// order, and a small border (biases, height, range biases, clock offsets,
// azimuth terms, the drone log's offsets). Every residual couples only
// neighbouring knots plus the border, so the damped Gauss-Newton matrix
//   [ A   B ]   A: knots x knots, banded (BandMatrix)
//   [ B^T C ]   B: knots x border, C: border x border, both dense
// is solved by a banded Cholesky of A and a dense Cholesky of the Schur
// complement S = C - B^T A^-1 B, in O(knots) time and memory.
//
// It runs Ceres 2.1's trust-region loop step for step: the same
// Levenberg-Marquardt damping (the diagonal of J^T J clamped, over the
// radius), step acceptance and radius update, the same stopping rules
// (function, gradient and parameter tolerance, iteration cap, callbacks), the
// same projection onto bounds, and the same robust-loss correction of each
// residual block (Triggs: rho' J^T J, plus 2 rho'' J^T r r^T J where rho'' >
// 0). The residuals and Jacobians come from the problem's own cost and loss
// functions, so no model is written twice. From the same start it reaches
// Ceres's solution to rounding (tests/banded_solver_test.cc).
#ifndef RADARCAL_ESTIMATORS_BANDED_SOLVER_H_
#define RADARCAL_ESTIMATORS_BANDED_SOLVER_H_

#include <ceres/ceres.h>

#include <functional>
#include <memory>
#include <string>

namespace radarcal {

class TermSource;  // estimators/terms.h (internal)

// The widest knot coupling the banded solver takes, in columns: a residual
// block whose knots span more is refused (it would not be banded).
constexpr int kMaxBandedBandwidth = 64;

// The solver for one problem: Init takes its structure once (the layout of
// the unknowns, the band, where each residual's terms go), so that several
// solves of the same problem (the batch estimator's refits, whose residuals
// read new sigmas and losses in place) do not redo it.
class BandedSolver {
 public:
  BandedSolver();
  ~BandedSolver();

  // False, with `why`, when the problem is outside what the solver
  // implements (see SolveBanded). The terms' cost functions, losses and
  // parameter blocks must outlive the solver; the source itself need not.
  bool Init(const TermSource& terms,
            const std::function<bool(const double*)>& is_knot,
            std::string* why);
  bool Init(ceres::Problem* problem,
            const std::function<bool(const double*)>& is_knot,
            std::string* why);
  // One minimisation from the values in the parameter blocks, as SolveBanded.
  // The problem's blocks must be those Init saw.
  bool Solve(const ceres::Solver::Options& options,
             ceres::Solver::Summary* summary, std::string* why) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Minimises `problem` from the values in its parameter blocks, like
// ceres::Solve(options, problem, summary), with the knots (`is_knot`; they
// must lie in time order in memory) banded and every other variable block in
// the border. Returns false, with `why` and the problem untouched, when the
// problem or the options are outside what it implements: only trust region
// Levenberg-Marquardt with monotonic steps, no Jacobi scaling, no inner
// iterations, and with bounds no projected line search
// (max_num_line_search_step_size_iterations = 0); no manifold; no residual
// coupling knots more than kMaxBandedBandwidth columns apart. Otherwise fills
// `summary` as Ceres would (termination type, message, iterations, costs, step
// counts, times) and leaves the solution in the parameter blocks.
bool SolveBanded(const ceres::Solver::Options& options,
                 const std::function<bool(const double*)>& is_knot,
                 ceres::Problem* problem, ceres::Solver::Summary* summary,
                 std::string* why);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_BANDED_SOLVER_H_
