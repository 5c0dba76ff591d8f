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
#ifndef itkTetrahedronRasterization_h
#define itkTetrahedronRasterization_h

#include "itkImageRegion.h"
#include "itkIndex.h"
#include "itkMacro.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace itk
{
/** \class TetrahedronRasterization
 * \brief Rasterization of one tetrahedron on a voxel lattice (Sermesant et al. 2003, section 4): the voxel
 * centres inside it, found by the paper's scanline (cross-section polygon per z-plane of centres, x-span per
 * y-line, edge intersections updated incrementally from plane to plane), and the exact volume it shares
 * with each voxel (partial volume, beyond the paper).
 *
 * Everything works in continuous-index space of the image grid, where voxel centres are the integer points:
 * oblique directions and anisotropic spacing are absorbed by the world-to-index map. Vertices are snapped to
 * 1/65536 of a voxel (SnapCoordinate) so that the inside test is an exact integer predicate (128-bit
 * determinants). A centre is inside when it is strictly inside every face plane; when it lies exactly on a
 * face plane, the tie is broken as if the centre were moved by an infinitesimal (d, d^2, d^3) towards
 * +i, then +j, then +k. Computed per face from the face's three vertex ids in sorted order, the rule gives
 * the two tetrahedra of a shared face opposite answers, so every centre inside a conforming mesh is given
 * to exactly one tetrahedron (watertight), also on shared faces, edges and vertices, and a centre on the
 * mesh boundary is inside exactly when the mesh lies on its +i side (then +j, +k): a half-open rule like
 * the top-left rule of GPU rasterizers.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class TetrahedronRasterization
{
public:
  using IndexType = Index<3>;
  using RegionType = ImageRegion<3>;
  using Coordinate = std::array<double, 3>;
  using FixedCoordinate = std::array<long long, 3>;

  /** 16 fractional bits; coordinates beyond 2^24 voxels from the grid are refused (the 128-bit determinants
   * of snapped coordinates then cannot overflow). */
  static constexpr double FixedScale = 65536.0;
  static constexpr double MaximumIndexCoordinate = 16777216.0;

  static FixedCoordinate
  SnapCoordinate(const Coordinate & c)
  {
    FixedCoordinate q;
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!(std::abs(c[d]) < MaximumIndexCoordinate))
      {
        itkGenericExceptionMacro("continuous index " << c[d] << " along axis " << d
                                                     << " is not finite or beyond 2^24 voxels from the grid");
      }
      q[d] = std::llround(c[d] * FixedScale);
    }
    return q;
  }

  /** One tetrahedron prepared for rasterization: snapped vertices and its four face predicates. */
  struct Tetrahedron
  {
    std::array<FixedCoordinate, 4> Fixed;
    std::array<Coordinate, 4>      Vertex;   // snapped, in voxels (exactly Fixed / FixedScale)
    std::array<Coordinate, 4>      Original; // as given: partial volumes need no snapping
    // Face f (opposite vertex f): inward normal n and offset so that inside means n . x + offset > 0.
    std::array<std::array<__int128, 3>, 4> ExactNormal;
    std::array<__int128, 4>                ExactOffset;
    std::array<Coordinate, 4>              Normal;
    std::array<double, 4>                  Offset;
    std::array<double, 4>                  Tolerance;
    std::array<bool, 4>                    TieInside;
    bool                                   Degenerate{ false };
  };

  /** Prepare a tetrahedron given its vertices' continuous indices and vertex ids (the ids make the face
   * predicates canonical, hence consistent between neighbours). */
  static Tetrahedron
  Prepare(const std::array<Coordinate, 4> & vertices, const std::array<IdentifierType, 4> & ids)
  {
    Tetrahedron t;
    t.Original = vertices;
    for (unsigned int v = 0; v < 4; ++v)
    {
      t.Fixed[v] = SnapCoordinate(vertices[v]);
      for (unsigned int d = 0; d < 3; ++d)
      {
        t.Vertex[v][d] = static_cast<double>(t.Fixed[v][d]) / FixedScale;
      }
    }
    double extent = 0.0; // largest |coordinate| of the vertices, in voxels
    for (unsigned int v = 0; v < 4; ++v)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        extent = std::max(extent, std::abs(t.Vertex[v][d]));
      }
    }
    for (unsigned int f = 0; f < 4; ++f)
    {
      // The face's vertices in increasing id order.
      std::array<unsigned int, 3> local;
      unsigned int                n = 0;
      for (unsigned int v = 0; v < 4; ++v)
      {
        if (v != f)
        {
          local[n++] = v;
        }
      }
      std::sort(local.begin(), local.end(), [&ids](unsigned int a, unsigned int b) { return ids[a] < ids[b]; });
      const FixedCoordinate & a = t.Fixed[local[0]];
      const FixedCoordinate & b = t.Fixed[local[1]];
      const FixedCoordinate & c = t.Fixed[local[2]];
      __int128                u[3], w[3], normal[3];
      for (unsigned int d = 0; d < 3; ++d)
      {
        u[d] = static_cast<__int128>(b[d]) - a[d];
        w[d] = static_cast<__int128>(c[d]) - a[d];
      }
      normal[0] = u[1] * w[2] - u[2] * w[1];
      normal[1] = u[2] * w[0] - u[0] * w[2];
      normal[2] = u[0] * w[1] - u[1] * w[0];
      __int128 offset = -(normal[0] * a[0] + normal[1] * a[1] + normal[2] * a[2]);
      // Orient towards the opposite vertex.
      const __int128 side = normal[0] * t.Fixed[f][0] + normal[1] * t.Fixed[f][1] + normal[2] * t.Fixed[f][2] + offset;
      if (side == 0)
      {
        t.Degenerate = true; // flat once snapped: it covers no volume and claims no centre
      }
      const int sign = side < 0 ? -1 : 1;
      double    magnitude = 0.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        t.ExactNormal[f][d] = sign * normal[d];
        t.Normal[f][d] = static_cast<double>(t.ExactNormal[f][d]);
        magnitude += std::abs(t.Normal[f][d]) * FixedScale * (extent + 2.0);
      }
      t.ExactOffset[f] = sign * offset;
      t.Offset[f] = static_cast<double>(t.ExactOffset[f]);
      // Bound on the rounding error of the double evaluation n . (FixedScale p) + offset for centres p within
      // a voxel of the tetrahedron's bounding box (a few ulps of the largest term, generously).
      t.Tolerance[f] = 1e-13 * (magnitude + std::abs(t.Offset[f]));
      // Tie: inside if the nudge (d, d^2, d^3) moves the point inwards, i.e. the first non-zero normal
      // component is positive.
      const __int128 * nn = t.ExactNormal[f].data();
      t.TieInside[f] = nn[0] > 0 || (nn[0] == 0 && (nn[1] > 0 || (nn[1] == 0 && nn[2] > 0)));
    }
    return t;
  }

  /** Exact inside test of the voxel centre with integer index (i, j, k). */
  static bool
  ContainsExactly(const Tetrahedron & t, long long i, long long j, long long k)
  {
    if (t.Degenerate)
    {
      return false;
    }
    const __int128 p[3] = { static_cast<__int128>(i) * 65536,
                            static_cast<__int128>(j) * 65536,
                            static_cast<__int128>(k) * 65536 };
    for (unsigned int f = 0; f < 4; ++f)
    {
      const __int128 s =
        t.ExactNormal[f][0] * p[0] + t.ExactNormal[f][1] * p[1] + t.ExactNormal[f][2] * p[2] + t.ExactOffset[f];
      if (s < 0 || (s == 0 && !t.TieInside[f]))
      {
        return false;
      }
    }
    return true;
  }

  /** Calls visit(index) for every voxel centre of the region inside the tetrahedron, by the scanline. */
  template <typename TVisitor>
  static void
  ForEachVoxelCentre(const Tetrahedron & t, const RegionType & region, TVisitor && visit)
  {
    if (t.Degenerate)
    {
      return;
    }
    Coordinate lo, hi;
    for (unsigned int d = 0; d < 3; ++d)
    {
      lo[d] = std::min({ t.Vertex[0][d], t.Vertex[1][d], t.Vertex[2][d], t.Vertex[3][d] });
      hi[d] = std::max({ t.Vertex[0][d], t.Vertex[1][d], t.Vertex[2][d], t.Vertex[3][d] });
    }
    long long first[3], last[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      first[d] = std::max<long long>(static_cast<long long>(std::ceil(lo[d])), region.GetIndex(d));
      last[d] = std::min<long long>(static_cast<long long>(std::floor(hi[d])),
                                    region.GetIndex(d) + static_cast<long long>(region.GetSize(d)) - 1);
      if (first[d] > last[d])
      {
        return;
      }
    }
    // Edges for the plane intersections, with their incremental step per unit of z (the paper's
    // Bresenham-like update: x_{k+1} = x_k + dx/dz).
    static constexpr unsigned int edges[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
    struct EdgeState
    {
      double zmin, zmax, x, y, dx, dy;
    };
    std::array<EdgeState, 6> edge;
    for (unsigned int e = 0; e < 6; ++e)
    {
      const Coordinate & a = t.Vertex[edges[e][0]];
      const Coordinate & b = t.Vertex[edges[e][1]];
      const Coordinate & p = a[2] <= b[2] ? a : b;
      const Coordinate & q = a[2] <= b[2] ? b : a;
      EdgeState          s{ p[2], q[2], p[0], p[1], 0.0, 0.0 };
      if (q[2] > p[2])
      {
        s.dx = (q[0] - p[0]) / (q[2] - p[2]);
        s.dy = (q[1] - p[1]) / (q[2] - p[2]);
        // Position at the first plane.
        s.x = p[0] + s.dx * (static_cast<double>(first[2]) - p[2]);
        s.y = p[1] + s.dy * (static_cast<double>(first[2]) - p[2]);
      }
      edge[e] = s;
    }
    for (long long k = first[2]; k <= last[2]; ++k)
    {
      const double z = static_cast<double>(k);
      // Cross-section polygon: intersections of the edges that span the plane (vertices on it included).
      // At most 12 points: an edge in the plane gives both its ends (vertices may repeat).
      std::array<std::array<double, 2>, 12> polygon;
      unsigned int                          n = 0;
      for (unsigned int e = 0; e < 6; ++e)
      {
        const EdgeState & s = edge[e];
        if (s.zmin <= z && z <= s.zmax)
        {
          if (s.zmax > s.zmin)
          {
            polygon[n++] = { s.x, s.y };
          }
          else
          {
            polygon[n++] = { t.Vertex[edges[e][0]][0], t.Vertex[edges[e][0]][1] };
            polygon[n++] = { t.Vertex[edges[e][1]][0], t.Vertex[edges[e][1]][1] };
          }
        }
      }
      for (auto & s : edge)
      {
        s.x += s.dx;
        s.y += s.dy;
      }
      if (n == 0)
      {
        continue;
      }
      double ylo = polygon[0][1], yhi = polygon[0][1];
      for (unsigned int v = 1; v < n; ++v)
      {
        ylo = std::min(ylo, polygon[v][1]);
        yhi = std::max(yhi, polygon[v][1]);
      }
      const long long jFirst = std::max<long long>(static_cast<long long>(std::ceil(ylo - 1e-7)), first[1]);
      const long long jLast = std::min<long long>(static_cast<long long>(std::floor(yhi + 1e-7)), last[1]);
      for (long long j = jFirst; j <= jLast; ++j)
      {
        // x-span of the convex polygon on the line y = j: over all pairs of its points,
        // the intersections of their segments with the line.
        const double y = static_cast<double>(j);
        double       xlo = std::numeric_limits<double>::max(), xhi = -std::numeric_limits<double>::max();
        for (unsigned int a = 0; a < n; ++a)
        {
          for (unsigned int b = a; b < n; ++b)
          {
            const double ya = polygon[a][1], yb = polygon[b][1];
            if ((ya - y) * (yb - y) > 0.0)
            {
              continue;
            }
            double x;
            if (ya == yb)
            {
              xlo = std::min({ xlo, polygon[a][0], polygon[b][0] });
              xhi = std::max({ xhi, polygon[a][0], polygon[b][0] });
              continue;
            }
            x = polygon[a][0] + (y - ya) / (yb - ya) * (polygon[b][0] - polygon[a][0]);
            xlo = std::min(xlo, x);
            xhi = std::max(xhi, x);
          }
        }
        if (xlo > xhi)
        {
          // The line passes within rounding of the polygon's extreme point: the exact test decides near it.
          unsigned int nearest = 0;
          for (unsigned int v = 1; v < n; ++v)
          {
            if (std::abs(polygon[v][1] - y) < std::abs(polygon[nearest][1] - y))
            {
              nearest = v;
            }
          }
          xlo = xhi = polygon[nearest][0];
        }
        // Candidates one voxel beyond the span on each side; the double predicate settles the clear cases
        // and the exact one those within rounding of a face.
        const long long iFirst = std::max<long long>(static_cast<long long>(std::ceil(xlo)) - 1, first[0]);
        const long long iLast = std::min<long long>(static_cast<long long>(std::floor(xhi)) + 1, last[0]);
        double          value[4], step[4];
        for (unsigned int f = 0; f < 4; ++f)
        {
          value[f] = t.Normal[f][0] * FixedScale * static_cast<double>(iFirst) + t.Normal[f][1] * FixedScale * y +
                     t.Normal[f][2] * FixedScale * z + t.Offset[f];
          step[f] = t.Normal[f][0] * FixedScale;
        }
        for (long long i = iFirst; i <= iLast; ++i)
        {
          bool inside = true, sure = true;
          for (unsigned int f = 0; f < 4; ++f)
          {
            const double v = value[f] + step[f] * static_cast<double>(i - iFirst);
            if (v < -t.Tolerance[f])
            {
              inside = false;
              break;
            }
            if (v <= t.Tolerance[f])
            {
              sure = false;
            }
          }
          if (inside && (sure || ContainsExactly(t, i, j, k)))
          {
            visit(IndexType{
              { static_cast<IndexValueType>(i), static_cast<IndexValueType>(j), static_cast<IndexValueType>(k) } });
          }
        }
      }
    }
  }

  /** Volume (in voxels) of the tetrahedron piece given by 4 points. */
  static double
  Volume(const Coordinate & a, const Coordinate & b, const Coordinate & c, const Coordinate & d)
  {
    const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
    return std::abs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                    u[2] * (v[0] * w[1] - v[1] * w[0])) /
           6.0;
  }

  using Piece = std::array<Coordinate, 4>;

  /** Splits tetrahedral pieces by the plane x_axis = c into those below and above (each part of a piece is
   * re-tetrahedralised: a corner tetrahedron or a prism of three tetrahedra). */
  static void
  Split(const std::vector<Piece> & pieces, unsigned int axis, double c, std::vector<Piece> & below,
        std::vector<Piece> & above)
  {
    for (const Piece & p : pieces)
    {
      unsigned int in[4], out[4], nIn = 0, nOut = 0;
      for (unsigned int v = 0; v < 4; ++v)
      {
        if (p[v][axis] <= c)
        {
          in[nIn++] = v;
        }
        else
        {
          out[nOut++] = v;
        }
      }
      if (nOut == 0)
      {
        below.push_back(p);
        continue;
      }
      if (nIn == 0)
      {
        above.push_back(p);
        continue;
      }
      const auto cut = [&](unsigned int a, unsigned int b) {
        const double s = (c - p[a][axis]) / (p[b][axis] - p[a][axis]);
        Coordinate   x;
        for (unsigned int d = 0; d < 3; ++d)
        {
          x[d] = p[a][d] + s * (p[b][d] - p[a][d]);
        }
        x[axis] = c;
        return x;
      };
      // Corner (one vertex alone on its side) and prism (the other three) parts.
      const auto corner = [&](unsigned int         a,
                              const unsigned int * others,
                              std::vector<Piece> & cornerSide,
                              std::vector<Piece> & prismSide) {
        const Coordinate x0 = cut(a, others[0]), x1 = cut(a, others[1]), x2 = cut(a, others[2]);
        cornerSide.push_back({ p[a], x0, x1, x2 });
        // Prism between triangle (others) and triangle (x0, x1, x2).
        prismSide.push_back({ p[others[0]], p[others[1]], p[others[2]], x0 });
        prismSide.push_back({ p[others[1]], p[others[2]], x0, x1 });
        prismSide.push_back({ p[others[2]], x0, x1, x2 });
      };
      if (nIn == 1)
      {
        corner(in[0], out, below, above);
      }
      else if (nOut == 1)
      {
        corner(out[0], in, above, below);
      }
      else
      {
        // Two and two: each side is a prism between the two vertices' cut triangles.
        const unsigned int a = in[0], b = in[1], cc = out[0], d = out[1];
        const Coordinate   ac = cut(a, cc), ad = cut(a, d), bc = cut(b, cc), bd = cut(b, d);
        below.push_back({ p[a], ac, ad, p[b] });
        below.push_back({ ac, ad, p[b], bc });
        below.push_back({ ad, p[b], bc, bd });
        above.push_back({ p[cc], ac, bc, p[d] });
        above.push_back({ ac, bc, p[d], ad });
        above.push_back({ bc, p[d], ad, bd });
      }
    }
  }

  /** Calls visit(index, volume) for every voxel of the region that the tetrahedron overlaps, with the exact
   * volume (in voxels, 1 = a whole voxel) of their intersection, from the unsnapped vertices. */
  template <typename TVisitor>
  static void
  ForEachVoxelOverlap(const Tetrahedron & t, const RegionType & region, TVisitor && visit)
  {
    long long first[3], last[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double lo = std::min({ t.Original[0][d], t.Original[1][d], t.Original[2][d], t.Original[3][d] });
      const double hi = std::max({ t.Original[0][d], t.Original[1][d], t.Original[2][d], t.Original[3][d] });
      // Voxel k spans [k - 1/2, k + 1/2].
      first[d] = std::max<long long>(static_cast<long long>(std::floor(lo + 0.5)), region.GetIndex(d));
      last[d] = std::min<long long>(static_cast<long long>(std::ceil(hi - 0.5)),
                                    region.GetIndex(d) + static_cast<long long>(region.GetSize(d)) - 1);
      if (first[d] > last[d])
      {
        return;
      }
    }
    std::vector<Piece> rest{ Piece{ t.Original[0], t.Original[1], t.Original[2], t.Original[3] } }, slab, rowRest, row,
      cellRest, cell, next;
    // Cut away what lies below the region's first voxel, then peel one voxel layer at a time per axis.
    next.clear();
    {
      std::vector<Piece> below;
      Split(rest, 2, static_cast<double>(first[2]) - 0.5, below, next);
      rest.swap(next);
    }
    for (long long k = first[2]; k <= last[2] && !rest.empty(); ++k)
    {
      slab.clear();
      next.clear();
      Split(rest, 2, static_cast<double>(k) + 0.5, slab, next);
      rest.swap(next);
      std::vector<Piece> below;
      rowRest.clear();
      Split(slab, 1, static_cast<double>(first[1]) - 0.5, below, rowRest);
      for (long long j = first[1]; j <= last[1] && !rowRest.empty(); ++j)
      {
        row.clear();
        next.clear();
        Split(rowRest, 1, static_cast<double>(j) + 0.5, row, next);
        rowRest.swap(next);
        below.clear();
        cellRest.clear();
        Split(row, 0, static_cast<double>(first[0]) - 0.5, below, cellRest);
        for (long long i = first[0]; i <= last[0] && !cellRest.empty(); ++i)
        {
          cell.clear();
          next.clear();
          Split(cellRest, 0, static_cast<double>(i) + 0.5, cell, next);
          cellRest.swap(next);
          double volume = 0.0;
          for (const Piece & p : cell)
          {
            volume += Volume(p[0], p[1], p[2], p[3]);
          }
          if (volume > 0.0)
          {
            visit(
              IndexType{
                { static_cast<IndexValueType>(i), static_cast<IndexValueType>(j), static_cast<IndexValueType>(k) } },
              volume);
          }
        }
      }
    }
  }
};
} // namespace itk

#endif
