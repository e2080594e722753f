# The Debian package: in a build against Debian's LAMMPS (liblammps0, python3-lammps)
# configured with -DCMAKE_INSTALL_PREFIX=/usr,
#     cmake --build BUILD --target package        (or: cd BUILD && cpack)
# makes BUILD/asphtribo_<version>_<arch>.deb of the install rules' files (without
# asphtribo-env.sh: the installed programs and modules are on Debian's own paths).
# Its dependencies: the lammps packages lmp_asph was built against, at exactly their
# version (dpkg-query), Debian's MPI runtime and python3-numpy; the libraries' packages
# from dpkg-shlibdeps. Included from CMakeLists.txt after the targets; reads
# _liblammps (what lmp_asph links) and ASPHTRIBO_PYTHON_INSTALL_DIR.

set(ASPHTRIBO_DEB_MAINTAINER "ASPH-TRIBO developers" CACHE STRING
    "Maintainer field of the Debian package")

# which Debian package holds the liblammps that lmp_asph links, and its version
set(_deb_why "")
find_program(ASPHTRIBO_DPKG_QUERY dpkg-query)
find_program(ASPHTRIBO_DPKG dpkg)
find_program(ASPHTRIBO_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(NOT ASPHTRIBO_DPKG_QUERY OR NOT ASPHTRIBO_DPKG)
  set(_deb_why "no dpkg-query here (not a Debian system)")
elseif(NOT ASPHTRIBO_DPKG_SHLIBDEPS)
  set(_deb_why "no dpkg-shlibdeps: apt-get install dpkg-dev")
elseif(TARGET "${_liblammps}")
  set(_deb_why "lmp_asph links ${_liblammps} of a CMake install of LAMMPS, not Debian's")
else()
  get_filename_component(_deb_lib "${_liblammps}" REALPATH)
  execute_process(COMMAND ${ASPHTRIBO_DPKG_QUERY} -S "${_deb_lib}"
                  OUTPUT_VARIABLE _deb_owner RESULT_VARIABLE _rc ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  # "liblammps0:amd64: /usr/lib/x86_64-linux-gnu/liblammps.so.0"
  if(NOT _rc EQUAL 0 OR NOT _deb_owner MATCHES "^([^:, ]+)(:[^:, ]+)?: ")
    set(_deb_why "lmp_asph links ${_deb_lib}, which no Debian package holds")
  else()
    set(ASPHTRIBO_DEB_LAMMPS_PACKAGE "${CMAKE_MATCH_1}")
    execute_process(COMMAND ${ASPHTRIBO_DPKG_QUERY} -W -f=\${Version} ${ASPHTRIBO_DEB_LAMMPS_PACKAGE}
                    OUTPUT_VARIABLE ASPHTRIBO_DEB_LAMMPS_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${ASPHTRIBO_DPKG_QUERY} -W -f=\${Version} python3-lammps
                    OUTPUT_VARIABLE _deb_pyversion RESULT_VARIABLE _rc ERROR_QUIET
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT _rc EQUAL 0 OR _deb_pyversion STREQUAL "")
      set(_deb_why "python3-lammps is not installed")
    elseif(NOT _deb_pyversion STREQUAL ASPHTRIBO_DEB_LAMMPS_VERSION)
      set(_deb_why "python3-lammps ${_deb_pyversion} and ${ASPHTRIBO_DEB_LAMMPS_PACKAGE} ${ASPHTRIBO_DEB_LAMMPS_VERSION} differ")
    endif()
  endif()
endif()

if(NOT _deb_why STREQUAL "")
  message(STATUS "Debian package: not available (${_deb_why})")
  return()
endif()
execute_process(COMMAND ${ASPHTRIBO_DPKG} --print-architecture
                OUTPUT_VARIABLE _deb_arch OUTPUT_STRIP_TRAILING_WHITESPACE)
set(_pin "(= ${ASPHTRIBO_DEB_LAMMPS_VERSION})")
message(STATUS "Debian package: asphtribo_${PROJECT_VERSION}_${_deb_arch}.deb "
               "(target package), for ${ASPHTRIBO_DEB_LAMMPS_PACKAGE} ${_pin}")

set(ASPHTRIBO_DEB_PYDIR "${ASPHTRIBO_PYTHON_INSTALL_DIR}")
if(NOT IS_ABSOLUTE "${ASPHTRIBO_DEB_PYDIR}")
  set(ASPHTRIBO_DEB_PYDIR "${CMAKE_INSTALL_PREFIX}/${ASPHTRIBO_DEB_PYDIR}")
endif()
# the Python modules' byte code: compiled at installation, removed before removal
configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/postinst.in ${CMAKE_BINARY_DIR}/debian/postinst @ONLY)
configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/prerm.in ${CMAKE_BINARY_DIR}/debian/prerm @ONLY)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME asphtribo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${ASPHTRIBO_DEB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "adaptive SPH for elastic solids and dry sliding friction, a LAMMPS package")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION_SUMMARY}
 ASPH-TRIBO adds adaptive smoothed particle hydrodynamics (each particle an
 anisotropic kernel, a tensor G that evolves with the flow) and the tools of
 dry-friction simulations to Debian's LAMMPS: lmp_asph (lmp with the package
 built in), the plugin asphtriboplugin.so, the Python module asphtribo for
 python3-lammps, the asph-* tools, the material file SiO2_alpha.asph, the
 documentation and the examples (/usr/share/asphtribo/examples).")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)          # asphtribo_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "${ASPHTRIBO_DEB_LAMMPS_PACKAGE} ${_pin}, python3-lammps ${_pin}, mpi-default-bin, python3, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/debian/postinst ${CMAKE_BINARY_DIR}/debian/prerm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
set(CPACK_STRIP_FILES ON)
# install with DESTDIR, so that the install rules see the final prefix (_config.py
# and the compiled-in potentials folder name it)
set(CPACK_SET_DESTDIR ON)
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
# the default component only: not asphtribo-env.sh (component env)
set(CPACK_INSTALL_CMAKE_PROJECTS "${CMAKE_BINARY_DIR};asphtribo;Unspecified;/")
# checked in the staged tree before packing (cmake/PackageCheck.cmake): Debian's
# python3 finds the modules in /usr/lib/python3/dist-packages; pair_style asph looks
# for material files in the CMAKE_INSTALL_FULL_DATADIR compiled into it
set(CPACK_ASPHTRIBO_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_ASPHTRIBO_CHECK_FILES
    "${ASPHTRIBO_DEB_PYDIR}/asphtribo/__init__.py"
    "${ASPHTRIBO_DEB_PYDIR}/asphtribo_tools/__init__.py"
    "${CMAKE_INSTALL_FULL_BINDIR}/lmp_asph"
    "${CMAKE_INSTALL_FULL_DATADIR}/asphtribo/potentials/SiO2_alpha.asph")
# where that python3 looks for modules (-E: whatever PYTHONPATH says here)
execute_process(COMMAND ${Python3_EXECUTABLE} -E -c "import sys; print(';'.join(sys.path))"
                OUTPUT_VARIABLE CPACK_ASPHTRIBO_PYTHON_PATH OUTPUT_STRIP_TRAILING_WHITESPACE)
set(CPACK_ASPHTRIBO_PYDIR "${ASPHTRIBO_DEB_PYDIR}")
set(CPACK_ASPHTRIBO_PYTHON "${Python3_EXECUTABLE}")
set(CPACK_PRE_BUILD_SCRIPTS ${CMAKE_CURRENT_LIST_DIR}/PackageCheck.cmake)
include(CPack)
