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
#ifndef itkTetrahedralMeshTopology_h
#define itkTetrahedralMeshTopology_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"

#include <array>
#include <utility>
#include <vector>

namespace itk
{
/** \class TetrahedralMeshTopology
 * \brief Connectivity of a tetrahedral mesh that the stages share: the boundary surface (outward
 * triangles, surface vertices), vertex-to-tetrahedron adjacency, the edge list, and area-weighted outward
 * vertex normals for any vertex positions.
 *
 * The boundary surface is where the external forces of the deformable model act and where the boundary
 * search samples image profiles along the normals (Sermesant et al. 2003, sections 3.1 and 3.3.2); the edge
 * list is the sparsity pattern of the tensor-mass stiffness (section 3.3.1). Topology does not change while
 * a model deforms, so it is computed once and the normals are recomputed from the current positions.
 *
 * Boundary triangles are faces that belong to exactly one tetrahedron, ordered so that their normal
 * (b-a) x (c-a) points out of the mesh when the tetrahedra are positively oriented. A face shared by more
 * than two tetrahedra makes the mesh non-manifold and is an error.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT TetrahedralMeshTopology
{
public:
  using IdType = IdentifierType;
  using TetrahedronType = std::array<IdType, 4>;
  using TriangleType = std::array<IdType, 3>;
  using EdgeType = std::pair<IdType, IdType>;
  using PointType = BiomechanicalModel::PointType;
  using VectorType = Vector<double, 3>;

  TetrahedralMeshTopology() = default;
  TetrahedralMeshTopology(const std::vector<TetrahedronType> & tets, SizeValueType numberOfPoints);
  explicit TetrahedralMeshTopology(const BiomechanicalModel * model);

  SizeValueType
  GetNumberOfPoints() const
  {
    return m_NumberOfPoints;
  }
  const std::vector<TetrahedronType> &
  GetTetrahedra() const
  {
    return m_Tetrahedra;
  }
  /** Outward-oriented boundary triangles, and for each the tetrahedron it belongs to. */
  const std::vector<TriangleType> &
  GetBoundaryTriangles() const
  {
    return m_BoundaryTriangles;
  }
  const std::vector<IdType> &
  GetBoundaryTriangleTetrahedra() const
  {
    return m_BoundaryTriangleTetrahedra;
  }
  /** Sorted ids of the vertices on the boundary surface. */
  const std::vector<IdType> &
  GetSurfaceVertices() const
  {
    return m_SurfaceVertices;
  }
  bool
  IsSurfaceVertex(IdType v) const
  {
    return m_IsSurfaceVertex[v] != 0;
  }
  /** Unique edges (i < j), sorted. */
  const std::vector<EdgeType> &
  GetEdges() const
  {
    return m_Edges;
  }
  /** Tetrahedra incident to vertex v, as a [begin, end) range of tetrahedron ids. */
  std::pair<const IdType *, const IdType *>
  GetVertexTetrahedra(IdType v) const
  {
    return { m_VertexTetrahedra.data() + m_VertexTetrahedraOffsets[v],
             m_VertexTetrahedra.data() + m_VertexTetrahedraOffsets[v + 1] };
  }

  /** Unit outward normals at every vertex (zero for interior vertices), each the area-weighted mean of the
   * incident boundary triangles' normals, for the given positions (indexed by vertex id). */
  std::vector<VectorType>
  ComputeVertexNormals(const std::vector<PointType> & positions) const;

  /** Where a ray from a surface vertex into the mesh leaves it again: the boundary triangle it crosses first and the
   * barycentric weights of the crossing on it, so that the crossing can follow the triangle as the mesh deforms. */
  struct WallCrossing
  {
    bool         Found{ false };
    TriangleType Triangle{ { 0, 0, 0 } };
    double       Weights[3]{ 0.0, 0.0, 0.0 };

    /** The crossing's position for the given vertex positions (those of the call, or later ones). */
    PointType
    Point(const std::vector<PointType> & positions) const
    {
      PointType p;
      p.Fill(0.0);
      for (unsigned int i = 0; i < 3; ++i)
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          p[d] += Weights[i] * positions[Triangle[i]][d];
        }
      }
      return p;
    }
  };

  /** For each of the given surface vertices, the first crossing of the boundary along the inward normal (-n) within
   * maxDistance, ignoring the triangles at the vertex itself: the opposite side of the wall (the epicardium seen
   * from the endocardium, and the other way round). Found is false when the ray leaves no boundary within reach. */
  std::vector<WallCrossing>
  ComputeWallCrossings(const std::vector<IdType> & vertices, const std::vector<PointType> & positions,
                       const std::vector<VectorType> & normals, double maxDistance) const;

  /** Positions of a model's vertices as a dense vector indexed by vertex id. */
  static std::vector<PointType>
  GetPositions(const BiomechanicalModel * model);

private:
  void
  Build();

  SizeValueType                m_NumberOfPoints{ 0 };
  std::vector<TetrahedronType> m_Tetrahedra;
  std::vector<TriangleType>    m_BoundaryTriangles;
  std::vector<IdType>          m_BoundaryTriangleTetrahedra;
  std::vector<IdType>          m_SurfaceVertices;
  std::vector<unsigned char>   m_IsSurfaceVertex;
  std::vector<EdgeType>        m_Edges;
  std::vector<IdType>          m_VertexTetrahedra;
  std::vector<SizeValueType>   m_VertexTetrahedraOffsets;
};

} // end namespace itk

#endif
