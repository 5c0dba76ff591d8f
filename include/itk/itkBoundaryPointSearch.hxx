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
#ifndef itkBoundaryPointSearch_hxx
#define itkBoundaryPointSearch_hxx

#include "itkBoundaryPointSearch.h"

#include "itkMath.h"
#include "itkModelImageOverlap.h"
#include "itkMultiThreaderBase.h"
#include "itkNumericTraits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace itk
{
template <typename TImage>
BoundaryPointSearch<TImage>::BoundaryPointSearch()
{
  m_Surface[static_cast<unsigned int>(SurfaceClass::Base)].Extent = 0.0;
  m_Surface[static_cast<unsigned int>(SurfaceClass::Untagged)].Extent = 0.0;
}

template <typename TImage>
auto
BoundaryPointSearch<TImage>::Bind(const ImageType * image, const BiomechanicalModel * model,
                                  const TetrahedralMeshTopology & topology) const -> Target
{
  if (image == nullptr || image->GetBufferedRegion().GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("the image to search is null or empty");
  }
  if (model == nullptr)
  {
    itkExceptionMacro("no model to search for");
  }
  ModelImageOverlap::CheckFinite(image, "boundary search");
  Target target;
  target.Image = image;
  target.SurfaceVertices = topology.GetSurfaceVertices();
  target.VertexSurface.resize(target.SurfaceVertices.size());
  target.VertexRegion.resize(target.SurfaceVertices.size());
  const int endoLV = static_cast<int>(SurfaceTagFlag::EndocardiumLV);
  const int endoRV = static_cast<int>(SurfaceTagFlag::EndocardiumRV);
  const int epi = static_cast<int>(SurfaceTagFlag::Epicardium);
  const int base = static_cast<int>(SurfaceTagFlag::Base);
  for (SizeValueType s = 0; s < target.SurfaceVertices.size(); ++s)
  {
    const IdentifierType v = target.SurfaceVertices[s];
    const int            tag = model->GetSurfaceTag(v);
    SurfaceClass         c = SurfaceClass::Untagged;
    if (tag & base)
      c = SurfaceClass::Base;
    else if (tag & endoLV)
      c = SurfaceClass::EndocardiumLV;
    else if (tag & endoRV)
      c = SurfaceClass::EndocardiumRV;
    else if (tag & epi)
      c = SurfaceClass::Epicardium;
    target.VertexSurface[s] = c;
    // Region: the smallest label among the vertex's tetrahedra (deterministic).
    const auto range = topology.GetVertexTetrahedra(v);
    int        label = std::numeric_limits<int>::max();
    for (auto t = range.first; t != range.second; ++t)
    {
      label = std::min(label, model->GetRegionLabel(*t));
    }
    target.VertexRegion[s] = range.first == range.second ? 0 : label;
  }
  // Surface neighbours of the same class, from the boundary triangles (each edge once per side). Every vertex of
  // a boundary triangle is a surface vertex.
  std::vector<SizeValueType> surfaceIndex(model->GetNumberOfPoints(), 0);
  for (SizeValueType s = 0; s < target.SurfaceVertices.size(); ++s)
  {
    surfaceIndex[target.SurfaceVertices[s]] = s;
  }
  target.Neighbours.resize(target.SurfaceVertices.size());
  for (const auto & triangle : topology.GetBoundaryTriangles())
  {
    for (unsigned int a = 0; a < 3; ++a)
    {
      const SizeValueType i = surfaceIndex[triangle[a]], j = surfaceIndex[triangle[(a + 1) % 3]];
      if (target.VertexSurface[i] == target.VertexSurface[j])
      {
        target.Neighbours[i].push_back(j);
        target.Neighbours[j].push_back(i);
      }
    }
  }
  for (auto & list : target.Neighbours)
  {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // The wall's other side of each searching vertex, within the farthest any scan can reach into the wall.
  double reach = 0.0, regionScale = 1.0;
  for (const auto & r : m_Regions)
  {
    regionScale = std::max(regionScale, r.second.ExtentScale);
  }
  std::vector<IdentifierType> searching;
  for (SizeValueType s = 0; s < target.SurfaceVertices.size(); ++s)
  {
    const double extent = m_Surface[static_cast<unsigned int>(target.VertexSurface[s])].Extent;
    if (extent > 0.0)
    {
      searching.push_back(target.SurfaceVertices[s]);
      reach = std::max(reach, extent * m_ExtentScale * regionScale);
    }
  }
  target.Wall.resize(target.SurfaceVertices.size());
  if (!searching.empty() && std::isfinite(reach))
  {
    const auto positions = TetrahedralMeshTopology::GetPositions(model);
    const auto crossings =
      topology.ComputeWallCrossings(searching, positions, topology.ComputeVertexNormals(positions), reach);
    for (SizeValueType s = 0, i = 0; s < target.SurfaceVertices.size() && i < searching.size(); ++s)
    {
      if (target.SurfaceVertices[s] == searching[i])
      {
        target.Wall[s] = crossings[i++];
      }
    }
  }
  return target;
}

template <typename TImage>
auto
BoundaryPointSearch<TImage>::Search(const Target & target, const std::vector<PointType> & positions,
                                    const std::vector<VectorType> & normals, double callExtentScale,
                                    MultiThreaderBase * threader) const -> std::vector<Match>
{
  std::vector<Match> matches(target.SurfaceVertices.size());
  this->SearchVertices(target,
                       positions,
                       normals,
                       callExtentScale,
                       std::vector<char>(target.SurfaceVertices.size(), 1),
                       matches,
                       threader);
  this->CheckNeighbourhoods(target, normals, matches);
  return matches;
}

template <typename TImage>
auto
BoundaryPointSearch<TImage>::GetVertexReach(const Target & target, SizeValueType s, double callExtentScale) const
  -> VertexReach
{
  const SurfaceParameters & p = m_Surface[static_cast<unsigned int>(target.VertexSurface[s])];
  double                    extentScale = m_ExtentScale * callExtentScale, weight = p.Weight;
  const auto                region = m_Regions.find(target.VertexRegion[s]);
  if (region != m_Regions.end())
  {
    extentScale *= region->second.ExtentScale;
    weight *= region->second.Weight;
  }
  return { p.Extent * extentScale, weight };
}

template <typename TImage>
double
BoundaryPointSearch<TImage>::GetExtent(const Target & target, SizeValueType s, double callExtentScale) const
{
  return this->GetVertexReach(target, s, callExtentScale).Extent;
}

template <typename TImage>
void
BoundaryPointSearch<TImage>::SearchVertices(const Target & target, const std::vector<PointType> & positions,
                                            const std::vector<VectorType> & normals, double callExtentScale,
                                            const std::vector<char> & which, std::vector<Match> & matches,
                                            MultiThreaderBase * threader) const
{
  if (which.size() != target.SurfaceVertices.size() || matches.size() != target.SurfaceVertices.size())
  {
    itkExceptionMacro("which vertices to search (" << which.size() << ") and the matches (" << matches.size()
                                                   << ") must have one entry per surface vertex ("
                                                   << target.SurfaceVertices.size() << ")");
  }
  if (!target.Image)
  {
    itkExceptionMacro("the search target has no image: make it with Bind()");
  }
  if (!(m_ProfileStep > 0.0))
  {
    itkExceptionMacro("profile step " << m_ProfileStep << " must be positive");
  }
  if (!(m_InsideOffset >= 0.0))
  {
    itkExceptionMacro("inside offset " << m_InsideOffset
                                       << " mm must be non-negative (it is read on the model's side)");
  }
  if (!(m_SlabWeight >= 0.0) || !std::isfinite(m_SlabWeight))
  {
    itkExceptionMacro("slab weight " << m_SlabWeight << " must be non-negative and finite");
  }
  if (!(m_SlabMinimumCosine > 0.0 && m_SlabMinimumCosine <= 1.0))
  {
    itkExceptionMacro("slab minimum cosine " << m_SlabMinimumCosine << " must lie in (0, 1]");
  }
  for (unsigned int c = 0; c < NumberOfSurfaceClasses; ++c)
  {
    if (!std::isfinite(m_Surface[c].SlabBeyondLevel) || !std::isfinite(m_Surface[c].SlabInsideLevel))
    {
      itkExceptionMacro("slab levels beyond " << m_Surface[c].SlabBeyondLevel << " and inside "
                                              << m_Surface[c].SlabInsideLevel << " of the "
                                              << static_cast<SurfaceClass>(c) << " must be finite");
    }
  }
  for (unsigned int c = 0; c < NumberOfSurfaceClasses; ++c)
  {
    const double tolerance = m_Surface[c].NeighbourhoodTolerance;
    if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    {
      itkExceptionMacro("neighbourhood tolerance " << tolerance << " of the " << static_cast<SurfaceClass>(c)
                                                   << " must be non-negative and finite (spacings; 0: no check)");
    }
  }
  // Where the model is now (after any initial transform): outside the image, nothing could be found.
  std::vector<PointType> surface;
  surface.reserve(target.SurfaceVertices.size());
  for (const IdentifierType v : target.SurfaceVertices)
  {
    if (v < positions.size())
    {
      surface.push_back(positions[v]);
    }
  }
  ModelImageOverlap::CheckPoints(surface, target.Image.GetPointer(), "boundary search");
  // The profile's smoothing kernel (normalised Gaussian on the samples), the same for every vertex.
  const double        sigma = this->GetEffectiveProfileSmoothing(target.Image);
  const int           kernelRadius = sigma > 0.0 ? static_cast<int>(std::ceil(3.0 * sigma / m_ProfileStep)) : 0;
  std::vector<double> kernel(2 * kernelRadius + 1, 1.0);
  if (kernelRadius > 0)
  {
    double total = 0.0;
    for (int j = -kernelRadius; j <= kernelRadius; ++j)
    {
      const double x = j * m_ProfileStep / sigma;
      kernel[j + kernelRadius] = std::exp(-0.5 * x * x);
      total += kernel[j + kernelRadius];
    }
    for (auto & w : kernel)
    {
      w /= total;
    }
  }
  // How well the image resolves a profile along n: the sampling spacing along n is sqrt(sum_i (n . d_i)^2 h_i^2)
  // for the image axes d_i and spacings h_i; a match's variance grows with its square, so its weight is
  // (smallest spacing / spacing along n)^2: 1 in plane, about 0.02 across 10 mm slices of 1.4 mm pixels.
  const auto & spacing = target.Image->GetSpacing();
  double       smallest = spacing[0];
  for (unsigned int i = 1; i < ImageType::ImageDimension; ++i)
  {
    smallest = std::min(smallest, static_cast<double>(spacing[i]));
  }
  const auto resolution = [&](const VectorType & n) {
    if (!m_AnisotropyWeighting)
    {
      return 1.0;
    }
    const double along = SquaredSpacingAlong(target.Image, n);
    return along > 0.0 ? smallest * smallest / along : 1.0;
  };
  // Trilinear interpolation straight from the buffer, with the arithmetic of ITK's LinearInterpolateImageFunction
  // (the same value bit for bit where the samples are finite: an axis is interpolated when the index lies past its
  // sample and a next sample exists, in the order x, y, z) but without its per-sample virtual call, branches and
  // index-to-offset products: sampling the profiles is most of a fit's time.
  using RealType = typename NumericTraits<typename ImageType::PixelType>::RealType;
  const auto * const buffer = target.Image->GetBufferPointer();
  const auto &       bufferedRegion = target.Image->GetBufferedRegion();
  IndexValueType     lowest[3], highest[3];
  OffsetValueType    stride[3];
  double             within[2][3]; // the continuous-index range of the buffer, as ITK's IsInsideBuffer
  OffsetValueType    jump = 1;
  for (unsigned int d = 0; d < 3; ++d)
  {
    lowest[d] = bufferedRegion.GetIndex()[d];
    highest[d] = lowest[d] + static_cast<IndexValueType>(bufferedRegion.GetSize()[d]) - 1;
    within[0][d] = static_cast<double>(lowest[d] - 0.5);
    within[1][d] = static_cast<double>(highest[d] + 0.5);
    stride[d] = jump;
    jump *= static_cast<OffsetValueType>(bufferedRegion.GetSize()[d]);
  }
  const auto sample = [&](const double * index, double & value) {
    OffsetValueType offset = 0, step[3];
    double          distance[3];
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!(index[d] >= within[0][d] && index[d] < within[1][d]))
      {
        return false;
      }
      const IndexValueType base = std::max(lowest[d], Math::Floor<IndexValueType>(index[d]));
      distance[d] = index[d] - static_cast<double>(base);
      step[d] = distance[d] > 0.0 && base < highest[d] ? stride[d] : 0;
      offset += (base - lowest[d]) * stride[d];
    }
    // Where ITK skips an axis its step is 0 here, so that the "next" sample is the same one and the lerp returns it
    // unchanged: the same value for finite samples, a non-finite one (invalid either way) otherwise.
    const auto * const p = buffer + offset;
    const auto         lerp = [](RealType a, RealType b, double t) { return static_cast<RealType>(a + (b - a) * t); };
    const auto         plane = [&](const auto * q) { // x then y, at one z
      return lerp(
        lerp(q[0], q[step[0]], distance[0]), lerp(q[step[1]], q[step[1] + step[0]], distance[0]), distance[1]);
    };
    value = static_cast<double>(lerp(plane(p), plane(p + step[2]), distance[2]));
    return true;
  };
  // Across thick slices (the largest spacing at least twice the smallest) a slice's value at a pixel is the mean
  // over its slab of what the column through the pixel crosses: where a surface crosses the slices, that mean places
  // it within the slab (MatchAcrossSlabs), which the profile's gradient does not resolve.
  int slabAxis = -1;
  {
    unsigned int thickest = 0;
    for (unsigned int i = 1; i < ImageType::ImageDimension; ++i)
    {
      if (spacing[i] > spacing[thickest])
      {
        thickest = i;
      }
    }
    if (spacing[thickest] >= 2.0 * smallest)
    {
      slabAxis = static_cast<int>(thickest);
    }
  }
  // Per work unit, the buffers of one profile, reused from vertex to vertex.
  struct Scratch
  {
    std::vector<double> Raw, Profile;
    std::vector<char>   RawValid, ProfileValid;
  };
  const auto search = [&](SizeValueType s, Scratch & scratch) {
    const IdentifierType      v = target.SurfaceVertices[s];
    const SurfaceParameters & p = m_Surface[static_cast<unsigned int>(target.VertexSurface[s])];
    const auto                reach = this->GetVertexReach(target, s, callExtentScale);
    const double              extent = reach.Extent, weight = reach.Weight;
    if (!(extent > 0.0) || !(weight > 0.0) || normals[v].GetSquaredNorm() == 0.0)
    {
      return;
    }
    const int n = static_cast<int>(std::floor(extent / m_ProfileStep));
    // Samples from s = -(n + k) h to (n + k) h: k extra on each side for the derivative, the inside offset and
    // the smoothing kernel.
    const int margin = 2 + static_cast<int>(std::ceil(m_InsideOffset / m_ProfileStep)) + kernelRadius;
    const int count = 2 * (n + margin) + 1;
    // Samples are taken and smoothed only where the nearest-first scan below looks: a window around the vertex
    // that grows with the scan, which usually stops within a few samples of the vertex, so most of the profile is
    // never needed. The values are the same as if the whole profile were computed first.
    scratch.Raw.resize(count);
    scratch.Profile.resize(count);
    scratch.RawValid.resize(count);
    scratch.ProfileValid.resize(count);
    double * const raw = scratch.Raw.data();
    double * const profile = scratch.Profile.data();
    char * const   rawValid = scratch.RawValid.data();
    char * const   profileValid = scratch.ProfileValid.data();
    // The profile is a line: sampled in continuous-index space, one physical-to-index transform per vertex.
    using IndexType = ContinuousIndex<double, ImageType::ImageDimension>;
    const PointType first = positions[v] + normals[v] * (-(n + margin) * m_ProfileStep);
    const PointType second = first + normals[v] * m_ProfileStep;
    const IndexType start = target.Image->template TransformPhysicalPointToContinuousIndex<double>(first);
    const IndexType next = target.Image->template TransformPhysicalPointToContinuousIndex<double>(second);
    // The computed samples: raw[rawLow .. rawHigh], profile[profileLow .. profileHigh], empty at first at the
    // vertex's sample; they grow one sample at a time, so they stay contiguous.
    const int  centre = n + margin;
    int        rawLow = centre, rawHigh = centre - 1, profileLow = centre, profileHigh = centre - 1;
    const auto takeRaw = [&](int k) {
      double index[3];
      for (unsigned int d = 0; d < ImageType::ImageDimension; ++d)
      {
        index[d] = start[d] + k * (next[d] - start[d]);
      }
      rawValid[k] = sample(index, raw[k]) && std::isfinite(raw[k]);
    };
    // Gaussian smoothing along the profile; a sample is valid when its whole window is.
    const auto smooth = [&](int k) {
      profileValid[k] = 0;
      if (k < kernelRadius || k + kernelRadius >= count)
      {
        return;
      }
      for (; rawLow > k - kernelRadius;)
      {
        takeRaw(--rawLow);
      }
      for (; rawHigh < k + kernelRadius;)
      {
        takeRaw(++rawHigh);
      }
      double sum = 0.0;
      char   ok = 1;
      for (int j = -kernelRadius; j <= kernelRadius; ++j)
      {
        ok &= rawValid[k + j];
        sum += kernel[j + kernelRadius] * raw[k + j];
      }
      profile[k] = sum;
      profileValid[k] = ok;
    };
    const auto valid = [&](int k) {
      if (k < 0 || k >= count)
      {
        return false;
      }
      for (; profileLow > k;)
      {
        smooth(--profileLow);
      }
      for (; profileHigh < k;)
      {
        smooth(++profileHigh);
      }
      return profileValid[k] != 0;
    };
    const auto derivative = [&](int k) { return (profile[k + 1] - profile[k - 1]) / (2.0 * m_ProfileStep); };
    const int  insideSteps = static_cast<int>(std::lround(m_InsideOffset / m_ProfileStep));
    int        best = -1;
    // How far the scan may go into the wall: short of its other side by the minimum thickness.
    int inward = n;
    if (m_MinimumWallThickness >= 0.0 && s < target.Wall.size() && target.Wall[s].Found)
    {
      const double room = -((target.Wall[s].Point(positions) - positions[v]) * normals[v]) - m_MinimumWallThickness;
      inward = room > 0.0 ? std::min(n, static_cast<int>(std::floor(room / m_ProfileStep))) : -1;
    }
    for (int offset = 0; offset <= n && best < 0; ++offset)
    {
      // Nearest first: s = +offset, then -offset (within the wall's room).
      for (const int sign : { 1, -1 })
      {
        if (sign < 0 && offset > inward)
        {
          continue;
        }
        const int k = (n + margin) + sign * offset;
        if (!valid(k - 2) || !valid(k - 1) || !valid(k) || !valid(k + 1) || !valid(k + 2) || !valid(k - insideSteps))
        {
          continue;
        }
        const double g = derivative(k);
        const double oriented = p.GradientSign == 0 ? std::abs(g) : p.GradientSign * g;
        const double before = p.GradientSign == 0 ? std::abs(derivative(k - 1)) : p.GradientSign * derivative(k - 1);
        const double after = p.GradientSign == 0 ? std::abs(derivative(k + 1)) : p.GradientSign * derivative(k + 1);
        const double inside = profile[k - insideSteps];
        if (oriented > 0.0 && oriented >= p.GradientThreshold && oriented >= before && oriented > after &&
            inside >= p.InsideMinimum && inside <= p.InsideMaximum)
        {
          best = k;
          break;
        }
        if (offset == 0)
        {
          break; // s = 0 once
        }
      }
    }
    if (best >= 0)
    {
      // Sub-sample position of the gradient extremum: the vertex of the parabola through the derivative at the
      // three samples around it, so that distances are not quantised to the profile step.
      const double gm = derivative(best - 1), g0 = derivative(best), gp = derivative(best + 1);
      const double curvature = gm - 2.0 * g0 + gp;
      const double shift = curvature != 0.0 ? std::max(-0.5, std::min(0.5, 0.5 * (gm - gp) / curvature)) : 0.0;
      Match &      m = matches[s];
      m.Found = true;
      m.Distance = (best - (n + margin) + shift) * m_ProfileStep;
      m.Point = positions[v] + normals[v] * m.Distance;
      m.Weight = weight * resolution(normals[v]);
    }
    if (slabAxis >= 0 && p.SlabBeyondLevel != p.SlabInsideLevel)
    {
      this->MatchAcrossSlabs(
        target, positions, normals, s, static_cast<unsigned int>(slabAxis), weight, extent, sample, matches[s]);
    }
  };
  MultiThreaderBase::Pointer own;
  if (threader == nullptr)
  {
    own = MultiThreaderBase::New();
    threader = own;
  }
  // One contiguous block of vertices per work unit (as ParallelizeArray would split them), each with its own
  // buffers. No filter given: the calling filter reports its own progress over its iterations.
  const SizeValueType total = target.SurfaceVertices.size();
  const SizeValueType blocks =
    std::max<SizeValueType>(1, std::min<SizeValueType>(total, threader->GetNumberOfWorkUnits()));
  threader->ParallelizeArray(
    0,
    blocks,
    [&](SizeValueType b) {
      Scratch scratch;
      for (SizeValueType s = b * total / blocks; s < (b + 1) * total / blocks; ++s)
      {
        if (which[s])
        {
          matches[s] = Match();
          search(s, scratch);
        }
      }
    },
    nullptr);
}

template <typename TImage>
void
BoundaryPointSearch<TImage>::CheckNeighbourhoods(const Target & target, const std::vector<VectorType> & normals,
                                                 std::vector<Match> & matches) const
{
  if (!target.Image)
  {
    itkExceptionMacro("the search target has no image: make it with Bind()");
  }
  if (target.Neighbours.size() == matches.size())
  {
    // Decided on the matches as found, then applied, so that the order of the vertices does not matter.
    std::vector<char> lone(matches.size(), 0);
    for (SizeValueType s = 0; s < matches.size(); ++s)
    {
      const double factor = m_Surface[static_cast<unsigned int>(target.VertexSurface[s])].NeighbourhoodTolerance;
      if (!matches[s].Found || !(factor > 0.0))
      {
        continue;
      }
      VectorType   mean;
      unsigned int count = 0;
      mean.Fill(0.0);
      for (const SizeValueType j : target.Neighbours[s])
      {
        if (matches[j].Found)
        {
          mean += matches[j].Point.GetVectorFromOrigin();
          ++count;
        }
      }
      if (count < 2)
      {
        continue;
      }
      const VectorType & n = normals[target.SurfaceVertices[s]];
      const double       tolerance = factor * std::sqrt(SquaredSpacingAlong(target.Image, n));
      lone[s] = std::abs((matches[s].Point.GetVectorFromOrigin() - mean / count) * n) > tolerance;
    }
    for (SizeValueType s = 0; s < matches.size(); ++s)
    {
      if (lone[s])
      {
        matches[s] = Match();
      }
    }
  }
}

template <typename TImage>
template <typename TSample>
void
BoundaryPointSearch<TImage>::MatchAcrossSlabs(const Target & target, const std::vector<PointType> & positions,
                                              const std::vector<VectorType> & normals, SizeValueType s,
                                              unsigned int axis, double weight, double extent, const TSample & sample,
                                              Match & match) const
{
  const SurfaceParameters & p = m_Surface[static_cast<unsigned int>(target.VertexSurface[s])];
  const auto &              direction = target.Image->GetDirection();
  const double              h = target.Image->GetSpacing()[axis];
  const IdentifierType      v = target.SurfaceVertices[s];
  const VectorType &        n = normals[v];
  const double              along = AlongAxis(direction, n, axis);
  const double              c = std::abs(along);
  if (!(c >= m_SlabMinimumCosine))
  {
    return;
  }
  const IndexValueType sign = along > 0.0 ? 1 : -1; // the slabs beyond the surface lie this way
  const auto           index = target.Image->template TransformPhysicalPointToContinuousIndex<double>(positions[v]);
  const auto           k0 = static_cast<IndexValueType>(std::lround(index[axis]));
  const double         vertexU = sign * (index[axis] - k0) * h; // the vertex's height in slab k0, towards beyond
  // The model's wall behind the vertex (perpendicular to the surface); none found within the search's reach at
  // Bind: thicker than that.
  const bool   crossed = s < target.Wall.size() && target.Wall[s].Found;
  const double wall =
    crossed ? -((target.Wall[s].Point(positions) - positions[v]) * n) : std::numeric_limits<double>::infinity();
  // The pair of slabs (j, and j + 1 beyond it) whose fractions of the way from the model's side's level to the
  // beyond's cross one half holds the surface between their centres, at top_j + h (1 - f_j - f_j+1); its height
  // is then read from the one slab it lies in, whose other part must be the tissue the levels say. Pairs nearest
  // the vertex first.
  using Order = std::array<IndexValueType, 4>; // pair m: slabs k0 + m and k0 + m + 1, towards beyond
  for (const IndexValueType m : vertexU >= 0.0 ? Order{ 0, -1, 1, -2 } : Order{ -1, 0, -2, 1 })
  {
    const IndexValueType kHere = k0 + sign * m, kBeyond = k0 + sign * (m + 1);
    double               here[3], beyond[3], valueHere = 0.0, valueBeyond = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      here[d] = beyond[d] = index[d];
    }
    here[axis] = static_cast<double>(kHere);
    beyond[axis] = static_cast<double>(kBeyond);
    if (!sample(here, valueHere) || !sample(beyond, valueBeyond) || !std::isfinite(valueHere) ||
        !std::isfinite(valueBeyond))
    {
      continue;
    }
    const double f = (valueHere - p.SlabInsideLevel) / (p.SlabBeyondLevel - p.SlabInsideLevel);
    const double fBeyond = (valueBeyond - p.SlabInsideLevel) / (p.SlabBeyondLevel - p.SlabInsideLevel);
    if (!(f <= 0.5 && fBeyond >= 0.5))
    {
      continue;
    }
    const double top = m * h + 0.5 * h;
    const bool   inBeyond = 1.0 - f - fBeyond >= 0.0;
    const double surfaceU = inBeyond ? top + h * (1.0 - fBeyond) : top - h * f;
    const double slabBottom = inBeyond ? top : top - h;
    const double distance = (surfaceU - vertexU) * c; // along n, between parallel planes
    // The slab's part on the model's side of the surface must be the model's wall, not what lies behind it.
    if (std::abs(distance) <= extent && (surfaceU - slabBottom) * c <= wall + distance &&
        !(m_MinimumWallThickness >= 0.0 && wall + distance < m_MinimumWallThickness))
    {
      match.Found = true;
      match.Distance = distance;
      match.Point = positions[v] + n * distance;
      match.Weight = weight * m_SlabWeight;
    }
    break;
  }
}

template <typename TImage>
double
BoundaryPointSearch<TImage>::GetEffectiveProfileSmoothing(const ImageType * image) const
{
  if (m_ProfileSmoothing >= 0.0 || image == nullptr)
  {
    return std::max(0.0, m_ProfileSmoothing);
  }
  const auto & spacing = image->GetSpacing();
  double       smallest = spacing[0];
  for (unsigned int d = 1; d < ImageType::ImageDimension; ++d)
  {
    smallest = std::min(smallest, static_cast<double>(spacing[d]));
  }
  return m_AutomaticSmoothingFactor * smallest;
}

template <typename TImage>
double
BoundaryPointSearch<TImage>::GetMaximumWeight(const Target & target) const
{
  double largest = 0.0;
  for (SizeValueType s = 0; s < target.SurfaceVertices.size(); ++s)
  {
    const auto reach = this->GetVertexReach(target, s, 1.0);
    if (reach.Extent > 0.0)
    {
      largest = std::max(largest, reach.Weight);
    }
  }
  return largest;
}

template <typename TImage>
LightObject::Pointer
BoundaryPointSearch<TImage>::InternalClone() const
{
  LightObject::Pointer created = Superclass::InternalClone();
  auto *               clone = dynamic_cast<Self *>(created.GetPointer());
  if (clone == nullptr)
  {
    itkExceptionMacro("the clone is not a " << this->GetNameOfClass());
  }
  clone->m_Surface = m_Surface;
  clone->m_Regions = m_Regions;
  clone->m_ExtentScale = m_ExtentScale;
  clone->m_ProfileStep = m_ProfileStep;
  clone->m_ProfileSmoothing = m_ProfileSmoothing;
  clone->m_AnisotropyWeighting = m_AnisotropyWeighting;
  clone->m_AutomaticSmoothingFactor = m_AutomaticSmoothingFactor;
  clone->m_InsideOffset = m_InsideOffset;
  clone->m_MinimumWallThickness = m_MinimumWallThickness;
  clone->m_SlabMinimumCosine = m_SlabMinimumCosine;
  clone->m_SlabWeight = m_SlabWeight;
  return created;
}

template <typename TImage>
void
BoundaryPointSearch<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  const char * names[NumberOfSurfaceClasses] = { "EndocardiumLV", "EndocardiumRV", "Epicardium", "Base", "Untagged" };
  for (unsigned int c = 0; c < NumberOfSurfaceClasses; ++c)
  {
    const auto & p = m_Surface[c];
    os << indent << names[c] << ": extent " << p.Extent << " mm, inside [" << p.InsideMinimum << ", " << p.InsideMaximum
       << "], gradient >= " << p.GradientThreshold << " sign " << p.GradientSign << ", weight " << p.Weight
       << ", neighbourhood tolerance " << p.NeighbourhoodTolerance << ", slab levels beyond " << p.SlabBeyondLevel
       << " inside " << p.SlabInsideLevel << std::endl;
  }
  os << indent << "AnisotropyWeighting: " << m_AnisotropyWeighting << std::endl;
  os << indent << "ProfileSmoothing: " << m_ProfileSmoothing
     << (m_ProfileSmoothing < 0.0 ? " (automatic: half the smallest spacing)" : " mm") << std::endl;
  os << indent << "SlabMinimumCosine: " << m_SlabMinimumCosine << ", SlabWeight: " << m_SlabWeight << std::endl;
  os << indent << "ExtentScale: " << m_ExtentScale << ", ProfileStep: " << m_ProfileStep
     << ", InsideOffset: " << m_InsideOffset << ", MinimumWallThickness: " << m_MinimumWallThickness << std::endl;
}
} // namespace itk

#endif
