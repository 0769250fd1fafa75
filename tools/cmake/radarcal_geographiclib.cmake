# GeographicLib as the imported target radarcal::GeographicLib. Debian ships a
# find module only (no config file, no target); the build and the installed
# radarcalConfig.cmake both include this file, so the exported library names
# the same target in both.
if(NOT TARGET radarcal::GeographicLib)
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
  find_package(GeographicLib REQUIRED)
  add_library(radarcal::GeographicLib INTERFACE IMPORTED)
  set_target_properties(radarcal::GeographicLib PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}")
endif()
