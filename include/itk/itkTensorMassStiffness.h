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
#ifndef itkTensorMassStiffness_h
#define itkTensorMassStiffness_h

#include "itkTetrahedralMeshTopology.h"
#include "itkTetrahedronGeometry.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)
#include ITK_EIGEN(Sparse)
#include ITK_EIGEN(IterativeLinearSolvers)

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

namespace itk
{
/** \class TensorMassStiffness
 * \brief Linear elasticity on linear tetrahedra as vertex and edge 3x3 tensors: the tensor-mass model
 * (Cotin, Delingette and Ayache, The Visual Computer 16(8), 2000) that Sermesant et al. 2003 (section 3.3.1)
 * use as internal energy, transversely isotropic about a per-tetrahedron fibre direction.
 *
 * With g_j the gradient of barycentric coordinate j, V the volume, fibre a (unit), A = a a^T, a_j = a . g_j:
 *   K_jk = V [ lambda g_j g_k^T + muT (g_k g_j^T + (g_j . g_k) I) + alpha (a_j a g_k^T + a_k g_j a^T)
 *            + (muL - muT) ((g_j . g_k) A + a_k a g_j^T + a_j a_k I + a_j g_k a^T) + beta a_j a_k A ]
 * which is V B_j^T C B_k for the law sigma = lambda tr(e) I + 2 muT e + alpha ((a.e a) I + tr(e) A)
 * + 2 (muL - muT) (A e + e A) + beta (a.e a) A; isotropic when muL = muT and alpha = beta = 0 (or a = 0).
 * K_jk takes the displacement of vertex k to the force on vertex j: f_j = -sum_k K_jk u_k. K_kj = K_jk^T and
 * each row of blocks sums to zero, so the vertex block is minus the sum of its edge blocks.
 *
 * Assembled over the mesh: one block per vertex and one per edge (i < j, K_ji = K_ij^T), the sparsity of
 * the mesh's edge list, so that a force evaluation costs one pass over vertices and edges.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class TensorMassStiffness
{
public:
  using Matrix3 = Eigen::Matrix3d;
  using Vector3 = Eigen::Vector3d;

  /** Material of one tetrahedron; Scale multiplies the whole stiffness (the paper's per-region scale of the
   * internal energy). */
  struct Material
  {
    double Lambda{ 1.0 };
    double MuTransverse{ 1.0 };
    double MuLongitudinal{ 1.0 };
    double Alpha{ 0.0 };
    double Beta{ 0.0 };
    double Scale{ 1.0 };

    /** Isotropic material from Young's modulus and Poisson's ratio. */
    static Material
    Isotropic(double youngModulus, double poissonRatio)
    {
      if (!(youngModulus > 0.0) || !std::isfinite(youngModulus))
      {
        itkGenericExceptionMacro("invalid material: Young's modulus " << youngModulus << " (it must be positive)");
      }
      if (!(poissonRatio > -1.0 && poissonRatio < 0.5))
      {
        itkGenericExceptionMacro("invalid material: Poisson's ratio " << poissonRatio << " (it must be in (-1, 0.5))");
      }
      Material m;
      m.Lambda = youngModulus * poissonRatio / ((1.0 + poissonRatio) * (1.0 - 2.0 * poissonRatio));
      m.MuTransverse = m.MuLongitudinal = youngModulus / (2.0 * (1.0 + poissonRatio));
      return m;
    }
  };

  /** Throws unless the material's elastic energy is positive for every strain (its 6x6 elasticity matrix, for
   * a fibre along z, positive definite) and every constant finite: a zero, negative or indefinite material
   * makes the explicit scheme diverge, which would otherwise be reported as a divergence. */
  static void
  CheckMaterial(const Material & m, SizeValueType cell)
  {
    const double constants[] = { m.Lambda, m.MuTransverse, m.MuLongitudinal, m.Alpha, m.Beta, m.Scale };
    for (const double c : constants)
    {
      if (!std::isfinite(c))
      {
        itkGenericExceptionMacro("invalid material of tetrahedron " << cell << ": a non-finite constant (lambda "
                                                                    << m.Lambda << ", muT " << m.MuTransverse
                                                                    << ", muL " << m.MuLongitudinal << ")");
      }
    }
    std::array<Matrix3, 6> basis;
    for (unsigned int k = 0; k < 6; ++k)
    {
      basis[k] = Matrix3::Zero();
    }
    for (unsigned int d = 0; d < 3; ++d)
    {
      basis[d](d, d) = 1.0;
    }
    const unsigned int pairs[3][2] = { { 0, 1 }, { 0, 2 }, { 1, 2 } };
    for (unsigned int k = 0; k < 3; ++k)
    {
      basis[3 + k](pairs[k][0], pairs[k][1]) = basis[3 + k](pairs[k][1], pairs[k][0]) = std::sqrt(0.5);
    }
    Eigen::Matrix<double, 6, 6> C;
    for (unsigned int i = 0; i < 6; ++i)
    {
      for (unsigned int j = 0; j < 6; ++j)
      {
        C(i, j) = basis[i].cwiseProduct(Stress(m, Vector3::UnitZ(), basis[j])).sum();
      }
    }
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(C).eigenvalues()(0);
    if (!(smallest > 0.0))
    {
      itkGenericExceptionMacro("invalid material of tetrahedron "
                               << cell << ": its elasticity is not positive definite (smallest eigenvalue " << smallest
                               << "; lambda " << m.Lambda << ", muT " << m.MuTransverse << ", muL " << m.MuLongitudinal
                               << ", alpha " << m.Alpha << ", beta " << m.Beta << ", scale " << m.Scale << ")");
    }
  }

  /** The stress of the constitutive law for a small strain e (symmetric) and unit fibre a (zero: isotropic):
   * sigma = Scale [lambda tr(e) I + 2 muT e + alpha ((a.e a) I + tr(e) A) + 2 (muL - muT) (A e + e A)
   * + beta (a.e a) A], in the units of the material's moduli. */
  static Matrix3
  Stress(const Material & m, const Vector3 & a, const Matrix3 & e)
  {
    const Matrix3 I = Matrix3::Identity();
    const Matrix3 A = a * a.transpose();
    const double  aea = a.dot(e * a);
    return m.Scale * (m.Lambda * e.trace() * I + 2.0 * m.MuTransverse * e + m.Alpha * (aea * I + e.trace() * A) +
                      2.0 * (m.MuLongitudinal - m.MuTransverse) * (A * e + e * A) + m.Beta * aea * A);
  }

  /** The block K_jk of one tetrahedron (g: barycentric gradients, volume V, unit fibre a or zero). */
  static Matrix3
  Block(const std::array<Vector3, 4> & g, double volume, const Vector3 & a, const Material & m, unsigned int j,
        unsigned int k)
  {
    const Matrix3 I = Matrix3::Identity();
    const Matrix3 A = a * a.transpose();
    const double  aj = a.dot(g[j]), ak = a.dot(g[k]), gjk = g[j].dot(g[k]);
    const Matrix3 K = m.Lambda * g[j] * g[k].transpose() + m.MuTransverse * (g[k] * g[j].transpose() + gjk * I) +
                      m.Alpha * (aj * a * g[k].transpose() + ak * g[j] * a.transpose()) +
                      (m.MuLongitudinal - m.MuTransverse) *
                        (gjk * A + ak * a * g[j].transpose() + aj * ak * I + aj * g[k] * a.transpose()) +
                      m.Beta * aj * ak * A;
    return m.Scale * volume * K;
  }

  /** Vertex blocks (indexed by vertex) and edge blocks (indexed like topology.GetEdges(), K_ij for i < j). */
  struct Assembly
  {
    std::vector<Matrix3> Vertex;
    std::vector<Matrix3> Edge;
  };

  /** Assembles the mesh's stiffness at the rest positions, with per-tetrahedron fibres (rows of 3, zero for
   * isotropic) and materials. */
  static Assembly
  Assemble(const TetrahedralMeshTopology & topology, const std::vector<Point<double, 3>> & rest,
           const std::vector<Vector3> & fibres, const std::vector<Material> & materials)
  {
    const auto & tets = topology.GetTetrahedra();
    const auto & edges = topology.GetEdges();
    Assembly     out;
    out.Vertex.assign(rest.size(), Matrix3::Zero());
    out.Edge.assign(edges.size(), Matrix3::Zero());
    for (SizeValueType c = 0; c < tets.size(); ++c)
    {
      // Materials come in runs (per region): each distinct one is checked once.
      const Material & m = materials[c];
      if (c == 0 || std::memcmp(&m, &materials[c - 1], sizeof(Material)) != 0)
      {
        CheckMaterial(m, c);
      }
      std::array<Vector<double, 3>, 4> gi;
      const double                     volume = TetrahedronGeometry::BarycentricGradients(
        rest[tets[c][0]], rest[tets[c][1]], rest[tets[c][2]], rest[tets[c][3]], gi);
      std::array<Vector3, 4> g;
      for (unsigned int k = 0; k < 4; ++k)
      {
        g[k] = Vector3(gi[k][0], gi[k][1], gi[k][2]);
      }
      for (unsigned int j = 0; j < 4; ++j)
      {
        out.Vertex[tets[c][j]] += Block(g, volume, fibres[c], materials[c], j, j);
        for (unsigned int k = j + 1; k < 4; ++k)
        {
          const IdentifierType a = tets[c][j], b = tets[c][k];
          const auto e = std::lower_bound(edges.begin(), edges.end(), std::make_pair(std::min(a, b), std::max(a, b)));
          // Stored as K_ab with a < b.
          out.Edge[e - edges.begin()] +=
            a < b ? Block(g, volume, fibres[c], materials[c], j, k) : Block(g, volume, fibres[c], materials[c], k, j);
        }
      }
    }
    return out;
  }

  /** f = -K u for displacements u (3 per vertex). */
  static void
  Force(const TetrahedralMeshTopology & topology, const Assembly & K, const std::vector<Vector3> & u,
        std::vector<Vector3> & f)
  {
    const auto & edges = topology.GetEdges();
    f.resize(u.size());
    for (SizeValueType v = 0; v < u.size(); ++v)
    {
      f[v] = -(K.Vertex[v] * u[v]);
    }
    for (SizeValueType e = 0; e < edges.size(); ++e)
    {
      const IdentifierType a = edges[e].first, b = edges[e].second;
      f[a] -= K.Edge[e] * u[b];
      f[b] -= K.Edge[e].transpose() * u[a];
    }
  }

  /** Static equilibrium K u = f for the free degrees of freedom, the others prescribed: u holds the prescribed
   * values on entry (where fixed[3 v + i] is set) and the solution on return. Preconditioned conjugate
   * gradient (the matrix restricted to free degrees of freedom is symmetric positive definite once rigid
   * motions are fixed). Returns the number of iterations; throws if it does not converge. */
  static unsigned int
  SolveStatic(const TetrahedralMeshTopology & topology, const Assembly & K, const std::vector<Vector3> & f,
              const std::vector<char> & fixed, std::vector<Vector3> & u, double tolerance = 1e-12)
  {
    const Eigen::SparseMatrix<double> full = Matrix(topology, K);
    const int                         n = full.rows();
    std::vector<int>                  map(n, -1);
    int                               free = 0;
    for (int d = 0; d < n; ++d)
    {
      if (!fixed[d])
      {
        map[d] = free++;
      }
    }
    Eigen::VectorXd known(n), rhs(free);
    for (int d = 0; d < n; ++d)
    {
      known[d] = fixed[d] ? u[d / 3][d % 3] : 0.0;
    }
    // rhs = f_free - K_free,fixed u_fixed
    const Eigen::VectorXd coupling = full * known;
    for (int d = 0; d < n; ++d)
    {
      if (map[d] >= 0)
      {
        rhs[map[d]] = f[d / 3][d % 3] - coupling[d];
      }
    }
    std::vector<Eigen::Triplet<double>> triplets;
    for (int c = 0; c < full.outerSize(); ++c)
    {
      for (Eigen::SparseMatrix<double>::InnerIterator it(full, c); it; ++it)
      {
        if (map[it.row()] >= 0 && map[it.col()] >= 0)
        {
          triplets.emplace_back(map[it.row()], map[it.col()], it.value());
        }
      }
    }
    Eigen::SparseMatrix<double> reduced(free, free);
    reduced.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver;
    solver.setTolerance(tolerance);
    solver.setMaxIterations(std::max(1000, 10 * free));
    solver.compute(reduced);
    const Eigen::VectorXd x = solver.solve(rhs);
    if (solver.info() != Eigen::Success)
    {
      itkGenericExceptionMacro("static solve did not converge: residual " << solver.error() << " after "
                                                                          << solver.iterations() << " iterations");
    }
    for (int d = 0; d < n; ++d)
    {
      if (map[d] >= 0)
      {
        u[d / 3][d % 3] = x[map[d]];
      }
    }
    return static_cast<unsigned int>(solver.iterations());
  }

  /** The assembled 3N x 3N sparse matrix (for the static solve). */
  static Eigen::SparseMatrix<double>
  Matrix(const TetrahedralMeshTopology & topology, const Assembly & K)
  {
    const auto &                        edges = topology.GetEdges();
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(9 * (K.Vertex.size() + 2 * edges.size()));
    const auto add = [&triplets](SizeValueType r, SizeValueType c, const Matrix3 & m) {
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          if (m(i, j) != 0.0)
            triplets.emplace_back(static_cast<int>(3 * r + i), static_cast<int>(3 * c + j), m(i, j));
    };
    for (SizeValueType v = 0; v < K.Vertex.size(); ++v)
    {
      add(v, v, K.Vertex[v]);
    }
    for (SizeValueType e = 0; e < edges.size(); ++e)
    {
      add(edges[e].first, edges[e].second, K.Edge[e]);
      add(edges[e].second, edges[e].first, K.Edge[e].transpose());
    }
    Eigen::SparseMatrix<double> matrix(static_cast<int>(3 * K.Vertex.size()), static_cast<int>(3 * K.Vertex.size()));
    matrix.setFromTriplets(triplets.begin(), triplets.end());
    return matrix;
  }
};
} // namespace itk

#endif
