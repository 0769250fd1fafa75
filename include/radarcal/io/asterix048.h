// ASTERIX category 048 (EUROCONTROL, monoradar target reports), decoded from
// its public specification: data blocks CAT (1 octet), LEN (2 octets, big
// endian, including these 3) and records, each an FSPEC (FX-extended, FRN
// 1..28 of the UAP) and the items it announces in UAP order. radarcal reads
//   I048/010 SAC/SIC (which radar), I048/140 time of day (1/128 s),
//   I048/040 RHO (slant range, 1/256 NM) and THETA (360/2^16 deg),
//   I048/161 track number, I048/110 3D height (25 ft, two's complement);
// every other item is skipped by its length rule (fixed, FX-extended,
// repetitive, compound I048/130 and I048/120, explicit SP and RE). Category
// 034 blocks (the same radars' service messages) are skipped whole. Input is
// raw concatenated data blocks or a pcap capture of UDP datagrams holding
// them (io/pcap.h).
#ifndef RADARCAL_IO_ASTERIX048_H_
#define RADARCAL_IO_ASTERIX048_H_

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/io/import_log.h"

namespace radarcal {

inline constexpr double kMetresPerNauticalMile = 1852.0;
inline constexpr double kRhoLsbM = kMetresPerNauticalMile / 256.0;  // 7.234 m
inline constexpr double kThetaLsbDeg = 360.0 / 65536.0;
inline constexpr double kTimeOfDayLsbS = 1.0 / 128.0;
inline constexpr double kHeightLsbM = 25.0 * 0.3048;  // 25 ft

// The items of one record that radarcal reads, as raw codes.
struct Cat048Record {
  std::size_t offset = 0;  // of its FSPEC in the input
  bool has_source = false;
  int sac = 0, sic = 0;
  bool has_time = false;
  std::uint32_t time_of_day = 0;  // 1/128 s since midnight UTC
  bool has_position = false;
  std::uint32_t rho = 0;    // 1/256 NM
  std::uint32_t theta = 0;  // 360/2^16 deg
  bool has_track = false;
  int track_number = 0;  // 12 bits
  bool has_height = false;
  int height = 0;  // 25 ft, signed 14 bits
};

struct AsterixCounts {
  std::int64_t blocks = 0;
  std::int64_t records = 0;
  std::int64_t cat034_blocks = 0;
};

// Decodes concatenated data blocks; calls `on_record` for each CAT048 record
// (it may fail the decode by returning false with an error). Offsets in
// errors and records are `base_offset` + the offset in `bytes`.
bool DecodeAsterixBlocks(
    std::string_view bytes, std::size_t base_offset, const std::string& name,
    const std::function<bool(const Cat048Record&, std::string*)>& on_record,
    AsterixCounts* counts, std::string* error);

// One record: FSPEC and the items that are set (in UAP order), plus an
// I048/020 (single PSR) and I048/170 (two octets, FX) so that a reader must
// skip variable items.
std::string EncodeCat048Record(const Cat048Record& record);
// A data block of category 048 around whole records.
std::string Cat048DataBlock(const std::string& records);

// Reads one input (raw blocks, or pcap when it starts with a pcap magic)
// into `builder`, which must have a --network with asterix_sac_sic keys.
bool ParseAsterix048(std::string_view bytes, const std::string& name,
                     ImportBuilder* builder, std::string* error);
bool ReadAsterix048File(const std::string& path, ImportBuilder* builder,
                        std::string* error);
// Ends the import: adds the quantisation to the network's sigmas (RHO's
// LSB^2/12 to range_sigma_m, THETA's to azimuth_sigma_deg, where given) and
// sorts the detections.
bool FinishAsterix048(ImportBuilder* builder, ImportedLog* log,
                      std::string* error);
bool ImportAsterix048(const std::vector<std::string>& paths,
                      const ImportOptions& options, ImportedLog* log,
                      std::string* error);

struct AsterixWriteOptions {
  std::int64_t start_unix_ns = 0;  // UTC of time_s = 0
  // The network origin's height: I048/110 heights are origin height + ENU up.
  double origin_height_m = 0.0;
  int udp_port = 8600;  // pcap: destination port
};

// The flight as CAT048 data blocks, one record per block, per measurement:
// the radar's asterix_sac_sic, time of day, RHO/THETA rounded to their LSBs,
// track number 1, I048/110 for 3D radars.
std::vector<std::string> Asterix048BlocksFromFlight(
    const FlightLog& log, const AsterixWriteOptions& options);
// The same blocks as one pcap capture of UDP datagrams.
std::string Asterix048PcapFromFlight(const FlightLog& log,
                                     const AsterixWriteOptions& options);

}  // namespace radarcal

#endif  // RADARCAL_IO_ASTERIX048_H_
