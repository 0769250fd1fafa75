// A symmetric band matrix and its Cholesky factor, for the trajectory block of
// the batch information (knots couple only to their neighbours): factor, solve
// and the entries of the inverse within the band (Takahashi's recurrence),
// each in O(n w^2) for n unknowns and bandwidth w.
#ifndef RADARCAL_ESTIMATORS_BAND_MATRIX_H_
#define RADARCAL_ESTIMATORS_BAND_MATRIX_H_

#include <Eigen/Core>
#include <vector>

namespace radarcal {

// Memory layout: the lower band by columns, entry (i, j) with
// 0 <= i - j <= w at values_[j (w + 1) + (i - j)].
class BandMatrix {
 public:
  BandMatrix() = default;
  BandMatrix(int size, int bandwidth);

  int size() const { return size_; }
  int bandwidth() const { return bandwidth_; }

  // Entry (i, j) of the lower band (i >= j, i - j <= w).
  double& at(int i, int j) { return values_[Index(i, j)]; }
  double at(int i, int j) const { return values_[Index(i, j)]; }
  // The band in the layout above, size() (bandwidth() + 1) values.
  double* data() { return values_.data(); }
  const double* data() const { return values_.data(); }
  // The symmetric entry, zero outside the band.
  double Symmetric(int i, int j) const;

  // This += scale * other (the same size and bandwidth).
  void AddScaled(const BandMatrix& other, double scale);

  // Right-hand sides stored by rows, so that each step of a solve or product
  // works on all of them at once.
  using Columns =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // A x for the (unfactored) symmetric matrix, every column of x.
  Columns Multiply(const Columns& x) const;

  // Replaces the matrix by its Cholesky factor L (A = L L^T); false when A is
  // not positive definite.
  bool Factor();
  // With the factor: x = A^-1 b, for every column of b in place; its two
  // halves, L^-1 b and L^-T b.
  void Solve(Columns* b) const;
  void SolveLower(Columns* b) const;
  void SolveUpper(Columns* b) const;
  // With the factor: the entries of A^-1 within the band, in this layout.
  BandMatrix InverseBand() const;

 private:
  int Index(int i, int j) const { return j * (bandwidth_ + 1) + (i - j); }

  int size_ = 0;
  int bandwidth_ = 0;
  std::vector<double> values_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_BAND_MATRIX_H_
