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
// TensorMassStiffness / TensorMassDeformableMeshFilter: explicit force evaluations (one iteration: f = -K u
// over vertices and edges) on generic models of about 2,000 / 10,000 / 50,000 tetrahedra, the module's
// precomputed vertex and edge blocks against a baseline that recomputes the
// per-tetrahedron blocks at every step; the explicit solve against the static conjugate-gradient solve; and
// the time to fit the 10,152-tet model to a 256x256x18 bright-blood frame after the affine registration.
// Sizes (argument 0, 1, 2): 2,052 / 10,152 / 50,112 tetrahedra.

#include "dbmRegistrationHelpers.h"
#include "itkLeftVentricleModelSource.h"
#include "itkTensorMassDeformableMeshFilter.h"

#include <benchmark/benchmark.h>

namespace
{
using namespace dbm_registration;
using K = itk::TensorMassStiffness;
using FilterType = itk::TensorMassDeformableMeshFilter<ImageType>;

struct Problem
{
  ModelType::Pointer                 model;
  itk::TetrahedralMeshTopology       topology;
  std::vector<itk::Point<double, 3>> rest;
  std::vector<K::Vector3>            fibres;
  std::vector<K::Material>           materials;
};

Problem
Make(unsigned int rings, unsigned int sectors, unsigned int layers)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->SetNumberOfLongitudinalLayers(rings);
  source->SetNumberOfCircumferentialSectors(sectors);
  source->SetNumberOfTransmuralLayers(layers);
  source->Update();
  Problem p{ source->GetOutput(),
             itk::TetrahedralMeshTopology(source->GetOutput()),
             itk::TetrahedralMeshTopology::GetPositions(source->GetOutput()),
             {},
             {} };
  for (itk::SizeValueType c = 0; c < p.topology.GetTetrahedra().size(); ++c)
  {
    const auto f = p.model->GetFibreDirection(c);
    p.fibres.emplace_back(f[0], f[1], f[2]);
  }
  K::Material m = K::Material::Isotropic(1.0, 0.3);
  m.MuLongitudinal = 1.5;
  m.Alpha = 0.2;
  m.Beta = 0.3;
  p.materials.assign(p.fibres.size(), m);
  return p;
}

// Sizes: 2,052 / 10,152 / 50,112 tetrahedra.
Problem
Sized(int which)
{
  static const unsigned int sizes[3][3] = { { 10, 12, 3 }, { 24, 24, 3 }, { 44, 48, 4 } };
  return Make(sizes[which][0], sizes[which][1], sizes[which][2]);
}

void
BM_TensorMassIteration_Module(benchmark::State & state)
{
  const Problem           p = Sized(static_cast<int>(state.range(0)));
  const auto              assembled = K::Assemble(p.topology, p.rest, p.fibres, p.materials);
  std::vector<K::Vector3> u(p.rest.size(), K::Vector3(0.01, -0.02, 0.005)), f;
  for (itk::SizeValueType v = 0; v < u.size(); ++v)
    u[v] *= std::sin(0.1 * v);
  for (auto _ : state)
  {
    K::Force(p.topology, assembled, u, f);
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["tetrahedra"] = p.topology.GetTetrahedra().size();
}

// Baseline: the forces recomputed per tetrahedron from its 16 blocks at every iteration (no precomputation).
void
BM_TensorMassIteration_PerTetrahedron(benchmark::State & state)
{
  const Problem           p = Sized(static_cast<int>(state.range(0)));
  std::vector<K::Vector3> u(p.rest.size(), K::Vector3(0.01, -0.02, 0.005)), f(p.rest.size());
  for (itk::SizeValueType v = 0; v < u.size(); ++v)
    u[v] *= std::sin(0.1 * v);
  const auto & tets = p.topology.GetTetrahedra();
  for (auto _ : state)
  {
    std::fill(f.begin(), f.end(), K::Vector3::Zero());
    for (itk::SizeValueType c = 0; c < tets.size(); ++c)
    {
      std::array<itk::Vector<double, 3>, 4> gi;
      const double                          volume = itk::TetrahedronGeometry::BarycentricGradients(
        p.rest[tets[c][0]], p.rest[tets[c][1]], p.rest[tets[c][2]], p.rest[tets[c][3]], gi);
      std::array<K::Vector3, 4> g;
      for (unsigned int k = 0; k < 4; ++k)
        g[k] = K::Vector3(gi[k][0], gi[k][1], gi[k][2]);
      for (unsigned int j = 0; j < 4; ++j)
        for (unsigned int k = 0; k < 4; ++k)
          f[tets[c][j]] -= K::Block(g, volume, p.fibres[c], p.materials[c], j, k) * u[tets[c][k]];
    }
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["tetrahedra"] = tets.size();
}

// Static equilibrium under an endocardial pressure with the base fixed: explicit (preconditioned) vs the
// static conjugate-gradient solve, on the 10,152-tet model.
void
Equilibrium(benchmark::State & state, FilterType::SolverModeType mode)
{
  const Problem                    p = Sized(1);
  FilterType::ForceContainerType   forces(p.rest.size(), FilterType::ForceType(0.0));
  std::vector<itk::IdentifierType> base;
  const int                        endo = static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV);
  for (const auto & tri : p.topology.GetBoundaryTriangles())
  {
    if ((p.model->GetSurfaceTag(tri[0]) & endo) && (p.model->GetSurfaceTag(tri[1]) & endo) &&
        (p.model->GetSurfaceTag(tri[2]) & endo))
    {
      K::Vector3 q[3];
      for (unsigned int k = 0; k < 3; ++k)
        q[k] = K::Vector3(p.rest[tri[k]][0], p.rest[tri[k]][1], p.rest[tri[k]][2]);
      const K::Vector3 n2 = (q[1] - q[0]).cross(q[2] - q[0]);
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int d = 0; d < 3; ++d)
          forces[tri[k]][d] -= 0.002 * n2[d] / 6.0;
    }
  }
  for (itk::IdentifierType v = 0; v < p.rest.size(); ++v)
    if (p.model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::Base))
      base.push_back(v);
  for (auto _ : state)
  {
    auto filter = FilterType::New();
    filter->SetInput(p.model);
    filter->SetFixedVertices(base);
    filter->SetExternalForces(forces);
    filter->SetSolverMode(mode);
    filter->SetMaximumNumberOfIterations(100000);
    filter->SetConvergenceTolerance(1e-7);
    filter->Update();
    state.counters["solver_iterations"] = filter->GetNumberOfIterations();
  }
}

void
BM_TensorMassEquilibrium_Module(benchmark::State & state)
{
  Equilibrium(state, FilterType::SolverModeType::Explicit);
}

void
BM_TensorMassEquilibrium_StaticCG(benchmark::State & state)
{
  Equilibrium(state, FilterType::SolverModeType::Static);
}

void
BM_TensorMassFit_Module(benchmark::State & state)
{
  auto         frame = Frame(Modality::BrightBlood);
  itk::Size<3> full = { { 256, 256, 18 } };
  frame->SetSizeKeepingCentre(full);
  frame->UpdateLargestPossibleRegion(); // its requested region is still the first, smaller grid's
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  auto registration = Register(source->GetOutput(),
                               frame->GetOutput(),
                               Modality::BrightBlood,
                               StartPose(source->GetOutput(), frame->GetModifiablePhantom(), 10.0, 5.0, 1.0));
  for (auto _ : state)
  {
    auto filter = FilterType::New();
    filter->SetInput(registration->GetOutput());
    filter->SetImage(frame->GetOutput());
    Configure(filter->GetModifiableBoundarySearch(), Modality::BrightBlood, 8.0);
    filter->SetExternalWeight(0.03);
    filter->SetDamping(1.0);
    filter->SetMaximumNumberOfIterations(400);
    filter->SetConvergenceTolerance(1e-3);
    filter->Update();
    state.counters["steps"] = filter->GetNumberOfIterations();
  }
}
} // namespace

BENCHMARK(BM_TensorMassIteration_Module)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TensorMassIteration_PerTetrahedron)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TensorMassEquilibrium_Module)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TensorMassEquilibrium_StaticCG)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_TensorMassFit_Module)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
