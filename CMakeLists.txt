# ASPH-TRIBO: adaptive SPH for elastic solids and dry-friction tools, as a LAMMPS package.
cmake_minimum_required(VERSION 3.16)
project(asphtribo VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)

option(ASPHTRIBO_ENABLE_TESTS "Build the tests (and, for them, a LAMMPS with PLUGIN)" ON)
set(LAMMPS_SOURCE_DIR "" CACHE PATH
    "LAMMPS source tree (top or src/) whose headers to build against; empty: fetch Debian's source of the installed lammps")
set(LAMMPS_LIBRARY "" CACHE FILEPATH "liblammps to link lmp_asph against; empty: LAMMPS_DIR's, or the system's")
set(LAMMPS_DIR "" CACHE PATH "lib/cmake/LAMMPS of an installed LAMMPS (CMake install) to link lmp_asph against")
set(LAMMPS_SIZES "LAMMPS_SMALLBIG" CACHE STRING "Integer sizes LAMMPS was built with (LAMMPS_SMALLBIG, LAMMPS_BIGBIG, LAMMPS_SMALLSMALL)")
set(Python3_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "python3 that has the lammps module (Debian's python3-lammps)")

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 REQUIRED NO_MODULE)

include(cmake/LAMMPSSource.cmake)    # sets LAMMPS_SRC, LAMMPS_TOP, LAMMPS_VERSION_STRING

# ---------------------------------------------------------------- the package
# src/ASPH-TRIBO: the package as LAMMPS takes it (styles and their math headers);
# src/loaders: what loads it into a LAMMPS that was built without it (the registration,
# the clear hook, the plugin-command shim, the plugin's entry points, lmp_asph's main)
file(GLOB ASPHTRIBO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ASPH-TRIBO/*.cpp)

add_library(asphtribo_objs OBJECT ${ASPHTRIBO_SOURCES})
set_target_properties(asphtribo_objs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(asphtribo_objs PUBLIC ${PROJECT_SOURCE_DIR}/src/ASPH-TRIBO ${LAMMPS_SRC}
                           ${MPI_CXX_INCLUDE_DIRS})
target_compile_definitions(asphtribo_objs PUBLIC ${LAMMPS_SIZES} ASPHTRIBO_LAMMPS_VERSION=${LAMMPS_VERSION_NUMBER} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX
  ASPHTRIBO_INSTALL_POTENTIALS="${CMAKE_INSTALL_FULL_DATADIR}/asphtribo/potentials"
  ASPHTRIBO_SOURCE_POTENTIALS="${PROJECT_SOURCE_DIR}/potentials")
target_link_libraries(asphtribo_objs PUBLIC Eigen3::Eigen)
target_compile_options(asphtribo_objs PRIVATE -Wall -Wextra -Wno-unused-parameter)
# the vectorised pair loop: GCC if-converts (and so vectorises) its masked lanes only if
# FP operations may be speculated; results are unchanged (LAMMPS enables no FP traps)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ASPH-TRIBO/pair_asph_cluster.cpp
                            ${PROJECT_SOURCE_DIR}/src/ASPH-TRIBO/pair_asph_dispatch.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
# the loop's instances, GCC: scheduled before register allocation, minding register
# pressure (x86 GCC schedules only after it by default), which spills less in the
# 16-register AVX2 loops (doc/performance.md, section 5)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/ASPH-TRIBO/pair_asph_dispatch.cpp APPEND
               PROPERTY COMPILE_OPTIONS -fschedule-insns -fsched-pressure)
endif()
# OpenMP threads in pair_style asph (doc/pair_asph.md, Threads: LAMMPS' count or keyword threads)
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(asphtribo_objs PUBLIC OpenMP::OpenMP_CXX)
endif()

add_library(asphtribo_loaders OBJECT ${PROJECT_SOURCE_DIR}/src/loaders/asph_register.cpp
            ${PROJECT_SOURCE_DIR}/src/loaders/asph_clear_hook.cpp
            ${PROJECT_SOURCE_DIR}/src/loaders/command_plugin_shim.cpp)
set_target_properties(asphtribo_loaders PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(asphtribo_loaders PUBLIC ${PROJECT_SOURCE_DIR}/src/loaders)
# ASPHTRIBO_VERSION: the one version number, which the loaders print when they load
target_compile_definitions(asphtribo_loaders PUBLIC ASPHTRIBO_VERSION="${PROJECT_VERSION}")
target_link_libraries(asphtribo_loaders PUBLIC asphtribo_objs)
target_compile_options(asphtribo_loaders PRIVATE -Wall -Wextra -Wno-unused-parameter)
# opt-in, not portable: tune for the build machine's CPU
option(ASPHTRIBO_NATIVE "Compile the package with -march=native (binaries for this CPU only)" OFF)
if(ASPHTRIBO_NATIVE)
  target_compile_options(asphtribo_objs PRIVATE -march=native)
endif()

# the pair loop alone, timed without LAMMPS (bench/loop_bench.py; built on request only:
# cmake --build BUILD --target asph_loop_bench)
add_executable(asph_loop_bench EXCLUDE_FROM_ALL bench/loop_bench.cpp
               src/ASPH-TRIBO/pair_asph_cluster.cpp src/ASPH-TRIBO/pair_asph_dispatch.cpp)
target_include_directories(asph_loop_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/ASPH-TRIBO)
target_link_libraries(asph_loop_bench PRIVATE Eigen3::Eigen)
target_compile_options(asph_loop_bench PRIVATE -Wall -Wextra -fopenmp-simd)
# position-independent as in the plugin and lmp_asph, so that the code is the same
set_target_properties(asph_loop_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(ASPHTRIBO_NATIVE)
  target_compile_options(asph_loop_bench PRIVATE -march=native)
endif()

# plugin: links no liblammps (nor MPI); takes both from the host process
add_library(asphtriboplugin MODULE src/loaders/asphtribo_plugin.cpp)
target_link_libraries(asphtriboplugin PRIVATE asphtribo_loaders asphtribo_objs ${CMAKE_DL_LIBS})
set_target_properties(asphtriboplugin PROPERTIES PREFIX "" POSITION_INDEPENDENT_CODE ON)

# drop-in executable for LAMMPS libraries without PLUGIN
if(LAMMPS_LIBRARY)
  set(_liblammps ${LAMMPS_LIBRARY})
elseif(LAMMPS_DIR)
  # an installed LAMMPS (its lib/cmake/LAMMPS); the headers still come from a source
  # tree of the same version (an install has only some of them)
  find_package(LAMMPS CONFIG REQUIRED)
  set(_liblammps LAMMPS::lammps)
else()
  find_library(_liblammps NAMES lammps REQUIRED)
endif()
message(STATUS "lmp_asph links ${_liblammps}")
add_executable(lmp_asph src/loaders/lmp_asph_main.cpp)
target_link_libraries(lmp_asph PRIVATE asphtribo_loaders asphtribo_objs ${_liblammps} MPI::MPI_CXX ${CMAKE_DL_LIBS})
# an installed lmp_asph finds a liblammps outside the system's paths where it was linked
# (explicitly for LAMMPS_LIBRARY: CMake's link-path RPATH leaves out directories inside
# the source or build tree, where tools/install-and-test.sh builds the 2025 LAMMPS)
set_target_properties(lmp_asph PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
if(LAMMPS_LIBRARY)
  get_filename_component(_libdir "${LAMMPS_LIBRARY}" DIRECTORY)
  get_filename_component(_libdir "${_libdir}" REALPATH)
  if(NOT _libdir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
    set_property(TARGET lmp_asph APPEND PROPERTY INSTALL_RPATH "${_libdir}")
  endif()
endif()

# Python module: the package's .py files plus _config.py saying where the plugin is
# lib/, not CMAKE_INSTALL_LIBDIR: with the prefix /usr that is lib/<multiarch>, where
# Debian's python3 does not look
set(ASPHTRIBO_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH
    "Where (under the prefix) to install the Python module asphtribo")
set(ASPHTRIBO_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/asphtribo" CACHE PATH
    "Where (under the prefix) to install asphtriboplugin.so")
file(GLOB ASPHTRIBO_PY CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/asphtribo/*.py)
set(PYBUILD ${CMAKE_BINARY_DIR}/python/asphtribo)
add_custom_target(asphtribo_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PYBUILD}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ASPHTRIBO_PY} ${PYBUILD}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PYBUILD}/_config.py -DPLUGIN=$<TARGET_FILE:asphtriboplugin>
          -DLMP_ASPH=$<TARGET_FILE:lmp_asph> -DPOTENTIALS=${PROJECT_SOURCE_DIR}/potentials
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/WritePyConfig.cmake
  DEPENDS ${ASPHTRIBO_PY} asphtriboplugin lmp_asph
  COMMENT "Python module asphtribo in ${PYBUILD}")

# ---------------------------------------------------------------- install
install(TARGETS asphtriboplugin LIBRARY DESTINATION ${ASPHTRIBO_PLUGIN_INSTALL_DIR})
install(TARGETS lmp_asph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${ASPHTRIBO_PY} DESTINATION ${ASPHTRIBO_PYTHON_INSTALL_DIR}/asphtribo)
install(CODE "execute_process(COMMAND \${CMAKE_COMMAND}
  -DOUT=\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${ASPHTRIBO_PYTHON_INSTALL_DIR}/asphtribo/_config.py
  -DPLUGIN=\${CMAKE_INSTALL_PREFIX}/${ASPHTRIBO_PLUGIN_INSTALL_DIR}/asphtriboplugin.so
  -DLMP_ASPH=\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/lmp_asph
  -DPOTENTIALS=\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/asphtribo/potentials
  -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/WritePyConfig.cmake)")
install(PROGRAMS tools/asph-build tools/asph-sweep tools/asph-analyze tools/asph-plot tools/asph-figures
        DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY tools/asphtribo_tools DESTINATION ${ASPHTRIBO_PYTHON_INSTALL_DIR}
        PATTERN __pycache__ EXCLUDE)
install(DIRECTORY potentials/ DESTINATION ${CMAKE_INSTALL_DATADIR}/asphtribo/potentials)
# README.md links doc/...: keep that layout under the doc folder
install(DIRECTORY doc DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/asphtribo/examples)
install(FILES README.md LICENSE CITATION.cff CHANGELOG.md cmake/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ---------------------------------------------------------------- tests
if(ASPHTRIBO_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(unittest)
endif()

# ---------------------------------------------------------------- environment
# asphtribo-env.sh: `. build/asphtribo-env.sh` puts lmp_asph, the tools and the Python
# modules of this build tree on PATH and PYTHONPATH (doc/tools.md); cmake --install
# writes one for the install, into its bin/
include(cmake/WriteEnvScript.cmake)
set(_envpy "${CMAKE_BINARY_DIR}/python|${PROJECT_SOURCE_DIR}/tools")
if(LAMMPS_PYTHON_DIR)
  set(_envpy "${LAMMPS_PYTHON_DIR}|${_envpy}")
endif()
asphtribo_write_env(${CMAKE_BINARY_DIR}/asphtribo-env.sh ${CMAKE_BINARY_DIR}/asphtribo-env.sh
  "the build tree ${CMAKE_BINARY_DIR}" "${CMAKE_BINARY_DIR}|${PROJECT_SOURCE_DIR}/tools"
  "${_envpy}" "${CMAKE_BINARY_DIR}")
set(_envpy "\${CMAKE_INSTALL_PREFIX}/${ASPHTRIBO_PYTHON_INSTALL_DIR}")
if(IS_ABSOLUTE "${ASPHTRIBO_PYTHON_INSTALL_DIR}")
  set(_envpy "${ASPHTRIBO_PYTHON_INSTALL_DIR}")
endif()
if(LAMMPS_PYTHON_DIR)
  set(_envpy "${LAMMPS_PYTHON_DIR}|${_envpy}")
endif()
install(CODE "execute_process(COMMAND \${CMAKE_COMMAND}
  -DOUT=\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/asphtribo-env.sh
  -DSELF=\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/asphtribo-env.sh
  \"-DWHAT=the install in \${CMAKE_INSTALL_PREFIX}\"
  -DBIN=\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
  \"-DPY=${_envpy}\"
  -DPLUGIN_DIR=\${CMAKE_INSTALL_PREFIX}/${ASPHTRIBO_PLUGIN_INSTALL_DIR}
  -P ${PROJECT_SOURCE_DIR}/cmake/WriteEnvScript.cmake)" COMPONENT env)

# ---------------------------------------------------------------- Debian package
include(cmake/Package.cmake)
