// radarcal: calibrates the north (azimuth) error of every radar in a network
// from one flight of a friend drone. See `radarcal --help`.
#include "cli.h"

int main(int argc, char** argv) { return radarcal::cli::Main(argc, argv); }
