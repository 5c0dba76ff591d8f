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
#ifndef itkTensorMassDeformableMeshFilter_hxx
#define itkTensorMassDeformableMeshFilter_hxx

#include "itkTensorMassDeformableMeshFilter.h"

#include "itkTetrahedronGeometry.h"

#include <cmath>
#include <limits>

namespace itk
{
template <typename TImage>
TensorMassDeformableMeshFilter<TImage>::TensorMassDeformableMeshFilter()
  : m_BoundarySearch(SearchType::New())
{
  this->AddOptionalInputName("Image");
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (auto * image = const_cast<ImageType *>(this->GetImage()))
  {
    image->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::GenerateData()
{
  using Matrix3 = TensorMassStiffness::Matrix3;
  const ModelType * input = this->GetInput();
  if (input == nullptr)
  {
    itkExceptionMacro("no input model");
  }
  const auto                              tets = input->GetCheckedTetrahedra();
  const TetrahedralMeshTopology           topology(input);
  const auto                              start = TetrahedralMeshTopology::GetPositions(input);
  const SizeValueType                     n = start.size();
  const std::vector<ModelType::PointType> rest = m_RestPositions.empty() ? start : m_RestPositions;
  if (rest.size() != n)
  {
    itkExceptionMacro("rest positions: " << rest.size() << " given for a model of " << n << " vertices");
  }
  const bool fixedForces = !m_FixedForces.empty();
  if (fixedForces && m_FixedForces.size() != n)
  {
    itkExceptionMacro("external forces: " << m_FixedForces.size() << " given for a model of " << n << " vertices");
  }
  const ImageType * image = this->GetImage();
  if (!fixedForces && image == nullptr)
  {
    itkExceptionMacro("an image (or fixed external forces) is needed");
  }
  if (m_Materials.empty())
  {
    itkExceptionMacro("the material table is empty");
  }

  // Materials and fibres per tetrahedron; per-region internal scale.
  std::vector<Material> materials(tets.size());
  std::vector<Vector3>  fibres(tets.size());
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    const int id = input->GetMaterialId(c);
    if (id < 0 || static_cast<SizeValueType>(id) >= m_Materials.size())
    {
      itkExceptionMacro("tetrahedron " << c << " has MaterialId " << id << " but the table has " << m_Materials.size()
                                       << " materials");
    }
    materials[c] = m_Materials[id];
    const auto region = m_RegionScales.find(input->GetRegionLabel(c));
    if (region != m_RegionScales.end())
    {
      materials[c].Scale *= region->second.Internal;
    }
    const auto   f = input->GetFibreDirection(c);
    const double norm = f.GetNorm();
    fibres[c] = norm > 0.0 ? Vector3(Vector3(f[0], f[1], f[2]) / norm) : Vector3(Vector3::Zero());
  }
  const auto        K = TensorMassStiffness::Assemble(topology, rest, fibres, materials);
  std::vector<char> isFixed(n, 0);
  for (const auto v : m_FixedVertices)
  {
    if (v >= n)
    {
      itkExceptionMacro("fixed vertex " << v << " does not exist (" << n << " vertices)");
    }
    isFixed[v] = 1;
  }
  std::vector<Vector3> x(n), x0(n);
  for (SizeValueType v = 0; v < n; ++v)
  {
    x[v] = Vector3(start[v][0], start[v][1], start[v][2]);
    x0[v] = Vector3(rest[v][0], rest[v][1], rest[v][2]);
    if (isFixed[v])
    {
      x[v] = x0[v];
    }
  }

  // External forces at the current positions: fixed ones, or from the boundary search along the normals.
  std::vector<Vector3> forces(n, Vector3::Zero());
  if (!fixedForces)
  {
    m_BoundarySearch->SetImage(image);
    m_BoundarySearch->SetModel(input, topology);
  }
  const double initialExtentScale = m_BoundarySearch->GetExtentScale();
  const auto   computeForces = [&](unsigned int iteration) {
    if (fixedForces)
    {
      forces = m_FixedForces;
      return;
    }
    const double progress = std::min(1.0, iteration / (0.5 * std::max(1u, m_MaximumNumberOfIterations)));
    m_BoundarySearch->SetExtentScale(initialExtentScale * (1.0 - (1.0 - m_FinalExtentScale) * progress));
    std::vector<ModelType::PointType> positions(n);
    for (SizeValueType v = 0; v < n; ++v)
    {
      positions[v] = ModelType::PointType(x[v].data());
    }
    const auto   normals = topology.ComputeVertexNormals(positions);
    const auto   matches = m_BoundarySearch->Search(positions, normals);
    const auto & surface = m_BoundarySearch->GetSurfaceVertices();
    const auto & regions = m_BoundarySearch->GetSurfaceVertexRegions();
    std::fill(forces.begin(), forces.end(), Vector3::Zero());
    for (SizeValueType s = 0; s < surface.size(); ++s)
    {
      if (!matches[s].Found)
      {
        continue;
      }
      double     scale = m_ExternalWeight * matches[s].Weight;
      const auto region = m_RegionScales.find(regions[s]);
      if (region != m_RegionScales.end())
      {
        scale *= region->second.External;
      }
      const IdentifierType v = surface[s];
      const Vector3        normal(normals[v][0], normals[v][1], normals[v][2]);
      forces[v] = scale * K.Vertex[v].norm() * matches[s].Distance * normal;
    }
  };

  ModelType * output = this->GetOutput();
  const auto  finish = [&]() {
    m_BoundarySearch->SetExtentScale(initialExtentScale);
    output->DeepCopy(input);
    ModelDataArray & displacement = output->AddPointArray("Displacement", 3, ModelDataArray::ValueKind::Real);
    for (SizeValueType v = 0; v < n; ++v)
    {
      output->SetPoint(v, ModelType::PointType(x[v].data()));
      for (unsigned int d = 0; d < 3; ++d)
      {
        displacement(v, d) = x[v][d] - x0[v][d];
      }
    }
    m_LastForces = forces;
  };

  if (m_SolverMode == SolverModeType::Static)
  {
    if (m_FixedVertices.empty())
    {
      itkExceptionMacro("the static mode needs fixed vertices (SetFixedVertices) to remove the rigid motions");
    }
    computeForces(0);
    std::vector<Vector3> u(n, Vector3::Zero());
    std::vector<char>    fixedDofs(3 * n, 0);
    for (SizeValueType v = 0; v < n; ++v)
    {
      fixedDofs[3 * v] = fixedDofs[3 * v + 1] = fixedDofs[3 * v + 2] = isFixed[v];
    }
    m_NumberOfIterations = TensorMassStiffness::SolveStatic(topology, K, forces, fixedDofs, u);
    for (SizeValueType v = 0; v < n; ++v)
    {
      x[v] = x0[v] + u[v];
    }
    finish();
    return;
  }

  // Per-vertex inverse "mass": the lumped mass, or with preconditioning the inverse diagonal stiffness block.
  std::vector<Matrix3> inverseMass(n, Matrix3::Zero());
  std::vector<double>  mass(n, 0.0);
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    const double volume =
      TetrahedronGeometry::SignedVolume(rest[tets[c][0]], rest[tets[c][1]], rest[tets[c][2]], rest[tets[c][3]]);
    for (const auto v : tets[c])
    {
      mass[v] += 0.25 * m_Density * volume;
    }
  }
  for (SizeValueType v = 0; v < n; ++v)
  {
    if (!isFixed[v])
    {
      inverseMass[v] = m_Preconditioning ? Matrix3(K.Vertex[v].inverse()) : Matrix3(Matrix3::Identity() / mass[v]);
    }
  }
  // The paper's Courant estimate: shortest edge, stiffest material.
  {
    double shortest = std::numeric_limits<double>::max(), stiffest = 0.0;
    for (const auto & e : topology.GetEdges())
    {
      shortest = std::min(shortest, rest[e.first].EuclideanDistanceTo(rest[e.second]));
    }
    for (const auto & m : materials)
    {
      stiffest = std::max(stiffest, m.Scale * (m.Lambda + 2.0 * std::max(m.MuTransverse, m.MuLongitudinal)));
    }
    m_CourantTimeStep = shortest * std::sqrt(m_Density / stiffest);
  }
  // Stable step of the symplectic Euler scheme: 2 / sqrt(largest eigenvalue of M^-1 K), by power iteration.
  {
    std::vector<Vector3> q(n), f;
    for (SizeValueType v = 0; v < n; ++v)
    {
      q[v] = Vector3(std::sin(1.0 + v), std::cos(2.0 + 3.0 * v), std::sin(0.5 * v + 0.3));
    }
    double lambda = 0.0;
    for (int it = 0; it < 60; ++it)
    {
      TensorMassStiffness::Force(topology, K, q, f);
      double norm = 0.0;
      for (SizeValueType v = 0; v < n; ++v)
      {
        q[v] = -(inverseMass[v] * f[v]);
        norm += q[v].squaredNorm();
      }
      norm = std::sqrt(norm);
      lambda = norm;
      for (auto & y : q)
      {
        y /= norm;
      }
    }
    m_StableTimeStep = 2.0 / std::sqrt(1.05 * lambda); // 5 % margin on the estimate
  }
  const double dt = m_TimeStep > 0.0 ? m_TimeStep : 0.5 * m_StableTimeStep;
  if (dt > m_StableTimeStep)
  {
    itkExceptionMacro(
      "time step " << dt << " exceeds the stable step " << m_StableTimeStep
                   << (m_Preconditioning ? " (preconditioned)" : " (Courant limit of this mesh and material)"));
  }

  std::vector<Vector3> velocity(n, Vector3::Zero()), internal, u(n);
  m_NumberOfIterations = 0;
  for (unsigned int step = 0; step < m_MaximumNumberOfIterations; ++step)
  {
    if (step % std::max(1u, m_SearchInterval) == 0)
    {
      computeForces(step);
    }
    for (SizeValueType v = 0; v < n; ++v)
    {
      u[v] = x[v] - x0[v];
    }
    TensorMassStiffness::Force(topology, K, u, internal);
    double motion = 0.0, total = 0.0;
    for (SizeValueType v = 0; v < n; ++v)
    {
      if (isFixed[v])
      {
        continue;
      }
      const Vector3 acceleration = inverseMass[v] * (internal[v] + forces[v]) - m_Damping * velocity[v];
      velocity[v] += dt * acceleration;
      const Vector3 delta = dt * velocity[v];
      x[v] += delta;
      motion = std::max(motion, delta.norm());
      total += delta.norm();
      if (!x[v].allFinite())
      {
        itkExceptionMacro("diverged at step " << step << ": vertex " << v << " has a non-finite coordinate");
      }
    }
    for (SizeValueType c = 0; c < tets.size(); ++c)
    {
      const auto & t = tets[c];
      const double volume = (x[t[1]] - x[t[0]]).dot((x[t[2]] - x[t[0]]).cross(x[t[3]] - x[t[0]])) / 6.0;
      if (!(volume > 0.0))
      {
        itkExceptionMacro("diverged at step " << step << ": tetrahedron " << c << " inverted (volume " << volume
                                              << "); lower ExternalWeight or TimeStep");
      }
    }
    ++m_NumberOfIterations;
    m_LastMaximumMotion = motion;
    this->InvokeEvent(IterationEvent());
    if (step > 2 && motion < m_ConvergenceTolerance &&
        (m_MeanConvergenceTolerance <= 0.0 || total / n < m_MeanConvergenceTolerance))
    {
      break;
    }
  }
  finish();
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SolverMode: " << (m_SolverMode == SolverModeType::Static ? "Static" : "Explicit") << std::endl;
  os << indent << "Preconditioning: " << m_Preconditioning << ", Density: " << m_Density << ", Damping: " << m_Damping
     << ", TimeStep: " << m_TimeStep << std::endl;
  os << indent << "ExternalWeight: " << m_ExternalWeight << ", FinalExtentScale: " << m_FinalExtentScale << std::endl;
  os << indent << "MaximumNumberOfIterations: " << m_MaximumNumberOfIterations
     << ", ConvergenceTolerance: " << m_ConvergenceTolerance << std::endl;
  os << indent << "Materials: " << m_Materials.size() << ", fixed vertices: " << m_FixedVertices.size() << std::endl;
}
} // namespace itk

#endif
