# One example program per stage, plus the end-to-end job the README runs.
set(DBM_EXAMPLES
  ModelInfo
  FillLabels
  CardiacModelDemo
  GeneratePhantom
  RasterizeModel
  RegisterModel
  DeformModel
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
