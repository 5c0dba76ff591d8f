# libFuzzer targets for the model readers (DBM_BUILD_FUZZERS=ON with Clang; scripts/run-fuzzers.sh builds and
# runs them). The inputs they found are kept in corpus/ and read by the test suite in every build.
foreach(_target fuzz_BiomechanicalModelFileReader fuzz_VTKUnstructuredGridMeshIO)
  add_executable(${_target} dbmModelFileFuzzer.cxx)
  target_link_libraries(${_target} PRIVATE DeformableBiomechanicalModels ${ITK_LIBRARIES})
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_VTKUnstructuredGridMeshIO PRIVATE DBM_FUZZ_MESH_IO)
