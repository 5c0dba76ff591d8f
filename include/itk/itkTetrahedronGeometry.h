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
#ifndef itkTetrahedronGeometry_h
#define itkTetrahedronGeometry_h

#include "itkPoint.h"
#include "itkVector.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace itk
{
/** \class TetrahedronGeometry
 * \brief Geometry of one linear tetrahedron, shared by every stage (volume, orientation, barycentric
 * coordinates and their gradients, shape quality).
 *
 * The barycentric gradients g_j are the constant gradients of the linear shape functions that the
 * tensor-mass stiffness (Sermesant et al. 2003, section 3.3.1) and the strain computation (section 6)
 * are built from. A tetrahedron (p0,p1,p2,p3) is positively oriented when p3 lies on the side of
 * (p1-p0) x (p2-p0), i.e. its signed volume is positive.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class TetrahedronGeometry
{
public:
  using PointType = Point<double, 3>;
  using VectorType = Vector<double, 3>;

  /** Relative volume below which a tetrahedron counts as degenerate: 6|V| / L^3, with L the longest edge
   * (a regular tetrahedron has 6V/L^3 = 1/sqrt(2)). */
  static constexpr double DegenerateRelativeVolume = 1e-10;

  /** Signed volume, (p1-p0) . ((p2-p0) x (p3-p0)) / 6. Any corner type with operator[] (itk::Point, the
   * solvers' Eigen vectors), so that every stage uses this one formula whatever its state is kept in. */
  template <typename TCorner>
  static double
  SignedVolume(const TCorner & p0, const TCorner & p1, const TCorner & p2, const TCorner & p3)
  {
    const double a[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
    const double b[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
    const double c[3] = { p3[0] - p0[0], p3[1] - p0[1], p3[2] - p0[2] };
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
            a[2] * (b[0] * c[1] - b[1] * c[0])) /
           6.0;
  }

  static double
  Determinant(const VectorType & a, const VectorType & b, const VectorType & c)
  {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }

  static VectorType
  Cross(const VectorType & a, const VectorType & b)
  {
    VectorType c;
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    return c;
  }

  static double
  LongestEdge(const PointType & p0, const PointType & p1, const PointType & p2, const PointType & p3)
  {
    const PointType * p[4] = { &p0, &p1, &p2, &p3 };
    double            longest = 0.0;
    for (unsigned int i = 0; i < 4; ++i)
    {
      for (unsigned int j = i + 1; j < 4; ++j)
      {
        longest = std::max(longest, p[i]->EuclideanDistanceTo(*p[j]));
      }
    }
    return longest;
  }

  /** 6|V| / L^3 (scale invariant); below DegenerateRelativeVolume the tetrahedron is degenerate. */
  static double
  RelativeVolume(const PointType & p0, const PointType & p1, const PointType & p2, const PointType & p3)
  {
    const double l = LongestEdge(p0, p1, p2, p3);
    return l > 0.0 ? 6.0 * SignedVolume(p0, p1, p2, p3) / (l * l * l) : 0.0;
  }

  /** Gradients of the four barycentric coordinates (constant over the tetrahedron); returns the signed
   * volume. For a degenerate tetrahedron the gradients are not defined and are set to zero. */
  static double
  BarycentricGradients(const PointType & p0, const PointType & p1, const PointType & p2, const PointType & p3,
                       std::array<VectorType, 4> & gradients)
  {
    const VectorType e1 = p1 - p0;
    const VectorType e2 = p2 - p0;
    const VectorType e3 = p3 - p0;
    const double     det = Determinant(e1, e2, e3);
    if (det == 0.0)
    {
      for (auto & g : gradients)
      {
        g.Fill(0.0);
      }
      return 0.0;
    }
    // Rows of the inverse of [e1 e2 e3] are the gradients of lambda_1..3.
    gradients[1] = Cross(e2, e3) / det;
    gradients[2] = Cross(e3, e1) / det;
    gradients[3] = Cross(e1, e2) / det;
    gradients[0] = -(gradients[1] + gradients[2] + gradients[3]);
    return det / 6.0;
  }

  /** Barycentric coordinates of x (they sum to 1; all >= 0 inside). */
  static std::array<double, 4>
  BarycentricCoordinates(const PointType & x, const PointType & p0, const PointType & p1, const PointType & p2,
                         const PointType & p3)
  {
    const double v = Determinant(p1 - p0, p2 - p0, p3 - p0);
    // Each coordinate is the volume of the tetrahedron with x in place of that vertex, over the whole.
    std::array<double, 4> l;
    l[1] = Determinant(x - p0, p2 - p0, p3 - p0) / v;
    l[2] = Determinant(p1 - p0, x - p0, p3 - p0) / v;
    l[3] = Determinant(p1 - p0, p2 - p0, x - p0) / v;
    l[0] = 1.0 - l[1] - l[2] - l[3];
    return l;
  }

  /** Radius ratio 3 r_in / R_circ: 1 for the regular tetrahedron, 0 for a flat one. */
  static double
  RadiusRatio(const PointType & p0, const PointType & p1, const PointType & p2, const PointType & p3)
  {
    const double volume = std::abs(SignedVolume(p0, p1, p2, p3));
    if (volume == 0.0)
    {
      return 0.0;
    }
    const double area =
      TriangleArea(p1, p2, p3) + TriangleArea(p0, p3, p2) + TriangleArea(p0, p1, p3) + TriangleArea(p0, p2, p1);
    const double rIn = 3.0 * volume / area;
    // Circumradius: |a^2 (b x c) + b^2 (c x a) + c^2 (a x b)| / (12 V) with edges from p0.
    const VectorType a = p1 - p0;
    const VectorType b = p2 - p0;
    const VectorType c = p3 - p0;
    const VectorType n =
      Cross(b, c) * a.GetSquaredNorm() + Cross(c, a) * b.GetSquaredNorm() + Cross(a, b) * c.GetSquaredNorm();
    const double rCirc = n.GetNorm() / (12.0 * volume);
    return 3.0 * rIn / rCirc;
  }

  /** Smallest of the six dihedral angles, in degrees (70.53 for the regular tetrahedron). */
  static double
  MinimumDihedralAngle(const PointType & p0, const PointType & p1, const PointType & p2, const PointType & p3)
  {
    const PointType * p[4] = { &p0, &p1, &p2, &p3 };
    // Outward face normals; face k is opposite vertex k.
    std::array<VectorType, 4> n;
    for (unsigned int k = 0; k < 4; ++k)
    {
      const PointType & a = *p[(k + 1) % 4];
      const PointType & b = *p[(k + 2) % 4];
      const PointType & c = *p[(k + 3) % 4];
      n[k] = Cross(b - a, c - a);
      const double norm = n[k].GetNorm();
      if (norm == 0.0)
      {
        return 0.0;
      }
      n[k] /= norm;
      if (n[k] * (*p[k] - a) > 0.0)
      {
        n[k] = -n[k];
      }
    }
    double smallest = 180.0;
    for (unsigned int i = 0; i < 4; ++i)
    {
      for (unsigned int j = i + 1; j < 4; ++j)
      {
        // The dihedral angle at the edge shared by faces i and j is pi minus the angle of their normals.
        const double c = std::max(-1.0, std::min(1.0, n[i] * n[j]));
        smallest = std::min(smallest, 180.0 - std::acos(c) * 180.0 / 3.14159265358979323846);
      }
    }
    return smallest;
  }

  static double
  TriangleArea(const PointType & a, const PointType & b, const PointType & c)
  {
    return 0.5 * Cross(b - a, c - a).GetNorm();
  }
};

} // end namespace itk

#endif
