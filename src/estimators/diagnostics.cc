// Residual diagnostics: the tests (one named regressor function per effect),
// the linearised fit they are projected on (knots banded, the radar unknowns
// dense) and the warnings. See diagnostics.h for the statistics.
#include "radarcal/estimators/diagnostics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/core/distributions.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/band_matrix.h"
#include "radarcal/estimators/telemetry.h"

namespace radarcal {
namespace {

constexpr int kRange = 0, kAzimuth = 1, kElevation = 2;
constexpr int kComponents = 3;
constexpr int kMaxRadarColumns =
    28;  // of one row: a radar's tests and the height
constexpr int kMaxHeightOrder = 8;
constexpr double kRadToDeg = 180.0 / kPi;
// Relative step of the priors' weight for their share of the leverage.
constexpr double kPriorStep = 1e-3;

// Matrices with a row per knot coordinate, stored by rows (band solves work on
// every column at once).
using KnotRows = BandMatrix::Columns;

// The fitted geometry of one measurement: where the drone was (the fitted
// trajectory at the measurement's time, its radar's clock offset removed),
// seen from the radar.
struct Geometry {
  int radar = -1;
  double phase = 0.0;    // flight time mapped onto [-1, 1]
  double minutes = 0.0;  // since the middle of the flight
  int knot = 0;          // first of the two bracketing knots
  double alpha = 0.0;    // interpolation weight of the second
  Eigen::Vector3d los = Eigen::Vector3d::Zero();  // antenna -> drone, ENU
  double range_m = 0.0;
  double cos_bearing = 1.0, sin_bearing = 0.0;  // bearing b, clockwise from N
  double elevation_rad = 0.0;                   // when measured
  // Rates of the modelled range, azimuth, elevation.
  double range_rate = 0.0, azimuth_rate = 0.0, elevation_rate = 0.0;
  // Gradients of the modelled range, azimuth, elevation by the drone position.
  Eigen::Vector3d d_range, d_azimuth, d_elevation;
  bool has_elevation = false;
};

// What decides which tests apply to one radar.
struct TestSetup {
  bool radar_has_elevation = false;  // a 3D radar
  int knot_dim = 2;
  bool height_free = true;
  int height_order = 2;
  bool estimate_range_bias = false;
  bool estimate_time_offset = false;
  std::array<bool, kNumAzimuthTerms> modelled{};  // BatchModel::azimuth_terms
};

// Where a test writes its regressors at one measurement: d(model)/d(its
// coefficient j) on component c (range m, azimuth rad, elevation rad) goes to
// values[c][offset + j], zero unless set.
struct Regressors {
  double (*values)[kMaxRadarColumns];
  int offset = 0;

  void Set(int column, int component, double value) {
    values[component][offset + column] = value;
  }
};

// ---- The effect tests: one named regressor function each. ----------------

// Azimuth error a cos(b) + c sin(b) of the bearing b: compass deviation,
// an off-centre antenna.
int BearingHarmonic1(const TestSetup&, const Geometry& g, Regressors* x) {
  x->Set(0, kAzimuth, g.cos_bearing);
  x->Set(1, kAzimuth, g.sin_bearing);
  return 2;
}

// Azimuth error a cos(2b) + c sin(2b): a quadrantal error, an elliptic
// antenna pattern.
int BearingHarmonic2(const TestSetup&, const Geometry& g, Regressors* x) {
  const double c = g.cos_bearing, s = g.sin_bearing;
  x->Set(0, kAzimuth, c * c - s * s);  // cos 2b
  x->Set(1, kAzimuth, 2.0 * s * c);    // sin 2b
  return 2;
}

// Azimuth error k * slant range (per km).
int AzimuthRangeSlope(const TestSetup&, const Geometry& g, Regressors* x) {
  x->Set(0, kAzimuth, g.range_m / 1000.0);
  return 1;
}

// Azimuth error drifting with time (per minute): a compass that settles.
int AzimuthTimeDrift(const TestSetup&, const Geometry& g, Regressors* x) {
  x->Set(0, kAzimuth, g.minutes);
  return 1;
}

// Azimuth error k * elevation (3D radars): a tilted or skewed antenna.
int AzimuthElevation(const TestSetup&, const Geometry& g, Regressors* x) {
  x->Set(0, kAzimuth, g.elevation_rad);
  return 1;
}

// Elevation error a cos(b) + c sin(b) (3D radars): the signature of an antenna
// whose up axis leans by sqrt(a^2 + c^2) (toward the bearing atan2(-c, -a)).
int ElevationBearingHarmonic1(const TestSetup&, const Geometry& g,
                              Regressors* x) {
  if (g.has_elevation) {
    x->Set(0, kElevation, g.cos_bearing);
    x->Set(1, kElevation, g.sin_bearing);
  }
  return 2;
}

// A constant range error: a range bias.
int RangeOffset(const TestSetup&, const Geometry&, Regressors* x) {
  x->Set(0, kRange, 1.0);
  return 1;
}

// A range error k * slant range (per km): a range scale error.
int RangeScale(const TestSetup&, const Geometry& g, Regressors* x) {
  x->Set(0, kRange, g.range_m / 1000.0);
  return 1;
}

// A clock offset tau (stamp = true time + tau): every component is seen tau
// late, so each errs by -tau times its rate (the radial speed for the range).
int ClockOffset(const TestSetup&, const Geometry& g, Regressors* x) {
  x->Set(0, kRange, -g.range_rate);
  x->Set(0, kAzimuth, -g.azimuth_rate);
  if (g.has_elevation) x->Set(0, kElevation, -g.elevation_rate);
  return 1;
}

// A drone height h + dh(t) where the 2D model holds one height h: the slant
// range errs by d(range)/dh * dh(t), dh a Legendre series in flight time
// (P1..Pn; P0 too when the height is not estimated freely, so a wrong given
// height shows). A range bias is constant instead, a clock offset follows the
// radial speed.
int HeightChange(const TestSetup& s, const Geometry& g, Regressors* x) {
  const double gain = g.d_range.z();  // (h - h_radar) / range
  const int first = s.height_free ? 1 : 0;
  double p_prev = 0.0, p = 1.0;  // P_{n-1}, P_n from n = 0
  int column = 0;
  for (int n = 0; n <= s.height_order; ++n) {
    if (n >= first) x->Set(column++, kRange, gain * p);
    // Bonnet: (n + 1) P_{n+1} = (2n + 1) t P_n - n P_{n-1}.
    const double next = ((2 * n + 1) * g.phase * p - n * p_prev) / (n + 1);
    p_prev = p;
    p = next;
  }
  return column;
}

using RegressorFunction = int (*)(const TestSetup&, const Geometry&,
                                  Regressors*);

// How a test's coefficients become its reported effect.
enum class Summary {
  kAmplitude,  // two coefficients: sqrt(a^2 + c^2)
  kSingle,     // one coefficient
  kHeight,     // the largest |dh(t)| of the fitted height series
};

constexpr int kRangeBit = 1 << kRange, kAzimuthBit = 1 << kAzimuth,
              kElevationBit = 1 << kElevation;

struct EffectTest {
  const char* name;
  RegressorFunction regressors;
  int components;  // bit c: the regressors touch component c
  Summary summary;
  const char* unit;
  double unit_scale;  // coefficient (m, rad, s, per km, per minute) -> unit
};

const std::array<EffectTest, 10>& EffectTests() {
  static const std::array<EffectTest, 10> tests = {{
      {kTestBearingHarmonic1, BearingHarmonic1, kAzimuthBit,
       Summary::kAmplitude, "deg", kRadToDeg},
      {kTestBearingHarmonic2, BearingHarmonic2, kAzimuthBit,
       Summary::kAmplitude, "deg", kRadToDeg},
      {kTestAzimuthRangeSlope, AzimuthRangeSlope, kAzimuthBit, Summary::kSingle,
       "deg/km", kRadToDeg},
      {kTestAzimuthDrift, AzimuthTimeDrift, kAzimuthBit, Summary::kSingle,
       "deg/min", kRadToDeg},
      {kTestAzimuthElevation, AzimuthElevation, kAzimuthBit, Summary::kSingle,
       "deg/deg", 1.0},
      {kTestElevationHarmonic1, ElevationBearingHarmonic1, kElevationBit,
       Summary::kAmplitude, "deg", kRadToDeg},
      {kTestRangeOffset, RangeOffset, kRangeBit, Summary::kSingle, "m", 1.0},
      {kTestRangeScale, RangeScale, kRangeBit, Summary::kSingle, "m/km", 1.0},
      {kTestClockOffset, ClockOffset, kRangeBit | kAzimuthBit | kElevationBit,
       Summary::kSingle, "s", 1.0},
      {kTestHeightChange, HeightChange, kRangeBit, Summary::kHeight, "m", 1.0},
  }};
  return tests;
}

// Why `test` does not apply to a radar with this setup ("" when it does).
std::string NotApplicable(const EffectTest& test, const TestSetup& s) {
  const std::string name = test.name;
  if ((name == kTestAzimuthElevation || name == kTestElevationHarmonic1) &&
      !s.radar_has_elevation) {
    return "2D radar: no elevation";
  }
  if (name == kTestRangeOffset && s.estimate_range_bias)
    return "range bias estimated (--estimate_range_bias)";
  if (name == kTestClockOffset && s.estimate_time_offset)
    return "clock offset estimated (--estimate_time_offset)";
  if (name == kTestBearingHarmonic1 && s.modelled[kHarmonic1Cos])
    return "modelled (--azimuth_model=harmonic)";
  if (name == kTestBearingHarmonic2 && s.modelled[kHarmonic2Cos])
    return "modelled (--azimuth_model=harmonic2)";
  if (name == kTestAzimuthRangeSlope && s.modelled[kRangeSlope])
    return "modelled (--azimuth_model=range)";
  if ((name == kTestAzimuthElevation || name == kTestElevationHarmonic1) &&
      s.modelled[kTiltEast])
    return "modelled (--azimuth_model=tilt)";
  if (name == kTestHeightChange && s.knot_dim == 3)
    return "3D knots: the height is estimated at every knot";
  return "";
}

// The reported effect of a test from its coefficients (SI units) and their
// covariance: the amplitude of a harmonic, the one coefficient, or the largest
// deviation of the fitted height series dh(t); each with its 1-sigma by the
// delta method.
void SummarizeEffect(const EffectTest& spec, const TestSetup& setup,
                     const Eigen::VectorXd& theta, const Eigen::MatrixXd& cov,
                     DiagnosticTest* out) {
  const double scale = spec.unit_scale;
  for (int j = 0; j < theta.size(); ++j) {
    out->coefficients.push_back(theta(j) * scale);
    out->coefficient_sigmas.push_back(std::sqrt(std::max(cov(j, j), 0.0)) *
                                      scale);
  }
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(theta.size());
  double value = theta(0);
  if (spec.summary == Summary::kAmplitude) {
    value = std::hypot(theta(0), theta(1));
    gradient(0) = value > 0.0 ? theta(0) / value : 1.0;
    gradient(1) = value > 0.0 ? theta(1) / value : 0.0;
  } else if (spec.summary == Summary::kSingle) {
    gradient(0) = 1.0;
  } else {  // the series at the flight time where it strays furthest
    Geometry g;
    g.d_range = Eigen::Vector3d::UnitZ();
    value = 0.0;
    for (int i = 0; i <= 200; ++i) {
      g.phase = -1.0 + i / 100.0;
      double values[kComponents][kMaxRadarColumns] = {};
      Regressors x{values};
      const int columns = HeightChange(setup, g, &x);
      Eigen::VectorXd basis(columns);
      for (int j = 0; j < columns; ++j) basis(j) = values[kRange][j];
      const double deviation = basis.dot(theta);
      if (std::abs(deviation) >= std::abs(value)) {
        value = deviation;
        gradient = basis;
      }
    }
  }
  out->effect = value * scale;
  out->effect_sigma =
      std::sqrt(std::max(gradient.dot(cov * gradient), 0.0)) * scale;
}

// ---- The linearised fit. ---------------------------------------------------

// Where every column of the linearised fit sits, and which radar tests what.
// Columns: the knots (banded, knot_dim per knot), the radar unknowns the fit
// estimated ("globals": height, biases, range biases, clock offsets), and per
// tested radar a block of test regressors.
struct Layout {
  int knot_dim = 2;
  int num_knot_columns = 0;
  int height = -1;  // global index; -1: held fixed
  std::vector<int> bias, range_bias, time_offset;  // per radar; -1: none
  int num_globals = 0;
  std::vector<int> inliers;  // per radar
  // Per log row: the first bracketing knot and the weight of the second.
  std::vector<int> knot;
  std::vector<double> alpha;
  std::vector<std::vector<int>> measurements;  // per radar: its log rows
  std::vector<TestSetup> setups;               // per radar
  std::vector<std::vector<int>> tests;         // per radar: into EffectTests()
  std::vector<std::vector<int>> offsets;       // per radar: first block column
  std::vector<int> block_size;                 // per radar
  std::vector<int> block_offset;               // per radar: first test column
  // The drone's height change is one effect of the flight: its columns (after
  // every radar's block) carry all 2D radars' range rows.
  int height_offset = -1;  // -1: not tested (3D knots)
  int height_size = 0;
  TestSetup height_setup;
  // A height held fixed (or at its bound) is wrong by a constant whose
  // effect on the slant range is not linear in it and so differs by antenna
  // height: once the height change is found, each radar's own P0 column
  // (after the height's) is allowed for too, not tested.
  std::vector<int> height_slot;  // per radar, -1: none
  int height_gain_offset = -1;
  int num_height_slots = 0;
  int num_test_columns = 0;  // m
};

// One whitened component row of the linearised fit.
struct Row {
  int radar = -1;
  int component = kRange;
  bool inlier = true;
  double y = 0.0;       // residual, measured - modelled, whitened
  int knot_column = 0;  // first column of the first bracketing knot
  int knot_width = 0;   // 2 knot_dim
  double jk[6] = {};    // d(model)/d(knot coordinates), whitened
  int num_globals = 0;
  int global[3] = {};
  double jg[3] = {};
  // The test regressors, whitened: the nonzero ones, by test column (only
  // in rows made with tests), num_x of them from x_first in the Diagnoser's
  // pool (RowRegressors while a row is made).
  int num_x = 0;
  size_t x_first = 0;
};

// A row's test regressors while it is made, before they go to the pool.
struct RowRegressors {
  int column[kMaxRadarColumns];
  double value[kMaxRadarColumns];
};

// The information J^T J of the fit's unknowns from a set of rows, each
// weighted, and the gradient J^T y: knots (band), knot x global, global.
struct NuisanceInformation {
  BandMatrix knots;
  KnotRows knot_global;
  Eigen::MatrixXd global;
  // With the priors' part, the gradient of the rows' least squares at the
  // fit; the outliers' pull on the fit leaves it nonzero.
  Eigen::VectorXd knot_gradient, global_gradient;

  NuisanceInformation() : knots(0, 0) {}
  explicit NuisanceInformation(const Layout& l)
      : knots(l.num_knot_columns, 2 * l.knot_dim),
        knot_global(KnotRows::Zero(l.num_knot_columns, l.num_globals)),
        global(Eigen::MatrixXd::Zero(l.num_globals, l.num_globals)),
        knot_gradient(Eigen::VectorXd::Zero(l.num_knot_columns)),
        global_gradient(Eigen::VectorXd::Zero(l.num_globals)) {}

  // This += scale * other.
  void Add(const NuisanceInformation& other, double scale) {
    knots.AddScaled(other.knots, scale);
    knot_global += scale * other.knot_global;
    global += scale * other.global;
    knot_gradient += scale * other.knot_gradient;
    global_gradient += scale * other.global_gradient;
  }

  void Add(const Row& row, double weight) {
    const int kc = row.knot_column;
    for (int p = 0; p < row.knot_width; ++p) {
      const double wp = weight * row.jk[p];
      knot_gradient(kc + p) += wp * row.y;
      for (int q = 0; q <= p; ++q) knots.at(kc + p, kc + q) += wp * row.jk[q];
      for (int e = 0; e < row.num_globals; ++e)
        knot_global(kc + p, row.global[e]) += wp * row.jg[e];
    }
    for (int e = 0; e < row.num_globals; ++e) {
      global_gradient(row.global[e]) += weight * row.jg[e] * row.y;
      for (int f = 0; f < row.num_globals; ++f)
        global(row.global[e], row.global[f]) += weight * row.jg[e] * row.jg[f];
    }
  }
};

// The fit's information H = [A B; B^T C] (A: knots, banded) factored by
// blocks, A = F F^T and the Schur complement S = C - B^T A^-1 B = L L^T: solves
// with H and each row's leverage j^T H^-1 j.
struct Elimination {
  BandMatrix factor;  // F
  KnotRows y_b;       // A^-1 B
  Eigen::LLT<Eigen::MatrixXd> s_llt;
  BandMatrix a_inverse_band;  // A^-1 within the band
  KnotRows y_tilde;           // A^-1 B L^-T
  Eigen::MatrixXd l_inverse;  // L^-1

  // False when H is not positive definite.
  bool Compute(const NuisanceInformation& h) {
    factor = h.knots;
    if (!factor.Factor()) return false;
    y_b = h.knot_global;
    factor.Solve(&y_b);
    s_llt.compute(h.global - h.knot_global.transpose() * y_b);
    if (s_llt.info() != Eigen::Success) return false;
    const Eigen::MatrixXd l = s_llt.matrixL();
    l_inverse = l.triangularView<Eigen::Lower>().solve(
        Eigen::MatrixXd::Identity(l.rows(), l.cols()));
    y_tilde = y_b * l_inverse.transpose();
    a_inverse_band = factor.InverseBand();
    return true;
  }

  // [u; v] = H^-1 [u; v] by blocks: v = S^-1 (v - (A^-1 B)^T u),
  // u = A^-1 u - A^-1 B v.
  void Solve(KnotRows* u, Eigen::MatrixXd* v) const {
    *v = s_llt.solve(*v - y_b.transpose() * *u);
    factor.Solve(u);
    *u -= y_b * *v;
  }

  // j^T H^-1 j of each of rows [first, last), which share their knot
  // interval: the knot part through A^-1's band, the rest through S as |q|^2,
  // q = (A^-1 B L^-T)^T j_knot - L^-1 j_global. The knot parts of all the
  // rows' q are one product of the interval's rows of A^-1 B L^-T with `jk`
  // (the rows' knot Jacobians by column); the global parts come from columns
  // of L^-1 (lower triangular: column f from row f). `q` is scratch.
  void Leverages(const Row* first, const Row* last, const Eigen::MatrixXd& jk,
                 Eigen::MatrixXd* q, double* h) const {
    using RowMajor =
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const int kc = first->knot_column, width = first->knot_width;
    const int count = static_cast<int>(last - first);
    const int n = static_cast<int>(l_inverse.rows());
    const Eigen::Map<const RowMajor> y(
        y_tilde.data() + static_cast<size_t>(kc) * n, width, n);
    q->noalias() = y.transpose() * jk;
    for (int i = 0; i < count; ++i) {
      const Row& row = first[i];
      double value = 0.0;
      for (int p = 0; p < width; ++p) {
        value += row.jk[p] * row.jk[p] * a_inverse_band.at(kc + p, kc + p);
        for (int r = 0; r < p; ++r)
          value +=
              2.0 * row.jk[p] * row.jk[r] * a_inverse_band.at(kc + p, kc + r);
      }
      double* qi = q->col(i).data();
      for (int f = 0; f < row.num_globals; ++f) {
        const int g = row.global[f];
        const double* l = l_inverse.data() + static_cast<size_t>(g) * n;
        const double j = row.jg[f];
        for (int e = g; e < n; ++e) qi[e] -= l[e] * j;
      }
      h[i] = value + q->col(i).squaredNorm();
    }
  }
};

// Every test's regressors against the fit's unknowns, summed over the rows
// twice: plainly, and with each row's sandwich weight (the "S-weighted" sums).
// J^T X has the plain sums in its first m columns and the weighted ones in the
// last m (knot and global rows), so that one product with Z serves both;
// X^T X likewise in `test` and `test_s`; X^T y plainly.
struct TestInformation {
  int m = 0;
  KnotRows knot_test;
  Eigen::MatrixXd global_test, test, test_s;
  Eigen::VectorXd score;

  TestInformation() = default;
  explicit TestInformation(const Layout& l)
      : m(l.num_test_columns),
        knot_test(KnotRows::Zero(l.num_knot_columns, 2 * m)),
        global_test(Eigen::MatrixXd::Zero(l.num_globals, 2 * m)),
        test(Eigen::MatrixXd::Zero(m, m)),
        test_s(Eigen::MatrixXd::Zero(m, m)),
        score(Eigen::VectorXd::Zero(m)) {}

  // X^T X is summed on the triangle of x_column order (a row's columns
  // increase) and mirrored by Symmetric().
  // `x_column` and `x_value` are the row's regressors (its num_x of them).
  void Add(const Row& row, const int* x_column, const double* x_value,
           double weight) {
    const int stride = static_cast<int>(knot_test.cols());
    double* knot_rows = knot_test.data() + row.knot_column * stride;
    for (int a = 0; a < row.num_x; ++a) {
      const int j = x_column[a];
      const double x = x_value[a], xs = weight * x_value[a];
      for (int p = 0; p < row.knot_width; ++p) {
        double* entry = knot_rows + p * stride + j;
        entry[0] += x * row.jk[p];
        entry[m] += xs * row.jk[p];
      }
      for (int e = 0; e < row.num_globals; ++e) {
        global_test(row.global[e], j) += x * row.jg[e];
        global_test(row.global[e], m + j) += xs * row.jg[e];
      }
      for (int b = 0; b <= a; ++b) {
        test(x_column[b], j) += x * x_value[b];
        test_s(x_column[b], j) += xs * x_value[b];
      }
      score(j) += x * row.y;
    }
  }

  // The full X^T X from its summed triangles.
  void Symmetric() {
    test.triangularView<Eigen::StrictlyLower>() = test.transpose();
    test_s.triangularView<Eigen::StrictlyLower>() = test_s.transpose();
  }
};

// Entries (rows, cols) of a matrix, and entries `rows` of a vector.
Eigen::MatrixXd Gather(const Eigen::MatrixXd& m, const std::vector<int>& rows,
                       const std::vector<int>& cols) {
  Eigen::MatrixXd out(rows.size(), cols.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t j = 0; j < cols.size(); ++j) out(i, j) = m(rows[i], cols[j]);
  }
  return out;
}

Eigen::VectorXd Gather(const Eigen::VectorXd& v, const std::vector<int>& rows) {
  Eigen::VectorXd out(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) out(i) = v(rows[i]);
  return out;
}

// The tests' projection onto what the fit leaves free, over the m test
// columns X, with J the fit's Jacobian and H its information:
//   M = X^T X - X^T J H^-1 J^T X,
//   V = X_S^T X - C - C^T + Z^T H_S Z  (the score's sandwich variance),
// where Z = H^-1 J^T X, C = X_S^T J Z and the subscript S marks the rows'
// sandwich weights. The tests read M and V only at the columns of the effects
// they weigh, mostly one radar's: entries are computed when first asked for,
// by the block of the columns asked for, so that a network of n radars costs
// n blocks rather than the n^2 of the full matrices.
class TestProjection {
 public:
  // `group` gives each test column's group (its radar's, the flight's), whose
  // columns are computed together.
  void Set(TestInformation sums, NuisanceInformation h_s, KnotRows z_knot,
           Eigen::MatrixXd z_global, const std::vector<int>& group) {
    groups_.clear();
    group_of_.assign(group.size(), -1);
    std::map<int, int> index;
    for (size_t j = 0; j < group.size(); ++j) {
      if (group[j] < 0) continue;
      const auto [it, inserted] = index.try_emplace(group[j], groups_.size());
      if (inserted) groups_.emplace_back();
      groups_[it->second].push_back(static_cast<int>(j));
      group_of_[j] = it->second;
    }
    sums_ = std::move(sums);
    h_s_ = std::move(h_s);
    z_knot_ = std::move(z_knot);
    z_global_ = std::move(z_global);
    const int m = sums_.m;
    m_.setZero(m, m);
    v_.setZero(m, m);
    done_.assign(static_cast<size_t>(m) * m, 0);
  }

  // M and V at (rows, cols).
  Eigen::MatrixXd M(const std::vector<int>& rows,
                    const std::vector<int>& cols) const {
    return At(m_, rows, cols);
  }
  Eigen::MatrixXd V(const std::vector<int>& rows,
                    const std::vector<int>& cols) const {
    return At(v_, rows, cols);
  }

 private:
  Eigen::MatrixXd At(const Eigen::MatrixXd& full, const std::vector<int>& rows,
                     const std::vector<int>& cols) const {
    std::vector<int> all = rows;
    all.insert(all.end(), cols.begin(), cols.end());
    Compute(all);
    return Gather(full, rows, cols);
  }
  bool Done(int i, int j) const {
    return done_[static_cast<size_t>(i) * sums_.m + j] != 0;
  }

  // Every entry of M and V among `asked` (test columns, repeats allowed) and
  // the rest of their groups: the rows N of those with an entry missing,
  // against all of them (S).
  void Compute(std::vector<int> asked) const {
    for (size_t a = 0, n = asked.size(); a < n; ++a) {
      const int g = group_of_[asked[a]];
      if (g >= 0)
        asked.insert(asked.end(), groups_[g].begin(), groups_[g].end());
    }
    std::sort(asked.begin(), asked.end());
    asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
    std::vector<int> missing;
    for (int i : asked) {
      for (int j : asked) {
        if (Done(i, j)) continue;
        missing.push_back(i);
        break;
      }
    }
    if (missing.empty()) return;
    const int m = sums_.m;
    const std::vector<int>& n = missing;
    const std::vector<int>& s = asked;
    const bool same = n.size() == s.size();  // N = S
    // By column, knot rows over global rows: X^T J plain (U) and weighted
    // (W), Z, and H_S Z. The knot rows (tens of MB for a long flight, row
    // major) are read once, row by row, not once per column.
    const auto stacked = [&](const KnotRows& knot,
                             const Eigen::MatrixXd& global, int offset,
                             const std::vector<int>& cols) {
      const Eigen::Index nk = knot.rows();
      Eigen::MatrixXd out(nk + global.rows(), cols.size());
      for (Eigen::Index r = 0; r < nk; ++r) {
        const double* row = knot.data() + r * knot.cols() + offset;
        for (size_t j = 0; j < cols.size(); ++j) out(r, j) = row[cols[j]];
      }
      for (size_t j = 0; j < cols.size(); ++j)
        out.col(j).tail(global.rows()) = global.col(offset + cols[j]);
      return out;
    };
    const Eigen::MatrixXd u_s =
        stacked(sums_.knot_test, sums_.global_test, 0, s);
    const Eigen::MatrixXd w_s =
        stacked(sums_.knot_test, sums_.global_test, m, s);
    const Eigen::MatrixXd z_s = stacked(z_knot_, z_global_, 0, s);
    const Eigen::Index nk = z_knot_.rows();
    Eigen::MatrixXd hz_s(z_s.rows(), z_s.cols());
    const KnotRows z_knot_s = z_s.topRows(nk);
    const auto zg_s = z_s.bottomRows(z_s.rows() - nk);
    hz_s.topRows(nk) = h_s_.knots.Multiply(z_knot_s) + h_s_.knot_global * zg_s;
    hz_s.bottomRows(zg_s.rows()) =
        h_s_.knot_global.transpose() * z_knot_s + h_s_.global * zg_s;
    // x_N^T y_S + y_N^T x_S: each product with its mirror (the (j, i) entry's),
    // so that M and V are symmetric to the last bit.
    std::vector<int> in_s;  // N's columns among S's
    for (size_t a = 0, k = 0; a < n.size(); ++a) {
      while (s[k] != n[a]) ++k;
      in_s.push_back(static_cast<int>(k));
    }
    const auto mirrored = [&](const Eigen::MatrixXd& x_s,
                              const Eigen::MatrixXd& y_s) -> Eigen::MatrixXd {
      if (same) {
        const Eigen::MatrixXd p = x_s.transpose() * y_s;
        return p + p.transpose();
      }
      const Eigen::MatrixXd x_n = x_s(Eigen::all, in_s);
      const Eigen::MatrixXd y_n = y_s(Eigen::all, in_s);
      return x_n.transpose() * y_s + y_n.transpose() * x_s;
    };
    const Eigen::MatrixXd u = mirrored(u_s, z_s);   // 2 X^T J Z
    const Eigen::MatrixXd c = mirrored(w_s, z_s);   // C + C^T
    const Eigen::MatrixXd q = mirrored(z_s, hz_s);  // 2 Z^T H_S Z
    for (size_t a = 0; a < n.size(); ++a) {
      for (size_t k = 0; k < s.size(); ++k) {
        const int i = n[a], j = s[k];
        if (Done(i, j)) continue;
        const double mv = sums_.test(i, j) - 0.5 * u(a, k);
        const double vv = sums_.test_s(i, j) - c(a, k) + 0.5 * q(a, k);
        m_(i, j) = m_(j, i) = mv;
        v_(i, j) = v_(j, i) = vv;
        done_[static_cast<size_t>(i) * m + j] = 1;
        done_[static_cast<size_t>(j) * m + i] = 1;
      }
    }
  }

  TestInformation sums_;
  NuisanceInformation h_s_;
  KnotRows z_knot_;           // H^-1 J^T X, knot rows
  Eigen::MatrixXd z_global_;  // and global rows
  mutable Eigen::MatrixXd m_, v_;
  mutable std::vector<char> done_;        // m x m, row by row
  std::vector<std::vector<int>> groups_;  // their columns
  std::vector<int> group_of_;             // per column, -1: none
};

// Per radar and component: the residual sums the tests need.
struct ComponentStats {
  int inliers = 0;
  double sum_y2 = 0.0;         // inlier residuals squared, whitened
  double dof = 0.0;            // their expected sum under unit noise
  std::vector<double> series;  // inlier residuals in time order
  // Sigma test: leverage-standardised residuals within the truncation.
  int sigma_count = 0;
  double sigma_sum_u2 = 0.0;
  // Results.
  double variance = 1.0;   // sum_y2 / dof
  double inflation = 1.0;  // for autocorrelation
  double lag1 = kNaN;
  // Var(sum of squares) grows by 1 + 2 sum_k rho_k^2 for correlated normals.
  double square_inflation = 1.0;
};

// One tested effect of one radar and its columns among all test columns.
struct Effect {
  int radar = -1;  // -1: the flight's (the height change)
  int test = -1;   // into EffectTests()
  std::vector<int> columns;
  // Columns allowed for with this effect once it is found, not tested.
  std::vector<int> also_given;
};

// The diagnostics of one fit in passes over its rows: the information of the
// fit's unknowns and its elimination; each row's leverage, each radar
// component's residual variance and autocorrelation; then every radar's test
// regressors, their projection and sandwich, the tests and the selection of
// the effects that are there.
class Diagnoser {
 public:
  Diagnoser(const FitForDiagnostics& fit, const DiagnosticsOptions& options)
      : fit_(fit), options_(options) {}

  std::vector<RadarDiagnostics> Run();

 private:
  int num_radars() const {
    return static_cast<int>(fit_.log->network.radars.size());
  }
  void PlanLayout();
  void PlanHeightEffect();
  bool MakeGeometry(int i, Geometry* g) const;
  int MakeRows(int i, bool with_tests, Row* rows,
               RowRegressors* regressors) const;
  void MakeAllRows();
  void AddPriors(NuisanceInformation* info) const;
  void AddTelemetryPriors(NuisanceInformation* info) const;
  bool Eliminate(const NuisanceInformation& rows,
                 const NuisanceInformation& priors);
  double Footprint(const Row& row, const Eigen::VectorXd& knot_part,
                   const Eigen::VectorXd& global_part) const;
  void MeasureResiduals();
  void MeasureResidual(const Row& row, double h, double h_step);
  void FinishComponents();
  void ProjectTests();
  bool ScoreTest(const Effect& effect, const std::vector<int>& given,
                 double* stat, double* dof2, double* p) const;
  DiagnosticTest MarginalTest(const Effect& effect) const;
  const TestSetup& Setup(const Effect& effect) const {
    return effect.radar >= 0 ? layout_.setups[effect.radar]
                             : layout_.height_setup;
  }
  std::vector<int> SelectEffects(std::vector<DiagnosticTest>* results) const;
  std::vector<int> ColumnsOf(const std::vector<int>& set, int skip) const;
  void Prune(std::vector<int>* selected) const;
  void JointEffects(const std::vector<int>& selected,
                    std::vector<DiagnosticTest>* results) const;
  void SigmaTests(int r, RadarDiagnostics* d) const;
  void Report(const std::vector<DiagnosticTest>& results,
              std::vector<RadarDiagnostics>* diagnostics) const;

  const FitForDiagnostics& fit_;
  const DiagnosticsOptions& options_;
  double t0_ = 0.0, t1_ = 1.0;  // flight time span
  Layout layout_;
  std::vector<Effect> effects_;
  // After Eliminate, with H = [A B; B^T C] the fit's information (A: knots)
  // and S = C - B^T A^-1 B = L L^T:
  Elimination inverse_;  // H
  // H(t) = G + t Lambda (G: the rows', Lambda: the priors' information) at
  // t = 1 + kPriorStep: the priors' share of each leverage, -dh/dt.
  Elimination stepped_;
  // The Newton step H^-1 G from the fit to the optimum of its inlier rows
  // (the outliers' pull removed), knot and global parts.
  Eigen::VectorXd delta_knot_, delta_global_;
  Eigen::VectorXd knot_gradient_, global_gradient_;  // G
  // Over all test columns: the efficient score g = X^T y - Z^T G
  // (Z = H^-1 J^T X), and M and its variance V as the tests ask for them.
  TestProjection projection_;
  Eigen::VectorXd g_;
  std::vector<std::array<ComponentStats, kComponents>> stats_;
  // Every component row of the fit, made once (with the test regressors) and
  // read by each pass; the rows' regressors, each row's run in turn.
  std::vector<Row> rows_;
  std::vector<int> x_columns_;
  std::vector<double> x_values_;
};

void Diagnoser::PlanLayout() {
  const FlightLog& log = *fit_.log;
  const int n = num_radars();
  Layout& l = layout_;
  l = Layout();
  l.knot_dim = fit_.knot_dim;
  l.num_knot_columns = fit_.grid->count * fit_.knot_dim;
  l.inliers.assign(n, 0);
  l.measurements.assign(n, {});
  l.setups.assign(n, TestSetup());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const ResidualRecord& rec = (*fit_.residuals)[i];
    const Measurement& m = log.measurements[i];
    l.measurements[m.radar].push_back(static_cast<int>(i));
    const KnotGrid& grid = *fit_.grid;
    l.knot.push_back(grid.Bracket(m.time_s));
    l.alpha.push_back(
        (m.time_s - fit_.time_offsets_s[m.radar] - grid.Time(l.knot.back())) /
        grid.interval_s);
    if (m.HasElevation()) l.setups[m.radar].radar_has_elevation = true;
    if (!rec.outlier && !rec.excluded && std::isfinite(rec.range_residual_m))
      ++l.inliers[m.radar];
  }
  if (fit_.knot_dim == 2 && fit_.height_free) l.height = l.num_globals++;
  auto globals = [&](auto estimated, std::vector<int>* index) {
    index->assign(n, -1);
    for (int r = 0; r < n; ++r) {
      if (estimated(r) && l.inliers[r] > 0) (*index)[r] = l.num_globals++;
    }
  };
  const BatchModel& model = fit_.model;
  globals([](int) { return true; }, &l.bias);
  globals([&](int r) { return model.EstimatesRangeBias(r); }, &l.range_bias);
  globals([&](int r) { return model.EstimatesTimeOffset(r); }, &l.time_offset);
  l.tests.assign(n, {});
  l.offsets.assign(n, {});
  for (int r = 0; r < n; ++r) {
    TestSetup& setup = l.setups[r];
    setup.knot_dim = fit_.knot_dim;
    setup.height_free = fit_.height_free;
    setup.height_order = options_.height_change_order;
    setup.estimate_range_bias = model.EstimatesRangeBias(r);
    setup.estimate_time_offset = model.EstimatesTimeOffset(r);
    setup.modelled = fit_.model.AzimuthTermsOf(r);
    int size = 0;
    if (l.inliers[r] >= options_.min_residuals) {
      for (size_t t = 0; t < EffectTests().size(); ++t) {
        if (!NotApplicable(EffectTests()[t], setup).empty() ||
            EffectTests()[t].regressors == HeightChange) {
          continue;
        }
        double unused[kComponents][kMaxRadarColumns];
        Regressors counting{unused};
        l.tests[r].push_back(static_cast<int>(t));
        l.offsets[r].push_back(size);
        size += EffectTests()[t].regressors(setup, Geometry(), &counting);
      }
    }
    l.block_size.push_back(size);
    l.block_offset.push_back(l.num_test_columns);
    for (size_t k = 0; k < l.tests[r].size(); ++k) {
      Effect effect;
      effect.radar = r;
      effect.test = l.tests[r][k];
      const int end = k + 1 < l.tests[r].size() ? l.offsets[r][k + 1] : size;
      for (int j = l.offsets[r][k]; j < end; ++j)
        effect.columns.push_back(l.num_test_columns + j);
      effects_.push_back(effect);
    }
    l.num_test_columns += size;
  }
  PlanHeightEffect();
}

void Diagnoser::PlanHeightEffect() {
  Layout& l = layout_;
  l.height_setup.knot_dim = fit_.knot_dim;
  l.height_setup.height_free = fit_.height_free;
  l.height_setup.height_order = options_.height_change_order;
  if (fit_.knot_dim != 2 || l.num_test_columns == 0) return;
  double unused[kComponents][kMaxRadarColumns];
  Regressors counting{unused};
  l.height_offset = l.num_test_columns;
  l.height_size = HeightChange(l.height_setup, Geometry(), &counting);
  l.height_slot.assign(num_radars(), -1);
  Effect effect;
  effect.test =
      static_cast<int>(std::find_if(EffectTests().begin(), EffectTests().end(),
                                    [](const EffectTest& t) {
                                      return t.regressors == HeightChange;
                                    }) -
                       EffectTests().begin());
  for (int j = 0; j < l.height_size; ++j)
    effect.columns.push_back(l.height_offset + j);
  l.num_test_columns += l.height_size;
  if (!fit_.height_free) {
    l.height_gain_offset = l.num_test_columns;
    for (int r = 0; r < num_radars(); ++r) {
      if (l.inliers[r] == 0) continue;
      l.height_slot[r] = l.num_height_slots++;
      effect.also_given.push_back(l.num_test_columns++);
    }
  }
  effects_.push_back(effect);
}

bool Diagnoser::MakeGeometry(int i, Geometry* g) const {
  const Measurement& m = fit_.log->measurements[i];
  g->radar = m.radar;
  g->knot = layout_.knot[i];
  g->alpha = layout_.alpha[i];
  const Eigen::Vector3d& a = fit_.knots[g->knot];
  const Eigen::Vector3d& b = fit_.knots[g->knot + 1];
  const Eigen::Vector3d velocity = (b - a) / fit_.grid->interval_s;
  g->los = (1.0 - g->alpha) * a + g->alpha * b -
           fit_.log->network.radars[m.radar].position_enu_m;
  const Eigen::Vector3d& d = g->los;
  const double horizontal2 = d.x() * d.x() + d.y() * d.y();
  const double horizontal = std::sqrt(horizontal2);
  g->range_m = d.norm();
  if (!(horizontal > 1e-6) || !std::isfinite(g->range_m)) return false;
  const double range2 = g->range_m * g->range_m;
  g->cos_bearing = d.y() / horizontal;
  g->sin_bearing = d.x() / horizontal;
  g->has_elevation = m.HasElevation();
  if (g->has_elevation) g->elevation_rad = std::atan2(d.z(), horizontal);
  g->d_range = d / g->range_m;
  g->d_azimuth = Eigen::Vector3d(d.y() / horizontal2, -d.x() / horizontal2, 0);
  g->d_elevation = Eigen::Vector3d(-d.z() * d.x() / (horizontal * range2),
                                   -d.z() * d.y() / (horizontal * range2),
                                   horizontal / range2);
  g->range_rate = g->d_range.dot(velocity);
  g->azimuth_rate = g->d_azimuth.dot(velocity);
  g->elevation_rate = g->d_elevation.dot(velocity);
  g->phase = 2.0 * (m.time_s - t0_) / (t1_ - t0_) - 1.0;
  g->minutes = (m.time_s - 0.5 * (t0_ + t1_)) / 60.0;
  return true;
}

// The component rows of log row i (0 when the fit left it out); the test
// regressors only `with_tests`.
int Diagnoser::MakeRows(int i, bool with_tests, Row* rows,
                        RowRegressors* regressors) const {
  const ResidualRecord& rec = (*fit_.residuals)[i];
  Geometry g;
  if (rec.excluded || !std::isfinite(rec.range_residual_m) ||
      !std::isfinite(rec.azimuth_residual_rad) || !MakeGeometry(i, &g)) {
    return 0;
  }
  const int r = g.radar;
  const Layout& l = layout_;
  if (l.bias[r] < 0) return 0;  // no inliers: not in the fit's information
  // The radar's block, then the flight's height columns and the radar's own
  // height gain (if any).
  const int own = with_tests ? l.block_size[r] : 0;
  const bool height = with_tests && l.height_offset >= 0;
  const bool gain = height && l.height_slot[r] >= 0;
  const int size = own + (height ? l.height_size : 0) + (gain ? 1 : 0);
  double x[kComponents][kMaxRadarColumns];
  if (size > 0) {
    std::fill(&x[0][0], &x[0][0] + kComponents * kMaxRadarColumns, 0.0);
    Regressors regressors{x};
    for (size_t k = 0; k < l.tests[r].size(); ++k) {
      regressors.offset = l.offsets[r][k];
      EffectTests()[l.tests[r][k]].regressors(l.setups[r], g, &regressors);
    }
    regressors.offset = own;
    if (height) HeightChange(l.height_setup, g, &regressors);
    if (gain) x[kRange][size - 1] = g.d_range.z();
  }
  const NoiseSigmas& sigma = fit_.sigmas[r];
  const int num_components = g.has_elevation ? 3 : 2;
  const Eigen::Vector3d* gradient[3] = {&g.d_range, &g.d_azimuth,
                                        &g.d_elevation};
  const double residual[3] = {rec.range_residual_m, rec.azimuth_residual_rad,
                              rec.elevation_residual_rad};
  const double sigmas[3] = {sigma.range_m, sigma.azimuth_rad,
                            sigma.elevation_rad};
  const double rate[3] = {g.range_rate, g.azimuth_rate, g.elevation_rate};
  for (int c = 0; c < num_components; ++c) {
    Row& row = rows[c];
    row.num_globals = 0;
    const double w = 1.0 / sigmas[c];
    row.radar = r;
    row.component = c;
    row.inlier = !rec.outlier;
    row.y = residual[c] * w;
    row.knot_column = g.knot * l.knot_dim;
    row.knot_width = 2 * l.knot_dim;
    for (int q = 0; q < l.knot_dim; ++q) {
      row.jk[q] = (1.0 - g.alpha) * (*gradient[c])[q] * w;
      row.jk[l.knot_dim + q] = g.alpha * (*gradient[c])[q] * w;
    }
    auto add_global = [&row](int index, double value) {
      if (index >= 0 && value != 0.0) {
        row.global[row.num_globals] = index;
        row.jg[row.num_globals++] = value;
      }
    };
    if (c == kRange) add_global(l.height, g.d_range.z() * w);
    if (c == kRange) add_global(l.range_bias[r], w);
    if (c == kAzimuth) add_global(l.bias[r], w);
    add_global(l.time_offset[r], -rate[c] * w);
    row.num_x = 0;
    for (int j = 0; j < size; ++j) {
      if (x[c][j] == 0.0) continue;
      regressors[c].column[row.num_x] =
          j < own                   ? l.block_offset[r] + j
          : j < own + l.height_size ? l.height_offset + (j - own)
                                    : l.height_gain_offset + l.height_slot[r];
      regressors[c].value[row.num_x++] = x[c][j] * w;
    }
  }
  return num_components;
}

void Diagnoser::MakeAllRows() {
  const size_t n = fit_.log->measurements.size();
  rows_.clear();
  rows_.reserve(2 * n);
  x_columns_.clear();
  x_values_.clear();
  Row rows[kComponents];
  RowRegressors regressors[kComponents];
  for (size_t i = 0; i < n; ++i) {
    const int count = MakeRows(static_cast<int>(i), true, rows, regressors);
    for (int c = 0; c < count; ++c) {
      rows[c].x_first = x_columns_.size();
      x_columns_.insert(x_columns_.end(), regressors[c].column,
                        regressors[c].column + rows[c].num_x);
      x_values_.insert(x_values_.end(), regressors[c].value,
                       regressors[c].value + rows[c].num_x);
      rows_.push_back(rows[c]);
    }
  }
  // Grown by doubling: up to half of each is spare, and the passes to come
  // allocate as much again.
  x_columns_.shrink_to_fit();
  x_values_.shrink_to_fit();
}

// The drone log's fixes (estimators/telemetry.h) as priors on the knots
// (and a 2D fit's height), at the fitted clock and position offsets, which
// the linearised fit holds fixed.
void Diagnoser::AddTelemetryPriors(NuisanceInformation* info) const {
  if (fit_.telemetry == nullptr) return;
  const double* x = fit_.telemetry;
  const int dim = layout_.knot_dim;
  for (const TelemetryRow& row :
       TelemetryRows(fit_.log->telemetry, *fit_.grid, x)) {
    const int a = row.knot_a;
    const double w[2] = {1.0 - row.weight_b, row.weight_b};
    for (int c = 0; c < 3; ++c) {
      const double s = row.sigma_m[c];
      const double model =
          (c < dim ? w[0] * fit_.knots[a][c] + w[1] * fit_.knots[a + 1][c]
                   : fit_.knots[a][c]) +
          x[1 + c];
      const double r = (model - row.fix->position_enu_m[c]) / s;
      if (c == dim) {  // 2D knots: the up axis measures the height
        if (layout_.height < 0) continue;
        info->global(layout_.height, layout_.height) += 1.0 / (s * s);
        info->global_gradient(layout_.height) -= r / s;
        continue;
      }
      const int column[2] = {a * dim + c, (a + 1) * dim + c};
      for (int p = 0; p < 2; ++p) {
        info->knot_gradient(column[p]) -= w[p] / s * r;
        for (int q = 0; q <= p; ++q)
          info->knots.at(column[p], column[q]) += w[p] * w[q] / (s * s);
      }
    }
  }
}

// The fit's priors, as rows of the linearised problem: their information and
// their part of the gradient, -j r for each prior residual r at the fit.
void Diagnoser::AddPriors(NuisanceInformation* info) const {
  const KnotGrid& grid = *fit_.grid;
  const BatchModel& model = fit_.model;
  const int dim = layout_.knot_dim;
  // The motion prior over knot triples of one segment, per axis, looser than
  // the fit's (DiagnosticsOptions::motion_prior_scale).
  // A height profile's vertical axis has its own sigma.
  const bool profile = HeightProfileFor(*fit_.log, model);
  auto weight = [&](int c) {
    const double sigma = profile && c == 2 ? model.vertical_motion_sigma_mps2
                                           : model.accel_sigma_mps2;
    return 1.0 / (grid.interval_s * grid.interval_s * sigma *
                  options_.motion_prior_scale);
  };
  for (int k = 1; k + 1 < grid.count; ++k) {
    if (grid.EndsSegment(k - 1) || grid.EndsSegment(k)) continue;
    for (int c = 0; c < dim; ++c) {
      const double w = weight(c);
      const double coefficient[3] = {w, -2.0 * w, w};
      double residual = 0.0;
      for (int p = 0; p < 3; ++p)
        residual += coefficient[p] * fit_.knots[k - 1 + p][c];
      for (int p = 0; p < 3; ++p) {
        const int column = (k - 1 + p) * dim + c;
        info->knot_gradient(column) -= coefficient[p] * residual;
        for (int q = 0; q <= p; ++q) {
          info->knots.at(column, (k - 1 + q) * dim + c) +=
              coefficient[p] * coefficient[q];
        }
      }
    }
  }
  AddTelemetryPriors(info);
  auto prior = [info](int index, double value, double mean, double sigma) {
    if (index < 0) return;
    info->global(index, index) += 1.0 / (sigma * sigma);
    info->global_gradient(index) -= (value - mean) / (sigma * sigma);
  };
  if (layout_.height >= 0) {
    prior(layout_.height, fit_.knots.front().z(),
          HeightPriorMean(fit_.log->network, model),
          model.height_prior_sigma_m);
  }
  double offset_sum = 0.0;
  std::vector<int> offsets;
  bool all = true;  // every tested radar estimates a clock offset
  for (int r = 0; r < num_radars(); ++r) {
    prior(layout_.range_bias[r], fit_.range_biases_m[r], 0.0,
          model.range_bias_prior_sigma_m);
    prior(layout_.time_offset[r], fit_.time_offsets_s[r], 0.0,
          model.time_offset_prior_sigma_s);
    if (layout_.time_offset[r] < 0) {
      all = all && layout_.bias[r] < 0;
      continue;
    }
    offsets.push_back(layout_.time_offset[r]);
    offset_sum += fit_.time_offsets_s[r];
  }
  // The clock offsets' mean, held at 0 (MeanClockOffsetError) when every
  // radar has one; else the radars held at 0 s are the reference.
  if (!all) return;
  const double scale = 1.0 / (offsets.size() * kMeanClockOffsetSigmaS);
  for (int a : offsets) {
    info->global_gradient(a) -= scale * scale * offset_sum;
    for (int b : offsets) info->global(a, b) += scale * scale;
  }
}

bool Diagnoser::Eliminate(const NuisanceInformation& rows,
                          const NuisanceInformation& priors) {
  NuisanceInformation h = rows;
  h.Add(priors, 1.0);
  NuisanceInformation h_step = rows;
  h_step.Add(priors, 1.0 + kPriorStep);
  if (!inverse_.Compute(h) || !stepped_.Compute(h_step)) return false;
  knot_gradient_ = h.knot_gradient;
  global_gradient_ = h.global_gradient;
  KnotRows step = h.knot_gradient;
  Eigen::MatrixXd global_step = h.global_gradient;
  inverse_.Solve(&step, &global_step);
  delta_knot_ = step.col(0);
  delta_global_ = global_step.col(0);
  return true;
}

// j^T z for a vector z over the unknowns, given by its knot and global parts.
double Diagnoser::Footprint(const Row& row, const Eigen::VectorXd& knot_part,
                            const Eigen::VectorXd& global_part) const {
  double value = 0.0;
  for (int p = 0; p < row.knot_width; ++p)
    value += row.jk[p] * knot_part(row.knot_column + p);
  for (int e = 0; e < row.num_globals; ++e)
    value += row.jg[e] * global_part(row.global[e]);
  return value;
}

// Pass 2: each residual at the inliers' optimum, its leverage, the sums of
// each radar component's variance and sigma test, and its residual series.
void Diagnoser::MeasureResiduals() {
  stats_.assign(num_radars(), {});
  Eigen::MatrixXd jk, scratch;
  std::vector<double> h, h_step;
  for (size_t first = 0; first < rows_.size();) {
    // The rows of one knot interval (time-sorted, so consecutive).
    size_t last = first + 1;
    while (last < rows_.size() &&
           rows_[last].knot_column == rows_[first].knot_column)
      ++last;
    const int count = static_cast<int>(last - first);
    const int width = rows_[first].knot_width;
    jk.resize(width, count);
    for (int i = 0; i < count; ++i) {
      for (int p = 0; p < width; ++p) jk(p, i) = rows_[first + i].jk[p];
    }
    h.resize(count);
    h_step.resize(count);
    const Row* begin = rows_.data() + first;
    const Row* end = rows_.data() + last;
    inverse_.Leverages(begin, end, jk, &scratch, h.data());
    stepped_.Leverages(begin, end, jk, &scratch, h_step.data());
    for (size_t i = first; i < last; ++i)
      MeasureResidual(rows_[i], h[i - first], h_step[i - first]);
    first = last;
  }
  FinishComponents();
}

// One residual's share of its component's sums, given its leverage h and that
// of the stepped priors.
void Diagnoser::MeasureResidual(const Row& row, double h, double h_step) {
  ComponentStats& s = stats_[row.radar][row.component];
  // A residual's variance: 1 - h fitted, 1 + h left out (h = j^T H^-1 j),
  // less the priors' share q = j^T H^-1 Lambda H^-1 j = -dh/dt: they
  // stiffen the fit but add no noise of their own (the drone flies
  // straight between turns).
  const double q = (h - h_step) / kPriorStep;
  const double expected = std::max(0.01, (row.inlier ? 1.0 - h : 1.0 + h) - q);
  const double y = row.y - Footprint(row, delta_knot_, delta_global_);
  const double u = y / std::sqrt(expected);
  if (std::abs(u) <= options_.sigma_test_truncation) {
    ++s.sigma_count;
    s.sigma_sum_u2 += u * u;
  }
  if (!row.inlier) return;
  ++s.inliers;
  s.sum_y2 += y * y;
  s.dof += expected;
  s.series.push_back(y);
}

// Each component's residual variance and its autocorrelation inflation. The
// autocorrelation is that of the residuals less their running mean over
// +-kDetrend scans, so that an unmodelled effect (slow on that scale) does not
// count as correlated noise; the mean's own -1/n is added back. The long-run
// variance factor 1 + 2 sum_k (1 - k / (L + 1)) rho_k (Bartlett) is used only
// by as much as it exceeds twice its standard error under white residuals,
// and never below 1.
void Diagnoser::FinishComponents() {
  constexpr int kDetrend = 20;
  const int lags = options_.autocorrelation_lags;
  for (auto& radar : stats_) {
    for (ComponentStats& s : radar) {
      const int n = static_cast<int>(s.series.size());
      if (n == 0 || !(s.dof > 0.0)) continue;
      s.variance = s.sum_y2 / s.dof;
      std::vector<double> prefix(n + 1, 0.0), e(n);
      for (int t = 0; t < n; ++t) prefix[t + 1] = prefix[t] + s.series[t];
      for (int t = 0; t < n; ++t) {
        const int a = std::max(0, t - kDetrend),
                  b = std::min(n, t + kDetrend + 1);
        e[t] = s.series[t] - (prefix[b] - prefix[a]) / (b - a);
      }
      std::vector<double> lag(lags + 1, 0.0);
      for (int k = 0; k <= lags; ++k) {
        for (int t = k; t < n; ++t) lag[k] += e[t] * e[t - k];
      }
      if (!(lag[0] > 0.0)) continue;
      const double mean_share = 1.0 / std::min(n, 2 * kDetrend + 1);
      double factor = 1.0, weights2 = 0.0;
      for (int k = 1; k <= lags; ++k) {
        const double weight = 1.0 - k / (lags + 1.0);
        const double rho = lag[k] / lag[0] + mean_share;
        factor += 2.0 * weight * rho;
        weights2 += weight * weight;
        s.square_inflation += 2.0 * rho * rho;
      }
      if (lags >= 1) s.lag1 = lag[1] / lag[0] + mean_share;
      const double noise = 2.0 * std::sqrt(weights2 / n);
      s.inflation = std::max(1.0, factor - 2.0 * noise);
      std::vector<double>().swap(s.series);
    }
  }
}

// Every radar's tests against the fit, in one pass over the rows with their
// regressors: with U = J^T X (knot and global rows) and Z = H^-1 U,
// M = X^T X - U^T Z, the efficient score g = X^T y - Z^T G, and the sandwich
// V = X~^T S X~ (X~ = X - J Z) from S-weighted sums (W_S, U_S, H_S):
// V = W_S - U_S^T Z - Z^T U_S + Z^T H_S Z.
void Diagnoser::ProjectTests() {
  const Layout& l = layout_;
  NuisanceInformation h_s(l);
  TestInformation sums(l);
  for (const Row& row : rows_) {
    if (!row.inlier) continue;
    const ComponentStats& s = stats_[row.radar][row.component];
    const double weight = s.variance * s.inflation;
    h_s.Add(row, weight);
    sums.Add(row, x_columns_.data() + row.x_first,
             x_values_.data() + row.x_first, weight);
  }
  sums.Symmetric();
  const int m = l.num_test_columns;
  KnotRows z_knot = sums.knot_test.leftCols(m);
  Eigen::MatrixXd z_global = sums.global_test.leftCols(m);
  inverse_.Solve(&z_knot, &z_global);
  g_ = sums.score - z_knot.transpose() * knot_gradient_ -
       z_global.transpose() * global_gradient_;
  std::vector<int> group(m, -1);  // by radar, the flight's last
  for (const Effect& effect : effects_) {
    const int owner = effect.radar >= 0 ? effect.radar : num_radars();
    for (const std::vector<int>* columns :
         {&effect.columns, &effect.also_given})
      for (int j : *columns) group[j] = owner;
  }
  projection_.Set(std::move(sums), std::move(h_s), std::move(z_knot),
                  std::move(z_global), group);
}

// x^T A^-1 x for a symmetric positive definite A; NaN when A is not (to the
// precision its scale allows).
double InverseQuadraticForm(const Eigen::MatrixXd& a,
                            const Eigen::VectorXd& x) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(a);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  if (values.size() == 0 || !(values(0) > 1e-10 * values.maxCoeff()))
    return kNaN;
  const Eigen::VectorXd projected = eigen.eigenvectors().transpose() * x;
  return (projected.array().square() / values.array()).sum();
}

// The score test of `effect`'s columns once the columns `given` are allowed
// for: g_c = g_T - M_TB M_BB^-1 g_B with variance L V L^T,
// L = [I, -M_TB M_BB^-1]; statistic g_c^T (L V L^T)^-1 g_c / k ~ F(k, dof2),
// dof2 that of the smallest residual variance of its radar involved.
bool Diagnoser::ScoreTest(const Effect& effect, const std::vector<int>& given,
                          double* stat, double* dof2, double* p) const {
  const std::vector<int>& columns = effect.columns;
  const int k = static_cast<int>(columns.size());
  Eigen::VectorXd g = Gather(g_, columns);
  Eigen::MatrixXd v = projection_.V(columns, columns);
  if (!given.empty()) {
    const Eigen::MatrixXd kt =  // (M_TB M_BB^-1)^T
        projection_.M(given, given).ldlt().solve(projection_.M(given, columns));
    if (!kt.allFinite()) return false;
    Eigen::MatrixXd l(k, k + given.size());
    l << Eigen::MatrixXd::Identity(k, k), -kt.transpose();
    std::vector<int> all = columns;
    all.insert(all.end(), given.begin(), given.end());
    g -= kt.transpose() * Gather(g_, given);
    v = l * projection_.V(all, all) * l.transpose();
  }
  const double q = InverseQuadraticForm(v, g);
  if (!std::isfinite(q)) return false;
  *stat = q / k;
  *dof2 = std::numeric_limits<double>::infinity();
  for (int r = 0; r < num_radars(); ++r) {
    if (effect.radar >= 0 && r != effect.radar) continue;
    for (int c = 0; c < kComponents; ++c) {
      const ComponentStats& s = stats_[r][c];
      if ((EffectTests()[effect.test].components & (1 << c)) && s.inliers > 0)
        *dof2 = std::min(*dof2, s.dof - k);
    }
  }
  if (!(*dof2 > 0.0)) return false;
  *p = FSurvival(*stat, k, *dof2);
  return true;
}

// An effect's test against the fit alone, and its estimate M^-1 g with
// covariance M^-1 V M^-1 in the test's unit.
DiagnosticTest Diagnoser::MarginalTest(const Effect& effect) const {
  const EffectTest& spec = EffectTests()[effect.test];
  DiagnosticTest result;
  result.name = spec.name;
  result.unit = spec.unit;
  if (!ScoreTest(effect, {}, &result.statistic, &result.dof2,
                 &result.p_value)) {
    result.note =
        "not determined by this flight (its regressors are "
        "absorbed by the fit)";
    return result;
  }
  result.tested = true;
  result.distribution = "F";
  result.dof1 = static_cast<double>(effect.columns.size());
  const Eigen::MatrixXd m = projection_.M(effect.columns, effect.columns);
  const Eigen::MatrixXd m_inverse =
      m.ldlt().solve(Eigen::MatrixXd::Identity(m.rows(), m.cols()));
  const Eigen::MatrixXd cov =
      m_inverse * projection_.V(effect.columns, effect.columns) * m_inverse;
  SummarizeEffect(spec, Setup(effect), m_inverse * Gather(g_, effect.columns),
                  cov, &result);
  return result;
}

// Forward selection over every radar's effects: of the effects whose p-value
// given those already selected (and own marginal one) is below the
// threshold, the one that explains most joins them, by the statistic's
// chi-square less ln(n) per coefficient (BIC: a one-coefficient range offset
// does not beat a seven-coefficient height change that explains three times
// as much; p-values of 1e-100 and 1e-160 do not rank reliably). An effect of
// one radar seen in another's residuals (they share the trajectory) then counts
// once, for the radar it belongs to. Returns the selected effects; each result
// gets its p-value given the others selected.
std::vector<int> Diagnoser::SelectEffects(
    std::vector<DiagnosticTest>* results) const {
  constexpr int kMaxSelected = 12;
  const double threshold = options_.p_threshold;
  std::vector<int> selected, given;
  std::vector<char> chosen(effects_.size(), 0);
  int rows = 0;
  for (const auto& radar : stats_) {
    for (const ComponentStats& c : radar) rows += c.inliers;
  }
  const double penalty = std::log(std::max(rows, 2));
  while (static_cast<int>(selected.size()) < kMaxSelected) {
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    for (size_t e = 0; e < effects_.size(); ++e) {
      const DiagnosticTest& r = (*results)[e];
      if (chosen[e] || !r.tested || !(r.p_value < threshold)) continue;
      double stat = kNaN, dof2 = kNaN, p = 1.0;
      if (!ScoreTest(effects_[e], given, &stat, &dof2, &p) || !(p < threshold))
        continue;
      const double k = static_cast<double>(effects_[e].columns.size());
      const double score = k * (stat - penalty);
      if (score > best_score) {
        best_score = score;
        best = static_cast<int>(e);
      }
    }
    if (best < 0) break;
    chosen[best] = 1;
    selected.push_back(best);
    given = ColumnsOf(selected, -1);
  }
  Prune(&selected);
  std::fill(chosen.begin(), chosen.end(), 0);
  for (int e : selected) chosen[e] = 1;
  // Each effect's p-value given the selected others.
  for (size_t e = 0; e < effects_.size(); ++e) {
    DiagnosticTest& r = (*results)[e];
    if (!r.tested) continue;
    const std::vector<int> others = ColumnsOf(selected, static_cast<int>(e));
    for (int s : selected) {
      if (s == static_cast<int>(e)) continue;
      const int radar = effects_[s].radar;
      r.given += (r.given.empty() ? "" : ", ") +
                 (radar >= 0 ? fit_.log->network.radars[radar].id + " "
                             : std::string()) +
                 EffectTests()[effects_[s].test].name;
    }
    double stat = kNaN, dof2 = kNaN, p = kNaN;
    r.conditional_p_value =
        others.empty()
            ? r.p_value
            : (ScoreTest(effects_[e], others, &stat, &dof2, &p) ? p : 1.0);
    r.failed = chosen[e] != 0;
  }
  return selected;
}

// The columns the effects in `set` but `skip` are allowed for with.
std::vector<int> Diagnoser::ColumnsOf(const std::vector<int>& set,
                                      int skip) const {
  std::vector<int> columns;
  for (int e : set) {
    if (e == skip) continue;
    const Effect& effect = effects_[e];
    columns.insert(columns.end(), effect.columns.begin(), effect.columns.end());
    columns.insert(columns.end(), effect.also_given.begin(),
                   effect.also_given.end());
  }
  return columns;
}

// Backward pruning of a forward selection: an effect picked early may be
// explained by those picked after it (a radar's range bias seen first in a
// neighbour's residuals); the one with the largest p-value given the others
// leaves while that p-value is above the threshold.
void Diagnoser::Prune(std::vector<int>* selected) const {
  while (selected->size() > 1) {
    int worst = -1;
    double worst_p = options_.p_threshold;
    for (int e : *selected) {
      double stat = kNaN, dof2 = kNaN, p = 1.0;
      if (!ScoreTest(effects_[e], ColumnsOf(*selected, e), &stat, &dof2, &p))
        p = 1.0;
      if (p >= worst_p) {
        worst_p = p;
        worst = e;
      }
    }
    if (worst < 0) return;
    selected->erase(std::find(selected->begin(), selected->end(), worst));
  }
}

// The selected effects' estimates fitted jointly (each net of the others), in
// place of their marginal ones.
void Diagnoser::JointEffects(const std::vector<int>& selected,
                             std::vector<DiagnosticTest>* results) const {
  std::vector<int> columns;
  for (int e : selected)
    columns.insert(columns.end(), effects_[e].columns.begin(),
                   effects_[e].columns.end());
  if (columns.empty()) return;
  const Eigen::MatrixXd m = projection_.M(columns, columns);
  const Eigen::MatrixXd m_inverse =
      m.ldlt().solve(Eigen::MatrixXd::Identity(m.rows(), m.cols()));
  if (!m_inverse.allFinite()) return;
  const Eigen::VectorXd theta = m_inverse * Gather(g_, columns);
  const Eigen::MatrixXd cov =
      m_inverse * projection_.V(columns, columns) * m_inverse;
  int offset = 0;
  for (int e : selected) {
    const int k = static_cast<int>(effects_[e].columns.size());
    DiagnosticTest& r = (*results)[e];
    r.coefficients.clear();
    r.coefficient_sigmas.clear();
    SummarizeEffect(EffectTests()[effects_[e].test], Setup(effects_[e]),
                    theta.segment(offset, k), cov.block(offset, offset, k, k),
                    &r);
    offset += k;
  }
}

// Mean and variance of x^2 for x ~ N(0, v) truncated to |x| <= t.
void TruncatedSquareMoments(double v, double t, double* mean,
                            double* variance) {
  const double z = t / std::sqrt(v);
  const double density = std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
  const double mass = std::erf(z / std::sqrt(2.0));  // P(|x| <= t)
  const double m2 = 1.0 - 2.0 * z * density / mass;
  const double m4 = 3.0 - 2.0 * z * (z * z + 3.0) * density / mass;
  *mean = v * m2;
  *variance = v * v * (m4 - m2 * m2);
}

// The sigma test of one component: n leverage-standardised residuals within
// +-t stated sigmas with sum of squares s2, against N(0, 1) truncated at t
// (their sum approximated by a scaled chi-square of the same mean and
// variance, the variance grown by `variance_factor` for correlation;
// two-sided). The effect is the ratio of the true to the stated
// sigma, v solving E_v[x^2] = s2 / n.
DiagnosticTest SigmaTest(const char* name, int n, double s2, double t,
                         double variance_factor) {
  DiagnosticTest result;
  result.name = name;
  result.unit = "ratio";
  if (n < 2) {
    result.note = "too few residuals";
    return result;
  }
  double mean = 0.0, variance = 0.0;
  TruncatedSquareMoments(1.0, t, &mean, &variance);
  variance *= variance_factor;
  const double scale = variance / (2.0 * mean);
  result.tested = true;
  result.distribution = "chi2 (two-sided)";
  result.dof1 = 2.0 * n * mean * mean / variance;
  result.statistic = s2 / scale;
  const double upper = ChiSquareSurvival(result.statistic, result.dof1);
  result.p_value = std::min(1.0, 2.0 * std::min(upper, 1.0 - upper));
  result.note =
      "residuals within +-" + FixedText(t, 6).substr(0, 3) + " stated sigmas";
  double low = std::log(1e-4), high = std::log(1e4);
  for (int i = 0; i < 100; ++i) {  // E_v[x^2] grows with v
    const double mid = 0.5 * (low + high);
    TruncatedSquareMoments(std::exp(mid), t, &mean, &variance);
    (mean < s2 / n ? low : high) = mid;
  }
  const double v = std::exp(0.5 * (low + high));
  double mean_up = 0.0, unused = 0.0;
  TruncatedSquareMoments(v, t, &mean, &variance);
  variance *= variance_factor;
  TruncatedSquareMoments(v * 1.001, t, &mean_up, &unused);
  const double slope = (mean_up - mean) / (0.001 * v);
  result.effect = std::sqrt(v);
  result.effect_sigma = std::sqrt(variance / n) / slope / (2.0 * result.effect);
  result.coefficients = {v};
  result.coefficient_sigmas = {std::sqrt(variance / n) / slope};
  return result;
}

void Diagnoser::SigmaTests(int r, RadarDiagnostics* d) const {
  const RadarSite& site = fit_.log->network.radars[r];
  const char* names[kComponents] = {kTestRangeSigma, kTestAzimuthSigma,
                                    kTestElevationSigma};
  const bool stated[kComponents] = {!std::isnan(site.range_sigma_m),
                                    !std::isnan(site.azimuth_sigma_rad),
                                    !std::isnan(site.elevation_sigma_rad)};
  for (int c = 0; c < kComponents; ++c) {
    const ComponentStats& s = stats_[r][c];
    DiagnosticTest test;
    if (c == kElevation && !layout_.setups[r].radar_has_elevation) {
      test.name = names[c];
      test.note = "2D radar: no elevation";
    } else if (!stated[c]) {
      test.name = names[c];
      test.note =
          "sigma estimated from these data (not in network.json): "
          "not testable";
      test.effect = std::sqrt(s.variance);
      test.unit = "ratio";
    } else {
      test = SigmaTest(names[c], s.sigma_count, s.sigma_sum_u2,
                       options_.sigma_test_truncation, s.square_inflation);
      test.failed = test.tested && test.p_value < options_.p_threshold;
    }
    d->tests.push_back(test);
  }
}

// Each radar's tests in EffectTests() order (those that do not apply with
// the reason), then its sigma tests.
void Diagnoser::Report(const std::vector<DiagnosticTest>& results,
                       std::vector<RadarDiagnostics>* diagnostics) const {
  const Layout& l = layout_;
  for (int r = 0; r < num_radars(); ++r) {
    if (l.block_size[r] == 0) continue;
    RadarDiagnostics& d = (*diagnostics)[r];
    d.computed = true;
    d.residuals = l.inliers[r];
    d.p_threshold = options_.p_threshold;
    const std::array<ComponentStats, kComponents>& s = stats_[r];
    d.range_autocorrelation = s[kRange].lag1;
    d.azimuth_autocorrelation = s[kAzimuth].lag1;
    d.range_variance_inflation = s[kRange].inflation;
    d.azimuth_variance_inflation = s[kAzimuth].inflation;
    if (l.setups[r].radar_has_elevation) {
      d.elevation_autocorrelation = s[kElevation].lag1;
      d.elevation_variance_inflation = s[kElevation].inflation;
    }
    for (size_t t = 0; t < EffectTests().size(); ++t) {
      const auto it =
          std::find_if(effects_.begin(), effects_.end(), [&](const Effect& e) {
            return (e.radar == r || e.radar < 0) &&
                   e.test == static_cast<int>(t);
          });
      if (it != effects_.end()) {
        d.tests.push_back(results[it - effects_.begin()]);
        if (it->radar < 0) {
          d.tests.back().note =
              "one test of the flight: every 2D radar's ranges, one height "
              "series";
        }
        continue;
      }
      DiagnosticTest test;
      test.name = EffectTests()[t].name;
      test.unit = EffectTests()[t].unit;
      test.note = NotApplicable(EffectTests()[t], l.setups[r]);
      d.tests.push_back(test);
    }
    SigmaTests(r, &d);
  }
}

std::vector<RadarDiagnostics> Diagnoser::Run() {
  const FlightLog& log = *fit_.log;
  std::vector<RadarDiagnostics> result(num_radars());
  if (log.measurements.empty()) return result;
  t0_ = t1_ = log.measurements.front().time_s;
  for (const Measurement& m : log.measurements) {
    t0_ = std::min(t0_, m.time_s);
    t1_ = std::max(t1_, m.time_s);
  }
  if (!(t1_ > t0_)) t1_ = t0_ + 1.0;
  PlanLayout();
  MakeAllRows();
  // Pass 1: the fit's information, with its priors, and its elimination.
  NuisanceInformation info(layout_);
  for (const Row& row : rows_) {
    if (row.inlier) info.Add(row, 1.0);
  }
  NuisanceInformation priors(layout_);
  AddPriors(&priors);
  if (!Eliminate(info, priors)) return result;  // singular: nothing computed
  MeasureResiduals();                           // pass 2
  if (layout_.num_test_columns > 0) ProjectTests();  // pass 3
  std::vector<DiagnosticTest> tests;
  for (const Effect& effect : effects_) tests.push_back(MarginalTest(effect));
  JointEffects(SelectEffects(&tests), &tests);
  Report(tests, &result);
  return result;
}

}  // namespace

bool DiagnosticsOptions::Check(std::string* why) const {
  if (!(p_threshold > 0.0 && p_threshold < 1.0)) {
    *why = "diagnostics p_threshold must lie in (0, 1)";
    return false;
  }
  if (autocorrelation_lags < 0 || autocorrelation_lags > 100) {
    *why = "diagnostics autocorrelation_lags must lie in [0, 100]";
    return false;
  }
  if (min_residuals < 10) {
    *why = "diagnostics min_residuals must be >= 10";
    return false;
  }
  if (height_change_order < 1 || height_change_order > kMaxHeightOrder) {
    *why = "diagnostics height_change_order must lie in [1, 8]";
    return false;
  }
  if (!(motion_prior_scale >= 1.0 && motion_prior_scale <= 100.0)) {
    *why = "diagnostics motion_prior_scale must lie in [1, 100]";
    return false;
  }
  if (!(sigma_test_truncation >= 2.0 && sigma_test_truncation <= 10.0)) {
    *why = "diagnostics sigma_test_truncation must lie in [2, 10]";
    return false;
  }
  return true;
}

std::vector<RadarDiagnostics> DiagnoseResiduals(
    const FitForDiagnostics& fit, const DiagnosticsOptions& options) {
  if (!options.enabled || fit.log == nullptr || fit.residuals == nullptr ||
      fit.grid == nullptr ||
      fit.residuals->size() != fit.log->measurements.size() ||
      static_cast<int>(fit.knots.size()) != fit.grid->count ||
      fit.sigmas.size() != fit.log->network.radars.size() ||
      fit.time_offsets_s.size() != fit.log->network.radars.size() ||
      fit.range_biases_m.size() != fit.log->network.radars.size()) {
    return std::vector<RadarDiagnostics>(
        fit.log == nullptr ? 0 : fit.log->network.radars.size());
  }
  return Diagnoser(fit, options).Run();
}

namespace {
// ---- Warnings. --------------------------------------------------------------

// "0.21 +- 0.03 deg"
std::string Size(const DiagnosticTest& test, int decimals, bool sign = true) {
  ClassicOStringStream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  if (sign && test.effect > 0.0) out << '+';
  out << test.effect << " +- " << test.effect_sigma;
  if (test.unit != "ratio") out << ' ' << test.unit;
  return out.str();
}

// "p = 2e-06"
std::string PValue(const DiagnosticTest& test) {
  ClassicOStringStream out;
  out.precision(2);
  out << "p = " << test.p_value;
  return out.str();
}

// What a failed test means and what to do about it.
std::string EffectWarning(const DiagnosticTest& t) {
  const std::string p = ", " + PValue(t) + "): ";
  const std::string circle =
      "not modelled yet, so the correction holds only for the bearings of "
      "this route: fly a route that circles the radar (off-centre, so that "
      "its range changes too)";
  if (t.name == kTestBearingHarmonic1)
    return "azimuth error varies with bearing (first harmonic, amplitude " +
           Size(t, 2, false) + p + circle;
  if (t.name == kTestBearingHarmonic2)
    return "azimuth error varies with bearing (second harmonic, amplitude " +
           Size(t, 2, false) + p + circle;
  if (t.name == kTestAzimuthRangeSlope)
    return "azimuth error changes with range (" + Size(t, 3) + p +
           "add --azimuth_model=range (without it the correction holds near "
           "this flight's mean range only)";
  if (t.name == kTestAzimuthDrift)
    return "azimuth error drifts during the flight (" + Size(t, 4) + p +
           "not modelled yet; the correction is the flight's mean (let the "
           "compass settle before the flight)";
  if (t.name == kTestAzimuthElevation)
    return "azimuth error changes with elevation (" + Size(t, 3) + p +
           "a tilted antenna? add --azimuth_model=tilt, or level the "
           "antenna";
  if (t.name == kTestElevationHarmonic1)
    return "elevation error varies with bearing (amplitude " +
           Size(t, 2, false) + p +
           "the antenna leans by about that much; add --azimuth_model=tilt "
           "(it needs bearings spread around the radar), or level the "
           "antenna";
  if (t.name == kTestRangeOffset)
    return "range residuals are offset (" + Size(t, 2) + p +
           "a range bias; add --estimate_range_bias";
  if (t.name == kTestRangeScale)
    return "range error grows with range (" + Size(t, 3) + p +
           "a range scale error; not modelled yet";
  if (t.name == kTestClockOffset)
    return "residuals follow the drone's motion as if the radar's clock ran " +
           Size(t, 3) + " ahead (" + PValue(t) +
           "): a clock offset; add --estimate_time_offset";
  const std::string what = t.name == kTestRangeSigma     ? "range"
                           : t.name == kTestAzimuthSigma ? "azimuth"
                                                         : "elevation";
  return "the " + what + " sigma in network.json is " +
         (t.effect > 1.0 ? "too small" : "too large") + " (residuals are " +
         Size(t, 3, false) + " times it" + p +
         "correct it, or leave it out so that it is estimated";
}

// The flight's warning of a height that is not what the model holds.
// `range_flags` names the flags of range offsets or clock offsets also found:
// unmodelled, they pull the poorly determined height too, so they go first.
std::string HeightWarning(const DiagnosticTest& t, const BatchModel& model,
                          bool height_free, const std::string& range_flags) {
  ClassicOStringStream out;
  out.precision(4);
  if (height_free && !range_flags.empty()) {
    out << "the drone's height seems to change during the flight (by up to "
        << Size(t, 1) << " from the fitted constant height, " << PValue(t)
        << "), which the range or clock offsets found above can cause: "
           "calibrate again with "
        << range_flags
        << " first; if this warning stays, the height changes: calibrate "
           "with --height_model=profile";
  } else if (height_free) {
    out << "the drone's height changes during the flight (by up to "
        << Size(t, 1) << " from the fitted constant height, " << PValue(t)
        << "): the constant height does not hold; calibrate again with "
           "--height_model=profile (or auto), which estimates the height at "
           "every knot (--estimate_range_bias would absorb it wrongly)";
  } else if (model.target_height_m) {
    out << "the drone's height is not --target_height_m="
        << *model.target_height_m << " (off by up to " << Size(t, 1) << ", "
        << PValue(t)
        << "): give the drone's true height (ENU up), or leave it out to "
           "have it estimated";
  } else {
    out << "the drone's height is not its estimate, which sits at its lower "
           "bound (the lowest ground_up_m in network.json, or 1 m above the "
           "lowest antenna where none is stated; off by up to "
        << Size(t, 1) << ", " << PValue(t)
        << "): if the drone flew lower, state each radar's ground_up_m in "
           "network.json or give its height with --target_height_m";
  }
  return out.str();
}

}  // namespace

std::vector<std::string> DiagnosticWarnings(
    const Network& network, const std::vector<RadarDiagnostics>& diagnostics,
    const BatchModel& model, bool height_free) {
  std::vector<std::string> warnings;
  const DiagnosticTest* height = nullptr;  // one test of the flight
  bool range_offset = false, clock_offset = false;
  for (size_t r = 0; r < diagnostics.size(); ++r) {
    for (const DiagnosticTest& test : diagnostics[r].tests) {
      if (!test.failed) continue;
      if (test.name == kTestHeightChange) {
        height = &test;
        continue;
      }
      range_offset |= test.name == kTestRangeOffset;
      clock_offset |= test.name == kTestClockOffset;
      warnings.push_back("radar " + network.radars[r].id + ": " +
                         EffectWarning(test));
    }
  }
  std::string flags = range_offset ? "--estimate_range_bias" : "";
  if (clock_offset)
    flags +=
        (flags.empty() ? "" : " and ") + std::string("--estimate_time_offset");
  if (height != nullptr)
    warnings.push_back(HeightWarning(*height, model, height_free, flags));
  return warnings;
}

}  // namespace radarcal
