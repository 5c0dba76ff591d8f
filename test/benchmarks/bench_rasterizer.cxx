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
// MeshToImageRasterizer against (a) a per-tetrahedron bounding-box barycentric test, (b) per-voxel point
// location through a uniform-grid cell locator (as a VTK probe filter does) and (c) what a user would call
// instead: VTK's vtkProbeFilter of a cell-id array onto the grid (threaded by vtkSMPTools), on the 11,934-tetrahedron
// generic model (26 x 26 x 3 cells) in a 256x256x18
// (1.3 x 1.3 x 6 mm) and a 256^3 (0.5 mm) grid, with 1 and 2 threads.
// Arguments: grid (0: 256x256x18, 1: 256^3), threads.

#include "itkLeftVentricleModelSource.h"
#include "itkMeshToImageRasterizer.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"

#include "itkMultiThreaderBase.h"
#include "itkImageRegionIteratorWithIndex.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkProbeFilter.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <benchmark/benchmark.h>

namespace
{
using ModelType = itk::BiomechanicalModel;
using IdImageType = itk::Image<int, 3>;

const ModelType *
Model()
{
  static ModelType::Pointer model;
  if (!model)
  {
    auto source = itk::LeftVentricleModelSource::New();
    source->SetNumberOfLongitudinalLayers(26);
    source->SetNumberOfCircumferentialSectors(26);
    source->Update();
    model = source->GetOutput();
  }
  return model;
}

IdImageType::Pointer
Grid(int which)
{
  auto                   image = IdImageType::New();
  itk::Size<3>           size;
  itk::Vector<double, 3> spacing;
  if (which == 0)
  {
    size = { { 256, 256, 18 } };
    spacing[0] = spacing[1] = 1.3;
    spacing[2] = 6.0;
  }
  else
  {
    size = { { 256, 256, 256 } };
    spacing.Fill(0.5);
  }
  image->SetRegions(size);
  IdImageType::SpacingType s;
  IdImageType::PointType   origin;
  for (unsigned int d = 0; d < 3; ++d)
  {
    s[d] = spacing[d];
    origin[d] = -0.5 * spacing[d] * (size[d] - 1) + (d == 2 ? -15.0 : 0.3);
  }
  image->SetSpacing(s);
  image->SetOrigin(origin);
  image->Allocate();
  return image;
}

void
BM_Rasterizer_Module(benchmark::State & state)
{
  auto grid = Grid(static_cast<int>(state.range(0)));
  // One filter re-run, so that its output buffer is reused like the baselines' grid: a new 67 MB image per
  // iteration would time this machine's page faults (first touch), not the rasterization.
  auto rasterizer = itk::MeshToImageRasterizer<IdImageType>::New();
  rasterizer->SetInput(Model());
  rasterizer->SetReferenceImage(grid);
  rasterizer->SetNumberOfWorkUnits(static_cast<unsigned int>(state.range(1)));
  for (auto _ : state)
  {
    rasterizer->Modified();
    rasterizer->Update();
    benchmark::DoNotOptimize(rasterizer->GetOutput()->GetBufferPointer());
  }
  const auto & buffer = *rasterizer->GetOutput()->GetPixelContainer();
  double       inside = 0;
  for (itk::SizeValueType i = 0; i < buffer.Size(); ++i)
    inside += buffer[i] >= 0;
  state.counters["inside_voxels"] = inside; // the same centres as the probe's valid mask, up to ties on faces
}

// (a) For each tetrahedron, every voxel centre of its bounding box tested by barycentric coordinates;
// tetrahedra split among threads by index (writes go to distinct voxels).
void
BM_Rasterizer_BoundingBox(benchmark::State & state)
{
  auto       grid = Grid(static_cast<int>(state.range(0)));
  const auto p = itk::TetrahedralMeshTopology::GetPositions(Model());
  const auto tets = Model()->GetTetrahedra();
  auto       threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(static_cast<unsigned int>(state.range(1)));
  threader->SetNumberOfWorkUnits(static_cast<unsigned int>(state.range(1)));
  const auto region = grid->GetLargestPossibleRegion();
  for (auto _ : state)
  {
    grid->FillBuffer(-1);
    threader->ParallelizeArray(
      0,
      tets.size(),
      [&](itk::SizeValueType c) {
        const auto & t = tets[c];
        double       lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
        for (const auto v : t)
        {
          const auto ci = grid->TransformPhysicalPointToContinuousIndex<double>(p[v]);
          for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], ci[d]);
            hi[d] = std::max(hi[d], ci[d]);
          }
        }
        itk::Index<3> first, last;
        for (unsigned int d = 0; d < 3; ++d)
        {
          first[d] = std::max<long>(static_cast<long>(std::ceil(lo[d])), 0);
          last[d] = std::min<long>(static_cast<long>(std::floor(hi[d])), static_cast<long>(region.GetSize(d)) - 1);
        }
        for (long k = first[2]; k <= last[2]; ++k)
          for (long j = first[1]; j <= last[1]; ++j)
            for (long i = first[0]; i <= last[0]; ++i)
            {
              itk::Point<double, 3> x;
              grid->TransformIndexToPhysicalPoint(itk::Index<3>{ { i, j, k } }, x);
              const auto l = itk::TetrahedronGeometry::BarycentricCoordinates(x, p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
              if (l[0] >= 0 && l[1] >= 0 && l[2] >= 0 && l[3] >= 0)
              {
                grid->SetPixel(itk::Index<3>{ { i, j, k } }, static_cast<int>(c));
              }
            }
      },
      nullptr);
    benchmark::DoNotOptimize(grid->GetBufferPointer());
  }
}

// (b) Per-voxel point location, as a probe filter does: tetrahedra filed in a uniform grid of 4 mm cells
// by bounding box (a static cell locator); for each voxel centre, the tetrahedra of its cell are tested by
// barycentric coordinates until one contains it.
void
BM_Rasterizer_CellLocator(benchmark::State & state)
{
  auto         grid = Grid(static_cast<int>(state.range(0)));
  const auto   p = itk::TetrahedralMeshTopology::GetPositions(Model());
  const auto   tets = Model()->GetTetrahedra();
  const double cell = 4.0;
  double       lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (const auto & q : p)
    for (unsigned int d = 0; d < 3; ++d)
    {
      lo[d] = std::min(lo[d], q[d]);
      hi[d] = std::max(hi[d], q[d]);
    }
  long n[3];
  for (unsigned int d = 0; d < 3; ++d)
    n[d] = static_cast<long>((hi[d] - lo[d]) / cell) + 1;
  std::vector<std::vector<unsigned int>> bins(n[0] * n[1] * n[2]);
  for (unsigned int c = 0; c < tets.size(); ++c)
  {
    long a[3], b[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      double tlo = 1e300, thi = -1e300;
      for (const auto v : tets[c])
      {
        tlo = std::min(tlo, p[v][d]);
        thi = std::max(thi, p[v][d]);
      }
      a[d] = static_cast<long>((tlo - lo[d]) / cell);
      b[d] = static_cast<long>((thi - lo[d]) / cell);
    }
    for (long z = a[2]; z <= b[2]; ++z)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long x = a[0]; x <= b[0]; ++x)
          bins[(z * n[1] + y) * n[0] + x].push_back(c);
  }
  auto threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(static_cast<unsigned int>(state.range(1)));
  threader->SetNumberOfWorkUnits(static_cast<unsigned int>(state.range(1)));
  const auto region = grid->GetLargestPossibleRegion();
  for (auto _ : state)
  {
    threader->ParallelizeImageRegion<3>(
      region,
      [&](const itk::ImageRegion<3> & piece) {
        itk::ImageRegionIteratorWithIndex<IdImageType> it(grid, piece);
        for (; !it.IsAtEnd(); ++it)
        {
          itk::Point<double, 3> x;
          grid->TransformIndexToPhysicalPoint(it.GetIndex(), x);
          int  found = -1;
          long b[3];
          bool inGrid = true;
          for (unsigned int d = 0; d < 3; ++d)
          {
            const double u = (x[d] - lo[d]) / cell;
            b[d] = static_cast<long>(std::floor(u));
            inGrid = inGrid && b[d] >= 0 && b[d] < n[d];
          }
          if (inGrid)
          {
            for (const auto c : bins[(b[2] * n[1] + b[1]) * n[0] + b[0]])
            {
              const auto & t = tets[c];
              const auto   l = itk::TetrahedronGeometry::BarycentricCoordinates(x, p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
              if (l[0] >= 0 && l[1] >= 0 && l[2] >= 0 && l[3] >= 0)
              {
                found = static_cast<int>(c);
                break;
              }
            }
          }
          it.Set(found);
        }
      },
      nullptr);
    benchmark::DoNotOptimize(grid->GetBufferPointer());
  }
}
// (c) vtkProbeFilter: the model as a vtkUnstructuredGrid with its cell ids as cell data, probed at every voxel
// centre of the same grid (vtkImageData with the same origin and spacing; the grid is axis-aligned). The probe
// gives each centre the id of the cell it finds there (its own cell locator), the valid mask says which were
// inside. Its output is a new image per run, as it is for a user. The inside counts differ by the centres on the
// model's boundary: the thin grid has a slice exactly on the base plane, which VTK takes in and the module's
// half-open rule leaves outside (so that abutting meshes claim each centre once).
void
BM_Rasterizer_VTKProbeFilter(benchmark::State & state)
{
  auto                        grid = Grid(static_cast<int>(state.range(0)));
  const auto                  p = itk::TetrahedralMeshTopology::GetPositions(Model());
  const auto                  tets = Model()->GetTetrahedra();
  vtkNew<vtkPoints>           points;
  vtkNew<vtkUnstructuredGrid> mesh;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(p.size()));
  for (vtkIdType v = 0; v < static_cast<vtkIdType>(p.size()); ++v)
    points->SetPoint(v, p[v][0], p[v][1], p[v][2]);
  mesh->SetPoints(points);
  mesh->Allocate(static_cast<vtkIdType>(tets.size()));
  vtkNew<vtkIntArray> ids;
  ids->SetName("TetrahedronId");
  ids->SetNumberOfTuples(static_cast<vtkIdType>(tets.size()));
  for (vtkIdType c = 0; c < static_cast<vtkIdType>(tets.size()); ++c)
  {
    const vtkIdType cell[4] = { static_cast<vtkIdType>(tets[c][0]),
                                static_cast<vtkIdType>(tets[c][1]),
                                static_cast<vtkIdType>(tets[c][2]),
                                static_cast<vtkIdType>(tets[c][3]) };
    mesh->InsertNextCell(VTK_TETRA, 4, cell);
    ids->SetValue(c, static_cast<int>(c));
  }
  mesh->GetCellData()->AddArray(ids);
  vtkNew<vtkImageData> image;
  const auto           size = grid->GetLargestPossibleRegion().GetSize();
  image->SetDimensions(static_cast<int>(size[0]), static_cast<int>(size[1]), static_cast<int>(size[2]));
  image->SetOrigin(grid->GetOrigin()[0], grid->GetOrigin()[1], grid->GetOrigin()[2]);
  image->SetSpacing(grid->GetSpacing()[0], grid->GetSpacing()[1], grid->GetSpacing()[2]);
  vtkSMPTools::Initialize(static_cast<int>(state.range(1)));
  vtkNew<vtkProbeFilter> probe;
  probe->SetInputData(image);
  probe->SetSourceData(mesh);
  for (auto _ : state)
  {
    probe->Modified();
    probe->Update();
    benchmark::DoNotOptimize(probe->GetOutput()->GetPointData()->GetArray("TetrahedronId"));
  }
  auto * mask = probe->GetOutput()->GetPointData()->GetArray(probe->GetValidPointMaskArrayName());
  double inside = 0;
  for (vtkIdType i = 0; mask && i < mask->GetNumberOfTuples(); ++i)
    inside += mask->GetTuple1(i) != 0;
  state.counters["inside_voxels"] = inside;
  state.SetLabel(std::string("vtkSMPTools ") + vtkSMPTools::GetBackend());
}
} // namespace

// The same arguments for the module and each baseline: (grid, threads).
void
SameArguments(benchmark::internal::Benchmark * b)
{
  b->Args({ 0, 1 })->Args({ 0, 2 })->Args({ 1, 1 })->Args({ 1, 2 })->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Rasterizer_Module)->Apply(SameArguments);
BENCHMARK(BM_Rasterizer_BoundingBox)->Apply(SameArguments);
BENCHMARK(BM_Rasterizer_CellLocator)->Apply(SameArguments);
BENCHMARK(BM_Rasterizer_VTKProbeFilter)->Apply(SameArguments);

BENCHMARK_MAIN();
