# GoogleTest suites, named after the class they test. Few executables with many tests each: every file that
# includes ITK headers takes about 10 s to compile.
# VTK is found again here: inside ITK's tree, ITK enters test/ from its own top level where the module's
# imported VTK targets are not visible.
find_package(VTK 9 REQUIRED COMPONENTS IOXML IOLegacy CommonDataModel CommonCore)

set(DBM_GTESTS
  itkBiomechanicalModelGTest.cxx
  itkBiomechanicalModelIOGTest.cxx
  itkVoronoiLabelFillGTest.cxx
  itkLeftVentricleModelSourceGTest.cxx
  itkCardiacPhantomGTest.cxx
  itkMeshToImageRasterizerGTest.cxx
  itkImageToModelDataFilterGTest.cxx
  itkPointSetTransformEstimationGTest.cxx
  itkSliceIntensityNormalizationImageFilterGTest.cxx
  itkSymmetricAffineICPRegistrationGTest.cxx
  itkTensorMassStiffnessGTest.cxx
  itkTensorMassDeformableMeshFilterGTest.cxx
  itkVentricularFunctionGTest.cxx
  itkTemporalMeshTrackerGTest.cxx
  itkCineImageSeriesReaderGTest.cxx
  itkLeftVentricleInitializerGTest.cxx
  itkCardiacMotionAnalyzerGTest.cxx
  itkBasicObjectMethodsGTest.cxx
  )

# Developers' own experiments: extra test sources built into the same driver (not part of the suite).
set(DBM_EXTRA_TESTS "" CACHE STRING "Extra GoogleTest sources to build into the test driver (local experiments)")
list(APPEND DBM_GTESTS ${DBM_EXTRA_TESTS})

# Tests that read ../shared/data find it through this definition and skip when it is absent. The module's own
# source directory, not PROJECT_SOURCE_DIR (ITK's, inside ITK's tree); its real path, for a symlinked module.
get_filename_component(_dbm_default_data "${DeformableBiomechanicalModels_SOURCE_DIR}/../shared/data" REALPATH)
set(DBM_SHARED_DATA_DIR "${_dbm_default_data}" CACHE PATH "The shared data folder (sunnybrook/); tests skip without it")

# Every public header compiles on its own, twice in one translation unit (include guards). ITK's own header
# test globs include/*.h and finds none of the module's headers in include/itk.
function(dbm_add_header_test)
  file(GLOB _headers CONFIGURE_DEPENDS ${DeformableBiomechanicalModels_SOURCE_DIR}/include/itk/*.h)
  set(_sources "")
  foreach(_header ${_headers})
    get_filename_component(DBM_HEADER ${_header} NAME)
    get_filename_component(_name ${_header} NAME_WE)
    set(_source ${CMAKE_CURRENT_BINARY_DIR}/HeaderTest/${_name}HeaderTest.cxx)
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/HeaderTest/HeaderTest.cxx.in ${_source} @ONLY)
    list(APPEND _sources ${_source})
  endforeach()
  add_executable(DeformableBiomechanicalModelsHeaderTest ${_sources}
                 ${CMAKE_CURRENT_SOURCE_DIR}/HeaderTest/HeaderTestMain.cxx)
  target_link_libraries(DeformableBiomechanicalModelsHeaderTest PRIVATE ${ARGN})
  add_test(NAME DeformableBiomechanicalModels.HeaderTest COMMAND DeformableBiomechanicalModelsHeaderTest)
endfunction()

if(NOT DBM_STANDALONE)
  itk_module_test()
  creategoogletestdriver(DeformableBiomechanicalModels "${DeformableBiomechanicalModels-Test_LIBRARIES};VTK::IOXML;VTK::IOLegacy" "${DBM_GTESTS}")
  target_compile_definitions(DeformableBiomechanicalModelsGTestDriver PRIVATE DBM_SHARED_DATA_DIR="${DBM_SHARED_DATA_DIR}"
                             DBM_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
  dbm_add_header_test(${DeformableBiomechanicalModels-Test_LIBRARIES})
  # An ITK program that finds this ITK build, links the module through ITK_LIBRARIES and reads and writes
  # .vtu through ITK's MeshFileReader/Writer.
  if(ITK_BINARY_DIR AND EXISTS "${ITK_BINARY_DIR}/ITKConfig.cmake")
    set(_dbm_itk_dir ${ITK_BINARY_DIR})
  else()
    set(_dbm_itk_dir ${ITK_DIR})
  endif()
  add_test(NAME DeformableBiomechanicalModels.ItkConsumer
    COMMAND ${CMAKE_COMMAND} -DITK_DIR=${_dbm_itk_dir} -DCLIENT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/itk-consumer
            -DCLIENT_PROGRAM=ItkConsumer -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/itk-consumer-work
            -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/RunDownstreamClient.cmake)
  set_tests_properties(DeformableBiomechanicalModels.ItkConsumer PROPERTIES TIMEOUT 900)
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(DeformableBiomechanicalModelsGTests ${DBM_GTESTS})
target_link_libraries(DeformableBiomechanicalModelsGTests PRIVATE DeformableBiomechanicalModels ${ITK_LIBRARIES}
  VTK::IOXML VTK::IOLegacy VTK::CommonDataModel GTest::gtest GTest::gtest_main)
target_compile_options(DeformableBiomechanicalModelsGTests PRIVATE ${DBM_WARNING_FLAGS})
target_compile_definitions(DeformableBiomechanicalModelsGTests PRIVATE DBM_SHARED_DATA_DIR="${DBM_SHARED_DATA_DIR}"
                           DBM_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
# Under the sanitizers the longest accuracy runs (minutes each, several times slower instrumented) are skipped;
# the same code paths run in the instrumented phantom tracking test.
if(DBM_ENABLE_SANITIZERS)
  target_compile_definitions(DeformableBiomechanicalModelsGTests PRIVATE DBM_SANITIZED=1)
endif()
gtest_discover_tests(DeformableBiomechanicalModelsGTests DISCOVERY_MODE PRE_TEST
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES TIMEOUT 600)

# Compile-only: instrumenting it would check nothing more.
if(NOT DBM_ENABLE_SANITIZERS)
  dbm_add_header_test(DeformableBiomechanicalModels ${ITK_LIBRARIES})
  target_compile_options(DeformableBiomechanicalModelsHeaderTest PRIVATE ${DBM_WARNING_FLAGS})
endif()

# A downstream project that find_package()s the installed module and runs a small ITK pipeline with it.
if(NOT DBM_ENABLE_SANITIZERS)
  add_test(NAME DownstreamClient.FindPackageAndRun
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCLIENT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
            -DCLIENT_PROGRAM=DownstreamClient
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream-work -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/RunDownstreamClient.cmake)
  set_tests_properties(DownstreamClient.FindPackageAndRun PROPERTIES TIMEOUT 900)
endif()

# The program users run, on the built-in phantom (examples are not built under the sanitizers).
if(DBM_BUILD_EXAMPLES)
  add_test(NAME CardiacMotionAnalysis.PhantomThroughTheProgram
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:CardiacMotionAnalysis>
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cma-phantom -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/RunCardiacMotionAnalysis.cmake)
  set_tests_properties(CardiacMotionAnalysis.PhantomThroughTheProgram PROPERTIES TIMEOUT 900)
  add_test(NAME RegisterModel.ReportsEveryIterationAndModelInfoTheCavity
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:RegisterModel> -DGENERATE_PHANTOM=$<TARGET_FILE:GeneratePhantom>
            -DMODEL_INFO=$<TARGET_FILE:ModelInfo>
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/register-model -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/RunRegisterModel.cmake)
  set_tests_properties(RegisterModel.ReportsEveryIterationAndModelInfoTheCavity PROPERTIES TIMEOUT 600)
  # The generic model with its options: the default geometry's exact cavity and wall (117.29 and 142.48 mL).
  add_test(NAME GenerateModel.WritesTheModelAndItsExactVolumes
    COMMAND GenerateModel ${CMAKE_CURRENT_BINARY_DIR}/generated-model.vtu --cells 6 8 2 --zoning levels)
  set_tests_properties(GenerateModel.WritesTheModelAndItsExactVolumes PROPERTIES
    PASS_REGULAR_EXPRESSION "tetrahedra: [0-9]+\nexact cavity volume: 117\.28[0-9]* mL\nexact myocardium volume: 142\.48[0-9]* mL")
  add_test(NAME GenerateModel.AnEpicardiumInsideTheEndocardiumIsAnError
    COMMAND GenerateModel ${CMAKE_CURRENT_BINARY_DIR}/unused.vtu --epicardium 20 60)
  set_tests_properties(GenerateModel.AnEpicardiumInsideTheEndocardiumIsAnError PROPERTIES
    PASS_REGULAR_EXPRESSION "GenerateModel: .*epicardium 20")
  # A value that is not a number is an error that names the option (atof read "abc" as 0).
  add_test(NAME ExampleOptions.NotANumberNamesTheOption COMMAND GeneratePhantom --ef abc --output-dir unused)
  add_test(NAME ExampleOptions.CountOutOfRangeNamesTheOption
    COMMAND CardiacMotionAnalysis --phantom bffe --output-dir unused --iterations -1)
  # An unknown choice is an error that lists the choices (it once silently took the default).
  add_test(NAME ExampleOptions.UnknownChoiceNamesTheChoices
    COMMAND RegisterModel model.vtu image.nii.gz out.vtu out.tfm --criterion bogus)
  set_tests_properties(ExampleOptions.UnknownChoiceNamesTheChoices PROPERTIES
    PASS_REGULAR_EXPRESSION "option --criterion: unknown value 'bogus' \\(symmetric, leastsquares\\)")
  set_tests_properties(ExampleOptions.NotANumberNamesTheOption PROPERTIES
    PASS_REGULAR_EXPRESSION "option --ef: 'abc' is not a number")
  set_tests_properties(ExampleOptions.CountOutOfRangeNamesTheOption PROPERTIES
    PASS_REGULAR_EXPRESSION "option --iterations: '-1' is not a number in \\[1, 1e\\+06\\]")
endif()

if(DBM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
