// Banded Cholesky factorisation, solves and the inverse within the band.
#include "radarcal/estimators/band_matrix.h"

#include <algorithm>
#include <cmath>

namespace radarcal {

BandMatrix::BandMatrix(int size, int bandwidth)
    : size_(size),
      bandwidth_(bandwidth),
      values_(static_cast<size_t>(size) * (bandwidth + 1), 0.0) {}

void BandMatrix::AddScaled(const BandMatrix& other, double scale) {
  for (size_t i = 0; i < values_.size(); ++i)
    values_[i] += scale * other.values_[i];
}

double BandMatrix::Symmetric(int i, int j) const {
  if (i < j) std::swap(i, j);
  return i - j <= bandwidth_ ? at(i, j) : 0.0;
}

namespace {

// y[c] += a x[c] for c < n: one row of right-hand sides against another.
inline void AddRow(double a, const double* x, double* y, int n) {
  for (int c = 0; c < n; ++c) y[c] += a * x[c];
}

}  // namespace

BandMatrix::Columns BandMatrix::Multiply(const Columns& x) const {
  const int n = static_cast<int>(x.cols());
  Columns y = Columns::Zero(size_, n);
  for (int j = 0; j < size_; ++j) {
    AddRow(at(j, j), x.row(j).data(), y.row(j).data(), n);
    for (int i = j + 1; i <= std::min(size_ - 1, j + bandwidth_); ++i) {
      const double a = at(i, j);
      AddRow(a, x.row(j).data(), y.row(i).data(), n);
      AddRow(a, x.row(i).data(), y.row(j).data(), n);
    }
  }
  return y;
}

bool BandMatrix::Factor() {
  const int w = bandwidth_;
  for (int j = 0; j < size_; ++j) {
    double diagonal = at(j, j);
    for (int k = std::max(0, j - w); k < j; ++k)
      diagonal -= at(j, k) * at(j, k);
    if (!(diagonal > 0.0)) return false;
    const double l_jj = std::sqrt(diagonal);
    at(j, j) = l_jj;
    for (int i = j + 1; i <= std::min(size_ - 1, j + w); ++i) {
      double v = at(i, j);
      for (int k = std::max(0, i - w); k < j; ++k) v -= at(i, k) * at(j, k);
      at(i, j) = v / l_jj;
    }
  }
  return true;
}

void BandMatrix::Solve(Columns* b) const {
  SolveLower(b);
  SolveUpper(b);
}

void BandMatrix::SolveLower(Columns* b) const {
  const int w = bandwidth_;
  const int n = static_cast<int>(b->cols());
  double* x = b->data();             // row i at x + i n
  for (int i = 0; i < size_; ++i) {  // L y = b
    for (int k = std::max(0, i - w); k < i; ++k)
      AddRow(-at(i, k), x + k * n, x + i * n, n);
    const double inverse = 1.0 / at(i, i);
    for (int c = 0; c < n; ++c) x[i * n + c] *= inverse;
  }
}

void BandMatrix::SolveUpper(Columns* b) const {
  const int w = bandwidth_;
  const int n = static_cast<int>(b->cols());
  double* x = b->data();
  for (int i = size_ - 1; i >= 0; --i) {  // L^T x = y
    for (int k = i + 1; k <= std::min(size_ - 1, i + w); ++k)
      AddRow(-at(k, i), x + k * n, x + i * n, n);
    const double inverse = 1.0 / at(i, i);
    for (int c = 0; c < n; ++c) x[i * n + c] *= inverse;
  }
}

BandMatrix BandMatrix::InverseBand() const {
  // From L^T Z = L^-1 (lower triangular, diagonal 1 / L_jj), for i >= j:
  //   Z_ij = delta_ij / L_jj^2 - (1 / L_jj) sum_{k > j} L_kj Z_ki,
  // where k runs over the band of column j, so only band entries of Z enter.
  const int w = bandwidth_;
  BandMatrix z(size_, w);
  for (int j = size_ - 1; j >= 0; --j) {
    const int last = std::min(size_ - 1, j + w);
    const double l_jj = at(j, j);
    for (int i = last; i >= j; --i) {
      double sum = 0.0;
      for (int k = j + 1; k <= last; ++k) sum += at(k, j) * z.Symmetric(k, i);
      z.at(i, j) = ((i == j ? 1.0 / l_jj : 0.0) - sum) / l_jj;
    }
  }
  return z;
}

}  // namespace radarcal
