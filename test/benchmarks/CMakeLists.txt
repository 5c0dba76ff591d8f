# Google Benchmark programs, one per stage: bench_<stage>. Each runs the module's case BM_<Stage>_Module
# side by side with its baselines BM_<Stage>_<Baseline> on the same arguments.
# Run: build/test/benchmarks/bench_voronoi --benchmark_format=json
find_package(benchmark REQUIRED)
set(DBM_BENCHMARKS bench_voronoi bench_rasterizer bench_registration bench_tensormass bench_tracker)
foreach(bench ${DBM_BENCHMARKS})
  add_executable(${bench} ${bench}.cxx)
  target_link_libraries(${bench} PRIVATE DeformableBiomechanicalModels ${ITK_LIBRARIES} benchmark::benchmark)
  target_compile_options(${bench} PRIVATE ${DBM_WARNING_FLAGS})
  target_include_directories(${bench} PRIVATE ${PROJECT_SOURCE_DIR}/test)
endforeach()
# The baselines a user would otherwise call: VTK's probe filter and its ICP (benchmarks may link VTK's filters;
# the library keeps VTK for file IO only).
find_package(VTK 9 REQUIRED COMPONENTS FiltersCore CommonDataModel CommonCore)
target_link_libraries(bench_rasterizer PRIVATE VTK::FiltersCore VTK::CommonDataModel VTK::CommonCore)
target_link_libraries(bench_registration PRIVATE VTK::CommonDataModel VTK::CommonCore)
