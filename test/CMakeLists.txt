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
  itkImageToTetrahedronDataFilterGTest.cxx
  itkPointSetTransformEstimationGTest.cxx
  itkSymmetricAffineICPRegistrationGTest.cxx
  itkTensorMassStiffnessGTest.cxx
  itkTensorMassDeformableMeshFilterGTest.cxx
  itkVentricularFunctionGTest.cxx
  itkTemporalMeshTrackerGTest.cxx
  itkCineImageSeriesReaderGTest.cxx
  itkLeftVentricleInitializerGTest.cxx
  itkCardiacMotionAnalyzerGTest.cxx
  )

# Developers' own experiments: extra test sources built into the same driver (not part of the suite).
set(DBM_EXTRA_TESTS "" CACHE STRING "Extra GoogleTest sources to build into the test driver (local experiments)")
list(APPEND DBM_GTESTS ${DBM_EXTRA_TESTS})

# Tests that read ../shared/data find it through this definition and skip when it is absent.
get_filename_component(DBM_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

if(NOT DBM_STANDALONE)
  itk_module_test()
  creategoogletestdriver(DeformableBiomechanicalModels "${DeformableBiomechanicalModels-Test_LIBRARIES};VTK::IOXML;VTK::IOLegacy" "${DBM_GTESTS}")
  target_compile_definitions(DeformableBiomechanicalModelsGTestDriver PRIVATE DBM_SHARED_DATA_DIR="${DBM_SHARED_DATA_DIR}")
  return()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(DeformableBiomechanicalModelsGTests ${DBM_GTESTS})
target_link_libraries(DeformableBiomechanicalModelsGTests PRIVATE DeformableBiomechanicalModels ${ITK_LIBRARIES}
  VTK::IOXML VTK::IOLegacy VTK::CommonDataModel GTest::gtest GTest::gtest_main)
target_compile_options(DeformableBiomechanicalModelsGTests PRIVATE ${DBM_WARNING_FLAGS})
target_compile_definitions(DeformableBiomechanicalModelsGTests PRIVATE DBM_SHARED_DATA_DIR="${DBM_SHARED_DATA_DIR}")
# Under the sanitizers the longest accuracy runs (minutes each, several times slower instrumented) are skipped;
# the same code paths run in the instrumented phantom tracking test.
if(DBM_ENABLE_SANITIZERS)
  target_compile_definitions(DeformableBiomechanicalModelsGTests PRIVATE DBM_SANITIZED=1)
endif()
gtest_discover_tests(DeformableBiomechanicalModelsGTests DISCOVERY_MODE PRE_TEST
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES TIMEOUT 600)

# A downstream project that find_package()s the installed module and runs a small ITK pipeline with it.
if(NOT DBM_ENABLE_SANITIZERS)
  add_test(NAME DownstreamClient.FindPackageAndRun
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCLIENT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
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
  # A value that is not a number is an error that names the option (atof read "abc" as 0).
  add_test(NAME ExampleOptions.NotANumberNamesTheOption COMMAND GeneratePhantom --ef abc --output-dir unused)
  add_test(NAME ExampleOptions.CountOutOfRangeNamesTheOption
    COMMAND CardiacMotionAnalysis --phantom bffe --output-dir unused --iterations -1)
  set_tests_properties(ExampleOptions.NotANumberNamesTheOption PROPERTIES
    PASS_REGULAR_EXPRESSION "option --ef: 'abc' is not a number")
  set_tests_properties(ExampleOptions.CountOutOfRangeNamesTheOption PROPERTIES
    PASS_REGULAR_EXPRESSION "option --iterations: '-1' is not a number in \\[1, 1e\\+06\\]")
endif()

if(DBM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
