# LAMMPS headers for the build: from LAMMPS_SOURCE_DIR, or fetched from Debian's
# source package of the installed lammps (cached in the build tree).
# Debian's liblammps-dev lacks fmt/, atom_vec.h, lammpsplugin.h, command.h, ...
if(LAMMPS_SOURCE_DIR)
  get_filename_component(_dir "${LAMMPS_SOURCE_DIR}" ABSOLUTE)
  if(EXISTS "${_dir}/src/lammps.h")
    set(LAMMPS_TOP "${_dir}")
  elseif(EXISTS "${_dir}/lammps.h")
    get_filename_component(LAMMPS_TOP "${_dir}/.." ABSOLUTE)
  else()
    message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} has no lammps.h in it or in its src/")
  endif()
elseif(LAMMPS_DIR)
  message(FATAL_ERROR "LAMMPS_DIR names another LAMMPS than the installed "
          "Debian one: set LAMMPS_SOURCE_DIR to a source tree of that LAMMPS version as well "
          "(the headers the styles need; an install has only some of them)")
else()
  set(_cache "${CMAKE_BINARY_DIR}/_lammps_source")
  execute_process(COMMAND sh ${PROJECT_SOURCE_DIR}/cmake/fetch-lammps-source.sh "${_cache}"
                  RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "Could not fetch Debian's source of lammps (see above). "
            "Install liblammps-dev, or set LAMMPS_SOURCE_DIR to a LAMMPS source tree.")
  endif()
  set(LAMMPS_TOP "${_cache}/lammps")
endif()
set(LAMMPS_SRC "${LAMMPS_TOP}/src")
foreach(_h fmt/format.h atom_vec.h lammpsplugin.h command.h version.h)
  if(NOT EXISTS "${LAMMPS_SRC}/${_h}")
    message(FATAL_ERROR "LAMMPS source ${LAMMPS_SRC} lacks ${_h}")
  endif()
endforeach()
file(STRINGS "${LAMMPS_SRC}/version.h" _v REGEX "LAMMPS_VERSION")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" LAMMPS_VERSION_STRING "${_v}")
message(STATUS "LAMMPS headers: ${LAMMPS_SRC} (LAMMPS ${LAMMPS_VERSION_STRING})")

# LAMMPS' version as a number (29 Sep 2021 -> 20210929), for the version-dependent
# code of src/ASPH-TRIBO/asph_compat.h (compile definition ASPHTRIBO_LAMMPS_VERSION)
string(REGEX MATCH "^([0-9]+) ([A-Za-z]+) ([0-9]+)" _m "${LAMMPS_VERSION_STRING}")
if(NOT _m)
  message(FATAL_ERROR "Cannot read the LAMMPS version from '${LAMMPS_VERSION_STRING}'")
endif()
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND _months "${CMAKE_MATCH_2}" _mon)
math(EXPR _mon "${_mon} + 1")
math(EXPR LAMMPS_VERSION_NUMBER "${CMAKE_MATCH_3} * 10000 + ${_mon} * 100 + ${CMAKE_MATCH_1}")
message(STATUS "LAMMPS version number: ${LAMMPS_VERSION_NUMBER}")
