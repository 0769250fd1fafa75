// Association of every radar's tracks with the friend drone: compass-free
// bias votes from track pairs, links between tracks whose positions agree, and
// a test of every track against the batch fit of the largest linked group
// (estimators/association.h).
#include "radarcal/estimators/association.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "radarcal/core/angles.h"
#include "radarcal/core/median.h"
#include "radarcal/estimators/batch_problem.h"
#include "radarcal/estimators/telemetry.h"

namespace radarcal {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One (radar, track_id) with its rows (indices into the log, time order).
struct Track {
  int radar = -1;
  std::string id;
  std::vector<int> rows;
  bool alive = true;  // not rejected by a hint
};

// What the tests need of the log: the rows, the radars' positions and sigmas,
// and the height assumed to turn slant ranges into horizontal ones.
struct Context {
  const FlightLog* log = nullptr;
  const AssociationOptions* options = nullptr;
  double height_m = 0.0;
  std::vector<double> azimuth_sigma_rad;
  std::vector<double> range_sigma_m;
};

Eigen::Vector2d Site(const Context& c, int radar) {
  return c.log->network.radars[radar].position_enu_m.head<2>();
}

double Horizontal(const Context& c, int radar, double slant_m) {
  const double dz =
      c.height_m - c.log->network.radars[radar].position_enu_m.z();
  return std::sqrt(std::max(slant_m * slant_m - dz * dz, 1.0));
}

Eigen::Vector2d Direction(double azimuth_rad) {
  return {std::sin(azimuth_rad), std::cos(azimuth_rad)};
}

// The track's horizontal range and azimuth at time t, linear between the
// detections around it when they are at most max_interpolation_gap_s apart.
bool Sample(const Context& c, const Track& track, double t, double* range_m,
            double* azimuth_rad) {
  const std::vector<Measurement>& rows = c.log->measurements;
  auto it = std::lower_bound(
      track.rows.begin(), track.rows.end(), t,
      [&](int row, double time) { return rows[row].time_s < time; });
  if (it == track.rows.end()) return false;
  const Measurement& b = rows[*it];
  if (it == track.rows.begin()) {
    if (b.time_s - t > 1e-9) return false;
    *range_m = Horizontal(c, b.radar, b.range_m);
    *azimuth_rad = b.azimuth_rad;
    return true;
  }
  const Measurement& a = rows[*(it - 1)];
  const double gap = b.time_s - a.time_s;
  if (gap > c.options->max_interpolation_gap_s) return false;
  const double w = gap > 0.0 ? (t - a.time_s) / gap : 0.0;
  *range_m = Horizontal(c, a.radar, a.range_m + w * (b.range_m - a.range_m));
  *azimuth_rad = a.azimuth_rad + w * WrapToPi(b.azimuth_rad - a.azimuth_rad);
  return true;
}

// Common epochs of two tracks on the grid epoch_step_s.
std::vector<double> CommonEpochs(const Context& c, const Track& a,
                                 const Track& b) {
  const std::vector<Measurement>& rows = c.log->measurements;
  const double start =
      std::max(rows[a.rows.front()].time_s, rows[b.rows.front()].time_s);
  const double end =
      std::min(rows[a.rows.back()].time_s, rows[b.rows.back()].time_s);
  std::vector<double> epochs;
  const double step = c.options->epoch_step_s;
  for (double t = std::ceil(start / step) * step; t <= end; t += step)
    epochs.push_back(t);
  return epochs;
}

// The window of `width_rad` holding the largest weight of the (circular)
// angles; its weighted circular mean in *mode_rad, its weight returned.
double BestWindow(const std::vector<std::pair<double, double>>& angles,
                  double width_rad, double* mode_rad) {
  if (angles.empty()) return 0.0;
  std::vector<std::pair<double, double>> sorted;
  for (const auto& [angle, weight] : angles)
    sorted.emplace_back(WrapToTwoPi(angle), weight);
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  for (size_t i = 0; i < n; ++i)
    sorted.emplace_back(sorted[i].first + 2.0 * kPi, sorted[i].second);
  double best = -1.0, sum = 0.0;
  size_t best_first = 0, best_last = 0, last = 0;
  for (size_t first = 0; first < n; ++first) {
    if (last < first) last = first, sum = 0.0;
    while (last < first + n &&
           sorted[last].first - sorted[first].first <= width_rad) {
      sum += sorted[last++].second;
    }
    if (sum > best) best = sum, best_first = first, best_last = last;
    sum -= sorted[first].second;
  }
  double s = 0.0, cs = 0.0;
  for (size_t k = best_first; k < best_last; ++k) {
    s += sorted[k].second * std::sin(sorted[k].first);
    cs += sorted[k].second * std::cos(sorted[k].first);
  }
  *mode_rad = std::atan2(s, cs);
  return best;
}

// Both votes of every common epoch of A (radar i) for b_i, given B's ranges.
std::vector<std::pair<double, double>> BiasVotes(
    const Context& c, const Track& a, const Track& b,
    const std::vector<double>& epochs) {
  const Eigen::Vector2d d = Site(c, a.radar) - Site(c, b.radar);
  const double distance = d.norm(), beta = std::atan2(d.x(), d.y());
  std::vector<std::pair<double, double>> votes;
  for (double t : epochs) {
    double ra, aa, rb, ab;
    if (!Sample(c, a, t, &ra, &aa) || !Sample(c, b, t, &rb, &ab)) continue;
    const double k =
        (rb * rb - distance * distance - ra * ra) / (2.0 * ra * distance);
    if (std::abs(k) > 0.98) continue;  // near the baseline: ill-conditioned
    const double half = std::acos(k);
    votes.emplace_back(aa - beta - half, 1.0);
    votes.emplace_back(aa - beta + half, 1.0);
  }
  return votes;
}

// Concentrated pair: the mode of A's votes and the epochs that voted.
bool PairMode(const Context& c, const Track& a, const Track& b,
              const std::vector<double>& epochs, double* mode_rad,
              double* weight) {
  const auto votes = BiasVotes(c, a, b, epochs);
  const double n = votes.size() / 2.0;
  if (n < c.options->min_pair_epochs) return false;
  const double width = 4.0 * c.azimuth_sigma_rad[a.radar];
  *weight = BestWindow(votes, width, mode_rad);
  return *weight >= c.options->pair_share * n;
}

}  // namespace

namespace {

bool Overlap(const Context& c, const Track& a, const Track& b) {
  const std::vector<Measurement>& rows = c.log->measurements;
  return rows[a.rows.front()].time_s < rows[b.rows.back()].time_s &&
         rows[b.rows.front()].time_s < rows[a.rows.back()].time_s;
}

// Each radar's bias: the peak of its concentrated pairs' modes, weighted by
// their votes in the window (NaN where no pair concentrated).
std::vector<double> VoteBiases(const Context& c,
                               const std::vector<Track>& tracks) {
  const int n = static_cast<int>(c.log->network.radars.size());
  std::vector<std::vector<std::pair<double, double>>> modes(n);
  for (size_t i = 0; i < tracks.size(); ++i) {
    for (size_t j = 0; j < tracks.size(); ++j) {
      const Track& a = tracks[i];
      const Track& b = tracks[j];
      if (i == j || !a.alive || !b.alive || a.radar == b.radar ||
          !Overlap(c, a, b)) {
        continue;
      }
      const std::vector<double> epochs = CommonEpochs(c, a, b);
      double mode = 0.0, weight = 0.0;
      if (PairMode(c, a, b, epochs, &mode, &weight))
        modes[a.radar].emplace_back(mode, weight);
    }
  }
  std::vector<double> bias(n, kNaN);
  for (int r = 0; r < n; ++r) {
    double mode = 0.0;
    if (BestWindow(modes[r], 4.0 * c.azimuth_sigma_rad[r], &mode) > 0.0)
      bias[r] = mode;
  }
  return bias;
}

// Mean of |P_A - P_B|^2 / sigma^2 over the common epochs, given the biases;
// NaN with fewer than min_link_epochs epochs.
double LinkStatistic(const Context& c, const Track& a, const Track& b,
                     const std::vector<double>& bias) {
  const std::vector<double> epochs = CommonEpochs(c, a, b);
  double sum = 0.0;
  int used = 0;
  for (double t : epochs) {
    double ra, aa, rb, ab;
    if (!Sample(c, a, t, &ra, &aa) || !Sample(c, b, t, &rb, &ab)) continue;
    const Eigen::Vector2d pa =
        Site(c, a.radar) + ra * Direction(aa - bias[a.radar]);
    const Eigen::Vector2d pb =
        Site(c, b.radar) + rb * Direction(ab - bias[b.radar]);
    const double sa = ra * c.azimuth_sigma_rad[a.radar];
    const double sb = rb * c.azimuth_sigma_rad[b.radar];
    sum += (pa - pb).squaredNorm() / (sa * sa + sb * sb + 25.0);
    ++used;
  }
  return used >= c.options->min_link_epochs ? sum / used : kNaN;
}

// True when B, on the same radar, starts where A stopped: within
// max_break_gap_s after A's last detection and within reach of its position
// (a bias turns both alike, so the radar's own azimuths do).
bool Continues(const Context& c, const Track& a, const Track& b) {
  const Measurement& end = c.log->measurements[a.rows.back()];
  const Measurement& start = c.log->measurements[b.rows.front()];
  const double gap = start.time_s - end.time_s;
  if (!(gap > 0.0) || gap > c.options->max_break_gap_s) return false;
  const double ra = Horizontal(c, end.radar, end.range_m);
  const double rb = Horizontal(c, start.radar, start.range_m);
  const Eigen::Vector2d pa = ra * Direction(end.azimuth_rad);
  const Eigen::Vector2d pb = rb * Direction(start.azimuth_rad);
  const double sigma = std::hypot(ra, rb) * c.azimuth_sigma_rad[end.radar];
  return (pb - pa).norm() <=
         c.options->max_break_speed_mps * gap + 4.0 * sigma + 10.0;
}

int Find(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) i = (*parent)[i] = (*parent)[(*parent)[i]];
  return i;
}

// Union-find over the links; each track's group root.
std::vector<int> LinkTracks(const Context& c, const std::vector<Track>& tracks,
                            const std::vector<double>& bias) {
  std::vector<int> parent(tracks.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t i = 0; i < tracks.size(); ++i) {
    for (size_t j = i + 1; j < tracks.size(); ++j) {
      const Track& a = tracks[i];
      const Track& b = tracks[j];
      if (!a.alive || !b.alive) continue;
      if (a.radar == b.radar) {
        if (Continues(c, a, b) || Continues(c, b, a))
          parent[Find(&parent, i)] = Find(&parent, j);
        continue;
      }
      if (std::isnan(bias[a.radar]) || std::isnan(bias[b.radar]) ||
          !Overlap(c, a, b)) {
        continue;
      }
      const double statistic = LinkStatistic(c, a, b, bias);
      if (statistic <= c.options->link_gate)
        parent[Find(&parent, i)] = Find(&parent, j);
    }
  }
  for (size_t i = 0; i < tracks.size(); ++i) parent[i] = Find(&parent, i);
  return parent;
}

// A linked group: its tracks, radars, detections and time span.
struct Group {
  std::vector<int> tracks;
  std::vector<bool> radars;
  int detections = 0;
  double first_s = 1e300, last_s = -1e300;
  int RadarCount() const {
    return static_cast<int>(std::count(radars.begin(), radars.end(), true));
  }
};

// Groups spanning >= 2 radars, most detections first.
std::vector<Group> Groups(const Context& c, const std::vector<Track>& tracks,
                          const std::vector<int>& root) {
  std::map<int, Group> by_root;
  const std::vector<Measurement>& rows = c.log->measurements;
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (!tracks[i].alive) continue;
    Group& g = by_root[root[i]];
    g.radars.resize(c.log->network.radars.size(), false);
    g.tracks.push_back(static_cast<int>(i));
    g.radars[tracks[i].radar] = true;
    g.detections += static_cast<int>(tracks[i].rows.size());
    g.first_s = std::min(g.first_s, rows[tracks[i].rows.front()].time_s);
    g.last_s = std::max(g.last_s, rows[tracks[i].rows.back()].time_s);
  }
  std::vector<Group> groups;
  for (auto& [r, g] : by_root) {
    if (g.RadarCount() >= 2) groups.push_back(g);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) {
                     return a.detections > b.detections;
                   });
  return groups;
}

}  // namespace

namespace {

// Median speed from the track's own positions (range, azimuth) over ~10 s
// steps; a bias rotates every position alike and does not change it.
double TrackSpeed(const Context& c, const Track& track) {
  const std::vector<Measurement>& rows = c.log->measurements;
  std::vector<double> speeds;
  const size_t stride = std::max<size_t>(1, track.rows.size() / 50);
  for (size_t k = 0; k < track.rows.size(); k += stride) {
    const Measurement& a = rows[track.rows[k]];
    size_t m = k + 1;
    while (m + 1 < track.rows.size() &&
           rows[track.rows[m]].time_s - a.time_s < 10.0) {
      ++m;
    }
    if (m >= track.rows.size()) break;
    const Measurement& b = rows[track.rows[m]];
    const double dt = b.time_s - a.time_s;
    if (dt < 3.0) break;
    const Eigen::Vector2d pa =
        Horizontal(c, a.radar, a.range_m) * Direction(a.azimuth_rad);
    const Eigen::Vector2d pb =
        Horizontal(c, b.radar, b.range_m) * Direction(b.azimuth_rad);
    speeds.push_back((pb - pa).norm() / dt);
  }
  return speeds.empty() ? kNaN : Median(speeds);
}

// True when most detections' horizontal ranges allow a position inside the
// hinted area (|range - distance to the centre| <= radius).
bool InsideArea(const Context& c, const Track& track) {
  const AssociationOptions& o = *c.options;
  const double centre_m = (o.area_centre_enu_m - Site(c, track.radar)).norm();
  int inside = 0;
  for (int row : track.rows) {
    const Measurement& m = c.log->measurements[row];
    if (std::abs(Horizontal(c, m.radar, m.range_m) - centre_m) <=
        o.area_radius_m) {
      ++inside;
    }
  }
  return 2 * inside >= static_cast<int>(track.rows.size());
}

// The log's tracks with the hints applied; assessments in the same order.
void BuildTracks(const Context& c, std::vector<Track>* tracks,
                 std::vector<TrackAssessment>* out) {
  const AssociationOptions& o = *c.options;
  std::map<std::pair<int, std::string>, int> index;
  const std::vector<Measurement>& rows = c.log->measurements;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto key = std::make_pair(rows[i].radar, rows[i].track_id);
    auto [it, added] = index.try_emplace(key, static_cast<int>(tracks->size()));
    if (added) tracks->push_back({rows[i].radar, rows[i].track_id, {}, true});
    const double t = rows[i].time_s;
    if (!(t < o.window_start_s) && !(t > o.window_end_s))
      (*tracks)[it->second].rows.push_back(static_cast<int>(i));
  }
  for (Track& track : *tracks) {
    TrackAssessment a;
    a.radar = track.radar;
    a.track_id = track.id;
    a.detections = static_cast<int>(track.rows.size());
    if (track.rows.empty()) {
      a.reason = "time window";
    } else {
      a.first_s = rows[track.rows.front()].time_s;
      a.last_s = rows[track.rows.back()].time_s;
      a.speed_mps = TrackSpeed(c, track);
      if (a.detections < o.min_track_detections) {
        a.reason = "too short";
      } else if (o.use_area && !InsideArea(c, track)) {
        a.reason = "outside area";
      } else if (a.speed_mps < o.min_speed_mps ||
                 a.speed_mps > o.max_speed_mps) {
        a.reason = "speed";
      }
    }
    track.alive = a.reason.empty();
    out->push_back(a);
  }
}

// The log with the rows of `chosen` tracks only, in log order.
FlightLog Subset(const FlightLog& log, const std::vector<Track>& tracks,
                 const std::vector<int>& chosen) {
  std::vector<int> rows;
  for (int t : chosen)
    rows.insert(rows.end(), tracks[t].rows.begin(), tracks[t].rows.end());
  std::sort(rows.begin(), rows.end());
  FlightLog subset;
  subset.network = log.network;
  for (int row : rows) subset.measurements.push_back(log.measurements[row]);
  return subset;
}

}  // namespace

namespace {

// The fitted friend: trajectory, each radar's bias and whitening sigmas.
struct Fit {
  BatchResult batch;
  // With a drone log: its positions, at stamped = radar time + clock offset,
  // stand in for the batch trajectory.
  const DroneTelemetry* drone_log = nullptr;
  double drone_log_clock_offset_s = 0.0;
  std::vector<double> bias_rad;
  std::vector<double> range_sigma_m;
  std::vector<double> azimuth_sigma_rad;
};

bool FitFriend(const Context& c, const std::vector<Track>& tracks,
               const std::vector<int>& chosen, Fit* fit, std::string* why) {
  BatchOptions options = c.options->batch;
  options.diagnostics.enabled = false;
  options.compute_uncertainty = false;
  fit->batch = CalibrateBatch(Subset(*c.log, tracks, chosen), options);
  if (!fit->batch.calibration.IsUsable()) {
    *why = "the friend's batch fit failed: " + fit->batch.calibration.message;
    return false;
  }
  for (size_t r = 0; r < c.log->network.radars.size(); ++r) {
    const RadarCalibration& rc = fit->batch.calibration.radars[r];
    fit->bias_rad.push_back(BiasFromCorrection(rc.azimuth_correction_rad));
    // The trajectory's own error widens the range gate a little.
    const double range_sigma =
        std::isnan(rc.range_sigma_m) ? c.range_sigma_m[r] : rc.range_sigma_m;
    fit->range_sigma_m.push_back(std::hypot(range_sigma, 1.0));
    fit->azimuth_sigma_rad.push_back(std::isnan(rc.azimuth_sigma_rad)
                                         ? c.azimuth_sigma_rad[r]
                                         : rc.azimuth_sigma_rad);
  }
  return true;
}

// The fitted position at t, false outside the trajectory's segments.
bool FittedPosition(const Fit& fit, double t, Eigen::Vector3d* position) {
  if (fit.drone_log != nullptr) {
    return DroneLogPosition(*fit.drone_log, t + fit.drone_log_clock_offset_s,
                            position);
  }
  const KnotGrid& grid = fit.batch.grid;
  if (grid.count < 2) return false;
  const int a = grid.Bracket(t);
  const KnotGrid::Segment& s = grid.segments[grid.SegmentOf(a)];
  const double start = grid.Time(s.first_knot);
  const double end = grid.Time(s.first_knot + s.count - 1);
  if (t < start - 0.5 * grid.interval_s || t > end + 0.5 * grid.interval_s)
    return false;
  const double w = (t - grid.Time(a)) / grid.interval_s;
  *position = (1.0 - w) * fit.batch.trajectory[a].position_enu_m +
              w * fit.batch.trajectory[a + 1].position_enu_m;
  return true;
}

// Tests one track against the fit; fills its statistics and decision.
void TestTrack(const Context& c, const Track& track, const Fit& fit,
               TrackAssessment* a) {
  const AssociationOptions& o = *c.options;
  const int r = track.radar;
  const Eigen::Vector3d site = c.log->network.radars[r].position_enu_m;
  const bool has_bias = !std::isnan(fit.bias_rad[r]);
  std::vector<double> range_z;
  double azimuth_sum = 0.0;
  int inliers = 0;
  for (int row : track.rows) {
    const Measurement& m = c.log->measurements[row];
    Eigen::Vector3d x;
    if (!FittedPosition(fit, m.time_s, &x)) continue;
    const Eigen::Vector3d v = x - site;
    const double zr = (m.range_m - v.norm()) / fit.range_sigma_m[r];
    const double da = has_bias ? WrapToPi(m.azimuth_rad - fit.bias_rad[r] -
                                          std::atan2(v.x(), v.y()))
                               : 0.0;
    range_z.push_back(std::abs(zr));
    azimuth_sum += da;
    if (std::abs(zr) <= o.gate_sigmas &&
        std::abs(da) <= o.gate_sigmas * fit.azimuth_sigma_rad[r]) {
      ++inliers;
    }
  }
  const int n = static_cast<int>(range_z.size());
  a->coverage = track.rows.empty() ? 0.0 : double(n) / track.rows.size();
  a->inlier_share = n > 0 ? double(inliers) / n : kNaN;
  a->median_abs_range_z = n > 0 ? Median(range_z) : kNaN;
  if (n > 0 && has_bias) {
    a->mean_azimuth_residual_rad = azimuth_sum / n;
    a->azimuth_offset_z = a->mean_azimuth_residual_rad /
                          (fit.azimuth_sigma_rad[r] / std::sqrt(double(n)));
  }
  a->chosen =
      a->coverage >= o.min_coverage && a->inlier_share >= o.min_inlier_share;
  a->reason = a->chosen                               ? ""
              : a->coverage < o.min_coverage          ? "not covered"
              : a->median_abs_range_z > o.gate_sigmas ? "range misfit"
                                                      : "azimuth misfit";
}

}  // namespace

bool AssociationOptions::Check(std::string* why) const {
  auto fail = [why](const char* text) {
    *why = text;
    return false;
  };
  if (window_start_s > window_end_s)
    return fail("the time window's start is after its end");
  if (use_area && !(area_radius_m > 0.0))
    return fail("the area's radius must be > 0");
  if (min_track_detections < 1)
    return fail("min_track_detections must be >= 1");
  if (!(min_speed_mps >= 0.0) || min_speed_mps > max_speed_mps)
    return fail("the speed range must have 0 <= min <= max");
  if (!(epoch_step_s > 0.0) || !(max_interpolation_gap_s > 0.0))
    return fail("epoch_step_s and max_interpolation_gap_s must be > 0");
  if (!(gate_sigmas > 0.0) || !(link_gate > 0.0) || !(ambiguity_ratio > 0.0) ||
      !(warn_ratio > 0.0))
    return fail("the gates and the ambiguity ratio must be > 0");
  return batch.Check(why);
}

namespace {

// Context of one association: the log, options, sigmas and assumed height.
Context MakeContext(const FlightLog& log, const AssociationOptions& options) {
  Context c;
  c.log = &log;
  c.options = &options;
  c.height_m = options.batch.model.target_height_m.value_or(
      HeightPriorMean(log.network, options.batch.model));
  for (const RadarSite& site : log.network.radars) {
    c.azimuth_sigma_rad.push_back(
        std::isnan(site.azimuth_sigma_rad)
            ? DegToRad(options.default_azimuth_sigma_deg)
            : site.azimuth_sigma_rad);
    c.range_sigma_m.push_back(std::isnan(site.range_sigma_m)
                                  ? options.default_range_sigma_m
                                  : site.range_sigma_m);
  }
  return c;
}

// Fits `chosen`, tests every live track, and refits once on what passed.
bool FitAndTest(const Context& c, const std::vector<Track>& tracks,
                std::vector<int> chosen, Association* out, std::string* why) {
  for (int pass = 0; pass < 2; ++pass) {
    Fit fit;
    if (!FitFriend(c, tracks, chosen, &fit, why)) return false;
    std::vector<int> passed;
    for (size_t i = 0; i < tracks.size(); ++i) {
      if (!tracks[i].alive) continue;
      TestTrack(c, tracks[i], fit, &out->tracks[i]);
      if (out->tracks[i].chosen) passed.push_back(static_cast<int>(i));
    }
    if (passed.empty()) {
      *why = "no track fits the friend's trajectory";
      return false;
    }
    if (passed == chosen) break;
    chosen = passed;
  }
  return true;
}

void Summarize(const Context& c, const std::vector<Track>& tracks,
               Association* out) {
  const size_t n = c.log->network.radars.size();
  out->kept.assign(n, 0);
  out->total = c.log->CountPerRadar();
  out->row_chosen.assign(c.log->measurements.size(), false);
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (!out->tracks[i].chosen) continue;
    out->kept[tracks[i].radar] += static_cast<int>(tracks[i].rows.size());
    for (int row : tracks[i].rows) out->row_chosen[row] = true;
  }
}

}  // namespace

namespace {

// One linked group's own fit: every track assessed against it, and the
// detections of the tracks it chose with their time span.
struct Candidate {
  int group = -1;
  std::vector<TrackAssessment> tracks;
  int consistent = 0;
  double first_s = 1e300, last_s = -1e300;
};

bool Assess(const Context& c, const std::vector<Track>& tracks,
            const std::vector<Group>& groups, int g, const Association& base,
            Candidate* out, std::string* why) {
  Association trial = base;
  if (!FitAndTest(c, tracks, groups[g].tracks, &trial, why)) return false;
  out->group = g;
  out->tracks = trial.tracks;
  const std::vector<Measurement>& rows = c.log->measurements;
  for (size_t t = 0; t < tracks.size(); ++t) {
    if (!out->tracks[t].chosen) continue;
    out->consistent += static_cast<int>(tracks[t].rows.size());
    out->first_s = std::min(out->first_s, rows[tracks[t].rows.front()].time_s);
    out->last_s = std::max(out->last_s, rows[tracks[t].rows.back()].time_s);
  }
  return true;
}

// True when `other` is a second target beside `best`: its chosen tracks are
// mostly not best's, and it flies mostly while best does.
bool DistinctAndSimultaneous(const std::vector<Track>& tracks,
                             const Candidate& best, const Candidate& other) {
  int shared = 0;
  for (size_t t = 0; t < tracks.size(); ++t) {
    if (other.tracks[t].chosen && best.tracks[t].chosen)
      shared += static_cast<int>(tracks[t].rows.size());
  }
  const double overlap = std::min(best.last_s, other.last_s) -
                         std::max(best.first_s, other.first_s);
  return 2 * shared < other.consistent &&
         overlap > 0.5 * (other.last_s - other.first_s);
}

// The groups worth a fit (up to 4 with >= warn_ratio of the largest's
// detections), each fitted; the one most detections fit is the friend, in
// candidates[0]; a distinct simultaneous one after it, if any, its rival.
std::vector<Candidate> RankCandidates(const Context& c,
                                      const std::vector<Track>& tracks,
                                      const std::vector<Group>& groups,
                                      const Association& base,
                                      std::string* why) {
  std::vector<Candidate> candidates;
  for (size_t g = 0; g < groups.size() && g < 4; ++g) {
    if (groups[g].detections < c.options->warn_ratio * groups[0].detections)
      break;
    Candidate candidate;
    if (Assess(c, tracks, groups, static_cast<int>(g), base, &candidate, why))
      candidates.push_back(std::move(candidate));
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) {
                     return a.consistent > b.consistent;
                   });
  for (size_t k = 1; k < candidates.size(); ++k) {
    if (DistinctAndSimultaneous(tracks, candidates[0], candidates[k])) {
      std::swap(candidates[1], candidates[k]);
      candidates.resize(2);
      return candidates;
    }
  }
  candidates.resize(std::min<size_t>(candidates.size(), 1));
  return candidates;
}

// Ambiguity (exit 3) or a warning when a rival fits a trajectory of its own.
void JudgeRival(const Context& c, const Candidate& best, const Candidate& rival,
                Association* out) {
  const std::string text =
      "another target fits a trajectory of its own at the same time (group " +
      std::to_string(rival.group) + ", " + std::to_string(rival.consistent) +
      " detections against the friend's " + std::to_string(best.consistent) +
      ")";
  if (rival.consistent >= c.options->ambiguity_ratio * best.consistent) {
    out->status = AssociationStatus::kAmbiguous;
    out->message = text +
                   ": either could be the friend; give a hint "
                   "(--friend_window, --friend_area, --friend_speed) or a "
                   "drone log";
    std::fill(out->kept.begin(), out->kept.end(), 0);
    std::fill(out->row_chosen.begin(), out->row_chosen.end(), false);
  } else if (rival.consistent >= c.options->warn_ratio * best.consistent) {
    out->warnings.push_back(text +
                            "; it was rejected as the smaller one: check "
                            "association.json (or give a hint)");
  }
}

}  // namespace

namespace {

// Each radar's bias from the azimuth residuals of its chosen tracks against
// the fit (circular mean); NaN for a radar without any.
std::vector<double> BiasesFromChosen(const Context& c,
                                     const std::vector<Track>& tracks,
                                     const Fit& fit,
                                     const std::vector<TrackAssessment>& a) {
  const size_t n = c.log->network.radars.size();
  std::vector<double> sin_sum(n, 0.0), cos_sum(n, 0.0), bias(n, kNaN);
  for (size_t t = 0; t < tracks.size(); ++t) {
    if (!a[t].chosen) continue;
    const int r = tracks[t].radar;
    const Eigen::Vector3d site = c.log->network.radars[r].position_enu_m;
    for (int row : tracks[t].rows) {
      const Measurement& m = c.log->measurements[row];
      Eigen::Vector3d x;
      if (!FittedPosition(fit, m.time_s, &x)) continue;
      const double d =
          m.azimuth_rad - std::atan2(x.x() - site.x(), x.y() - site.y());
      sin_sum[r] += std::sin(d);
      cos_sum[r] += std::cos(d);
    }
  }
  for (size_t r = 0; r < n; ++r) {
    if (sin_sum[r] != 0.0 || cos_sum[r] != 0.0)
      bias[r] = std::atan2(sin_sum[r], cos_sum[r]);
  }
  return bias;
}

// With a drone log the association is a matching against it: every track's
// ranges against the log's positions (bias-free), then, with each radar's
// bias from the tracks that matched, ranges and azimuths together.
bool MatchDroneLog(const Context& c, const std::vector<Track>& tracks,
                   Association* out, std::string* why) {
  const TelemetryModel& model = c.options->batch.model.telemetry;
  Fit fit;
  fit.drone_log = &c.log->telemetry;
  fit.drone_log_clock_offset_s = CheckTelemetry(*c.log, model).clock_offset_s;
  const size_t n = c.log->network.radars.size();
  fit.bias_rad.assign(n, kNaN);
  fit.azimuth_sigma_rad = c.azimuth_sigma_rad;
  for (size_t r = 0; r < n; ++r)
    fit.range_sigma_m.push_back(
        std::hypot(c.range_sigma_m[r], 2.0 * model.default_sigma_m));
  for (int pass = 0; pass < 2; ++pass) {
    int chosen = 0;
    for (size_t t = 0; t < tracks.size(); ++t) {
      if (!tracks[t].alive) continue;
      TestTrack(c, tracks[t], fit, &out->tracks[t]);
      chosen += out->tracks[t].chosen ? 1 : 0;
    }
    if (chosen == 0) {
      *why = "no track matches the drone log";
      return false;
    }
    fit.bias_rad = BiasesFromChosen(c, tracks, fit, out->tracks);
  }
  return true;
}

}  // namespace

Association AssociateFriend(const FlightLog& log,
                            const AssociationOptions& options) {
  Association out;
  for (const Measurement& m : log.measurements) {
    if (m.track_id.empty()) {
      out.message = "line " + std::to_string(m.line) +
                    ": no track_id (--friend=auto needs every row's track)";
      return out;
    }
  }
  const Context c = MakeContext(log, options);
  std::vector<Track> tracks;
  BuildTracks(c, &tracks, &out.tracks);
  out.vote_bias_rad = VoteBiases(c, tracks);
  const std::vector<Group> groups =
      Groups(c, tracks, LinkTracks(c, tracks, out.vote_bias_rad));
  for (size_t g = 0; g < groups.size(); ++g) {
    out.component_detections.push_back(groups[g].detections);
    for (int t : groups[g].tracks)
      out.tracks[t].component = static_cast<int>(g);
  }
  if (!log.telemetry.empty()) {
    std::string why;
    if (!MatchDroneLog(c, tracks, &out, &why)) {
      out.message = why;
      return out;
    }
    for (TrackAssessment& a : out.tracks) {
      if (!a.chosen && a.reason.empty()) a.reason = "other target";
    }
    Summarize(c, tracks, &out);
    out.status = AssociationStatus::kOk;
    out.message = "matched against the drone log";
    return out;
  }
  std::string why = "no target is seen consistently by 2 or more radars";
  const std::vector<Candidate> candidates =
      RankCandidates(c, tracks, groups, out, &why);
  if (candidates.empty()) {
    out.message = why;
    return out;
  }
  out.tracks = candidates[0].tracks;
  for (TrackAssessment& a : out.tracks) {
    if (!a.chosen && a.reason.empty()) a.reason = "other target";
  }
  Summarize(c, tracks, &out);
  out.status = AssociationStatus::kOk;
  if (candidates.size() > 1) JudgeRival(c, candidates[0], candidates[1], &out);
  return out;
}

FlightLog FriendRows(const FlightLog& log, const Association& association) {
  FlightLog friend_log;
  friend_log.network = log.network;
  friend_log.telemetry = log.telemetry;
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    if (i < association.row_chosen.size() && association.row_chosen[i])
      friend_log.measurements.push_back(log.measurements[i]);
  }
  return friend_log;
}

}  // namespace radarcal
