# radarcal: north (azimuth) calibration of FMCW radar networks from one drone flight.
cmake_minimum_required(VERSION 3.25)
project(radarcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A sanitizer build of everything (README, "Reliability"): ASan + UBSan, -O1 -g,
# in its own build folder, e.g. cmake -S . -B build-asan -DRADARCAL_SANITIZE=ON.
option(RADARCAL_SANITIZE "Build with AddressSanitizer and UBSan (-O1 -g)" OFF)
if(RADARCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting malloc's 16-byte alignment under ASan and frees with
  # its own aligned allocator, while libceres (built without ASan) allocates
  # with malloc: an Eigen matrix made inside Ceres and freed here reads as a
  # heap-buffer-overflow. Keep Eigen's Debian default (glibc on x86-64 aligns to
  # 16 bytes, Eigen's default alignment without AVX).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# All dependencies come from Debian 12 packages (see tools/setup).
find_package(Ceres 2.1 REQUIRED)  # brings Eigen, SuiteSparse, glog, gflags
find_package(gflags REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Protobuf REQUIRED)   # protobuf-compiler, libprotobuf-dev

# GeographicLib (a find module only) as the imported target radarcal::GeographicLib;
# radarcalConfig.cmake defines the same for the installed library.
include(tools/cmake/radarcal_geographiclib.cmake)

# The library is position-independent so that the Python module (a shared
# object) can link it; the same holds for everything linked into it.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Our subset of the SAPIENT (BSI Flex 335 v2.0) messages, compiled by Debian's
# protoc into the build tree; only src/io/sapient.cc includes it. Its objects go
# into the radarcal library itself.
add_library(radarcal_sapient_proto OBJECT src/io/proto/sapient.proto)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated)
protobuf_generate(TARGET radarcal_sapient_proto LANGUAGE cpp APPEND_PATH
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(radarcal_sapient_proto
  PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(radarcal_sapient_proto PUBLIC protobuf::libprotobuf)

add_library(radarcal
  src/core/angles.cc
  src/core/azimuth_model.cc
  src/core/distributions.cc
  src/core/geodesy.cc
  src/core/median.cc
  src/core/number_text.cc
  src/core/types.cc
  src/io/asterix048.cc
  src/io/association_io.cc
  src/io/calibration_io.cc
  src/io/csv.cc
  src/io/data_dir.cc
  src/io/file_util.cc
  src/io/format.cc
  src/io/import_log.cc
  src/io/json.cc
  src/io/measurements_io.cc
  src/io/network_io.cc
  src/io/pcap.cc
  src/io/sapient.cc
  src/io/tables_io.cc
  src/io/telemetry.cc
  src/io/utc_time.cc
  src/sim/problem.cc
  src/sim/random.cc
  src/sim/route.cc
  src/sim/simulator.cc
  src/sim/simulator_scene.cc
  src/sim/telemetry_sim.cc
  src/estimators/crlb.cc
  src/estimators/epoch_average.cc
  src/estimators/grouped_cost.cc
  src/estimators/azimuth_model_choice.cc
  src/estimators/model_choice.cc
  src/estimators/batch.cc
  src/estimators/band_matrix.cc
  src/estimators/banded_solver.cc
  src/estimators/batch_problem.cc
  src/estimators/cost_functions.cc
  src/estimators/diagnostics.cc
  src/estimators/information.cc
  src/estimators/radar_series.cc
  src/estimators/robust_loss.cc
  src/estimators/clutter_mixture.cc
  src/estimators/noise.cc
  src/estimators/option_table.cc
  src/estimators/initialization.cc
  src/plan/expected_bound.cc
  src/plan/planner.cc
  src/plan/route_files.cc
  src/estimators/association.cc
  src/estimators/telemetry.cc
  src/estimators/terms.cc
  src/study/records.cc
  src/study/simulated_crlb.cc
  src/study/statistics.cc
  src/study/study.cc
  src/study/association_study.cc
  $<TARGET_OBJECTS:radarcal_sapient_proto>
)
add_dependencies(radarcal radarcal_sapient_proto)
# include/ holds the headers, build/include the generated version.h and the
# umbrella radarcal/radarcal.h (tools/cmake/install.cmake).
target_include_directories(radarcal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(radarcal PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# GeographicLib is used by core/geodesy.cc alone: no public header includes it.
target_link_libraries(radarcal
  PUBLIC Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE protobuf::libprotobuf radarcal::GeographicLib)
target_compile_options(radarcal PRIVATE -Wall -Wextra)

add_executable(radarcal_cli
  tools/radarcal/main.cc
  tools/radarcal/cli.cc
  tools/radarcal/common_flags.cc
  tools/radarcal/report.cc
  tools/radarcal/apply_command.cc
  tools/radarcal/bench_command.cc
  tools/radarcal/calibrate_command.cc
  tools/radarcal/friend_flags.cc
  tools/radarcal/telemetry_flags.cc
  tools/radarcal/friend_study_command.cc
  tools/radarcal/crlb_command.cc
  tools/radarcal/demo_command.cc
  tools/radarcal/expected_crlb_command.cc
  tools/radarcal/import_command.cc
  tools/radarcal/merge_command.cc
  tools/radarcal/output_folder.cc
  tools/radarcal/plan_command.cc
  tools/radarcal/route_flags.cc
  tools/radarcal/simulate_command.cc
  tools/radarcal/study_command.cc
  tools/radarcal/text_util.cc
)
set_target_properties(radarcal_cli PROPERTIES
  OUTPUT_NAME radarcal RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The CLI finds problems/ and data/ at run time (io/data_dir.h, --data_dir):
# no source path is compiled in.
target_link_libraries(radarcal_cli PRIVATE radarcal gflags)
target_compile_options(radarcal_cli PRIVATE -Wall -Wextra)

# cmake --install: library, headers, radarcalConfig.cmake, CLI, share/radarcal.
include(tools/cmake/install.cmake)

# The Python module, when pybind11 is found (tools/python/).
add_subdirectory(tools/python)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# libFuzzer harnesses of the readers (tests/fuzz/, run by tools/fuzz; clang).
option(RADARCAL_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
if(RADARCAL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
