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
#include <cstdint>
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

  /** A signed 128-bit integer in portable C++: two's complement in two 64-bit limbs, arithmetic modulo 2^128,
   * hence exact whenever the true result fits, which the coordinate bound below guarantees for the face
   * predicates. It replaces a compiler-specific 128-bit type that MSVC lacks; the predicates run only for
   * the rare centres within rounding of a face, so its speed does not matter. */
  struct Int128
  {
    std::uint64_t Low{ 0 };
    std::uint64_t High{ 0 };

    Int128() = default;
    Int128(long long value) // NOLINT(google-explicit-constructor): an integer literal or coordinate is one
      : Low(static_cast<std::uint64_t>(value))
      , High(value < 0 ? ~std::uint64_t{ 0 } : std::uint64_t{ 0 })
    {}

    friend Int128
    operator+(const Int128 & a, const Int128 & b)
    {
      Int128 r;
      r.Low = a.Low + b.Low;
      r.High = a.High + b.High + (r.Low < a.Low ? 1u : 0u);
      return r;
    }
    friend Int128
    operator-(const Int128 & a)
    {
      Int128 r;
      r.Low = ~a.Low + 1u;
      r.High = ~a.High + (r.Low == 0 ? 1u : 0u);
      return r;
    }
    friend Int128
    operator-(const Int128 & a, const Int128 & b)
    {
      return a + (-b);
    }
    friend Int128
    operator*(const Int128 & a, const Int128 & b)
    {
      // The full 128-bit product of the low limbs from 32-bit halves; the high limbs only add to the top half.
      constexpr std::uint64_t mask = 0xffffffffu;
      const std::uint64_t     a0 = a.Low & mask, a1 = a.Low >> 32, b0 = b.Low & mask, b1 = b.Low >> 32;
      const std::uint64_t     p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
      const std::uint64_t     middle = (p00 >> 32) + (p01 & mask) + (p10 & mask);
      Int128                  r;
      r.Low = (middle << 32) | (p00 & mask);
      r.High = p11 + (p01 >> 32) + (p10 >> 32) + (middle >> 32) + a.High * b.Low + a.Low * b.High;
      return r;
    }
    /** -1, 0 or +1. */
    int
    Sign() const
    {
      return (High >> 63) != 0 ? -1 : ((High | Low) != 0 ? 1 : 0);
    }
  };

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
      q[d] = static_cast<long long>(std::floor(c[d] * FixedScale + 0.5)); // round half up, inline
    }
    return q;
  }

  /** One tetrahedron prepared for rasterization: snapped vertices and its four face planes in double
   * precision (the exact integer planes are derived on demand, for the rare centres within rounding of a
   * face). */
  struct Tetrahedron
  {
    std::array<FixedCoordinate, 4> Fixed;
    std::array<Coordinate, 4>      Vertex;   // snapped, in voxels (exactly Fixed / FixedScale)
    std::array<Coordinate, 4>      Original; // as given: partial volumes need no snapping
    std::array<IdentifierType, 4>  Ids{};
    // Face f (opposite vertex f): inward normal n and offset, in voxel units: inside means n . x + offset > 0.
    std::array<Coordinate, 4> Normal;
    std::array<double, 4>     Offset;
    std::array<double, 4>     Tolerance;
    bool                      Degenerate{ false };
  };

  /** The exact plane of face f, in fixed-point units, oriented towards the opposite vertex, from the face's
   * vertices in increasing id order (so that the two tetrahedra of a face get exactly opposite planes).
   * Returns false if the snapped tetrahedron is flat at that face. */
  static bool
  ExactFacePlane(const Tetrahedron & t, unsigned int f, Int128 normal[3], Int128 & offset)
  {
    std::array<unsigned int, 3> local;
    unsigned int                n = 0;
    for (unsigned int v = 0; v < 4; ++v)
    {
      if (v != f)
      {
        local[n++] = v;
      }
    }
    std::sort(local.begin(), local.end(), [&t](unsigned int a, unsigned int b) { return t.Ids[a] < t.Ids[b]; });
    const FixedCoordinate & a = t.Fixed[local[0]];
    const FixedCoordinate & b = t.Fixed[local[1]];
    const FixedCoordinate & c = t.Fixed[local[2]];
    Int128                  u[3], w[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      u[d] = Int128(b[d]) - Int128(a[d]);
      w[d] = Int128(c[d]) - Int128(a[d]);
    }
    normal[0] = u[1] * w[2] - u[2] * w[1];
    normal[1] = u[2] * w[0] - u[0] * w[2];
    normal[2] = u[0] * w[1] - u[1] * w[0];
    offset = -(normal[0] * a[0] + normal[1] * a[1] + normal[2] * a[2]);
    const int side =
      (normal[0] * t.Fixed[f][0] + normal[1] * t.Fixed[f][1] + normal[2] * t.Fixed[f][2] + offset).Sign();
    if (side < 0)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        normal[d] = -normal[d];
      }
      offset = -offset;
    }
    return side != 0;
  }

  /** Prepare a tetrahedron given its vertices' continuous indices and vertex ids (the ids make the exact face
   * predicates canonical, hence consistent between neighbours). */
  static Tetrahedron
  Prepare(const std::array<Coordinate, 4> & vertices, const std::array<IdentifierType, 4> & ids)
  {
    Tetrahedron t;
    t.Original = vertices;
    t.Ids = ids;
    double extent = 0.0; // largest |coordinate| of the vertices, in voxels
    for (unsigned int v = 0; v < 4; ++v)
    {
      t.Fixed[v] = SnapCoordinate(vertices[v]);
      for (unsigned int d = 0; d < 3; ++d)
      {
        t.Vertex[v][d] = static_cast<double>(t.Fixed[v][d]) / FixedScale;
        extent = std::max(extent, std::abs(t.Vertex[v][d]));
      }
    }
    for (unsigned int f = 0; f < 4; ++f)
    {
      const Coordinate & a = t.Vertex[(f + 1) % 4];
      const Coordinate & b = t.Vertex[(f + 2) % 4];
      const Coordinate & c = t.Vertex[(f + 3) % 4];
      const double       u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double       w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      Coordinate         n = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0] };
      double             offset = -(n[0] * a[0] + n[1] * a[1] + n[2] * a[2]);
      const Coordinate & o = t.Vertex[f];
      double             side = n[0] * o[0] + n[1] * o[1] + n[2] * o[2] + offset;
      double             magnitude = 0.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        magnitude += std::abs(n[d]) * (extent + 2.0);
      }
      // Rounding of n . x + offset for centres x within a voxel of the box: a few ulps of the largest term.
      const double tolerance = 1e-12 * (magnitude + std::abs(offset));
      if (std::abs(side) <= tolerance)
      {
        t.Degenerate = true; // flat once snapped (or within rounding of it): covers no centre
      }
      const double sign = side < 0.0 ? -1.0 : 1.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        t.Normal[f][d] = sign * n[d];
      }
      t.Offset[f] = sign * offset;
      t.Tolerance[f] = tolerance;
    }
    return t;
  }

  /** Exact inside test of the voxel centre with integer index (i, j, k). On a face plane the centre is
   * inside when the nudge (d, d^2, d^3) moves it inwards, i.e. the plane's first non-zero normal component
   * is positive. */
  static bool
  ContainsExactly(const Tetrahedron & t, long long i, long long j, long long k)
  {
    if (t.Degenerate)
    {
      return false;
    }
    const Int128 p[3] = { Int128(i * 65536), Int128(j * 65536), Int128(k * 65536) };
    for (unsigned int f = 0; f < 4; ++f)
    {
      Int128 n[3], offset;
      if (!ExactFacePlane(t, f, n, offset))
      {
        return false;
      }
      const int  s = (n[0] * p[0] + n[1] * p[1] + n[2] * p[2] + offset).Sign();
      const int  n0 = n[0].Sign(), n1 = n[1].Sign(), n2 = n[2].Sign();
      const bool tieInside = n0 > 0 || (n0 == 0 && (n1 > 0 || (n1 == 0 && n2 > 0)));
      if (s < 0 || (s == 0 && !tieInside))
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
      // Along each y-line the face planes are linear in x: value_f(x) = n_fx x + c_f, with c_f stepped
      // incrementally from line to line. The x-span is where all four are >= 0: centres where every value
      // exceeds its rounding tolerance are surely inside, those within tolerance of a face go to the exact test.
      double c[4];
      for (unsigned int f = 0; f < 4; ++f)
      {
        c[f] = t.Normal[f][1] * static_cast<double>(jFirst) + t.Normal[f][2] * z + t.Offset[f];
      }
      for (long long j = jFirst; j <= jLast; ++j)
      {
        double possibleLo = -std::numeric_limits<double>::max(), possibleHi = std::numeric_limits<double>::max();
        double sureLo = possibleLo, sureHi = possibleHi;
        bool   empty = false, sureLine = true;
        for (unsigned int f = 0; f < 4; ++f)
        {
          const double nx = t.Normal[f][0];
          const double tol = t.Tolerance[f];
          if (nx > 0.0)
          {
            possibleLo = std::max(possibleLo, (-tol - c[f]) / nx);
            sureLo = std::max(sureLo, (tol - c[f]) / nx);
          }
          else if (nx < 0.0)
          {
            possibleHi = std::min(possibleHi, (-tol - c[f]) / nx);
            sureHi = std::min(sureHi, (tol - c[f]) / nx);
          }
          else
          {
            empty = empty || c[f] < -tol;
            sureLine = sureLine && c[f] > tol;
          }
          c[f] += t.Normal[f][1];
        }
        if (empty || possibleLo > possibleHi)
        {
          continue;
        }
        const long long iFirst = std::max<long long>(static_cast<long long>(std::ceil(possibleLo)), first[0]);
        const long long iLast = std::min<long long>(static_cast<long long>(std::floor(possibleHi)), last[0]);
        for (long long i = iFirst; i <= iLast; ++i)
        {
          const double x = static_cast<double>(i);
          if ((sureLine && x > sureLo && x < sureHi) || ContainsExactly(t, i, j, k))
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
