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
// SymmetricAffineICPRegistration: one full rigid -> similarity -> affine registration of the 10,152-tet
// generic model to a 256x256x18 bright-blood phantom frame (Rician noise, SNR 20), with the symmetric
// criterion (the module) and with least squares (the baseline), and one boundary search over all surface
// vertices. The PoseGrid cases register from 27 start poses (rotations 0/15/30 deg, offsets 0/10/15 mm,
// scales 0.8/1/1.25) and report as counters the success rate (mean surface distance to the true
// boundaries under 1.5 voxels) and the collapses (det A < 0.1 or a degenerate estimate).

#include "dbmRegistrationHelpers.h"
#include "itkLeftVentricleModelSource.h"
#include "itkTetrahedralMeshTopology.h"

#include "vnl/vnl_det.h"

#include <benchmark/benchmark.h>

namespace
{
using namespace dbm_registration;

struct Data
{
  SourceType::Pointer                    frame;
  ModelType::Pointer                     model;
  itk::LeftVentricleModelSource::Pointer source;
};

const Data &
Setup()
{
  static Data data;
  if (!data.frame)
  {
    data.frame = Frame(Modality::BrightBlood);
    itk::Size<3> size = { { 256, 256, 18 } };
    data.frame->SetSizeKeepingCentre(size);
    data.frame->Update();
    data.source = itk::LeftVentricleModelSource::New();
    data.source->Update();
    data.model = data.source->GetOutput();
  }
  return data;
}

RegistrationType::Pointer
Run(RegistrationType::CriterionType criterion, const RegistrationType::TransformType * start)
{
  const Data & d = Setup();
  auto         registration = RegistrationType::New();
  registration->SetInput(d.model);
  registration->SetImage(d.frame->GetOutput());
  registration->SetInitialTransform(start);
  registration->SetCriterion(criterion);
  Configure(registration->GetModifiableBoundarySearch(), Modality::BrightBlood, 20.0);
  registration->Update();
  return registration;
}

void
Registration(benchmark::State & state, RegistrationType::CriterionType criterion)
{
  const Data & d = Setup();
  auto         start = StartPose(d.model, d.frame->GetModifiablePhantom(), 15.0, 10.0, 1.1);
  for (auto _ : state)
  {
    auto registration = Run(criterion, start);
    state.counters["icp_iterations"] = registration->GetTotalIterations();
  }
}

void
BM_Registration_Module(benchmark::State & state)
{
  Registration(state, RegistrationType::CriterionType::Symmetric);
}

void
BM_Registration_LeastSquares(benchmark::State & state)
{
  Registration(state, RegistrationType::CriterionType::LeastSquares);
}

void
BM_BoundarySearch_Module(benchmark::State & state)
{
  const Data &                       d = Setup();
  const itk::TetrahedralMeshTopology topology(d.model);
  auto                               start = StartPose(d.model, d.frame->GetModifiablePhantom(), 0.0, 0.0, 1.0);
  auto                               positions = itk::TetrahedralMeshTopology::GetPositions(d.model);
  for (auto & p : positions)
    p = start->TransformPoint(p);
  const auto normals = topology.ComputeVertexNormals(positions);
  auto       search = SearchType::New();
  const auto target = search->Bind(d.frame->GetOutput(), d.model, topology);
  Configure(search, Modality::BrightBlood, 20.0);
  for (auto _ : state)
  {
    auto matches = search->Search(target, positions, normals);
    benchmark::DoNotOptimize(matches.data());
  }
  state.counters["surface_vertices"] = topology.GetSurfaceVertices().size();
}

void
PoseGrid(benchmark::State & state, RegistrationType::CriterionType criterion)
{
  const Data & d = Setup();
  const double voxel = d.frame->GetSpacing()[0];
  for (auto _ : state)
  {
    unsigned int success = 0, collapse = 0, total = 0;
    double       worst = 0.0;
    for (const double degrees : { 0.0, 15.0, 30.0 })
      for (const double offset : { 0.0, 10.0, 15.0 })
        for (const double scale : { 0.8, 1.0, 1.25 })
        {
          ++total;
          auto start = StartPose(d.model, d.frame->GetModifiablePhantom(), degrees, offset, scale);
          try
          {
            auto         registration = Run(criterion, start);
            const double det = vnl_det(registration->GetTransform()->GetMatrix().GetVnlMatrix());
            const double distance =
              MeanSurfaceDistance(registration->GetOutput(), d.frame->GetModifiablePhantom(), 0.0);
            worst = std::max(worst, distance);
            collapse += det < 0.1;
            success += distance < 1.5 * voxel && det >= 0.1;
          }
          catch (const itk::ExceptionObject &)
          {
            ++collapse;
          }
        }
    state.counters["success_rate"] = static_cast<double>(success) / total;
    state.counters["collapses"] = collapse;
    state.counters["worst_mean_distance_mm"] = worst;
  }
}

void
BM_RegistrationPoseGrid_Module(benchmark::State & state)
{
  PoseGrid(state, RegistrationType::CriterionType::Symmetric);
}

void
BM_RegistrationPoseGrid_LeastSquares(benchmark::State & state)
{
  PoseGrid(state, RegistrationType::CriterionType::LeastSquares);
}
} // namespace

BENCHMARK(BM_Registration_Module)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Registration_LeastSquares)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoundarySearch_Module)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RegistrationPoseGrid_Module)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_RegistrationPoseGrid_LeastSquares)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
