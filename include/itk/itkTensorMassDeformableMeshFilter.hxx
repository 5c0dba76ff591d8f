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

#include <algorithm>
#include <cmath>
#include <limits>

namespace itk
{
template <typename TImage>
TensorMassDeformableMeshFilter<TImage>::TensorMassDeformableMeshFilter()
  : m_BoundarySearch(SearchType::New())
{
  this->SetImageRequired(false); // fixed external forces need no image
  m_BasePlanePoint.Fill(0.0);
  m_BasePlaneNormal.Fill(0.0);
  m_BasePlaneNormal[2] = 1.0;
  m_ApexPlanePoint.Fill(0.0);
  m_ApexPlaneNormal.Fill(0.0);
  m_ApexPlaneNormal[2] = 1.0;
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::SetBasePlane(const ModelType::PointType & point,
                                                     const Vector<double, 3> &    normal)
{
  m_BasePlaneNormal = this->CheckedUnitNormal("base", point, normal);
  m_BasePlanePoint = point;
  m_HasBasePlane = true;
  this->Modified();
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::SetApexPlane(const ModelType::PointType & point,
                                                     const Vector<double, 3> &    normal)
{
  m_ApexPlaneNormal = this->CheckedUnitNormal("apex", point, normal);
  m_ApexPlanePoint = point;
  m_HasApexPlane = true;
  this->Modified();
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::Prepare(const ModelType * input, Problem & problem)
{
  problem.Tetrahedra = input->GetCheckedTetrahedra();
  const auto          start = TetrahedralMeshTopology::GetPositions(input);
  const SizeValueType n = start.size();
  if (m_Topology.GetNumberOfPoints() != n || m_Topology.GetTetrahedra() != problem.Tetrahedra)
  {
    m_Topology = TetrahedralMeshTopology(problem.Tetrahedra, n);
  }
  problem.Topology = &m_Topology;
  const auto rest = m_RestPositions.empty() ? start : m_RestPositions;
  if (rest.size() != n)
  {
    itkExceptionMacro("rest positions: " << rest.size() << " given for a model of " << n << " vertices");
  }
  for (SizeValueType v = 0; v < n; ++v)
  {
    const auto range = problem.Topology->GetVertexTetrahedra(v);
    if (range.first == range.second)
    {
      itkExceptionMacro("vertex " << v << " belongs to no tetrahedron: it has no mass or stiffness");
    }
    if (!std::isfinite(rest[v][0]) || !std::isfinite(rest[v][1]) || !std::isfinite(rest[v][2]))
    {
      itkExceptionMacro("rest position of vertex " << v << " is not finite: " << rest[v]);
    }
  }
  problem.CollapseReference.clear();
  if (!m_CollapseReferencePositions.empty())
  {
    if (m_CollapseReferencePositions.size() != n)
    {
      itkExceptionMacro("collapse reference positions: " << m_CollapseReferencePositions.size()
                                                         << " given for a model of " << n << " vertices");
    }
    for (const auto & t : problem.Tetrahedra)
    {
      const double volume = TetrahedronGeometry::SignedVolume(m_CollapseReferencePositions[t[0]],
                                                              m_CollapseReferencePositions[t[1]],
                                                              m_CollapseReferencePositions[t[2]],
                                                              m_CollapseReferencePositions[t[3]]);
      if (!(volume > 0.0))
      {
        itkExceptionMacro("collapse reference positions: tetrahedron "
                          << problem.CollapseReference.size() << " has volume " << volume << " (it must be positive)");
      }
      problem.CollapseReference.push_back(volume);
    }
  }
  if (!m_FixedForces.empty() && m_FixedForces.size() != n)
  {
    itkExceptionMacro("external forces: " << m_FixedForces.size() << " given for a model of " << n << " vertices");
  }
  problem.ImageForces = m_FixedForces.empty();
  problem.FixedForces.resize(m_FixedForces.size());
  for (SizeValueType v = 0; v < m_FixedForces.size(); ++v)
  {
    const ForceType & f = m_FixedForces[v];
    if (!std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2]))
    {
      itkExceptionMacro("external force on vertex " << v << " is not finite: " << f);
    }
    problem.FixedForces[v] = Vector3(f[0], f[1], f[2]);
  }
  if (problem.ImageForces && this->GetImage() == nullptr)
  {
    itkExceptionMacro("an image (or fixed external forces) is needed");
  }
  if (m_Materials.empty())
  {
    itkExceptionMacro("the material table is empty");
  }
  if (!(m_Density > 0.0) || !std::isfinite(m_Density) || !(m_Damping >= 0.0) || !std::isfinite(m_Damping) ||
      !(m_ExternalWeight >= 0.0) || !std::isfinite(m_ExternalWeight) || !(m_TimeStep >= 0.0))
  {
    itkExceptionMacro("density " << m_Density << ", damping " << m_Damping << ", external weight " << m_ExternalWeight
                                 << " and time step " << m_TimeStep
                                 << ": the density must be positive, the others non-negative and finite");
  }
  if (m_ConvergenceWindow < 1)
  {
    itkExceptionMacro("convergence window " << m_ConvergenceWindow << " (it must be at least 1 step)");
  }
  if (!(m_MatchReuseDistance >= 0.0) || !std::isfinite(m_MatchReuseDistance))
  {
    itkExceptionMacro("match reuse distance " << m_MatchReuseDistance
                                              << " mm must be non-negative and finite (0: search every vertex)");
  }

  // Materials and fibres per tetrahedron; per-region internal scale.
  const SizeValueType tets = problem.Tetrahedra.size();
  problem.Fibres.resize(tets);
  problem.Materials.resize(tets);
  for (SizeValueType c = 0; c < tets; ++c)
  {
    const int id = input->GetMaterialId(c);
    if (id < 0 || static_cast<SizeValueType>(id) >= m_Materials.size())
    {
      itkExceptionMacro("tetrahedron " << c << " has MaterialId " << id << " but the table has " << m_Materials.size()
                                       << " materials");
    }
    problem.Materials[c] = m_Materials[id];
    const auto region = m_RegionScales.find(input->GetRegionLabel(c));
    if (region != m_RegionScales.end())
    {
      problem.Materials[c].Scale *= region->second.Internal;
    }
    const auto   f = input->GetFibreDirection(c);
    const double norm = f.GetNorm();
    problem.Fibres[c] = norm > 0.0 ? Vector3(Vector3(f[0], f[1], f[2]) / norm) : Vector3(Vector3::Zero());
  }
  problem.Base.assign(n, 0);
  problem.Endocardium.assign(n, 0);
  for (SizeValueType v = 0; v < n; ++v)
  {
    problem.Base[v] = (input->GetSurfaceTag(v) & static_cast<int>(SurfaceTagFlag::Base)) != 0;
    problem.Endocardium[v] = (input->GetSurfaceTag(v) & static_cast<int>(SurfaceTagFlag::EndocardiumLV)) != 0;
  }
  if (m_HasBasePlane && std::find(problem.Base.begin(), problem.Base.end(), 1) == problem.Base.end())
  {
    itkExceptionMacro("a base plane is set but no vertex of the model is tagged Base");
  }
  if (m_HasApexPlane &&
      std::find(problem.Endocardium.begin(), problem.Endocardium.end(), 1) == problem.Endocardium.end())
  {
    itkExceptionMacro("an apex plane is set but no vertex of the model is tagged EndocardiumLV");
  }
  problem.Fixed.assign(n, 0);
  for (const auto v : m_FixedVertices)
  {
    if (v >= n)
    {
      itkExceptionMacro("fixed vertex " << v << " does not exist (" << n << " vertices)");
    }
    problem.Fixed[v] = 1;
  }
  problem.Rest.resize(n);
  problem.X.resize(n);
  for (SizeValueType v = 0; v < n; ++v)
  {
    problem.Rest[v] = Vector3(rest[v][0], rest[v][1], rest[v][2]);
    problem.X[v] = problem.Fixed[v] ? problem.Rest[v] : Vector3(start[v][0], start[v][1], start[v][2]);
  }
  problem.OriginalRest = problem.Rest;
  this->AssembleAtRest(problem);
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::AssembleAtRest(Problem & problem) const
{
  std::vector<ModelType::PointType> rest(problem.Rest.size());
  for (SizeValueType v = 0; v < rest.size(); ++v)
  {
    rest[v] = ModelType::PointType(problem.Rest[v].data());
  }
  problem.K = TensorMassStiffness::Assemble(*problem.Topology, rest, problem.Fibres, problem.Materials);
  problem.InverseDiagonal.assign(rest.size(), Matrix3::Zero());
  for (SizeValueType v = 0; v < rest.size(); ++v)
  {
    // A material that is not positive definite (E <= 0, nu >= 0.5 or < -1) shows here first.
    Eigen::SelfAdjointEigenSolver<Matrix3> eigen(problem.K.Vertex[v]);
    if (!(eigen.eigenvalues()[0] > 0.0) || !problem.K.Vertex[v].allFinite())
    {
      itkExceptionMacro("the stiffness at vertex " << v << " is not positive definite (smallest eigenvalue "
                                                   << eigen.eigenvalues()[0]
                                                   << "): check the materials (E > 0, -1 < nu < 0.5)");
    }
    problem.InverseDiagonal[v] = problem.K.Vertex[v].inverse();
  }
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::ComputeExternalForces(Problem & problem, unsigned int iteration,
                                                              std::vector<Vector3> & forces)
{
  const SizeValueType n = problem.X.size();
  forces = problem.ImageForces ? std::vector<Vector3>(n, Vector3::Zero()) : problem.FixedForces;
  // The planes pull their vertices along the normal towards them (the apex plane only pulls a vertex back), with
  // the stiffness along the normal as scale, as the image forces do.
  const auto planeForces = [&](const std::vector<char> &    tagged,
                               const ModelType::PointType & point,
                               const VectorType &           planeNormal,
                               double                       weight,
                               bool                         oneSided) {
    const Vector3 origin(point[0], point[1], point[2]);
    const Vector3 normal(planeNormal[0], planeNormal[1], planeNormal[2]);
    for (SizeValueType v = 0; v < n; ++v)
    {
      const double distance = normal.dot(origin - problem.X[v]); // > 0: on the side the normal points away from
      if (tagged[v] && (!oneSided || distance > 0.0))
      {
        const double stiffness = 1.0 / normal.dot(problem.InverseDiagonal[v] * normal);
        forces[v] += weight * stiffness * distance * normal;
      }
    }
  };
  if (m_HasBasePlane)
  {
    planeForces(problem.Base, m_BasePlanePoint, m_BasePlaneNormal, m_BasePlaneWeight, false);
  }
  if (m_HasApexPlane)
  {
    planeForces(problem.Endocardium, m_ApexPlanePoint, m_ApexPlaneNormal, m_ApexPlaneWeight, true);
  }
  if (!problem.ImageForces)
  {
    return;
  }
  // Coarse to fine: the extent shrinks linearly over the first half of the iterations.
  const double progress = std::min(1.0, iteration / (0.5 * std::max(1u, m_MaximumNumberOfIterations)));
  const double extentScale = 1.0 - (1.0 - m_FinalExtentScale) * progress;
  std::vector<ModelType::PointType> positions(n);
  for (SizeValueType v = 0; v < n; ++v)
  {
    positions[v] = ModelType::PointType(problem.X[v].data());
  }
  const auto   normals = problem.Topology->ComputeVertexNormals(positions);
  const auto & surface = problem.Search.SurfaceVertices;
  // Matches are kept only while the extent shrinks: from then on the flip damping needs each step's own matches,
  // and a fit that has not settled by half its cap keeps the search's own dynamics (measured: kept to the end, 20
  // of SCD0000201's 40 fits ran to their cap, 14 this way). Without kept matches this is Search(), bit for bit.
  std::vector<char> which(surface.size(), 1);
  if (m_MatchReuseDistance > 0.0 && progress < 1.0)
  {
    // The profile read from the vertex to its match has moved by at most the vertex's motion plus the normal's
    // turn times the match's distance.
    for (SizeValueType s = 0; s < surface.size(); ++s)
    {
      auto & kept = problem.Kept[s];
      if (!kept.Found)
      {
        continue;
      }
      const IdentifierType v = surface[s];
      const double         moved = positions[v].EuclideanDistanceTo(problem.SearchedAt[s]) +
                           (normals[v] - problem.SearchedNormal[s]).GetNorm() * std::abs(kept.Distance);
      const double distance = (kept.Point - positions[v]) * normals[v];
      if (moved <= m_MatchReuseDistance &&
          std::abs(distance) <= m_BoundarySearch->GetExtent(problem.Search, s, extentScale))
      {
        which[s] = 0;
        kept.Distance = distance;
        ++m_NumberOfReusedMatches;
      }
    }
  }
  m_BoundarySearch->SearchVertices(
    problem.Search, positions, normals, extentScale, which, problem.Kept, this->GetMultiThreader());
  for (SizeValueType s = 0; s < surface.size(); ++s)
  {
    if (which[s])
    {
      problem.SearchedAt[s] = positions[surface[s]];
      problem.SearchedNormal[s] = normals[surface[s]];
      ++m_NumberOfVertexSearches;
    }
  }
  auto matches = problem.Kept;
  m_BoundarySearch->CheckNeighbourhoods(problem.Search, normals, matches);
  const auto & regions = problem.Search.VertexRegion;
  m_NumberOfMatches = 0;
  m_MeanMatchDistance = 0.0;
  // Flips count once the extent is final: while it shrinks, matches move because the extent does. A match that
  // moves by less than a pixel (the image's smallest spacing) may be the same edge, overshot.
  const bool   countFlips = m_MatchFlipDamping && progress >= 1.0;
  const auto & spacing = this->GetImage()->GetSpacing();
  const double pixel = std::min({ spacing[0], spacing[1], spacing[2] });
  for (SizeValueType s = 0; s < surface.size(); ++s)
  {
    if (!matches[s].Found)
    {
      continue;
    }
    ++m_NumberOfMatches;
    m_MeanMatchDistance += std::abs(matches[s].Distance);
    double     weight = m_ExternalWeight * matches[s].Weight;
    const auto region = m_RegionScales.find(regions[s]);
    if (region != m_RegionScales.end())
    {
      weight *= region->second.External;
    }
    const IdentifierType v = surface[s];
    const Vector3        normal(normals[v][0], normals[v][1], normals[v][2]);
    const auto &         last = problem.LastMatches[s];
    if (countFlips && last.Found && matches[s].Distance * last.Distance < 0.0 &&
        matches[s].Point.EuclideanDistanceTo(last.Point) > pixel)
    {
      problem.Mobility[v] *= 0.5;
      ++m_NumberOfMatchFlips;
    }
    // The vertex's stiffness along its normal: preconditioned, the force is a spring of stiffness weight.
    const double stiffness = 1.0 / normal.dot(problem.InverseDiagonal[v] * normal);
    forces[v] += weight * stiffness * matches[s].Distance * normal;
  }
  if (m_NumberOfMatches > 0)
  {
    m_MeanMatchDistance /= m_NumberOfMatches;
  }
  problem.LastMatches = std::move(matches);
}

template <typename TImage>
auto
TensorMassDeformableMeshFilter<TImage>::ComputeInverseMass(const Problem & problem) const -> std::vector<Matrix3>
{
  const SizeValueType  n = problem.X.size();
  std::vector<double>  mass(n, 0.0);
  std::vector<Matrix3> inverseMass(n, Matrix3::Zero());
  for (const auto & t : problem.Tetrahedra)
  {
    const double volume = TetrahedronVolume(t, problem.Rest);
    for (const auto v : t)
    {
      mass[v] += 0.25 * m_Density * volume;
    }
  }
  for (SizeValueType v = 0; v < n; ++v)
  {
    if (!problem.Fixed[v])
    {
      inverseMass[v] = m_Preconditioning ? problem.InverseDiagonal[v] : Matrix3(Matrix3::Identity() / mass[v]);
    }
  }
  return inverseMass;
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::EstimateStableTimeStep(const Problem &              problem,
                                                               const std::vector<Matrix3> & inverseMass)
{
  const SizeValueType n = problem.X.size();
  // The paper's Courant estimate: shortest edge, stiffest material.
  double shortest = std::numeric_limits<double>::max(), stiffest = 0.0;
  for (const auto & e : problem.Topology->GetEdges())
  {
    shortest = std::min(shortest, (problem.Rest[e.first] - problem.Rest[e.second]).norm());
  }
  for (const auto & m : problem.Materials)
  {
    stiffest = std::max(stiffest, m.Scale * (m.Lambda + 2.0 * std::max(m.MuTransverse, m.MuLongitudinal)));
  }
  m_CourantTimeStep = shortest * std::sqrt(m_Density / stiffest);
  // Largest eigenvalue of M^-1 K by power iteration.
  std::vector<Vector3> q(n), f;
  for (SizeValueType v = 0; v < n; ++v)
  {
    q[v] = Vector3(std::sin(1.0 + v), std::cos(2.0 + 3.0 * v), std::sin(0.5 * v + 0.3));
  }
  double lambda = 0.0;
  for (int it = 0; it < 60; ++it)
  {
    TensorMassStiffness::Force(*problem.Topology, problem.K, q, f);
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
  lambda *= 1.05; // margin on the estimate
  // The external springs: stiffness at most w along a normal, which preconditioned adds at most w to the
  // eigenvalues and with lumped masses at most w lambda (each vertex block is bounded by lambda M_vv).
  // A base or apex vertex can also be a matched one.
  double external = std::max(m_HasBasePlane ? m_BasePlaneWeight : 0.0, m_HasApexPlane ? m_ApexPlaneWeight : 0.0);
  if (problem.ImageForces)
  {
    double regionScale = 1.0;
    for (const auto & r : m_RegionScales)
    {
      regionScale = std::max(regionScale, r.second.External);
    }
    external += m_ExternalWeight * m_BoundarySearch->GetMaximumWeight(problem.Search) * regionScale;
  }
  m_StableTimeStep = 2.0 / std::sqrt(m_Preconditioning ? lambda + external : lambda * (1.0 + external));
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::SolveStatic(Problem & problem)
{
  if (m_FixedVertices.empty())
  {
    itkExceptionMacro("the static mode needs fixed vertices (SetFixedVertices) to remove the rigid motions");
  }
  const SizeValueType  n = problem.X.size();
  std::vector<Vector3> forces;
  this->ComputeExternalForces(problem, 0, forces);
  this->StoreLastForces(forces);
  std::vector<Vector3> u(n, Vector3::Zero());
  std::vector<char>    fixedDofs(3 * n, 0);
  for (SizeValueType v = 0; v < n; ++v)
  {
    fixedDofs[3 * v] = fixedDofs[3 * v + 1] = fixedDofs[3 * v + 2] = problem.Fixed[v];
  }
  m_NumberOfIterations = TensorMassStiffness::SolveStatic(*problem.Topology, problem.K, forces, fixedDofs, u);
  for (SizeValueType v = 0; v < n; ++v)
  {
    problem.X[v] = problem.Rest[v] + u[v];
  }
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::Integrate(Problem & problem)
{
  constexpr unsigned int halvings = 8;
  constexpr unsigned int consecutiveLimit = 50;
  constexpr double       collapse = 0.1;         // of the rest volume
  constexpr double       crushedFraction = 0.05; // of the vertices
  const SizeValueType    n = problem.X.size();
  std::vector<Matrix3>   inverseMass;
  double                 dt = 0.0;
  const auto             setUp = [&]() {
    inverseMass = this->ComputeInverseMass(problem);
    this->EstimateStableTimeStep(problem, inverseMass);
    dt = m_TimeStep > 0.0 ? m_TimeStep : 0.5 * m_StableTimeStep;
    if (dt > m_StableTimeStep)
    {
      itkExceptionMacro(
        "time step " << dt << " exceeds the stable step " << m_StableTimeStep
                     << (m_Preconditioning ? " (preconditioned)" : " (Courant limit of this mesh and material)"));
    }
  };
  setUp();

  std::vector<Vector3> velocity(n, Vector3::Zero()), next(n), trial(n), internal, u(n), forces;
  std::vector<double>  scale(n, 1.0), current(problem.Tetrahedra.size()), restVolume(problem.Tetrahedra.size()),
    trialVolume(problem.Tetrahedra.size());
  std::vector<char>    marked(n, 0);
  unsigned int         consecutive = 0;
  long                 fromRest = -1;     // the last step that started from rest (the start, a rest update)
  long                 quenched = -1;     // the last step the quench restarted from rest
  unsigned int         sinceSnapshot = 0; // steps since the positions were last kept for the window
  std::vector<Vector3> snapshot = problem.X;
  const auto           measureRest = [&]() {
    for (SizeValueType c = 0; c < problem.Tetrahedra.size(); ++c)
    {
      restVolume[c] = problem.CollapseReference.empty() ? TetrahedronVolume(problem.Tetrahedra[c], problem.Rest)
                                                                  : problem.CollapseReference[c];
    }
  };
  measureRest();
  // The volumes now; after each step those of its last trial, which became the positions (computed once).
  for (SizeValueType c = 0; c < problem.Tetrahedra.size(); ++c)
  {
    current[c] = TetrahedronVolume(problem.Tetrahedra[c], problem.X);
  }
  for (unsigned int step = 0; step < m_MaximumNumberOfIterations; ++step)
  {
    if (this->GetAbortGenerateData())
    {
      ProcessAborted e(__FILE__, __LINE__);
      e.SetDescription("TensorMassDeformableMeshFilter aborted at step " + std::to_string(step));
      throw e;
    }
    if (step % std::max(1u, m_SearchInterval) == 0)
    {
      this->ComputeExternalForces(problem, step, forces);
    }
    for (SizeValueType v = 0; v < n; ++v)
    {
      u[v] = problem.X[v] - problem.Rest[v];
    }
    TensorMassStiffness::Force(*problem.Topology, problem.K, u, internal);
    // The velocity after this step from the velocity before it (zero for a start from rest).
    const auto advance = [&](SizeValueType v, const Vector3 & before) -> Vector3 {
      return problem.Fixed[v]
               ? Vector3(Vector3::Zero())
               : Vector3((before + dt * problem.Mobility[v] * (inverseMass[v] * (internal[v] + forces[v]))) /
                         (1.0 + m_Damping * dt));
    };
    for (SizeValueType v = 0; v < n; ++v)
    {
      // Damping taken implicitly, v' = (v + dt a) / (1 + c dt): stable for any damping, where the explicit
      // v' = v + dt (a - c v) diverges once c dt > 2.
      next[v] = advance(v, velocity[v]);
      if (!next[v].allFinite())
      {
        itkExceptionMacro("diverged at step " << step << ": vertex " << v << " has a non-finite velocity");
      }
    }
    // Beyond the paper, the quench of FIRE (Bitzek et al. 2006): a step whose velocity opposes the net force has
    // overshot; it restarts from rest. With it a light damping settles the slow, smooth modes (the wall sliding
    // along itself, which the normal image forces do not hold) that a heavy damping leaves crawling.
    if (m_VelocityQuench)
    {
      double power = 0.0;
      for (SizeValueType v = 0; v < n; ++v)
      {
        power += next[v].dot(internal[v] + forces[v]);
      }
      if (power < 0.0)
      {
        for (SizeValueType v = 0; v < n; ++v)
        {
          next[v] = advance(v, Vector3::Zero());
        }
        quenched = step;
        ++m_NumberOfQuenches;
      }
    }
    // Backtracking, per vertex: the vertices of a tetrahedron that this step would shrink below a tenth of its
    // rest volume have their step halved, up to 8 times, then are held where they are; the others move on. Holding
    // a vertex changes its other tetrahedra, so holding goes on until no tetrahedron collapses (it ends: a
    // tetrahedron whose four vertices are held keeps its current, positive volume).
    std::fill(scale.begin(), scale.end(), 1.0);
    for (SizeValueType v = 0; v < n; ++v)
    {
      trial[v] = problem.X[v] + dt * next[v];
    }
    SizeValueType worst = 0;
    double        worstVolume = 0.0;
    for (unsigned int attempt = 0;; ++attempt)
    {
      std::fill(marked.begin(), marked.end(), 0);
      bool any = false;
      for (SizeValueType c = 0; c < problem.Tetrahedra.size(); ++c)
      {
        const double volume = TetrahedronVolume(problem.Tetrahedra[c], trial);
        trialVolume[c] = volume;
        if (volume < collapse * restVolume[c] && volume < current[c])
        {
          any = true;
          worst = c;
          worstVolume = volume;
          for (const auto v : problem.Tetrahedra[c])
          {
            marked[v] = 1;
          }
        }
      }
      if (!any)
      {
        break;
      }
      for (SizeValueType v = 0; v < n; ++v)
      {
        if (marked[v])
        {
          scale[v] = attempt < halvings ? 0.5 * scale[v] : 0.0; // after the halvings: held
          trial[v] = problem.X[v] + scale[v] * dt * next[v];
        }
      }
    }
    SizeValueType heldVertices = 0;
    for (SizeValueType v = 0; v < n; ++v)
    {
      heldVertices += scale[v] < 1.0;
    }
    for (SizeValueType c = 0; c < problem.Tetrahedra.size(); ++c)
    {
      const double volume = trialVolume[c]; // of the last trial: the loop above ends with a pass over them all
      if (!(volume > 0.0))
      {
        itkExceptionMacro("diverged at step " << step << ": tetrahedron " << c << " inverted (volume " << volume
                                              << ") with its vertices held; lower ExternalWeight or TimeStep");
      }
    }
    if (heldVertices > 0)
    {
      ++m_NumberOfBacktrackedSteps;
    }
    // True divergence: the forces crush a large part of the mesh, step after step.
    consecutive = heldVertices > crushedFraction * n ? consecutive + 1 : 0;
    if (consecutive >= consecutiveLimit)
    {
      itkExceptionMacro("diverged at step " << step << ": for " << consecutive << " steps more than "
                                            << 100 * crushedFraction << " % of the vertices (now " << heldVertices
                                            << ") were held back so that their tetrahedra would not be inverted "
                                               "(e.g. tetrahedron "
                                            << worst << ", volume " << worstVolume
                                            << "); the forces exceed what the material can take: lower "
                                               "ExternalWeight or the forces");
    }
    double motion = 0.0, total = 0.0;
    for (SizeValueType v = 0; v < n; ++v)
    {
      velocity[v] = scale[v] * next[v];
      const double delta = (trial[v] - problem.X[v]).norm();
      motion = std::max(motion, delta);
      total += delta;
    }
    problem.X.swap(trial);
    current.swap(trialVolume);
    this->StoreLastForces(forces);
    ++m_NumberOfIterations;
    m_LastMaximumMotion = motion;
    m_LastMeanMotion = total / n;
    this->UpdateProgress(static_cast<float>(step + 1) / m_MaximumNumberOfIterations);
    this->InvokeEvent(IterationEvent());
    // Settled: the mean motion per step below the tolerance, as net motion over the window's steps, so that
    // vertices flipping between two matches (noise in real images) do not keep a settled shape moving.
    bool settled = false;
    if (++sinceSnapshot == m_ConvergenceWindow)
    {
      double drift = 0.0;
      for (SizeValueType v = 0; v < n; ++v)
      {
        drift += (problem.X[v] - snapshot[v]).norm();
      }
      settled = drift / (n * m_ConvergenceWindow) < m_ConvergenceTolerance;
      snapshot = problem.X;
      sinceSnapshot = 0;
    }
    // A step from rest (the start, a quench, a rest-shape update) moves little whether or not the shape has settled:
    // the steps just after one do not show convergence. A window that reaches back before a quench does (its net
    // motion includes the steps that overshot): a settled fit can quench every few steps, circling its minimum.
    const long sinceQuench = static_cast<long>(step) - quenched;
    const bool quenchMeasured = sinceQuench > 3 || sinceQuench + 1 < static_cast<long>(m_ConvergenceWindow);
    // A step that held back many vertices moved less than its forces ask; a few held at the collapse floor (which
    // on a real heart can last the whole fit) leave the others' motion to measure convergence by.
    if (settled && static_cast<long>(step) > fromRest + 3 && quenchMeasured && heldVertices <= crushedFraction * n &&
        (m_MaximumMotionTolerance <= 0.0 || motion < m_MaximumMotionTolerance))
    {
      if (m_RestShapeUpdatesDone == m_NumberOfRestShapeUpdates)
      {
        m_ReachedIterationLimit = false;
        return;
      }
      // Converged against this rest shape: it becomes the rest shape of the next increment.
      ++m_RestShapeUpdatesDone;
      problem.Rest = problem.X;
      this->AssembleAtRest(problem);
      setUp();
      measureRest();
      std::fill(velocity.begin(), velocity.end(), Vector3::Zero());
      fromRest = step;
    }
  }
  m_ReachedIterationLimit = m_MaximumNumberOfIterations > 0;
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::StoreLastForces(const std::vector<Vector3> & forces)
{
  m_LastForces.resize(forces.size());
  for (SizeValueType v = 0; v < forces.size(); ++v)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      m_LastForces[v][d] = forces[v][d];
    }
  }
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::WriteOutput(const ModelType * input, const Problem & problem)
{
  ModelType * output = this->GetOutput();
  output->DeepCopy(input);
  ModelDataArray & displacement = output->AddPointArray("Displacement", 3, ModelDataArray::ValueKind::Real);
  for (SizeValueType v = 0; v < problem.X.size(); ++v)
  {
    output->SetPoint(v, ModelType::PointType(problem.X[v].data()));
    for (unsigned int d = 0; d < 3; ++d)
    {
      displacement(v, d) = problem.X[v][d] - problem.OriginalRest[v][d];
    }
  }
  output->SetBufferedRegionToLargestPossibleRegion();
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::GenerateData()
{
  const ModelType * input = this->GetInput();
  if (input == nullptr)
  {
    itkExceptionMacro("no input model");
  }
  m_NumberOfIterations = 0;
  m_NumberOfBacktrackedSteps = 0;
  m_NumberOfQuenches = 0;
  m_NumberOfMatchFlips = 0;
  m_NumberOfVertexSearches = 0;
  m_NumberOfReusedMatches = 0;
  m_RestShapeUpdatesDone = 0;
  m_ReachedIterationLimit = false;
  m_NumberOfMatches = 0;
  m_MeanMatchDistance = 0.0;
  Problem problem;
  this->Prepare(input, problem);
  problem.Mobility.assign(problem.X.size(), 1.0);
  if (problem.ImageForces)
  {
    problem.Search = m_BoundarySearch->Bind(this->GetImage(), input, *problem.Topology);
    problem.LastMatches.assign(problem.Search.SurfaceVertices.size(), typename SearchType::Match{});
    problem.Kept = problem.LastMatches;
    problem.SearchedAt.resize(problem.Search.SurfaceVertices.size());
    problem.SearchedNormal.resize(problem.Search.SurfaceVertices.size());
    // The search runs on this filter's threader, with its number of work units.
    this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  }
  if (m_SolverMode == SolverModeType::Static)
  {
    this->SolveStatic(problem);
  }
  else
  {
    this->Integrate(problem);
  }
  m_NumberOfVerticesSlowed =
    std::count_if(problem.Mobility.begin(), problem.Mobility.end(), [](double m) { return m < 1.0; });
  this->WriteOutput(input, problem);
}

template <typename TImage>
ModifiedTimeType
TensorMassDeformableMeshFilter<TImage>::GetMTime() const
{
  ModifiedTimeType t = Superclass::GetMTime();
  t = std::max(t, m_BoundarySearch->GetMTime());
  return t;
}

template <typename TImage>
LightObject::Pointer
TensorMassDeformableMeshFilter<TImage>::InternalClone() const
{
  LightObject::Pointer created = Superclass::InternalClone();
  auto *               clone = dynamic_cast<Self *>(created.GetPointer());
  if (clone == nullptr)
  {
    itkExceptionMacro("the clone is not a " << this->GetNameOfClass());
  }
  clone->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  clone->m_BoundarySearch = m_BoundarySearch->Clone();
  clone->m_Materials = m_Materials;
  clone->m_RegionScales = m_RegionScales;
  clone->m_RestPositions = m_RestPositions;
  clone->m_CollapseReferencePositions = m_CollapseReferencePositions;
  clone->m_FixedVertices = m_FixedVertices;
  clone->m_FixedForces = m_FixedForces;
  clone->m_SolverMode = m_SolverMode;
  clone->m_Preconditioning = m_Preconditioning;
  clone->m_Density = m_Density;
  clone->m_Damping = m_Damping;
  clone->m_TimeStep = m_TimeStep;
  clone->m_ExternalWeight = m_ExternalWeight;
  clone->m_FinalExtentScale = m_FinalExtentScale;
  clone->m_MaximumNumberOfIterations = m_MaximumNumberOfIterations;
  clone->m_ConvergenceTolerance = m_ConvergenceTolerance;
  clone->m_MaximumMotionTolerance = m_MaximumMotionTolerance;
  clone->m_ConvergenceWindow = m_ConvergenceWindow;
  clone->m_VelocityQuench = m_VelocityQuench;
  clone->m_MatchFlipDamping = m_MatchFlipDamping;
  clone->m_SearchInterval = m_SearchInterval;
  clone->m_MatchReuseDistance = m_MatchReuseDistance;
  clone->m_HasBasePlane = m_HasBasePlane;
  clone->m_BasePlanePoint = m_BasePlanePoint;
  clone->m_BasePlaneNormal = m_BasePlaneNormal;
  clone->m_BasePlaneWeight = m_BasePlaneWeight;
  clone->m_HasApexPlane = m_HasApexPlane;
  clone->m_ApexPlanePoint = m_ApexPlanePoint;
  clone->m_ApexPlaneNormal = m_ApexPlaneNormal;
  clone->m_ApexPlaneWeight = m_ApexPlaneWeight;
  clone->m_NumberOfRestShapeUpdates = m_NumberOfRestShapeUpdates;
  return created;
}

template <typename TImage>
void
TensorMassDeformableMeshFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SolverMode: " << m_SolverMode << std::endl;
  os << indent << "Preconditioning: " << m_Preconditioning << ", Density: " << m_Density << ", Damping: " << m_Damping
     << ", TimeStep: " << m_TimeStep << std::endl;
  os << indent << "ExternalWeight: " << m_ExternalWeight << ", FinalExtentScale: " << m_FinalExtentScale << std::endl;
  os << indent << "MaximumNumberOfIterations: " << m_MaximumNumberOfIterations
     << ", ConvergenceTolerance: " << m_ConvergenceTolerance << ", MaximumMotionTolerance: " << m_MaximumMotionTolerance
     << ", ConvergenceWindow: " << m_ConvergenceWindow << ", VelocityQuench: " << m_VelocityQuench
     << ", MatchFlipDamping: " << m_MatchFlipDamping << ", SearchInterval: " << m_SearchInterval
     << ", MatchReuseDistance: " << m_MatchReuseDistance << " mm"
     << ", NumberOfRestShapeUpdates: " << m_NumberOfRestShapeUpdates << std::endl;
  os << indent << "BasePlane: " << (m_HasBasePlane ? "set" : "none") << " (point " << m_BasePlanePoint << ", normal "
     << m_BasePlaneNormal << ", weight " << m_BasePlaneWeight << ")" << std::endl;
  os << indent << "ApexPlane: " << (m_HasApexPlane ? "set" : "none") << " (point " << m_ApexPlanePoint << ", normal "
     << m_ApexPlaneNormal << ", weight " << m_ApexPlaneWeight << ")" << std::endl;
  os << indent << "Materials: " << m_Materials.size() << ", region scales: " << m_RegionScales.size()
     << ", fixed vertices: " << m_FixedVertices.size() << ", rest positions: " << m_RestPositions.size()
     << ", collapse reference positions: " << m_CollapseReferencePositions.size()
     << ", fixed forces: " << m_FixedForces.size() << std::endl;
  os << indent << "Last run: " << m_NumberOfIterations << " steps (stable step " << m_StableTimeStep << ", Courant "
     << m_CourantTimeStep << "), " << m_NumberOfBacktrackedSteps << " backtracked, " << m_NumberOfQuenches
     << " quenched, " << m_NumberOfMatchFlips << " match flips (" << m_NumberOfVerticesSlowed << " vertices slowed), "
     << m_NumberOfVertexSearches << " vertex searches, " << m_NumberOfReusedMatches << " matches kept" << std::endl;
  m_BoundarySearch->Print(os, indent.GetNextIndent());
}
} // namespace itk

#endif
