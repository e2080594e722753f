# Run by CPack (CPACK_PRE_BUILD_SCRIPTS, cmake/Package.cmake) on the staged tree,
# before it packs: a Debian package installs into /usr, where Debian's python3 finds
# the modules and where the compiled-in potentials folder of pair_style asph is.
if(NOT CPACK_ASPHTRIBO_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "asphtribo Debian package: this build installs into "
          "'${CPACK_ASPHTRIBO_PREFIX}'; a Debian package needs /usr: configure with "
          "-DCMAKE_INSTALL_PREFIX=/usr and build again")
endif()
foreach(_f IN LISTS CPACK_ASPHTRIBO_CHECK_FILES)
  if(NOT EXISTS "${CPACK_TEMPORARY_DIRECTORY}${_f}")
    message(FATAL_ERROR "asphtribo Debian package: ${_f} "
            "is not in the staged tree ${CPACK_TEMPORARY_DIRECTORY}")
  endif()
endforeach()
