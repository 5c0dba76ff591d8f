/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
// VoronoiLabelFill against ITK's DanielssonDistanceMapImageFilter (Voronoi map, approximate) and
// SignedMaurerDistanceMapImageFilter (exact distances, no labels): a 256^3 image with 200 random seeds of
// 17 labels, at 1 and 2 threads (the benchmark argument).

#include "itkVoronoiLabelFill.h"

#include "itkDanielssonDistanceMapImageFilter.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <benchmark/benchmark.h>

#include <random>

namespace
{
using LabelImageType = itk::Image<unsigned short, 3>;
using FloatImageType = itk::Image<float, 3>;

LabelImageType::Pointer
MakeSeeds()
{
  static LabelImageType::Pointer image;
  if (image)
  {
    return image;
  }
  image = LabelImageType::New();
  image->SetRegions(itk::Size<3>{ { 256, 256, 256 } });
  image->Allocate(true);
  std::mt19937 rng(2003);
  for (unsigned int i = 0; i < 200; ++i)
  {
    LabelImageType::IndexType idx;
    for (unsigned int d = 0; d < 3; ++d)
    {
      idx[d] = static_cast<long>(rng() % 256);
    }
    image->SetPixel(idx, static_cast<unsigned short>(1 + rng() % 17));
  }
  return image;
}

void
BM_Voronoi_Module(benchmark::State & state)
{
  auto input = MakeSeeds();
  for (auto _ : state)
  {
    auto filter = itk::VoronoiLabelFill<LabelImageType>::New();
    filter->SetInput(input);
    filter->SetNumberOfWorkUnits(static_cast<unsigned int>(state.range(0)));
    filter->Update();
    benchmark::DoNotOptimize(filter->GetOutput()->GetBufferPointer());
  }
}

void
BM_Voronoi_Danielsson(benchmark::State & state)
{
  auto input = MakeSeeds();
  for (auto _ : state)
  {
    auto filter = itk::DanielssonDistanceMapImageFilter<LabelImageType, FloatImageType, LabelImageType>::New();
    filter->SetInput(input);
    filter->InputIsBinaryOff();
    filter->UseImageSpacingOn();
    filter->SetNumberOfWorkUnits(static_cast<unsigned int>(state.range(0)));
    filter->Update();
    benchmark::DoNotOptimize(filter->GetVoronoiMap()->GetBufferPointer());
  }
}

void
BM_Voronoi_MaurerDistanceOnly(benchmark::State & state)
{
  auto input = MakeSeeds();
  for (auto _ : state)
  {
    auto filter = itk::SignedMaurerDistanceMapImageFilter<LabelImageType, FloatImageType>::New();
    filter->SetInput(input);
    filter->SetBackgroundValue(0);
    filter->UseImageSpacingOn();
    filter->SquaredDistanceOff();
    filter->SetNumberOfWorkUnits(static_cast<unsigned int>(state.range(0)));
    filter->Update();
    benchmark::DoNotOptimize(filter->GetOutput()->GetBufferPointer());
  }
}
} // namespace

BENCHMARK(BM_Voronoi_Module)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Voronoi_Danielsson)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_Voronoi_MaurerDistanceOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
