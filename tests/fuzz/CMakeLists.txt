# libFuzzer harnesses of the readers, one per input format (README,
# "Reliability"). Built by tools/fuzz in its own folder with Debian's clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DRADARCAL_FUZZ=ON
# Each harness is <name>_fuzz.cc here, with seeds in corpus/<name>/ and a
# dictionary dict/<name>.dict; tools/fuzz runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RADARCAL_FUZZ needs clang (libFuzzer): "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

# The readers alone: core, io and sim (layers 1-3 depend on nothing below
# them) and the route files of plan (which need only those), compiled with coverage for libFuzzer, ASan and UBSan.
set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all
               -fno-omit-frame-pointer -O2 -g)
get_target_property(reader_sources radarcal SOURCES)
list(FILTER reader_sources INCLUDE REGEX
     "^src/(core|io|sim)/|^src/plan/route_files.cc")
list(TRANSFORM reader_sources PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(radarcal_readers_fuzz STATIC ${reader_sources})
target_include_directories(radarcal_readers_fuzz
  PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(radarcal_readers_fuzz SYSTEM PRIVATE
  ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(radarcal_readers_fuzz
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE radarcal_sapient_proto ${GeographicLib_LIBRARIES})
target_compile_options(radarcal_readers_fuzz PRIVATE
  ${fuzz_flags} -fsanitize=fuzzer-no-link)

# One harness per reader.
set(RADARCAL_FUZZ_HARNESSES
  network measurements calibration problem sapient asterix pcap telemetry
  route)
foreach(name IN LISTS RADARCAL_FUZZ_HARNESSES)
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE radarcal_readers_fuzz)
  target_compile_options(${name}_fuzz PRIVATE ${fuzz_flags} -fsanitize=fuzzer)
  target_link_options(${name}_fuzz PRIVATE
    -fsanitize=fuzzer,address,undefined)
endforeach()
list(TRANSFORM RADARCAL_FUZZ_HARNESSES APPEND _fuzz
     OUTPUT_VARIABLE fuzz_targets)
add_custom_target(fuzz_harnesses DEPENDS ${fuzz_targets})
