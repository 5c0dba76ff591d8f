# The only place that lists the ITK modules this module depends on. The top-level
# CMakeLists.txt reads it in all three build modes (inside ITK's tree, against an ITK
# build tree, standalone against an installed ITK).
get_filename_component(MY_CURRENT_DIR "${CMAKE_CURRENT_LIST_FILE}" PATH)
file(READ "${MY_CURRENT_DIR}/README.md" DOCUMENTATION)

itk_module(DeformableBiomechanicalModels
  ENABLE_SHARED
  DEPENDS
    ITKCommon
    ITKMesh
    ITKIOMeshBase
    ITKEigen3
    ITKImageFunction
    ITKTransform
  COMPILE_DEPENDS
    ITKImageSources
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKDistanceMap
    ITKIOMeshVTK
    ITKIOImageBase
    ITKIOMeta
    ITKIONIFTI
    ITKIOGDCM
    ITKIOTransformBase
    ITKIOTransformInsightLegacy
  FACTORY_NAMES
    MeshIO::VTKUnstructuredGrid
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
  )
