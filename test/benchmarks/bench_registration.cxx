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
// vertices. BM_Registration_VTKICP is what a user of VTK would run instead: vtkIterativeClosestPointTransform
// (affine) of the model's surface vertices onto a fixed cloud, the boundary points the module's search finds
// from the same start pose (VTK's ICP matches closest points in a cloud; it does not search the image again).
// Both report the mean surface distance to the phantom's true boundaries (mean_distance_mm). The PoseGrid cases
// register from 27 start poses (rotations 0/15/30 deg, offsets 0/10/15 mm, scales 0.8/1/1.25) and report as counters
// the success rate (mean surface distance to the true boundaries under 1.5 voxels) and the collapses (det A < 0.1 or a
// degenerate estimate).

#include "dbmRegistrationHelpers.h"
#include "itkLeftVentricleModelSource.h"
#include "itkTetrahedralMeshTopology.h"

#include "vnl/vnl_det.h"
#include "vtkCellArray.h"
#include "vtkIterativeClosestPointTransform.h"
#include "vtkLandmarkTransform.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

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
    data.frame->UpdateLargestPossibleRegion(); // its requested region is still the first, smaller grid's
    data.source = itk::LeftVentricleModelSource::New();
    data.source->Update();
    data.model = data.source->GetOutput();
  }
  return data;
}

// The model's vertices at a start pose.
std::vector<ModelType::PointType>
StartPositions(double degrees, double offset, double scale)
{
  const Data & d = Setup();
  auto         start = StartPose(d.model, d.frame->GetModifiablePhantom(), degrees, offset, scale);
  auto         positions = itk::TetrahedralMeshTopology::GetPositions(d.model);
  for (auto & p : positions)
    p = start->TransformPoint(p);
  return positions;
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
    state.counters["mean_distance_mm"] =
      MeanSurfaceDistance(registration->GetOutput(), d.frame->GetModifiablePhantom(), 0.0);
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
BM_Registration_VTKICP(benchmark::State & state)
{
  const Data &                       d = Setup();
  const itk::TetrahedralMeshTopology topology(d.model);
  const auto                         positions = StartPositions(15.0, 10.0, 1.1);
  auto                               search = SearchType::New();
  Configure(search, Modality::BrightBlood, 20.0);
  const auto        target = search->Bind(d.frame->GetOutput(), d.model, topology);
  const auto        matches = search->Search(target, positions, topology.ComputeVertexNormals(positions));
  vtkNew<vtkPoints> sourcePoints, targetPoints;
  for (const auto v : target.SurfaceVertices)
    sourcePoints->InsertNextPoint(positions[v][0], positions[v][1], positions[v][2]);
  for (const auto & m : matches)
    if (m.Found)
      targetPoints->InsertNextPoint(m.Point[0], m.Point[1], m.Point[2]);
  vtkNew<vtkPolyData> sourceCloud, targetCloud;
  sourceCloud->SetPoints(sourcePoints);
  targetCloud->SetPoints(targetPoints);
  // VTK's ICP finds the closest point through a cell locator: the target's points as vertex cells.
  vtkNew<vtkCellArray> vertices;
  for (vtkIdType i = 0; i < targetPoints->GetNumberOfPoints(); ++i)
    vertices->InsertNextCell(1, &i);
  targetCloud->SetVerts(vertices);
  vtkNew<vtkMatrix4x4> matrix;
  int                  iterations = 0;
  for (auto _ : state)
  {
    vtkNew<vtkIterativeClosestPointTransform> icp;
    icp->SetSource(sourceCloud);
    icp->SetTarget(targetCloud);
    icp->GetLandmarkTransform()->SetModeToAffine();
    icp->SetMaximumNumberOfLandmarks(sourcePoints->GetNumberOfPoints());
    icp->SetMaximumNumberOfIterations(150);
    icp->CheckMeanDistanceOn();
    icp->SetMaximumMeanDistance(0.01);
    icp->Update();
    matrix->DeepCopy(icp->GetMatrix());
    iterations = icp->GetNumberOfIterations();
  }
  // The whole model moved by the start pose and then by VTK's transform.
  auto moved = ModelType::New();
  moved->DeepCopy(d.model);
  for (itk::IdentifierType v = 0; v < positions.size(); ++v)
  {
    const double in[4] = { positions[v][0], positions[v][1], positions[v][2], 1.0 };
    double       out[4];
    matrix->MultiplyPoint(in, out);
    moved->SetPoint(v, ModelType::PointType(out));
  }
  state.counters["icp_iterations"] = iterations;
  state.counters["target_points"] = targetPoints->GetNumberOfPoints();
  state.counters["mean_distance_mm"] = MeanSurfaceDistance(moved, d.frame->GetModifiablePhantom(), 0.0);
}

void
BM_BoundarySearch_Module(benchmark::State & state)
{
  const Data &                       d = Setup();
  const itk::TetrahedralMeshTopology topology(d.model);
  const auto                         positions = StartPositions(0.0, 0.0, 1.0);
  const auto                         normals = topology.ComputeVertexNormals(positions);
  auto                               search = SearchType::New();
  const auto                         target = search->Bind(d.frame->GetOutput(), d.model, topology);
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
BENCHMARK(BM_Registration_VTKICP)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BoundarySearch_Module)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RegistrationPoseGrid_Module)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_RegistrationPoseGrid_LeastSquares)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
