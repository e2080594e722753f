# ASPH-TRIBO built into LAMMPS: LAMMPS' CMake reads this file (installed by
# tools/install-into-lammps.sh as cmake/Modules/Packages/ASPH-TRIBO.cmake) when
# -D PKG_ASPH-TRIBO=on. The package's sources (src/ASPH-TRIBO/*.cpp) are compiled
# into liblammps like those of any package; this file adds what they need.

# LAMMPS' version as YYYYMMDD, for the version switches of asph_compat.h
get_lammps_version(${LAMMPS_SOURCE_DIR}/version.h ASPHTRIBO_LAMMPS_VERSION)

# Eigen 3: found, or downloaded, the way the MACHDYN package does it (the same
# DOWNLOAD_EIGEN3, EIGEN3_URL and EIGEN3_MD5 settings); with MACHDYN in the same
# build its Eigen is the one used
if(NOT PKG_MACHDYN)
  find_package(Eigen3 NO_MODULE)
  if(EIGEN3_FOUND)
    set(DOWNLOAD_EIGEN3_DEFAULT OFF)
  else()
    set(DOWNLOAD_EIGEN3_DEFAULT ON)
  endif()
  option(DOWNLOAD_EIGEN3 "Download Eigen3 instead of using an already installed one)" ${DOWNLOAD_EIGEN3_DEFAULT})
  if(DOWNLOAD_EIGEN3)
    message(STATUS "ASPH-TRIBO: Eigen3 download requested")
    set(EIGEN3_URL "${LAMMPS_THIRDPARTY_URL}/eigen-3.4.0.tar.gz" CACHE STRING "URL for Eigen3 tarball")
    set(EIGEN3_MD5 "4c527a9171d71a72a9d4186e65bea559" CACHE STRING "MD5 checksum of Eigen3 tarball")
    mark_as_advanced(EIGEN3_URL EIGEN3_MD5)
    include(ExternalProject)
    ExternalProject_Add(Eigen3_build URL ${EIGEN3_URL} URL_MD5 ${EIGEN3_MD5}
                        CONFIGURE_COMMAND "" BUILD_COMMAND "" INSTALL_COMMAND "")
    ExternalProject_get_property(Eigen3_build SOURCE_DIR)
    add_library(LAMMPS::EIGEN3 INTERFACE IMPORTED)
    set_target_properties(LAMMPS::EIGEN3 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${SOURCE_DIR}")
    add_dependencies(LAMMPS::EIGEN3 Eigen3_build)
    target_link_libraries(lammps PRIVATE LAMMPS::EIGEN3)
  else()
    mark_as_advanced(Eigen3_DIR)
    if(NOT EIGEN3_FOUND)
      message(FATAL_ERROR "ASPH-TRIBO needs Eigen3: set Eigen3_DIR, or -D DOWNLOAD_EIGEN3=on")
    endif()
    target_link_libraries(lammps PRIVATE Eigen3::Eigen)
  endif()
endif()

# the package's code is C++17 (LAMMPS 2022 and later default to it; 29 Sep 2021 to C++11)
foreach(_t lammps lmp)
  if(TARGET ${_t})
    get_target_property(_std ${_t} CXX_STANDARD)
    if(NOT _std OR _std LESS 17)
      set_target_properties(${_t} PROPERTIES CXX_STANDARD 17)
      message(STATUS "ASPH-TRIBO: ${_t} compiled as C++17 (was C++${_std})")
    endif()
  endif()
endforeach()

# OpenMP threads in pair_style asph come with LAMMPS' own BUILD_OMP (which links
# OpenMP into liblammps); without it the pair loop runs one thread per rank, and its
# "omp simd" loops are still vectorised
set(_asph_sources ${LAMMPS_SOURCE_DIR}/ASPH-TRIBO)
if(NOT BUILD_OMP)
  file(GLOB _asph_cpp ${_asph_sources}/[^.]*.cpp)
  set_property(SOURCE ${_asph_cpp} APPEND PROPERTY COMPILE_OPTIONS -fopenmp-simd)
endif()
# the vectorised pair loop: GCC if-converts (so vectorises) its masked lanes only if FP
# operations may be speculated (LAMMPS enables no FP traps; results are unchanged)
set_property(SOURCE ${_asph_sources}/pair_asph_cluster.cpp ${_asph_sources}/pair_asph_dispatch.cpp
             APPEND PROPERTY COMPILE_OPTIONS -fno-trapping-math)
# the loop's instances, GCC: scheduled before register allocation, minding register
# pressure (fewer spills in the AVX2 loops), as in the plugin build
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_property(SOURCE ${_asph_sources}/pair_asph_dispatch.cpp APPEND
               PROPERTY COMPILE_OPTIONS -fschedule-insns -fsched-pressure)
endif()

# material files (pair_style asph file NAME): after LAMMPS' own search (the name as
# given, $LAMMPS_POTENTIALS), $ASPHTRIBO_POTENTIALS, then LAMMPS' installed
# share/lammps/potentials, then this source tree's potentials/
include(GNUInstallDirs)
target_compile_definitions(lammps PRIVATE ASPHTRIBO_LAMMPS_VERSION=${ASPHTRIBO_LAMMPS_VERSION}
  ASPHTRIBO_INSTALL_POTENTIALS="${CMAKE_INSTALL_FULL_DATADIR}/lammps/potentials"
  ASPHTRIBO_SOURCE_POTENTIALS="${LAMMPS_POTENTIALS_DIR}")
message(STATUS "ASPH-TRIBO: LAMMPS version ${ASPHTRIBO_LAMMPS_VERSION}, material files in ${LAMMPS_POTENTIALS_DIR}")
