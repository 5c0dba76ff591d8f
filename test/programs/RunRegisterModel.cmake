# First, without --phase on the 4D phantom: an error that says so. Then runs RegisterModel on the first frame of a three-frame phantom (the initializer needs 3 frames) and checks
# that it reports every ICP iteration (its observer was once attached as a const command, which the filter's
# non-const events never call) and writes the registered model and the transform; then ModelInfo on the
# registered model, whose LV cavity must be the phantom's exact end-diastolic cavity (ground-truth.csv) within
# 10 % (measured: 116 mL against 120).
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND "${GENERATE_PHANTOM}" --frames 3 --output-dir "${WORK_DIR}" RESULT_VARIABLE rv
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "GeneratePhantom failed (${rv}):\n${err}")
endif()
# A 4D image given to a 3D tool without --phase is an error (it once used frame 0 and dropped the direction).
execute_process(COMMAND "${PROGRAM}" "${WORK_DIR}/generic-model.vtu" "${WORK_DIR}/phantom.nii.gz"
                        "${WORK_DIR}/unused.vtu" "${WORK_DIR}/unused.tfm"
                RESULT_VARIABLE rv OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rv EQUAL 0 OR NOT err MATCHES "holds 3 phases: choose one with --phase \\(0-2\\)")
  message(FATAL_ERROR "RegisterModel on a 4D image without --phase (${rv}):\n${out}\n${err}")
endif()
execute_process(COMMAND "${PROGRAM}" "${WORK_DIR}/generic-model.vtu" "${WORK_DIR}/phantom.nii.gz"
                        "${WORK_DIR}/registered.vtu" "${WORK_DIR}/registered.tfm" --phase 0
                RESULT_VARIABLE rv OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "RegisterModel failed (${rv}):\n${out}\n${err}")
endif()
foreach(stage rigid similarity affine)
  string(REGEX MATCHALL "${stage} [0-9]+: [0-9]+ matches, mean distance [0-9.e+-]+ mm" lines "${out}")
  list(LENGTH lines n)
  if(n LESS 1)
    message(FATAL_ERROR "RegisterModel printed no ${stage} iteration:\n${out}")
  endif()
endforeach()
foreach(f registered.vtu registered.tfm)
  if(NOT EXISTS "${WORK_DIR}/${f}")
    message(FATAL_ERROR "RegisterModel did not write ${f}")
  endif()
endforeach()

execute_process(COMMAND "${MODEL_INFO}" "${WORK_DIR}/registered.vtu" RESULT_VARIABLE rv OUTPUT_VARIABLE info
                ERROR_VARIABLE err)
if(NOT rv EQUAL 0)
  message(FATAL_ERROR "ModelInfo failed (${rv}):\n${info}\n${err}")
endif()
if(NOT info MATCHES "volume: [0-9.e+]+ mm\\^3 \\([0-9.e+]+ mL\\)")
  message(FATAL_ERROR "ModelInfo printed no volume in mm^3 and mL:\n${info}")
endif()
if(NOT info MATCHES "LV cavity volume: ([0-9]+)(\\.[0-9]*)? mL")
  message(FATAL_ERROR "ModelInfo printed no LV cavity volume:\n${info}")
endif()
set(cavity ${CMAKE_MATCH_1})
file(STRINGS "${WORK_DIR}/ground-truth.csv" truth)
list(GET truth 1 first) # frame, phase, time, cavity (mL), myocardium (mL)
string(REPLACE "," ";" first "${first}")
list(GET first 3 exact)
string(REGEX MATCH "^[0-9]+" exact "${exact}")
math(EXPR low "${exact} * 9 / 10")
math(EXPR high "${exact} * 11 / 10 + 1")
if(cavity LESS low OR cavity GREATER high)
  message(FATAL_ERROR "registered cavity ${cavity} mL, the phantom's exact ED cavity ${exact} mL")
endif()
message(STATUS "registered cavity ${cavity} mL, exact ${exact} mL")
