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
#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"
#include "itkNumericTraits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace itk
{

TetrahedralMeshTopology::TetrahedralMeshTopology(const std::vector<TetrahedronType> & tets,
                                                 SizeValueType                        numberOfPoints)
  : m_NumberOfPoints(numberOfPoints)
  , m_Tetrahedra(tets)
{
  this->Build();
}

TetrahedralMeshTopology::TetrahedralMeshTopology(const BiomechanicalModel * model)
{
  if (model == nullptr)
  {
    itkGenericExceptionMacro("TetrahedralMeshTopology: the model is null");
  }
  m_NumberOfPoints = model->GetNumberOfPoints();
  m_Tetrahedra = model->GetTetrahedra();
  this->Build();
}

std::vector<TetrahedralMeshTopology::PointType>
TetrahedralMeshTopology::GetPositions(const BiomechanicalModel * model)
{
  std::vector<PointType> positions(model->GetNumberOfPoints());
  for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
  {
    if (it.Index() >= positions.size())
    {
      itkGenericExceptionMacro("vertex ids must run from 0 to " << positions.size() - 1 << ", found " << it.Index());
    }
    positions[it.Index()] = it.Value();
  }
  return positions;
}

void
TetrahedralMeshTopology::Build()
{
  const SizeValueType numberOfTets = m_Tetrahedra.size();
  for (SizeValueType t = 0; t < numberOfTets; ++t)
  {
    for (const IdType v : m_Tetrahedra[t])
    {
      if (v >= m_NumberOfPoints)
      {
        itkGenericExceptionMacro("tetrahedron " << t << " refers to vertex " << v << ", but the mesh has "
                                                << m_NumberOfPoints << " vertices");
      }
    }
  }

  // Outward faces of a positively oriented tetrahedron (0,1,2,3); face k is opposite vertex k.
  static constexpr unsigned int faceVertices[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  struct FaceRecord
  {
    std::array<IdType, 3> key;
    IdType                tet;
    unsigned int          face;
  };
  std::vector<FaceRecord> faces;
  faces.reserve(4 * numberOfTets);
  for (SizeValueType t = 0; t < numberOfTets; ++t)
  {
    for (unsigned int f = 0; f < 4; ++f)
    {
      FaceRecord r{ { m_Tetrahedra[t][faceVertices[f][0]],
                      m_Tetrahedra[t][faceVertices[f][1]],
                      m_Tetrahedra[t][faceVertices[f][2]] },
                    t,
                    f };
      std::sort(r.key.begin(), r.key.end());
      faces.push_back(r);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const FaceRecord & a, const FaceRecord & b) {
    return a.key < b.key || (a.key == b.key && a.tet < b.tet);
  });

  m_BoundaryTriangles.clear();
  m_BoundaryTriangleTetrahedra.clear();
  m_IsSurfaceVertex.assign(m_NumberOfPoints, 0);
  for (SizeValueType i = 0; i < faces.size();)
  {
    SizeValueType j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key)
    {
      ++j;
    }
    if (j - i > 2)
    {
      itkGenericExceptionMacro("face (" << faces[i].key[0] << ", " << faces[i].key[1] << ", " << faces[i].key[2]
                                        << ") is shared by " << j - i
                                        << " tetrahedra; a tetrahedral mesh face has at most two");
    }
    if (j - i == 1)
    {
      const TetrahedronType & tet = m_Tetrahedra[faces[i].tet];
      const unsigned int *    fv = faceVertices[faces[i].face];
      m_BoundaryTriangles.push_back({ tet[fv[0]], tet[fv[1]], tet[fv[2]] });
      m_BoundaryTriangleTetrahedra.push_back(faces[i].tet);
      for (unsigned int k = 0; k < 3; ++k)
      {
        m_IsSurfaceVertex[tet[fv[k]]] = 1;
      }
    }
    i = j;
  }
  m_SurfaceVertices.clear();
  for (IdType v = 0; v < m_NumberOfPoints; ++v)
  {
    if (m_IsSurfaceVertex[v])
    {
      m_SurfaceVertices.push_back(v);
    }
  }

  // Edges: the six of each tetrahedron, made unique.
  m_Edges.clear();
  m_Edges.reserve(6 * numberOfTets);
  for (const auto & tet : m_Tetrahedra)
  {
    for (unsigned int a = 0; a < 4; ++a)
    {
      for (unsigned int b = a + 1; b < 4; ++b)
      {
        m_Edges.emplace_back(std::min(tet[a], tet[b]), std::max(tet[a], tet[b]));
      }
    }
  }
  std::sort(m_Edges.begin(), m_Edges.end());
  m_Edges.erase(std::unique(m_Edges.begin(), m_Edges.end()), m_Edges.end());

  // Vertex-to-tetrahedron adjacency in compressed rows.
  m_VertexTetrahedraOffsets.assign(m_NumberOfPoints + 1, 0);
  for (const auto & tet : m_Tetrahedra)
  {
    for (const IdType v : tet)
    {
      ++m_VertexTetrahedraOffsets[v + 1];
    }
  }
  for (SizeValueType v = 0; v < m_NumberOfPoints; ++v)
  {
    m_VertexTetrahedraOffsets[v + 1] += m_VertexTetrahedraOffsets[v];
  }
  m_VertexTetrahedra.resize(4 * numberOfTets);
  std::vector<SizeValueType> fill(m_VertexTetrahedraOffsets.begin(), m_VertexTetrahedraOffsets.end() - 1);
  for (SizeValueType t = 0; t < numberOfTets; ++t)
  {
    for (const IdType v : m_Tetrahedra[t])
    {
      m_VertexTetrahedra[fill[v]++] = t;
    }
  }
}

std::vector<TetrahedralMeshTopology::VectorType>
TetrahedralMeshTopology::ComputeVertexNormals(const std::vector<PointType> & positions) const
{
  if (positions.size() != m_NumberOfPoints)
  {
    itkGenericExceptionMacro("ComputeVertexNormals: " << positions.size() << " positions given for a mesh of "
                                                      << m_NumberOfPoints << " vertices");
  }
  VectorType zero;
  zero.Fill(0.0);
  std::vector<VectorType> normals(m_NumberOfPoints, zero);
  for (const auto & tri : m_BoundaryTriangles)
  {
    // The cross product's length is twice the area: summing it weights each face by its area.
    const VectorType n =
      TetrahedronGeometry::Cross(positions[tri[1]] - positions[tri[0]], positions[tri[2]] - positions[tri[0]]);
    for (const IdType v : tri)
    {
      normals[v] += n;
    }
  }
  for (auto & n : normals)
  {
    const double norm = n.GetNorm();
    if (norm > 0.0)
    {
      n /= norm;
    }
  }
  return normals;
}

std::vector<TetrahedralMeshTopology::WallCrossing>
TetrahedralMeshTopology::ComputeWallCrossings(const std::vector<IdType> &     vertices,
                                              const std::vector<PointType> &  positions,
                                              const std::vector<VectorType> & normals, double maxDistance) const
{
  if (positions.size() != m_NumberOfPoints || normals.size() != m_NumberOfPoints)
  {
    itkGenericExceptionMacro("ComputeWallCrossings: " << positions.size() << " positions and " << normals.size()
                                                      << " normals given for a mesh of " << m_NumberOfPoints
                                                      << " vertices");
  }
  if (!(maxDistance >= 0.0) || !std::isfinite(maxDistance))
  {
    itkGenericExceptionMacro("ComputeWallCrossings: the distance to search, "
                             << maxDistance << " mm, must be finite and non-negative");
  }
  std::vector<WallCrossing> crossings(vertices.size());
  if (m_BoundaryTriangles.empty() || vertices.empty() || !(maxDistance > 0.0))
  {
    return crossings;
  }
  // Non-finite coordinates would make no grid cell (and casting NaN to an index is undefined): named instead.
  for (const auto & tri : m_BoundaryTriangles)
  {
    for (const IdType v : tri)
    {
      if (!std::isfinite(positions[v][0]) || !std::isfinite(positions[v][1]) || !std::isfinite(positions[v][2]))
      {
        itkGenericExceptionMacro("ComputeWallCrossings: surface vertex " << v << " is not finite: " << positions[v]);
      }
    }
  }
  for (const IdType v : vertices)
  {
    if (v >= m_NumberOfPoints)
    {
      itkGenericExceptionMacro("ComputeWallCrossings: vertex " << v << " is beyond the mesh's " << m_NumberOfPoints
                                                               << " vertices");
    }
  }
  // The boundary triangles binned in a uniform grid of cells about a quarter of the reach wide (at most 64 per
  // axis), so that each ray tests only the triangles near its segment.
  using Box = std::array<PointType, 2>; // lower and upper corner
  const auto boxOf = [](const PointType & a, const PointType & b) {
    Box box{ { a, a } };
    for (unsigned int d = 0; d < 3; ++d)
    {
      box[0][d] = std::min(a[d], b[d]);
      box[1][d] = std::max(a[d], b[d]);
    }
    return box;
  };
  const auto grow = [](Box & box, const PointType & p) {
    for (unsigned int d = 0; d < 3; ++d)
    {
      box[0][d] = std::min(box[0][d], p[d]);
      box[1][d] = std::max(box[1][d], p[d]);
    }
  };
  std::vector<Box> triangleBoxes;
  triangleBoxes.reserve(m_BoundaryTriangles.size());
  for (const auto & tri : m_BoundaryTriangles)
  {
    triangleBoxes.push_back(boxOf(positions[tri[0]], positions[tri[1]]));
    grow(triangleBoxes.back(), positions[tri[2]]);
  }
  Box all = triangleBoxes.front();
  for (const Box & box : triangleBoxes)
  {
    grow(all, box[0]);
    grow(all, box[1]);
  }
  double cell = 0.25 * maxDistance;
  int    cells[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    cell = std::max(cell, (all[1][d] - all[0][d]) / 64.0);
  }
  for (unsigned int d = 0; d < 3; ++d)
  {
    cells[d] = std::max(1, static_cast<int>(std::ceil((all[1][d] - all[0][d]) / cell)));
  }
  // Calls f with the index of every cell that the box overlaps.
  const auto forCells = [&](const Box & box, const auto & f) {
    int from[3], to[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      for (int corner = 0; corner < 2; ++corner)
      {
        (corner == 0 ? from : to)[d] =
          std::max(0, std::min(cells[d] - 1, static_cast<int>(std::floor((box[corner][d] - all[0][d]) / cell))));
      }
    }
    for (int k = from[2]; k <= to[2]; ++k)
      for (int j = from[1]; j <= to[1]; ++j)
        for (int i = from[0]; i <= to[0]; ++i)
        {
          f((static_cast<size_t>(k) * cells[1] + j) * cells[0] + i);
        }
  };
  std::vector<std::vector<SizeValueType>> bins(static_cast<size_t>(cells[0]) * cells[1] * cells[2]);
  for (SizeValueType t = 0; t < m_BoundaryTriangles.size(); ++t)
  {
    forCells(triangleBoxes[t], [&](size_t b) { bins[b].push_back(t); });
  }
  std::vector<SizeValueType> stamp(m_BoundaryTriangles.size(), NumericTraits<SizeValueType>::max());
  for (SizeValueType s = 0; s < vertices.size(); ++s)
  {
    const IdType      v = vertices[s];
    const VectorType  direction = -normals[v];
    const PointType & origin = positions[v];
    if (!(direction.GetSquaredNorm() > 0.0) || !std::isfinite(direction.GetSquaredNorm()))
    {
      continue; // an interior vertex (no normal): no wall to cross
    }
    WallCrossing & crossing = crossings[s];
    double         nearest = maxDistance;
    forCells(boxOf(origin, origin + direction * maxDistance), [&](size_t b) {
      for (const SizeValueType t : bins[b])
      {
        const auto & tri = m_BoundaryTriangles[t];
        if (stamp[t] == s || tri[0] == v || tri[1] == v || tri[2] == v)
        {
          continue;
        }
        stamp[t] = s;
        // Moller-Trumbore: origin + distance * direction = (1 - u - w) a + u b + w c.
        const VectorType e1 = positions[tri[1]] - positions[tri[0]];
        const VectorType e2 = positions[tri[2]] - positions[tri[0]];
        const VectorType p = TetrahedronGeometry::Cross(direction, e2);
        const double     det = e1 * p;
        if (std::abs(det) < 1e-12 * e1.GetSquaredNorm() * e2.GetNorm())
        {
          continue; // the ray runs along the triangle's plane
        }
        const VectorType q = origin - positions[tri[0]];
        const double     u = (q * p) / det;
        const VectorType r = TetrahedronGeometry::Cross(q, e1);
        const double     w = (direction * r) / det;
        const double     distance = (e2 * r) / det;
        // A ray through an edge or a vertex of the surface hits its triangles at the rounding's mercy: a small
        // tolerance keeps the hit on one of them.
        constexpr double tolerance = 1e-9;
        if (u < -tolerance || w < -tolerance || u + w > 1.0 + tolerance || !(distance > 0.0) || distance >= nearest)
        {
          continue;
        }
        nearest = distance;
        crossing.Found = true;
        crossing.Triangle = tri;
        crossing.Weights[0] = 1.0 - u - w;
        crossing.Weights[1] = u;
        crossing.Weights[2] = w;
      }
    });
  }
  return crossings;
}

} // end namespace itk
