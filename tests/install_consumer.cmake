# CTest driver: install the built tree into a scratch prefix, then configure,
# build and run tests/consumer against it. Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/tests/consumer" -B "${WORK_DIR}/build"
                        "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer against the installed KneeSim failed (${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed (${rc})")
endif()
foreach(program consumer consumer_cmc)
  execute_process(COMMAND "${WORK_DIR}/build/${program}" RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "the consumer program ${program} failed (${rc})")
  endif()
endforeach()

# The installed programs start from the scratch prefix on their own (no
# LD_LIBRARY_PATH: their RUNPATH finds the installed libraries), each answers
# --help, and one runs end to end: a one-step anterior laxity test at 30 deg
# writes its table, summary and plot.
file(GLOB installed_programs "${WORK_DIR}/prefix/bin/kneesim-*")
list(LENGTH installed_programs n_programs)
if(n_programs LESS 9)
  message(FATAL_ERROR "expected the nine kneesim programs in ${WORK_DIR}/prefix/bin, found ${n_programs}")
endif()
foreach(program ${installed_programs})
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH "${program}" --help
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "the installed ${program} --help failed (${rc}): ${err}")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH --unset=KNEESIM_MODEL_DIR
                        "${WORK_DIR}/prefix/bin/kneesim-laxity" --tests ap --angles 30 --steps 1
                        --out "${WORK_DIR}/laxity"
                WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "the installed kneesim-laxity failed (${rc}): ${out}${err}")
endif()
foreach(f laxity_ap.sto summary.json summary.md)
  if(NOT EXISTS "${WORK_DIR}/laxity/${f}")
    message(FATAL_ERROR "the installed kneesim-laxity wrote no ${f} in ${WORK_DIR}/laxity: ${out}${err}")
  endif()
endforeach()
file(GLOB laxity_pngs "${WORK_DIR}/laxity/*.png")
if(EXISTS /usr/bin/python3 AND NOT laxity_pngs)
  message(FATAL_ERROR "the installed kneesim-laxity drew no plot (its installed scripts): ${out}${err}")
endif()
message(STATUS "installed kneesim-laxity: ${out}")

# The installed plot scripts (what the installed programs run, from
# share/kneesim/tools) find the modules they import there: each one is
# imported by Debian's python3 (the scripts' own main() is not run), and a
# figure is saved through the shared plot_common.save().
set(TOOLS "${WORK_DIR}/prefix/share/kneesim/tools")
if(EXISTS /usr/bin/python3)
  foreach(script plot_cmc plot_gait plot_laxity plot_loading plot_sensitivity plot_pressure_map plot_sto)
    if(NOT EXISTS "${TOOLS}/${script}.py")
      message(FATAL_ERROR "${script}.py is not installed in ${TOOLS}")
    endif()
    execute_process(COMMAND /usr/bin/python3 -c "import sys; sys.path.insert(0, sys.argv[1]); import ${script}"
                            "${TOOLS}" WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(rc)
      message(FATAL_ERROR "the installed ${script}.py does not import (${rc}): ${err}")
    endif()
  endforeach()
  execute_process(COMMAND /usr/bin/python3 -c
                          "import sys; sys.path.insert(0, sys.argv[1]); from plot_common import plt, save; fig = plt.figure(); save(fig, sys.argv[2])"
                          "${TOOLS}" "${WORK_DIR}/saved.png" RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc OR NOT EXISTS "${WORK_DIR}/saved.png")
    message(FATAL_ERROR "plot_common.save from the installed tools failed (${rc}): ${err}")
  endif()
endif()

# The Python module (python/README.md), when the build has it: Debian's
# python3 imports kneesim from the scratch prefix alone (not the build tree),
# the module loads the installed libraries beside it, and one call runs (a
# ligament tension of the installed knee and a one-step laxity test).
load_cache("${BUILD_DIR}" READ_WITH_PREFIX KS_ KNEESIM_PYTHON KNEESIM_PYTHON_INSTALL_DIR Python3_EXECUTABLE)
if(KS_KNEESIM_PYTHON)
  set(PYDIR "${WORK_DIR}/prefix/${KS_KNEESIM_PYTHON_INSTALL_DIR}")
  if(NOT EXISTS "${PYDIR}/kneesim/__init__.py")
    message(FATAL_ERROR "the kneesim Python package is not installed in ${PYDIR}")
  endif()
  file(WRITE "${WORK_DIR}/import_kneesim.py" [=[
import math, os, sys
prefix = os.path.realpath(sys.argv[1])
import kneesim
assert os.path.realpath(kneesim.__file__).startswith(prefix), kneesim.__file__
libs = [l.split()[-1] for l in open("/proc/self/maps") if "libkneesim_scenarios" in l]
assert libs and all(os.path.realpath(p).startswith(prefix) for p in libs), libs
spec = kneesim.load_model(os.path.join(sys.argv[2], "knee", "knee.toml"), set=["LCL.reference_strain=0.08"])
lcl = kneesim.KneeModel(spec).ligament_states()["LCL"]
k = spec.ligament("LCL")["stiffness"]
assert abs(lcl["tension_N"] - k * (0.08 - 0.03)) < 1e-6 * k, lcl  # seed Eq 6 at the reference strain
r = kneesim.run_laxity(tests=["ap"], angles=[30], steps=1)
assert r.info["failed_runs"] == 0 and len(r.table("laxity_ap")) == 3
print("kneesim", kneesim.version(), "from", kneesim.__file__)
]=])
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${PYDIR}" --unset=KNEESIM_MODEL_DIR
                          "${KS_Python3_EXECUTABLE}" "${WORK_DIR}/import_kneesim.py" "${WORK_DIR}/prefix"
                          "${WORK_DIR}/prefix/share/kneesim/models"
                  WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "the installed kneesim Python module failed (${rc}): ${out}${err}")
  endif()
  message(STATUS "${out}")
endif()
