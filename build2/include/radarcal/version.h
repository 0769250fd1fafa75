// The radarcal version this header was installed with (CMake project()).
#ifndef RADARCAL_VERSION_H_
#define RADARCAL_VERSION_H_

#define RADARCAL_VERSION_MAJOR 0
#define RADARCAL_VERSION_MINOR 1
#define RADARCAL_VERSION_PATCH 0
#define RADARCAL_VERSION_STRING "0.1.0"

#endif  // RADARCAL_VERSION_H_
