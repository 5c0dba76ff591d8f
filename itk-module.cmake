# The only place that lists the ITK modules this module depends on. The top-level
# CMakeLists.txt reads it in all three build modes (inside ITK's tree, against an ITK
# build tree, standalone against an installed ITK).
set(DOCUMENTATION "Volumetric biomechanical models of the heart (linear tetrahedra with regions, fibres and \
materials) that segment and track 4D cardiac images: rasterization, Voronoi label fill, symmetric affine ICP, \
tensor-mass deformable model, temporal tracking and cardiac function, after Sermesant et al. 2003.")

itk_module(DeformableBiomechanicalModels
  ENABLE_SHARED
  DEPENDS
    ITKCommon
    ITKMesh
    ITKIOMeshBase
    ITKEigen3
    ITKImageFunction
    ITKTransform
    ITKIOImageBase
    ITKIOGDCM
  PRIVATE_DEPENDS
    ITKGDCM
    ITKZLIB
  COMPILE_DEPENDS
    ITKImageSources
  TEST_DEPENDS
    ITKTestKernel
    ITKGoogleTest
    ITKDistanceMap
    ITKIOMeshVTK
    ITKIOMeta
    ITKIONIFTI
    ITKIOPNG
    ITKIOTransformBase
    ITKIOTransformInsightLegacy
  FACTORY_NAMES
    MeshIO::VTKUnstructuredGrid
  DESCRIPTION
    "${DOCUMENTATION}"
  EXCLUDE_FROM_DEFAULT
  )
