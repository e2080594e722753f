# Run by CPack (CPACK_PRE_BUILD_SCRIPTS, cmake/Package.cmake) on the staged tree,
# before it packs: a Debian package installs into /usr, where the compiled-in
# potentials folder of pair_style asph is, and its Python modules go where Debian's
# python3 looks for them.
if(NOT CPACK_ASPHTRIBO_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "asphtribo Debian package: this build installs into "
          "'${CPACK_ASPHTRIBO_PREFIX}'; a Debian package needs /usr: configure with "
          "-DCMAKE_INSTALL_PREFIX=/usr and build again")
endif()
list(FIND CPACK_ASPHTRIBO_PYTHON_PATH "${CPACK_ASPHTRIBO_PYDIR}" _found)
if(_found LESS 0)
  message(FATAL_ERROR "asphtribo Debian package: the Python modules would go to "
          "${CPACK_ASPHTRIBO_PYDIR}, where ${CPACK_ASPHTRIBO_PYTHON} does not look; "
          "configure with -UASPHTRIBO_PYTHON_INSTALL_DIR (its default, lib/python3/dist-packages)")
endif()
foreach(_f IN LISTS CPACK_ASPHTRIBO_CHECK_FILES)
  if(NOT EXISTS "${CPACK_TEMPORARY_DIRECTORY}${_f}")
    message(FATAL_ERROR "asphtribo Debian package: ${_f} "
            "is not in the staged tree ${CPACK_TEMPORARY_DIRECTORY}")
  endif()
endforeach()
