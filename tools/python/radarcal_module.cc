// The Python module `radarcal`: a thin pybind11 layer over the library. Flights
// are read or simulated, calibrated by either estimator with the option names
// and defaults of the command line (estimators/option_table.h), bounded by the
// CRLB, and studied in process. Numbers come back as NumPy arrays filled in
// C++ and as pandas tables built from them; bad input raises
// radarcal.InputError with the library's `path:line: reason` text. The GIL is
// released while the library works, so Python threads run solves in parallel.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/crlb.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/estimators/option_table.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/data_dir.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/sim/problem.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/records.h"
#include "radarcal/study/simulated_crlb.h"
#include "radarcal/study/statistics.h"
#include "radarcal/study/study.h"
#include "radarcal/version.h"

namespace py = pybind11;

namespace radarcal::python {
namespace {

// Bad input: a ValueError subclass carrying the library's message.
struct InputError {
  std::string message;
};

void Require(bool ok, const std::string& message) {
  if (!ok) throw InputError{message};
}

// This module's own file: the bundled problems and data are found from it.
std::string ModulePath() {
  py::gil_scoped_acquire gil;
  return py::module_::import("radarcal").attr("__file__").cast<std::string>();
}

// P/lib/python3/dist-packages/radarcal*.so and build/python/radarcal*.so.
const std::vector<std::string> kDataBesideModule = {"../../../share/radarcal",
                                                    "../share/radarcal"};

std::string DataDir(const std::string& explicit_dir) {
  std::string dir, why;
  Require(
      FindDataDir(explicit_dir, ModulePath(), kDataBesideModule, &dir, &why),
      why);
  return dir;
}

// A NumPy array of `n` values (doubles unless T says otherwise) filled by
// value(i), in C++.
template <typename T = double, typename F>
py::array_t<T> Column(size_t n, F value) {
  py::array_t<T> array(static_cast<py::ssize_t>(n));
  T* data = array.mutable_data();
  for (size_t i = 0; i < n; ++i) data[i] = value(i);
  return array;
}

// An n x 3 array from Vector3d values.
template <typename F>
py::array_t<double> Matrix3(size_t n, F value) {
  py::array_t<double> array({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  auto view = array.mutable_unchecked<2>();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v = value(i);
    for (int j = 0; j < 3; ++j) view(i, j) = v[j];
  }
  return array;
}

py::object DataFrame(const py::dict& columns) {
  return py::module_::import("pandas").attr("DataFrame")(columns);
}

// radar ids of `radar` indices, as a Python list (an object column).
py::list RadarIds(const Network& network, const std::vector<int>& radar) {
  py::list ids;
  for (int r : radar) ids.append(network.radars[r].id);
  return ids;
}

// The `id` of every element (radars, truths, calibrations) as a Python list.
template <typename T>
py::list Ids(const std::vector<T>& items) {
  py::list ids;
  for (const T& item : items) ids.append(item.id);
  return ids;
}

// ---- options: keyword arguments as option-table text ----------------------

// The canonical text of a keyword's value, as a flag would carry it.
std::string OptionText(const py::handle& value) {
  if (value.is_none()) return "";
  if (py::isinstance<py::bool_>(value))
    return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value))
    return std::to_string(value.cast<long long>());
  if (py::isinstance<py::float_>(value))
    return OptionNumberText(value.cast<double>());
  return py::str(value).cast<std::string>();
}

struct Options {
  BatchOptions batch;
  EpochAverageOptions baseline;
  std::string approximation_radar;
};

template <typename T>
bool SetOption(const OptionTable<T>& table, const std::string& name,
               const std::string& text, T* options) {
  const OptionField<T>* field = FindOption(table, name);
  if (field == nullptr) return false;
  std::string why;
  const bool set = field->set(text, options, &why);
  Require(set, name + ": " + why);
  return true;
}

// Options from keywords, exactly as the flags of the same names build them:
// the struct's defaults, each keyword set through its table field, the
// baseline's known height from target_height_m (else `known_height_m`).
Options OptionsFromKeywords(const py::kwargs& kwargs, const Network& network,
                            double known_height_m) {
  Options o;
  // model first: a per-component keyword given with it overrides it.
  std::vector<std::pair<std::string, std::string>> keywords;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key).cast<std::string>();
    const auto at = name == "model" ? keywords.begin() : keywords.end();
    keywords.insert(at, {name, OptionText(value)});
  }
  for (const auto& [name, text] : keywords) {
    if (name == "approximation_radar") {
      o.approximation_radar = text;
      continue;
    }
    const bool batch = SetOption(BatchOptionTable(), name, text, &o.batch);
    const bool baseline =
        SetOption(EpochAverageOptionTable(), name, text, &o.baseline);
    if (!batch && !baseline) {
      throw py::type_error("unknown option '" + name +
                           "' (radarcal.option_defaults() lists them)");
    }
  }
  std::string why;
  const bool batch_ok = o.batch.Check(&why);  // before `why` is read
  Require(batch_ok, "batch options: " + why);
  o.baseline.target_height_m =
      o.batch.model.target_height_m.value_or(known_height_m);
  o.baseline.approximation_radar = 0;
  if (!o.approximation_radar.empty()) {
    o.baseline.approximation_radar = network.FindRadar(o.approximation_radar);
    Require(o.baseline.approximation_radar >= 0,
            "approximation_radar: no radar '" + o.approximation_radar +
                "' in the network");
  }
  const bool baseline_ok = o.baseline.Check(&why);
  Require(baseline_ok, "epoch_average options: " + why);
  return o;
}

py::dict OptionDefaults() {
  py::dict defaults;
  const BatchOptions batch;
  const EpochAverageOptions baseline;
  for (const auto& field : BatchOptionTable())
    defaults[py::str(field.name)] = field.get(batch);
  for (const auto& field : EpochAverageOptionTable())
    defaults[py::str(field.name)] = field.get(baseline);
  return defaults;
}

// ---- flights ------------------------------------------------------------

struct Flight {
  FlightLog log;
  double known_height_m = kNaN;  // the problem's drone height (simulated)
};

py::dict MeasurementColumns(const Flight& flight) {
  const std::vector<Measurement>& m = flight.log.measurements;
  std::vector<int> radar(m.size());
  for (size_t i = 0; i < m.size(); ++i) radar[i] = m[i].radar;
  py::dict c;
  c["time_s"] = Column(m.size(), [&](size_t i) { return m[i].time_s; });
  c["radar_id"] = RadarIds(flight.log.network, radar);
  c["range_m"] = Column(m.size(), [&](size_t i) { return m[i].range_m; });
  c["azimuth_deg"] =
      Column(m.size(), [&](size_t i) { return RadToDeg(m[i].azimuth_rad); });
  c["elevation_deg"] =
      Column(m.size(), [&](size_t i) { return RadToDeg(m[i].elevation_rad); });
  c["line"] = Column<int>(m.size(), [&](size_t i) { return m[i].line; });
  return c;
}

Flight ReadFlight(const std::string& network, const std::string& measurements) {
  Flight flight;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = ReadFlightLog(network, measurements, &flight.log, &error);
  }
  Require(ok, error);
  return flight;
}

struct Simulation {
  Flight flight;
  SimulatedFlight simulated;
};

// A problem path as given, or a bundled problem by name ("paper_3radar").
std::string ProblemPath(const std::string& problem) {
  if (problem.find('/') != std::string::npos ||
      problem.find(".json") != std::string::npos) {
    return problem;
  }
  return DataDir("") + "/problems/" + problem + ".json";
}

Simulation SimulateProblem(const std::string& problem, std::uint64_t seed) {
  const std::string path = ProblemPath(problem);
  Simulation s;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    Problem p;
    ok = ReadProblem(path, &p, &error);
    if (ok) {
      ok = Simulate(p, seed, SimulateOptions(), &s.simulated, &error);
      if (!ok) error = path + ": " + error;
    }
  }
  Require(ok, error);
  s.flight.log = s.simulated.log;
  s.flight.known_height_m = s.simulated.truth.target_height_m;
  return s;
}

py::object TruthTable(const Simulation& s) {
  const std::vector<RadarTruth>& radars = s.simulated.truth.radars;
  py::dict c;
  c["radar_id"] = Ids(radars);
  c["azimuth_bias_deg"] = Column(radars.size(), [&](size_t i) {
    return RadToDeg(radars[i].azimuth_bias_rad);
  });
  c["true_correction_deg"] = Column(radars.size(), [&](size_t i) {
    return RadToDeg(CorrectionFromBias(radars[i].azimuth_bias_rad));
  });
  return DataFrame(c);
}

// ---- calibration --------------------------------------------------------

struct Result {
  Network network;
  Calibration calibration;
  std::vector<TrajectorySample> trajectory;  // batch
  std::vector<ResidualRecord> residuals;     // batch
};

py::dict CorrectionColumns(const Result& r) {
  const std::vector<RadarCalibration>& radars = r.calibration.radars;
  py::dict c;
  c["radar_id"] = Ids(radars);
  c["azimuth_correction_deg"] = Column(radars.size(), [&](size_t i) {
    return RadToDeg(radars[i].azimuth_correction_rad);
  });
  c["azimuth_correction_sigma_deg"] = Column(radars.size(), [&](size_t i) {
    return RadToDeg(radars[i].azimuth_correction_sigma_rad);
  });
  c["detections"] = Column<int>(radars.size(),
                                [&](size_t i) { return radars[i].detections; });
  c["detections_used"] = Column<int>(
      radars.size(), [&](size_t i) { return radars[i].detections_used; });
  c["outliers"] =
      Column<int>(radars.size(), [&](size_t i) { return radars[i].outliers; });
  return c;
}

py::dict ResidualColumns(const Result& r) {
  const std::vector<ResidualRecord>& x = r.residuals;
  std::vector<int> radar(x.size());
  for (size_t i = 0; i < x.size(); ++i) radar[i] = x[i].radar;
  py::dict c;
  c["time_s"] = Column(x.size(), [&](size_t i) { return x[i].time_s; });
  c["radar_id"] = RadarIds(r.network, radar);
  c["range_residual_m"] =
      Column(x.size(), [&](size_t i) { return x[i].range_residual_m; });
  c["azimuth_residual_deg"] = Column(
      x.size(), [&](size_t i) { return RadToDeg(x[i].azimuth_residual_rad); });
  c["elevation_residual_deg"] = Column(x.size(), [&](size_t i) {
    return RadToDeg(x[i].elevation_residual_rad);
  });
  c["robust_weight"] =
      Column(x.size(), [&](size_t i) { return x[i].robust_weight; });
  py::array_t<bool> outlier(static_cast<py::ssize_t>(x.size()));
  for (size_t i = 0; i < x.size(); ++i)
    outlier.mutable_data()[i] = x[i].outlier;
  c["outlier"] = outlier;
  return c;
}

py::dict TrajectoryColumns(const Result& r) {
  const std::vector<TrajectorySample>& t = r.trajectory;
  py::dict c;
  c["time_s"] = Column(t.size(), [&](size_t i) { return t[i].time_s; });
  const char* axes[] = {"east", "north", "up"};
  for (int j = 0; j < 3; ++j) {
    c[py::str(std::string(axes[j]) + "_m")] =
        Column(t.size(), [&](size_t i) { return t[i].position_enu_m[j]; });
  }
  for (int j = 0; j < 3; ++j) {
    c[py::str(std::string(axes[j]) + "_sigma_m")] =
        Column(t.size(), [&](size_t i) { return t[i].sigma_enu_m[j]; });
  }
  return c;
}

Result RunEstimator(const Flight& flight, const std::string& estimator,
                    const Options& options) {
  Result r;
  r.network = flight.log.network;
  py::gil_scoped_release release;
  if (estimator == "batch") {
    BatchResult batch = CalibrateBatch(flight.log, options.batch);
    r.calibration = std::move(batch.calibration);
    r.trajectory = std::move(batch.trajectory);
    r.residuals = std::move(batch.residuals);
  } else {
    r.calibration =
        CalibrateEpochAverage(flight.log, options.baseline).calibration;
  }
  return r;
}

py::object Calibrate(const Flight& flight, const std::string& estimator,
                     const py::kwargs& kwargs) {
  if (estimator != "batch" && estimator != "epoch_average" &&
      estimator != "both") {
    throw py::value_error(
        "estimator must be batch, epoch_average or both, "
        "got '" +
        estimator + "'");
  }
  const Options options =
      OptionsFromKeywords(kwargs, flight.log.network, flight.known_height_m);
  if (estimator != "both")
    return py::cast(RunEstimator(flight, estimator, options));
  py::list both;
  both.append(RunEstimator(flight, "batch", options));
  both.append(RunEstimator(flight, "epoch_average", options));
  return both;
}

// calibration.json of these results, byte for byte as `radarcal calibrate`.
std::string CalibrationJson(const py::object& results) {
  std::vector<Calibration> list;
  Network network;
  if (py::isinstance<Result>(results)) {
    network = results.cast<const Result&>().network;
    list.push_back(results.cast<const Result&>().calibration);
  } else {
    for (const py::handle& r : results) {
      network = r.cast<const Result&>().network;
      list.push_back(r.cast<const Result&>().calibration);
    }
  }
  return CalibrationsToJson(network, list);
}

// ---- CRLB ---------------------------------------------------------------

py::object CrlbTable(const Network& network, const CrlbResult& crlb) {
  const std::vector<double>& s = crlb.azimuth_bias_sigma_rad;
  py::dict c;
  c["radar_id"] = Ids(network.radars);
  c["crlb_deg"] = Column(s.size(), [&](size_t i) { return RadToDeg(s[i]); });
  py::object table = DataFrame(c);
  table.attr("attrs")["singular"] = crlb.singular;
  return table;
}

// At the truth for a simulation; at the batch estimate for a logged flight.
py::object Crlb(const py::object& flight_or_simulation,
                const py::kwargs& kwargs) {
  if (py::isinstance<Simulation>(flight_or_simulation)) {
    const Simulation& s = flight_or_simulation.cast<const Simulation&>();
    const Options o = OptionsFromKeywords(kwargs, s.flight.log.network, kNaN);
    CrlbResult crlb;
    {
      py::gil_scoped_release release;
      crlb = CrlbAtTruth(s.simulated, o.batch.model);
    }
    return CrlbTable(s.flight.log.network, crlb);
  }
  const Flight& flight = flight_or_simulation.cast<const Flight&>();
  const Options o = OptionsFromKeywords(kwargs, flight.log.network, kNaN);
  CrlbResult crlb;
  std::string failure;
  {
    py::gil_scoped_release release;
    const BatchResult result = CalibrateBatch(flight.log, o.batch);
    if (result.calibration.IsUsable()) {
      crlb = CrlbAtEstimate(
          flight.log, FittedModel(o.batch.model, result.calibration), result);
    } else {
      failure = result.calibration.message;
    }
  }
  if (!failure.empty())
    throw std::runtime_error("crlb: the batch estimate failed: " + failure);
  return CrlbTable(flight.log.network, crlb);
}

// ---- study --------------------------------------------------------------

struct StudyResult {
  std::string problem;
  std::vector<RunRecord> records;
  nlohmann::json paper;
};

StudyResult RunSmallStudy(const std::string& problem_name, long runs,
                          std::uint64_t seed, int threads,
                          const py::kwargs& kwargs) {
  const std::string path = ProblemPath(problem_name);
  Problem problem;
  std::string error;
  Require(ReadProblem(path, &problem, &error), error);
  Network ids;
  for (const ProblemRadar& radar : problem.radars) {
    RadarSite site;
    site.id = radar.id;
    ids.radars.push_back(site);
  }
  const Options o = OptionsFromKeywords(kwargs, ids, problem.route.height_m);
  StudyOptions options;
  options.SetBatch(o.batch, kwargs.contains("solver"));
  options.runs = runs;
  options.seed = seed;
  options.threads = threads;
  options.baseline = o.baseline;
  Require(options.Check(&error), "study: " + error);
  StudyResult result;
  result.problem = problem.name;
  Require(PaperReferenceFor(DataDir("") + "/data/paper_reference.json",
                            problem.name, &result.paper, &error),
          error);
  result.records.resize(runs);
  py::gil_scoped_release release;
  std::atomic<long> next{0};
  auto work = [&] {
    for (long run = next++; run < runs; run = next++)
      result.records[run] = RunOneFlight(problem, options, run);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return result;
}

py::object ReadCsv(const std::string& csv) {
  py::object io = py::module_::import("io");
  return py::module_::import("pandas").attr("read_csv")(
      io.attr("StringIO")(csv));
}

py::object Summary(const StudyResult& s) {
  return py::module_::import("json").attr("loads")(
      SummaryToJson(Summarize(s.problem, s.records), s.paper));
}

}  // namespace
}  // namespace radarcal::python

PYBIND11_MODULE(radarcal, m) {
  using namespace radarcal;          // NOLINT: the module's own names
  using namespace radarcal::python;  // NOLINT
  m.doc() =
      "radarcal: north (azimuth) calibration of a radar network from one "
      "drone flight (README, \"Python and notebooks\").";
  m.attr("__version__") = RADARCAL_VERSION_STRING;
  static py::exception<InputError> input_error(m, "InputError",
                                               PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.message.c_str());
    }
  });

  m.def("data_dir", &DataDir, py::arg("data_dir") = "",
        "The folder of the bundled problems/ and data/ ($RADARCAL_DATA_DIR, "
        "else share/radarcal of this module's install prefix).");
  m.def("option_defaults", &OptionDefaults,
        "Every estimator option and its default, as the CLI flags show it.");

  py::class_<Flight>(m, "Flight",
                     "A network and the measurements of one flight.")
      .def_property_readonly("radar_ids",
                             [](const Flight& f) {
                               std::vector<std::string> ids;
                               for (const auto& r : f.log.network.radars)
                                 ids.push_back(r.id);
                               return ids;
                             })
      .def_property_readonly("radar_positions_enu_m",
                             [](const Flight& f) {
                               const auto& r = f.log.network.radars;
                               return Matrix3(r.size(), [&](size_t i) {
                                 return r[i].position_enu_m;
                               });
                             })
      .def("__len__", [](const Flight& f) { return f.log.measurements.size(); })
      .def("measurements", &MeasurementColumns,
           "The measurements as NumPy columns (time_s, radar_id, range_m, "
           "azimuth_deg, elevation_deg, line).")
      .def("to_pandas",
           [](const Flight& f) { return DataFrame(MeasurementColumns(f)); });

  py::class_<Simulation>(m, "Simulation", "A simulated flight and its truth.")
      .def_property_readonly("flight",
                             [](const Simulation& s) { return s.flight; })
      .def_property_readonly(
          "target_height_m",
          [](const Simulation& s) { return s.simulated.truth.target_height_m; })
      .def("truth", &TruthTable,
           "Per radar: the simulated azimuth bias and the correction that "
           "undoes it (degrees).")
      .def("true_trajectory", [](const Simulation& s) {
        const std::vector<TrajectorySample> t =
            SampleTruePath(s.simulated.path, kTrajectoryStepS);
        return Matrix3(t.size(), [&](size_t i) { return t[i].position_enu_m; });
      });

  py::class_<Result>(m, "Result", "One estimator's calibration of a flight.")
      .def_property_readonly(
          "estimator", [](const Result& r) { return r.calibration.estimator; })
      .def_property_readonly(
          "status",
          [](const Result& r) {
            return std::string(CalibrationStatusName(r.calibration.status));
          })
      .def_property_readonly(
          "converged", [](const Result& r) { return r.calibration.IsUsable(); })
      .def_property_readonly(
          "message", [](const Result& r) { return r.calibration.message; })
      .def_property_readonly(
          "warnings", [](const Result& r) { return r.calibration.warnings; })
      .def_property_readonly(
          "iterations",
          [](const Result& r) { return r.calibration.iterations; })
      .def_property_readonly(
          "corrections_deg",
          [](const Result& r) {
            const py::dict columns = CorrectionColumns(r);
            return py::object(columns["azimuth_correction_deg"]);
          })
      .def(
          "to_pandas",
          [](const Result& r) { return DataFrame(CorrectionColumns(r)); },
          "Per radar: the correction, its sigma and the counts (degrees).")
      .def("residuals", &ResidualColumns,
           "Per measurement (batch): NumPy columns of the fit's residuals.")
      .def("residuals_to_pandas",
           [](const Result& r) { return DataFrame(ResidualColumns(r)); })
      .def("trajectory", &TrajectoryColumns,
           "Per knot (batch): time_s, ENU position and sigma as NumPy columns.")
      .def("trajectory_to_pandas",
           [](const Result& r) { return DataFrame(TrajectoryColumns(r)); })
      .def(
          "to_json",
          [](const py::object& self) { return CalibrationJson(self); },
          "calibration.json of this result, as radarcal calibrate writes it.");

  py::class_<StudyResult>(m, "StudyResult", "A small in-process study.")
      .def_property_readonly("problem",
                             [](const StudyResult& s) { return s.problem; })
      .def(
          "to_pandas",
          [](const StudyResult& s) { return ReadCsv(RunsCsv(s.records)); },
          "runs.csv of the study as a table.")
      .def("summary", &Summary,
           "summary.json of the study (with the paper's numbers) as a dict.");

  m.def("read_flight", &ReadFlight, py::arg("network"), py::arg("measurements"),
        "Reads network.json and measurements.csv (raises InputError with "
        "`path:line: reason`).");
  m.def("simulate", &SimulateProblem, py::arg("problem") = "paper_4radar",
        py::arg("seed") = 1,
        "Simulates a problem file (or a bundled problem by name).");
  m.def("calibrate", &Calibrate, py::arg("flight"),
        py::arg("estimator") = "batch",
        "Calibrates a Flight with 'batch', 'epoch_average' or 'both'; keyword "
        "options are the CLI flags (radarcal.option_defaults()).");
  m.def("calibration_json", &CalibrationJson, py::arg("results"),
        "calibration.json of one result or a list of results.");
  m.def("crlb", &Crlb, py::arg("flight"),
        "The Cramer-Rao bound of every radar's bias: at the truth for a "
        "Simulation, at the batch estimate for a Flight.");
  m.def("study", &RunSmallStudy, py::arg("problem") = "paper_4radar",
        py::arg("runs") = 20, py::arg("seed") = 1, py::arg("threads") = 1,
        "A small Monte Carlo study in process (both estimators and the CRLB "
        "per run, as radarcal study: solver='banded' unless given).");
}
