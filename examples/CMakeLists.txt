# One example program per stage, plus the end-to-end job the README runs.
set(DBM_EXAMPLES
  ModelInfo
  GenerateModel
  FillLabels
  CardiacModelDemo
  GeneratePhantom
  RasterizeModel
  RegisterModel
  DeformModel
  TrackModel
  CardiacMotionAnalysis
  )
foreach(example ${DBM_EXAMPLES})
  add_executable(${example} ${example}.cxx)
  if(DBM_STANDALONE)
    target_link_libraries(${example} PRIVATE DeformableBiomechanicalModels ${ITK_LIBRARIES})
    target_compile_options(${example} PRIVATE ${DBM_WARNING_FLAGS})
  else()
    target_link_libraries(${example} PRIVATE ${DeformableBiomechanicalModels_LIBRARIES} ${ITK_LIBRARIES})
  endif()
endforeach()
# The figures of CardiacMotionAnalysis (volume curve, bull's-eye) are drawn by matplotlib through this script.
target_compile_definitions(CardiacMotionAnalysis PRIVATE
  DBM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_cardiac_motion.py")
