# The compiled part of the module: the model type and its VTK-backed file IO. VTK stays private to
# this library so that a user who includes the module's headers does not pull VTK into their build.
set(DeformableBiomechanicalModels_SRCS
  itkBiomechanicalModel.cxx
  itkTetrahedralMeshTopology.cxx
  itkLeftVentricleModelSource.cxx
  itkCardiacPhantom.cxx
  itkVentricularFunction.cxx
  itkModelSliceOverlay.cxx
  itkMyocardialStrainFilter.cxx
  itkCineStudyIndex.cxx
  itkImageFileIntegrity.cxx
  itkHugePageAdvice.cxx
  itkVTKFileScreening.cxx
  itkVTKUnstructuredGridConversion.cxx
  itkBiomechanicalModelFileReader.cxx
  itkBiomechanicalModelFileWriter.cxx
  itkBiomechanicalModelSeriesWriter.cxx
  itkVTKUnstructuredGridMeshIO.cxx
  itkVTKUnstructuredGridMeshIOFactory.cxx
  itkMeshToImageRasterizer.cxx
  itkCardiacPhantomImageSource.cxx
  itkImageToModelDataFilter.cxx
  itkSymmetricAffineICPRegistration.cxx
  itkTensorMassDeformableMeshFilter.cxx
  itkTemporalMeshTracker.cxx
  itkLeftVentricleInitializer.cxx
  itkPointSetTransformEstimation.cxx
  itkBoundaryPointSearch.cxx
  )

if(NOT DBM_STANDALONE)
  itk_module_add_library(DeformableBiomechanicalModels ${DeformableBiomechanicalModels_SRCS})
  target_link_libraries(DeformableBiomechanicalModels PRIVATE VTK::IOXML VTK::IOCore VTK::IOLegacy VTK::CommonDataModel)
  # ITK 5.2's tree sets CMAKE_CXX_STANDARD 11; the module's headers use C++14 (generic lambdas, aggregates with
  # default member initialisers), so it is required of every target that links the module.
  target_compile_features(DeformableBiomechanicalModels PUBLIC cxx_std_14)
  return()
endif()

add_library(DeformableBiomechanicalModels SHARED ${DeformableBiomechanicalModels_SRCS})
include(GenerateExportHeader)
generate_export_header(DeformableBiomechanicalModels
  EXPORT_MACRO_NAME DeformableBiomechanicalModels_EXPORT
  EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/include/DeformableBiomechanicalModelsExport.h)
target_include_directories(DeformableBiomechanicalModels PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include/itk>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${DBM_INSTALL_INCLUDE_DIR}>)
target_link_libraries(DeformableBiomechanicalModels PUBLIC ${DBM_ITK_LIBRARIES}
  PRIVATE VTK::IOXML VTK::IOCore VTK::IOLegacy VTK::CommonDataModel VTK::CommonCore)
target_compile_features(DeformableBiomechanicalModels PUBLIC cxx_std_14)
target_compile_options(DeformableBiomechanicalModels PRIVATE ${DBM_WARNING_FLAGS})
set_target_properties(DeformableBiomechanicalModels PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
install(TARGETS DeformableBiomechanicalModels EXPORT DeformableBiomechanicalModelsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/DeformableBiomechanicalModelsExport.h
        DESTINATION ${DBM_INSTALL_INCLUDE_DIR})
