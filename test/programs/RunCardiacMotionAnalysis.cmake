# Runs CardiacMotionAnalysis on the built-in phantom, as README command 1 does, and checks what it wrote: every
# file other tools read, and the EF within 1 point of the phantom's exact EF at its frames (issue 15); then the
# SPECT phantom's EF likewise.

# |EF - exact| < 1 point for the summary.json in DIR, without floating point in CMake: compared in hundredths.
function(check_ejection_fraction dir)
  file(READ "${dir}/summary.json" summary)
  string(JSON ef GET "${summary}" EF_percent)
  string(JSON exact GET "${summary}" phantom_exact EF_percent)
  string(JSON input GET "${summary}" input)
  foreach(v ef exact)
    string(REGEX MATCH "^-?[0-9]+" whole "${${v}}")
    string(REGEX MATCH "\\.([0-9][0-9]?)" fraction "${${v}}")
    set(digits "${CMAKE_MATCH_1}")
    string(LENGTH "${digits}" len)
    if(len EQUAL 0)
      set(digits "00")
    elseif(len EQUAL 1)
      set(digits "${digits}0")
    endif()
    math(EXPR ${v}_hundredths "${whole} * 100 + 1${digits} - 100")
  endforeach()
  math(EXPR difference "${ef_hundredths} - ${exact_hundredths}")
  if(difference LESS -100 OR difference GREATER 100)
    message(FATAL_ERROR "${input}: EF ${ef} % against the phantom's exact ${exact} %: more than 1 point apart")
  endif()
  message(STATUS "CardiacMotionAnalysis on ${input}: EF ${ef} % (exact ${exact} %)")
endfunction()

# The program on a phantom preset into a fresh DIR (extra arguments after DIR); a non-zero exit fails the test.
function(run_analysis preset dir)
  file(REMOVE_RECURSE "${dir}")
  execute_process(COMMAND "${PROGRAM}" --phantom ${preset} ${ARGN} --output-dir "${dir}" RESULT_VARIABLE rv
                  ERROR_VARIABLE progress)
  if(NOT rv EQUAL 0)
    message(FATAL_ERROR "CardiacMotionAnalysis --phantom ${preset} failed (${rv}):\n${progress}")
  endif()
endfunction()

run_analysis(bffe "${WORK_DIR}")
foreach(f summary.json volumes.csv slices.csv strain_aha.csv models.pvd models_0000.vtu models_0014.vtu
          overlays/ED_frame00_slice09.png)
  if(NOT EXISTS "${WORK_DIR}/${f}")
    message(FATAL_ERROR "CardiacMotionAnalysis did not write ${f}")
  endif()
endforeach()
file(READ "${WORK_DIR}/summary.json" summary)
string(JSON frames GET "${summary}" frames)
string(JSON discEf GET "${summary}" disc_summation EF_percent) # fails when the key is missing
# The minimum wall is the phantom's in-plane pixel, measured, not a constant.
string(JSON wall GET "${summary}" parameters minimum_wall_mm value)
string(JSON wallAutomatic GET "${summary}" parameters minimum_wall_mm automatic)
if(NOT wall GREATER 0 OR NOT wallAutomatic STREQUAL "ON")
  message(FATAL_ERROR "summary.json: minimum_wall_mm ${wall} (automatic ${wallAutomatic}), expected a measured pixel")
endif()
# The generic model's subdivision is listed (the default, Kuhn).
string(JSON subdivision GET "${summary}" parameters subdivision value)
if(NOT subdivision STREQUAL "kuhn")
  message(FATAL_ERROR "summary.json: subdivision '${subdivision}', expected the default 'kuhn'")
endif()
math(EXPR lines "${frames} + 1")
file(STRINGS "${WORK_DIR}/volumes.csv" volumes)
list(LENGTH volumes n)
if(NOT n EQUAL lines)
  message(FATAL_ERROR "volumes.csv has ${n} lines, expected ${lines}")
endif()
# slices.csv: one row per frame and slice (the slices counted by the ED overlays, one per slice).
file(GLOB overlays "${WORK_DIR}/overlays/ED_*.png")
list(LENGTH overlays slices)
math(EXPR lines "${frames} * ${slices} + 1")
file(STRINGS "${WORK_DIR}/slices.csv" sections)
list(LENGTH sections n)
if(NOT n EQUAL lines)
  message(FATAL_ERROR "slices.csv has ${n} lines, expected ${lines} (${frames} frames, ${slices} slices)")
endif()
check_ejection_fraction("${WORK_DIR}")

# SPECT (8 frames of 4.5 mm voxels, Gaussian noise by default for this preset).
run_analysis(spect "${WORK_DIR}-spect" --no-figures)
check_ejection_fraction("${WORK_DIR}-spect")
