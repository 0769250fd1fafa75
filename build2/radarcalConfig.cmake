# radarcalConfig.cmake: find_package(radarcal) gives radarcal::radarcal, with
# its dependencies found here (Debian 12 packages, tools/setup).

####### Expanded from @PACKAGE_INIT@ by configure_package_config_file() #######
####### Any changes to this file will be overwritten by the next CMake run ####
####### The input file was radarcalConfig.cmake.in                            ########

get_filename_component(PACKAGE_PREFIX_DIR "${CMAKE_CURRENT_LIST_DIR}/../../../" ABSOLUTE)

macro(set_and_check _var _file)
  set(${_var} "${_file}")
  if(NOT EXISTS "${_file}")
    message(FATAL_ERROR "File or directory ${_file} referenced by variable ${_var} does not exist !")
  endif()
endmacro()

macro(check_required_components _NAME)
  foreach(comp ${${_NAME}_FIND_COMPONENTS})
    if(NOT ${_NAME}_${comp}_FOUND)
      if(${_NAME}_FIND_REQUIRED_${comp})
        set(${_NAME}_FOUND FALSE)
      endif()
    endif()
  endforeach()
endmacro()

####################################################################################

# Where the bundled problems/ and data/ are (the CLI finds them by itself).
# Set before the dependencies: their config files redefine PACKAGE_PREFIX_DIR.
set(radarcal_DATA_DIR "${PACKAGE_PREFIX_DIR}/share/radarcal")
if(NOT EXISTS "${radarcal_DATA_DIR}/problems")
  message(FATAL_ERROR "radarcal: no problems/ in ${radarcal_DATA_DIR}")
endif()

include(CMakeFindDependencyMacro)
find_dependency(Ceres 2.1)
find_dependency(nlohmann_json 3)
# A static libradarcal links these too (they are private to a shared one).
find_dependency(Protobuf)
include("${CMAKE_CURRENT_LIST_DIR}/radarcal_geographiclib.cmake")

include("${CMAKE_CURRENT_LIST_DIR}/radarcalTargets.cmake")
check_required_components(radarcal)
