// Where radarcal's bundled problems/ and data/ are at run time. No source path
// is compiled in: the folder is given (--data_dir, a Python argument), named by
// $RADARCAL_DATA_DIR, or found at a fixed place relative to the running binary
// in its install prefix: P/bin/radarcal and P/lib/python3/dist-packages/ beside
// P/share/radarcal. The build tree mirrors that with build/share/radarcal
// linking to the sources (build/radarcal, build/python/).
#ifndef RADARCAL_IO_DATA_DIR_H_
#define RADARCAL_IO_DATA_DIR_H_

#include <string>
#include <vector>

namespace radarcal {

// The environment variable that names the data folder.
inline constexpr char kDataDirEnvironment[] = "RADARCAL_DATA_DIR";

// The data folder: `explicit_dir` when not empty, else $RADARCAL_DATA_DIR when
// set and not empty, else the first <folder of binary_path>/<relative> of
// `beside_binary` that exists. The folder must hold problems/ and data/; false
// with a reason that names what was tried and how to fix it. Only these fixed
// places are tried, never the folders above them: a prefix moved into another
// tree must not pick up that tree's data.
bool FindDataDir(const std::string& explicit_dir,
                 const std::string& binary_path,
                 const std::vector<std::string>& beside_binary,
                 std::string* dir, std::string* why);

// Where the data is relative to the command line's binary: P/bin/../share,
// and build/share for build/radarcal.
inline const std::vector<std::string> kDataBesideCli = {"../share/radarcal",
                                                        "share/radarcal"};

// The path of the running executable (/proc/self/exe), "" when unknown.
std::string RunningExecutablePath();

}  // namespace radarcal

#endif  // RADARCAL_IO_DATA_DIR_H_
