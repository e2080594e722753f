# Writes asphtribo-env.sh from asphtribo-env.sh.in: the build tree's (at configure
# time, from CMakeLists.txt) and the install's (cmake --install, in script mode:
#   cmake -DOUT=... -DSELF=... -DWHAT=... -DBIN="d1|d2" -DPY="d1|d2" -DPLUGIN_DIR=...
#         -P this file; OUT is where to write it (with DESTDIR), SELF its final path).
# The first directory of BIN and PY comes first in PATH and PYTHONPATH.
set(_ASPHTRIBO_ENV_TEMPLATE ${CMAKE_CURRENT_LIST_DIR}/asphtribo-env.sh.in)
function(asphtribo_write_env out self what bin py plugin_dir)
  set(ENV_LINES "")
  foreach(_var PATH PYTHONPATH)
    if(_var STREQUAL "PATH")
      string(REPLACE "|" ";" _dirs "${bin}")
    else()
      string(REPLACE "|" ";" _dirs "${py}")
    endif()
    list(REVERSE _dirs)
    foreach(_d IN LISTS _dirs)
      string(APPEND ENV_LINES "_asphtribo_prepend ${_var} \"${_d}\"\n")
    endforeach()
  endforeach()
  string(APPEND ENV_LINES "_asphtribo_prepend LAMMPS_PLUGIN_PATH \"${plugin_dir}\"\n"
                          "_asphtribo_prepend LD_LIBRARY_PATH \"${plugin_dir}\"")
  set(ENV_WHAT "${what}")
  set(ENV_SELF "${self}")
  configure_file(${_ASPHTRIBO_ENV_TEMPLATE} ${out} @ONLY)
endfunction()

if(CMAKE_SCRIPT_MODE_FILE)
  asphtribo_write_env("${OUT}" "${SELF}" "${WHAT}" "${BIN}" "${PY}" "${PLUGIN_DIR}")
endif()
