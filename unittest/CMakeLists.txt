# Tests: C++ unit tests of the math layer (GoogleTest), LAMMPS-level tests
# through the Python module and the executables (pytest, one ctest each),
# MPI tests, and plugin loading into a LAMMPS built with PLUGIN.
find_package(GTest REQUIRED)
include(GoogleTest)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/math/CMakeLists.txt)
  add_subdirectory(math)
endif()

# A LAMMPS with the PLUGIN package, as a shared library, from the same source
# (core + PLUGIN only); cached in the build tree, so later builds reuse it.
option(ASPHTRIBO_PLUGIN_HOST "Build a LAMMPS with PLUGIN to test 'plugin load'" ON)
set(ASPHTRIBO_PLUGIN_HOST_LMP "" CACHE FILEPATH
    "An lmp with PLUGIN (shared library) to test 'plugin load' in; empty: build one")
set(LAMMPS_PYTHON_DIR "" CACHE PATH
    "Directory holding the lammps Python module of LAMMPS_LIBRARY; empty: the python3's own")
set(PLUGIN_HOST_LMP "")
if(ASPHTRIBO_PLUGIN_HOST_LMP)
  set(PLUGIN_HOST_LMP ${ASPHTRIBO_PLUGIN_HOST_LMP})
elseif(ASPHTRIBO_PLUGIN_HOST)
  include(ExternalProject)
  set(_host ${CMAKE_BINARY_DIR}/lammps-plugin-host)
  ExternalProject_Add(lammps_plugin_host
    SOURCE_DIR ${LAMMPS_TOP}/cmake
    BINARY_DIR ${_host}
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON -DPKG_PLUGIN=ON
               -DBUILD_MPI=ON -DBUILD_OMP=OFF -DWITH_JPEG=OFF -DWITH_PNG=OFF
               -DWITH_GZIP=OFF -DWITH_FFMPEG=OFF -DBUILD_TOOLS=OFF -DBUILD_DOC=OFF
               -DLAMMPS_SIZES=smallbig
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${_host} --target lmp
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${_host}/lmp
    LOG_CONFIGURE ON LOG_BUILD ON LOG_OUTPUT_ON_FAILURE ON)
  set(PLUGIN_HOST_LMP ${_host}/lmp)
endif()

set(_pydir "")
if(LAMMPS_PYTHON_DIR)
  set(_pydir "${LAMMPS_PYTHON_DIR}:")
endif()
set(ASPHTRIBO_TEST_ENV
  "PYTHONPATH=${_pydir}${CMAKE_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tools:${CMAKE_CURRENT_SOURCE_DIR}"
  "ASPHTRIBO_LAMMPS_VERSION=${LAMMPS_VERSION_NUMBER}"
  "ASPHTRIBO_LAMMPS_PYTHON_DIR=${LAMMPS_PYTHON_DIR}"
  "ASPHTRIBO_BUILD=${CMAKE_BINARY_DIR}"
  "ASPHTRIBO_SOURCE=${PROJECT_SOURCE_DIR}"
  "ASPHTRIBO_LMP_ASPH=$<TARGET_FILE:lmp_asph>"
  "ASPHTRIBO_PLUGIN=$<TARGET_FILE:asphtriboplugin>"
  "ASPHTRIBO_PLUGIN_HOST_LMP=${PLUGIN_HOST_LMP}"
  "ASPHTRIBO_MPIEXEC=${MPIEXEC_EXECUTABLE}"
  "ASPHTRIBO_PYTHON=${Python3_EXECUTABLE}"
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1" "OMP_NUM_THREADS=1")

file(GLOB _pytests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.py)
foreach(_t ${_pytests})
  get_filename_component(_name ${_t} NAME_WE)
  get_filename_component(_dir ${_t} DIRECTORY)
  get_filename_component(_group ${_dir} NAME)
  add_test(NAME ${_group}.${_name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${_t}
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${_group}.${_name} PROPERTIES ENVIRONMENT "${ASPHTRIBO_TEST_ENV}"
                       SKIP_RETURN_CODE 5 TIMEOUT 900)
endforeach()

# installs a .deb system-wide (root only; skipped otherwise): no other test beside it
if(TEST foundation.test_debian_package)
  set_tests_properties(foundation.test_debian_package PROPERTIES RUN_SERIAL TRUE)
endif()
