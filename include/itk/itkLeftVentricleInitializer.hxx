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
#ifndef itkLeftVentricleInitializer_hxx
#define itkLeftVentricleInitializer_hxx

#include "itkLeftVentricleInitializer.h"
#include "itkPrintHelper.h"

#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkSequenceFrameExtractor.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkVentricularFunction.h"
#include "itkVoronoiLabelFill.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <sstream>

namespace itk
{
namespace LeftVentricleInitializerDetail
{
constexpr double Pi = 3.14159265358979323846;

/** A binary mask on the region of interest of one slice (row-major, width W). */
struct SliceMask
{
  unsigned int      W{ 0 }, H{ 0 };
  std::vector<char> M;
  SliceMask() = default;
  SliceMask(unsigned int w, unsigned int h)
    : W(w)
    , H(h)
    , M(static_cast<size_t>(w) * h, 0)
  {}
  char &
  operator()(unsigned int x, unsigned int y)
  {
    return M[static_cast<size_t>(y) * W + x];
  }
  char
  operator()(unsigned int x, unsigned int y) const
  {
    return M[static_cast<size_t>(y) * W + x];
  }
  size_t
  Count() const
  {
    return static_cast<size_t>(std::count(M.begin(), M.end(), 1));
  }
  SliceMask
  And(const SliceMask & o) const
  {
    SliceMask r(W, H);
    for (size_t i = 0; i < M.size(); ++i)
    {
      r.M[i] = M[i] && o.M[i];
    }
    return r;
  }
  SliceMask
  Minus(const SliceMask & o) const
  {
    SliceMask r(W, H);
    for (size_t i = 0; i < M.size(); ++i)
    {
      r.M[i] = M[i] && !o.M[i];
    }
    return r;
  }
};

/** Exact Euclidean distance (mm) of every pixel to the nearest set pixel of the mask (the module's own exact
 * transform, VoronoiLabelFill); a large value everywhere when the mask is empty. */
inline std::vector<float>
Distance(const SliceMask & mask, double sx, double sy)
{
  std::vector<float> d(mask.M.size(), 1e9f);
  if (mask.Count() == 0)
  {
    return d;
  }
  using LabelImage = Image<unsigned char, 2>;
  auto                 image = LabelImage::New();
  LabelImage::SizeType size = { { mask.W, mask.H } };
  image->SetRegions(size);
  LabelImage::SpacingType spacing;
  spacing[0] = sx;
  spacing[1] = sy;
  image->SetSpacing(spacing);
  image->Allocate();
  std::copy(mask.M.begin(), mask.M.end(), image->GetBufferPointer());
  auto fill = VoronoiLabelFill<LabelImage>::New();
  fill->SetInput(image);
  fill->SetNumberOfWorkUnits(1);
  fill->Update();
  const float * distance = fill->GetDistanceMap()->GetBufferPointer();
  std::copy(distance, distance + d.size(), d.begin());
  return d;
}

inline SliceMask
Dilate(const SliceMask & mask, double radius, double sx, double sy)
{
  const auto d = Distance(mask, sx, sy);
  SliceMask  r(mask.W, mask.H);
  for (size_t i = 0; i < d.size(); ++i)
  {
    r.M[i] = d[i] <= radius + 1e-6;
  }
  return r;
}

inline SliceMask
Erode(const SliceMask & mask, double radius, double sx, double sy)
{
  SliceMask inverse(mask.W, mask.H);
  for (size_t i = 0; i < mask.M.size(); ++i)
  {
    inverse.M[i] = !mask.M[i];
  }
  const auto d = Distance(inverse, sx, sy);
  SliceMask  r(mask.W, mask.H);
  for (size_t i = 0; i < d.size(); ++i)
  {
    r.M[i] = mask.M[i] && d[i] > radius + 1e-6;
  }
  return r;
}

// Mean of the values under a mask (0 for an empty mask).
inline double
MaskedMean(const std::vector<double> & values, const SliceMask & mask)
{
  double sum = 0, n = 0;
  for (size_t i = 0; i < values.size(); ++i)
  {
    if (mask.M[i])
    {
      sum += values[i];
      n += 1;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

/** Opening by the 3x3 square: removes one-pixel bridges and specks. */
inline SliceMask
Open(const SliceMask & mask)
{
  SliceMask eroded(mask.W, mask.H), opened(mask.W, mask.H);
  for (unsigned int y = 1; y + 1 < mask.H; ++y)
  {
    for (unsigned int x = 1; x + 1 < mask.W; ++x)
    {
      bool all = true;
      for (int dy = -1; dy <= 1 && all; ++dy)
      {
        for (int dx = -1; dx <= 1 && all; ++dx)
        {
          all = mask(x + dx, y + dy) != 0;
        }
      }
      eroded(x, y) = all;
    }
  }
  for (unsigned int y = 1; y + 1 < mask.H; ++y)
  {
    for (unsigned int x = 1; x + 1 < mask.W; ++x)
    {
      if (eroded(x, y))
      {
        for (int dy = -1; dy <= 1; ++dy)
        {
          for (int dx = -1; dx <= 1; ++dx)
          {
            opened(x + dx, y + dy) = 1;
          }
        }
      }
    }
  }
  return opened;
}

/** 8-connected components; labels 1..count, 0 background. */
inline std::vector<int>
Label(const SliceMask & mask, int & count)
{
  std::vector<int> label(mask.M.size(), 0);
  count = 0;
  std::deque<size_t> queue;
  for (size_t start = 0; start < mask.M.size(); ++start)
  {
    if (!mask.M[start] || label[start])
    {
      continue;
    }
    label[start] = ++count;
    queue.push_back(start);
    while (!queue.empty())
    {
      const size_t i = queue.front();
      queue.pop_front();
      const int x = static_cast<int>(i % mask.W), y = static_cast<int>(i / mask.W);
      for (int dy = -1; dy <= 1; ++dy)
      {
        for (int dx = -1; dx <= 1; ++dx)
        {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= static_cast<int>(mask.W) || ny >= static_cast<int>(mask.H))
          {
            continue;
          }
          const size_t j = static_cast<size_t>(ny) * mask.W + nx;
          if (mask.M[j] && !label[j])
          {
            label[j] = count;
            queue.push_back(j);
          }
        }
      }
    }
  }
  return label;
}

inline SliceMask
Component(const std::vector<int> & label, unsigned int W, unsigned int H, int which)
{
  SliceMask r(W, H);
  for (size_t i = 0; i < label.size(); ++i)
  {
    r.M[i] = label[i] == which;
  }
  return r;
}

/** The component with the largest overlap with a reference mask (0 when none overlaps). */
inline int
MostOverlapping(const std::vector<int> & label, int count, const SliceMask & reference, size_t & overlap)
{
  std::vector<size_t> votes(count + 1, 0);
  for (size_t i = 0; i < label.size(); ++i)
  {
    if (reference.M[i] && label[i])
    {
      ++votes[label[i]];
    }
  }
  const auto best = std::max_element(votes.begin() + 1, votes.end());
  overlap = count > 0 ? *best : 0;
  return count > 0 && *best > 0 ? static_cast<int>(best - votes.begin()) : 0;
}

/** The connected component of a mask that overlaps a reference most (empty when none does). */
inline SliceMask
OverlappingComponent(const SliceMask & mask, const SliceMask & reference)
{
  int        count = 0;
  const auto label = Label(mask, count);
  size_t     overlap = 0;
  const int  c = MostOverlapping(label, count, reference, overlap);
  return c == 0 ? SliceMask(mask.W, mask.H) : Component(label, mask.W, mask.H, c);
}

/** Holes (background not connected to the border) filled. */
inline SliceMask
FillHoles(const SliceMask & mask)
{
  SliceMask          outside(mask.W, mask.H);
  std::deque<size_t> queue;
  const auto         seed = [&](unsigned int x, unsigned int y) {
    const size_t i = static_cast<size_t>(y) * mask.W + x;
    if (!mask.M[i] && !outside.M[i])
    {
      outside.M[i] = 1;
      queue.push_back(i);
    }
  };
  for (unsigned int x = 0; x < mask.W; ++x)
  {
    seed(x, 0);
    seed(x, mask.H - 1);
  }
  for (unsigned int y = 0; y < mask.H; ++y)
  {
    seed(0, y);
    seed(mask.W - 1, y);
  }
  while (!queue.empty())
  {
    const size_t i = queue.front();
    queue.pop_front();
    const unsigned int x = static_cast<unsigned int>(i % mask.W), y = static_cast<unsigned int>(i / mask.W);
    if (x > 0)
      seed(x - 1, y);
    if (x + 1 < mask.W)
      seed(x + 1, y);
    if (y > 0)
      seed(x, y - 1);
    if (y + 1 < mask.H)
      seed(x, y + 1);
  }
  SliceMask r(mask.W, mask.H);
  for (size_t i = 0; i < mask.M.size(); ++i)
  {
    r.M[i] = !outside.M[i];
  }
  return r;
}

struct Shape
{
  double Area{ 0 };      // mm^2
  double X{ 0 }, Y{ 0 }; // centroid, pixels
  double Roundness{ 0 }; // smallest / largest second moment
  double Convexity{ 0 }; // area / area of the ellipse of the same moments
};

inline Shape
Measure(const SliceMask & m, double sx, double sy)
{
  Shape  s;
  double n = 0, mx = 0, my = 0;
  for (unsigned int y = 0; y < m.H; ++y)
    for (unsigned int x = 0; x < m.W; ++x)
      if (m(x, y))
      {
        n += 1;
        mx += x;
        my += y;
      }
  if (n == 0)
  {
    return s;
  }
  mx /= n;
  my /= n;
  double cxx = 0, cyy = 0, cxy = 0;
  for (unsigned int y = 0; y < m.H; ++y)
    for (unsigned int x = 0; x < m.W; ++x)
      if (m(x, y))
      {
        const double dx = (x - mx) * sx, dy = (y - my) * sy;
        cxx += dx * dx;
        cyy += dy * dy;
        cxy += dx * dy;
      }
  // Pixels are squares: add their own second moment so that a single pixel is not degenerate.
  cxx = cxx / n + sx * sx / 12.0;
  cyy = cyy / n + sy * sy / 12.0;
  cxy /= n;
  const double trace = cxx + cyy, det = cxx * cyy - cxy * cxy;
  const double root = std::sqrt(std::max(0.0, trace * trace / 4.0 - det));
  const double l1 = trace / 2.0 + root, l2 = std::max(1e-12, trace / 2.0 - root);
  s.Area = n * sx * sy;
  s.X = mx;
  s.Y = my;
  s.Roundness = l2 / l1;
  s.Convexity = s.Area / (4.0 * Pi * std::sqrt(l1 * l2));
  return s;
}

/** Fraction of the ring (3 mm, at least a pixel) around the filled mask whose values lie on the myocardium's side of t.
 */
inline double
SurroundedFraction(const SliceMask & mask, const std::vector<double> & values, double t, bool brightBlood, double sx,
                   double sy)
{
  const SliceMask filled = FillHoles(mask);
  const SliceMask ring = Dilate(filled, std::max(3.0, 1.5 * std::max(sx, sy)), sx, sy).Minus(filled);
  double          hits = 0, total = 0;
  for (size_t i = 0; i < ring.M.size(); ++i)
  {
    if (ring.M[i])
    {
      total += 1;
      hits += brightBlood ? values[i] < t : values[i] > t;
    }
  }
  return total > 0 ? hits / total : 0.0;
}

/** Star-shaped outline of a (filled) mask about its centroid: 72 rays, radii capped at 1.25 times their median
 * and median-filtered over 7 rays, so that a leak through a gap is cut and papillary muscles are inside. */
inline SliceMask
StarShape(const SliceMask & mask, double sx, double sy)
{
  const Shape s = Measure(mask, sx, sy);
  SliceMask   out(mask.W, mask.H);
  if (s.Area == 0)
  {
    return out;
  }
  const SliceMask     filled = FillHoles(mask);
  constexpr int       rays = 72;
  std::vector<double> radius(rays);
  for (int r = 0; r < rays; ++r)
  {
    const double angle = 2.0 * Pi * r / rays, cx = std::cos(angle) / sx, cy = std::sin(angle) / sy;
    double       d = 0.0; // mm
    for (;; d += 0.25 * std::min(sx, sy))
    {
      const long x = std::lround(s.X + (d + 0.25 * sx) * cx), y = std::lround(s.Y + (d + 0.25 * sy) * cy);
      if (x < 0 || y < 0 || x >= static_cast<long>(mask.W) || y >= static_cast<long>(mask.H) || !filled(x, y))
      {
        break;
      }
    }
    radius[r] = d;
  }
  std::vector<double> sorted = radius;
  std::nth_element(sorted.begin(), sorted.begin() + rays / 2, sorted.end());
  const double        cap = 1.25 * sorted[rays / 2];
  std::vector<double> capped(rays), smooth(rays);
  for (int r = 0; r < rays; ++r)
  {
    capped[r] = std::min(radius[r], cap);
  }
  for (int r = 0; r < rays; ++r)
  {
    double window[7];
    for (int j = -3; j <= 3; ++j)
    {
      window[j + 3] = capped[(r + j + rays) % rays];
    }
    std::nth_element(window, window + 3, window + 7);
    smooth[r] = window[3];
  }
  // Inside the outline: the radius towards the pixel, interpolated between the two rays around it.
  for (unsigned int y = 0; y < mask.H; ++y)
  {
    for (unsigned int x = 0; x < mask.W; ++x)
    {
      const double dx = (x - s.X) * sx, dy = (y - s.Y) * sy;
      double       angle = std::atan2(dy, dx);
      if (angle < 0)
      {
        angle += 2.0 * Pi;
      }
      const double u = angle / (2.0 * Pi) * rays;
      const int    r0 = static_cast<int>(std::floor(u)) % rays;
      const double w = u - std::floor(u);
      const double limit = (1.0 - w) * smooth[r0] + w * smooth[(r0 + 1) % rays];
      out(x, y) = std::sqrt(dx * dx + dy * dy) <= limit + 0.5 * std::min(sx, sy);
    }
  }
  return out;
}

/** The convex hull of a mask (Andrew's monotone chain on the pixel centres, with half-pixel tolerance). LV
 * sections are convex: the hull takes in the trabeculae and papillary muscles next to the wall, as expert
 * contours do. */
inline SliceMask
ConvexHull(const SliceMask & mask)
{
  std::vector<std::array<double, 2>> points;
  for (unsigned int y = 0; y < mask.H; ++y)
    for (unsigned int x = 0; x < mask.W; ++x)
      if (mask(x, y))
        points.push_back({ { static_cast<double>(x), static_cast<double>(y) } });
  SliceMask out(mask.W, mask.H);
  if (points.size() < 3)
  {
    return mask;
  }
  std::sort(points.begin(), points.end());
  const auto cross =
    [](const std::array<double, 2> & o, const std::array<double, 2> & a, const std::array<double, 2> & b) {
      return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    };
  std::vector<std::array<double, 2>> hull(2 * points.size());
  size_t                             k = 0;
  for (size_t i = 0; i < points.size(); ++i)
  {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0)
      --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i)
  {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0)
      --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  // Inside (or within half a pixel of) every counterclockwise edge.
  for (unsigned int y = 0; y < mask.H; ++y)
  {
    for (unsigned int x = 0; x < mask.W; ++x)
    {
      bool inside = true;
      for (size_t e = 0; e < hull.size() && inside; ++e)
      {
        const auto & a = hull[e];
        const auto & b = hull[(e + 1) % hull.size()];
        const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
        inside = cross(a, b, { { static_cast<double>(x), static_cast<double>(y) } }) >= -0.5 * length;
      }
      out(x, y) = inside || mask(x, y);
    }
  }
  return out;
}

/** Otsu's threshold of a set of values (256 bins between their extremes). */
inline double
Otsu(const std::vector<double> & values)
{
  const auto   range = std::minmax_element(values.begin(), values.end());
  const double lo = *range.first, hi = *range.second;
  if (!(hi > lo))
  {
    return lo;
  }
  constexpr int       bins = 256;
  std::vector<double> h(bins, 0.0);
  for (const double v : values)
  {
    h[std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins))] += 1;
  }
  double total = 0, sum = 0;
  for (int b = 0; b < bins; ++b)
  {
    total += h[b];
    sum += b * h[b];
  }
  double w0 = 0, s0 = 0, best = -1, threshold = 0;
  for (int b = 0; b < bins; ++b)
  {
    w0 += h[b];
    s0 += b * h[b];
    const double w1 = total - w0;
    if (w0 == 0 || w1 == 0)
    {
      continue;
    }
    const double m0 = s0 / w0, m1 = (sum - s0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best)
    {
      best = between;
      threshold = b + 1;
    }
  }
  return lo + threshold / bins * (hi - lo);
}

inline double
Median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/** The most frequent value (smoothed 64-bin histogram up to the 99th percentile). */
inline double
Mode(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const double        lo = v.front(), hi = v[static_cast<size_t>(0.99 * (v.size() - 1))];
  constexpr int       bins = 64;
  std::vector<double> h(bins, 0.0), smooth(bins, 0.0);
  if (!(hi > lo))
  {
    return lo;
  }
  for (const double x : v)
  {
    if (x <= hi)
    {
      h[std::min(bins - 1, static_cast<int>((x - lo) / (hi - lo) * bins))] += 1;
    }
  }
  for (int b = 0; b < bins; ++b)
  {
    for (int j = -4; j <= 4; ++j)
    {
      if (b + j >= 0 && b + j < bins)
      {
        smooth[b] += std::exp(-0.5 * (j * j) / 4.0) * h[b + j];
      }
    }
  }
  const int best = static_cast<int>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  return lo + (best + 0.5) / bins * (hi - lo);
}

inline double
Correlation(const std::vector<double> & a, const std::vector<double> & b)
{
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double       sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}
} // namespace LeftVentricleInitializerDetail

template <typename TSequence>
void
LeftVentricleInitializer<TSequence>::Compute()
{
  using namespace LeftVentricleInitializerDetail;
  if (!m_Sequence)
  {
    itkExceptionMacro("no sequence to analyse (SetSequence)");
  }
  m_Computed = false;
  const_cast<SequenceType *>(m_Sequence.GetPointer())->UpdateOutputInformation();
  const auto         largest = m_Sequence->GetLargestPossibleRegion();
  const unsigned int X = static_cast<unsigned int>(largest.GetSize(0));
  const unsigned int Y = static_cast<unsigned int>(largest.GetSize(1));
  const unsigned int S = static_cast<unsigned int>(largest.GetSize(2));
  const unsigned int T = static_cast<unsigned int>(largest.GetSize(3));
  if (T < 3 || S < 2 || X < 8 || Y < 8)
  {
    itkExceptionMacro("the sequence (size " << largest.GetSize()
                                            << ") needs at least 8 x 8 pixels, 2 slices and 3 frames");
  }
  const double sx = m_Sequence->GetSpacing()[0], sy = m_Sequence->GetSpacing()[1], sz = m_Sequence->GetSpacing()[2];
  if (!(sx > 0.0) || !(sy > 0.0) || !(sz > 0.0))
  {
    itkExceptionMacro("the sequence's spacing " << m_Sequence->GetSpacing() << " must be positive");
  }
  {
    const double       inPlane = std::max(sx, sy);
    std::ostringstream text;
    if (m_Modality != ModalityType::SPECT && inPlane > 3.5)
    {
      text << "the pixels are " << inPlane
           << " mm in-plane, coarser than cine MR (at most about 3 mm): if this is SPECT, set the modality to SPECT";
    }
    else if (m_Modality == ModalityType::SPECT && inPlane < 2.0)
    {
      text << "the pixels are " << inPlane
           << " mm in-plane, finer than SPECT (3 mm or more): if this is cine MR, set the modality to bright or black "
              "blood";
    }
    m_ModalityWarning = text.str();
    m_WallWarning.clear(); // measured below; an exception before then leaves none from an earlier sequence
  }
  const bool   bright = m_Modality == ModalityType::BrightBloodMR;
  const size_t sliceSize = static_cast<size_t>(X) * Y;
  const auto   frameValues = [&](const FrameType * frame, unsigned int k) {
    std::vector<double>                   v(sliceSize);
    const typename FrameType::PixelType * p = frame->GetBufferPointer() + k * sliceSize;
    for (size_t i = 0; i < sliceSize; ++i)
    {
      v[i] = static_cast<double>(p[i]);
    }
    return v;
  };

  // Pass 1: temporal mean and first harmonic of every voxel.
  // For the dark-blood modalities the cavities are looked for in the temporal maximum instead of the mean: the
  // bright myocardium there surrounds them at every level the base ever reaches.
  std::vector<double> mean(sliceSize * S, 0.0), re(sliceSize * S, 0.0), im(sliceSize * S, 0.0);
  std::vector<double> maximum(sliceSize * S, -std::numeric_limits<double>::max());
  std::vector<double> minimum(sliceSize * S, std::numeric_limits<double>::max());
  // Each image's range (slice k of frame t at k * T + t): a blank image is a missing one, not a heart.
  std::vector<double> imageLow(static_cast<size_t>(S) * T, std::numeric_limits<double>::max());
  std::vector<double> imageHigh(static_cast<size_t>(S) * T, -std::numeric_limits<double>::max());
  for (unsigned int t = 0; t < T; ++t)
  {
    const auto                            frame = SequenceFrameExtractor<SequenceType>::Extract(m_Sequence, t);
    const typename FrameType::PixelType * p = frame->GetBufferPointer();
    const double                          c = std::cos(2.0 * Pi * t / T), s = std::sin(2.0 * Pi * t / T);
    for (size_t i = 0; i < mean.size(); ++i)
    {
      const double v = static_cast<double>(p[i]);
      if (!std::isfinite(v))
      {
        itkExceptionMacro("the sequence has a non-finite value at frame " << t << ", voxel " << i);
      }
      mean[i] += v / T;
      maximum[i] = std::max(maximum[i], v);
      minimum[i] = std::min(minimum[i], v);
      const size_t image = (i / sliceSize) * T + t;
      imageLow[image] = std::min(imageLow[image], v);
      imageHigh[image] = std::max(imageHigh[image], v);
      re[i] += v * c;
      im[i] += v * s;
    }
  }
  // Blank images (one value throughout) in a sequence that is not blank throughout are data missing from the study,
  // and analysing around them would give volumes of another heart: a frame blank on every slice, a slice blank in
  // every frame between slices that are not, an image blank between its two neighbours in the frame. Slices blank
  // at either end of the stack are padding, or lie beyond a noise-free heart, and are left to the analysis.
  {
    const auto blank = [&](unsigned int k, unsigned int t) {
      return imageLow[static_cast<size_t>(k) * T + t] == imageHigh[static_cast<size_t>(k) * T + t];
    };
    const auto        value = [&](unsigned int k, unsigned int t) { return imageLow[static_cast<size_t>(k) * T + t]; };
    std::vector<bool> blankThroughout(S, true);
    unsigned int      firstImaged = S, lastImaged = 0;
    for (unsigned int k = 0; k < S; ++k)
    {
      for (unsigned int t = 0; t < T; ++t)
        blankThroughout[k] = blankThroughout[k] && blank(k, t);
      if (!blankThroughout[k])
      {
        firstImaged = std::min(firstImaged, k);
        lastImaged = k;
      }
    }
    for (unsigned int t = 0; t < T && firstImaged < S; ++t) // (all blank: "does not change over time" below)
    {
      bool everySlice = true;
      for (unsigned int k = firstImaged; k <= lastImaged && everySlice; ++k)
        everySlice = blank(k, t);
      if (everySlice)
      {
        itkExceptionMacro("frame " << t << " is blank (every pixel " << value(firstImaged, t)
                                   << "): a phase is missing from the sequence");
      }
    }
    for (unsigned int k = firstImaged + 1; k < lastImaged; ++k)
    {
      if (blankThroughout[k])
      {
        itkExceptionMacro("slice " << k << " is blank in every frame (every pixel " << value(k, 0)
                                   << "), between slices " << firstImaged << " and " << lastImaged
                                   << " that are not: a slice is missing from the sequence");
      }
      for (unsigned int t = 0; t < T; ++t)
      {
        if (blank(k, t) && !blank(k - 1, t) && !blank(k + 1, t))
        {
          itkExceptionMacro("slice " << k << " of frame " << t << " is blank (every pixel " << value(k, t)
                                     << "), between slices " << k - 1 << " and " << k + 1
                                     << " that are not: an image is missing from the sequence");
        }
      }
    }
  }
  // The heart: where the first harmonic is largest, in the central slices.
  const unsigned int  k0lo = S > 4 ? static_cast<unsigned int>(0.15 * S) : 0;
  const unsigned int  k0hi = S > 4 ? static_cast<unsigned int>(std::ceil(0.85 * S)) : S;
  std::vector<double> harmonic;
  for (unsigned int k = k0lo; k < k0hi; ++k)
  {
    for (size_t i = 0; i < sliceSize; ++i)
    {
      const size_t j = k * sliceSize + i;
      harmonic.push_back(std::hypot(re[j], im[j]));
    }
  }
  std::vector<double> sortedHarmonic = harmonic;
  std::nth_element(
    sortedHarmonic.begin(), sortedHarmonic.begin() + 99 * sortedHarmonic.size() / 100, sortedHarmonic.end());
  const double harmonicLevel = sortedHarmonic[99 * sortedHarmonic.size() / 100];
  double       hx = 0, hy = 0, hw = 0;
  for (size_t j = 0; j < harmonic.size(); ++j)
  {
    if (harmonic[j] >= harmonicLevel && harmonic[j] > 0)
    {
      const size_t i = j % sliceSize;
      hx += harmonic[j] * (i % X);
      hy += harmonic[j] * (i / X);
      hw += harmonic[j];
    }
  }
  if (!(hw > 0))
  {
    itkExceptionMacro("the sequence does not change over time: no heart to find");
  }
  hx /= hw;
  hy /= hw;
  // Region of interest: 70 mm around the heart in each slice.
  const double       radiusOfInterest = 70.0;
  const int          bx0 = std::max(0, static_cast<int>(std::floor(hx - radiusOfInterest / sx)));
  const int          bx1 = std::min(static_cast<int>(X), static_cast<int>(std::ceil(hx + radiusOfInterest / sx)) + 1);
  const int          by0 = std::max(0, static_cast<int>(std::floor(hy - radiusOfInterest / sy)));
  const int          by1 = std::min(static_cast<int>(Y), static_cast<int>(std::ceil(hy + radiusOfInterest / sy)) + 1);
  const unsigned int W = bx1 - bx0, H = by1 - by0;
  SliceMask          disk(W, H);
  for (unsigned int y = 0; y < H; ++y)
    for (unsigned int x = 0; x < W; ++x)
      disk(x, y) = std::hypot((x + bx0 - hx) * sx, (y + by0 - hy) * sy) <= radiusOfInterest;
  // Values of a slice on the box.
  const auto crop = [&](const std::vector<double> & all, unsigned int k, bool whole) {
    std::vector<double> v(static_cast<size_t>(W) * H);
    for (unsigned int y = 0; y < H; ++y)
      for (unsigned int x = 0; x < W; ++x)
        v[static_cast<size_t>(y) * W + x] = all[(whole ? k * sliceSize : 0) + (y + by0) * X + (x + bx0)];
    return v;
  };
  // The blood class of a slice at level t: bright pixels for bright-blood MR; for the others, the dark pixels
  // enclosed by the bright myocardium (so that background and lung, also dark, are not blood), or all of them
  // (enclosed false).
  const auto bloodMask = [&](const std::vector<double> & v, double t, bool enclosed = true) {
    SliceMask m(W, H);
    for (size_t i = 0; i < v.size(); ++i)
    {
      m.M[i] = disk.M[i] && v[i] > t;
    }
    if (!bright)
    {
      m = enclosed ? FillHoles(m).Minus(m) : disk.Minus(m);
    }
    return Open(m);
  };
  // A dark-blood ring opens where an oblique slice leaves the ventricle through its base: the cavity joins the
  // dark atrium or background, and no dark pixel is enclosed (on the black-blood phantom with 14 degrees of
  // obliquity that lost a basal slice with 1,784 mm^2 of cavity, and 22 % of the volume). Its section is then
  // the dark component within `near` (the neighbouring section grown) that overlaps `reference` most, if it is
  // at least 0.3 of the reference and the myocardium surrounds at least half of it; else nothing. Only the slice
  // where the run opens is outlined so, not every section whose outline opens at end-diastole: an open apical
  // ring is a partial-volume section, which the spheroid's tip replaces (outlining those too took the
  // black-blood phantom's cycle closure from 3.1 to 7.0 mm).
  const auto openSection =
    [&](const std::vector<double> & v, double t, const SliceMask & near, const SliceMask & reference) {
      const SliceMask m = OverlappingComponent(bloodMask(v, t, false).And(near), reference);
      if (m.Count() == 0 || m.Count() < 0.3 * reference.Count() || SurroundedFraction(m, v, t, bright, sx, sy) < 0.5)
      {
        return SliceMask(W, H);
      }
      return m;
    };
  // The blood section within `within` at level t: the blood class's component that overlaps `reference` most,
  // or, on a slice whose ring opened in the run (`open`), the open section when none is enclosed.
  const auto sectionOf =
    [&](const std::vector<double> & v, double t, const SliceMask & within, const SliceMask & reference, bool open) {
      const SliceMask m = OverlappingComponent(bloodMask(v, t).And(within), reference);
      return m.Count() == 0 && open ? openSection(v, t, within, reference) : m;
    };

  // Candidates on the mean image, per slice.
  struct Candidate
  {
    int    Label;
    Shape  Geometry;
    double Surrounded;
  };
  std::vector<std::vector<double>>    meanSlice(S);
  std::vector<double>                 threshold(S);
  std::vector<std::vector<int>>       labels(S);
  std::vector<int>                    labelCount(S);
  std::vector<std::vector<Candidate>> candidates(S);
  for (unsigned int k = 0; k < S; ++k)
  {
    meanSlice[k] = crop(bright ? mean : maximum, k, true);
    std::vector<double> inside;
    for (size_t i = 0; i < meanSlice[k].size(); ++i)
    {
      if (disk.M[i])
      {
        inside.push_back(meanSlice[k][i]);
      }
    }
    threshold[k] = Otsu(inside);
    const SliceMask blood = bloodMask(meanSlice[k], threshold[k]);
    labels[k] = Label(blood, labelCount[k]);
    for (int c = 1; c <= labelCount[k]; ++c)
    {
      const SliceMask component = Component(labels[k], W, H, c);
      const Shape     shape = Measure(component, sx, sy);
      if (shape.Area < 100.0 || shape.Area > 12000.0)
      {
        continue;
      }
      candidates[k].push_back({ c, shape, SurroundedFraction(component, meanSlice[k], threshold[k], bright, sx, sy) });
    }
  }
  // Seed: the most LV-like component of the middle half of the slices that a neighbouring slice continues (its
  // most overlapping component there is at least half as LV-like). The LV is a stack of round sections; a round blob
  // that one slice alone shows (a ventricle cut obliquely near the base) is not its section. Without any such
  // component (a single slice), the most LV-like one.
  const auto score = [](const Candidate & c) {
    return c.Geometry.Area > 300.0 ? c.Geometry.Roundness * std::min(1.0, c.Geometry.Convexity) * c.Surrounded : 0.0;
  };
  // The component of slice j that continues a mask of a neighbouring slice: the most overlapping one, if it covers
  // a fifth of the mask; else 0.
  const auto continuation = [&](int j, const SliceMask & mask) {
    size_t    overlap = 0;
    const int label = j >= 0 && j < static_cast<int>(S) ? MostOverlapping(labels[j], labelCount[j], mask, overlap) : 0;
    return overlap < 0.2 * mask.Count() ? 0 : label;
  };
  const auto continued = [&](unsigned int k, const Candidate & c) {
    const SliceMask component = Component(labels[k], W, H, c.Label);
    for (const int j : { static_cast<int>(k) - 1, static_cast<int>(k) + 1 })
    {
      const int label = continuation(j, component);
      if (label == 0)
      {
        continue;
      }
      for (const auto & n : candidates[j])
      {
        if (n.Label == label && score(n) >= 0.5 * score(c))
        {
          return true;
        }
      }
    }
    return false;
  };
  const unsigned int mid0 = S > 3 ? static_cast<unsigned int>(0.25 * S) : 0;
  const unsigned int mid1 = S > 3 ? static_cast<unsigned int>(std::ceil(0.75 * S)) : S;
  int                seedSlice = -1;
  const Candidate *  seed = nullptr;
  for (const bool requireContinuation : { true, false })
  {
    for (unsigned int k = mid0; k < mid1; ++k)
    {
      for (const auto & c : candidates[k])
      {
        if ((!seed || score(c) > score(*seed)) && (!requireContinuation || continued(k, c)))
        {
          seed = &c;
          seedSlice = static_cast<int>(k);
        }
      }
    }
    if (seed)
    {
      break;
    }
  }
  if (!seed || score(*seed) < 0.2)
  {
    itkExceptionMacro("no LV-like cavity (round, convex, surrounded by myocardium) in the middle slices "
                      << mid0 << "-" << mid1 - 1 << "; is the modality ("
                      << (bright ? "bright blood" : "dark blood / SPECT") << ") right?");
  }
  // A bright-blood cavity is a filled pool (papillary muscles make small holes: at most 0.6 % of the seed's area on
  // the phantoms and the Sunnybrook patients). A bright ring around a dark core is myocardium around dark blood:
  // a black-blood study read as bright blood (the phantom's: 41 %), which would otherwise be fitted inside out.
  const SliceMask seedSection = Component(labels[seedSlice], W, H, seed->Label);
  if (bright)
  {
    const double hole =
      1.0 - static_cast<double>(seedSection.Count()) / static_cast<double>(FillHoles(seedSection).Count());
    if (hole > 0.25)
    {
      itkExceptionMacro(
        "the most LV-like bright region (slice "
        << seedSlice << ") is a ring around a dark core (" << 100.0 * hole
        << " % of its area), as myocardium around dark blood is; is the modality (bright blood) right?");
    }
  }
  // Follow the cavity through the slices on the mean image.
  std::vector<SliceMask> region(S);
  std::vector<char>      inRun(S, 0), openRing(S, 0);
  region[seedSlice] = seedSection;
  inRun[seedSlice] = 1;
  for (const int step : { 1, -1 })
  {
    SliceMask previous = region[seedSlice];
    for (int k = seedSlice + step; k >= 0 && k < static_cast<int>(S); k += step)
    {
      const int c = continuation(k, previous);
      if (c == 0)
      {
        // A dark-blood ring that opens gives its section and ends the run: beyond it the slices leave the ventricle.
        const SliceMask m =
          bright ? SliceMask(W, H) : openSection(meanSlice[k], threshold[k], Dilate(previous, 5.0, sx, sy), previous);
        if (m.Count() > 0)
        {
          region[k] = m;
          inRun[k] = 1;
          openRing[k] = 1;
        }
        break;
      }
      SliceMask  m = Component(labels[k], W, H, c);
      const auto shape = Measure(m, sx, sy);
      const bool lvLike = shape.Roundness > 0.3 && shape.Convexity > 0.9 && m.Count() < 1.5 * previous.Count();
      if (!lvLike)
      {
        // Merged with a neighbour: keep what lies within the previous cavity grown by 5 mm.
        m = m.And(Dilate(previous, 5.0, sx, sy));
        if (m.Count() < 0.3 * previous.Count() ||
            SurroundedFraction(m, meanSlice[k], threshold[k], bright, sx, sy) < 0.5)
        {
          break;
        }
      }
      region[k] = m;
      inRun[k] = 1;
      previous = m;
    }
  }
  // Each slice's core (to follow its blood pool over time) and the region it may occupy. Slices outside the run
  // borrow the nearest run slice's, for their intensity curves.
  std::vector<SliceMask> core(S), allowed(S);
  for (unsigned int k = 0; k < S; ++k)
  {
    if (inRun[k])
    {
      core[k] = Erode(region[k], 2.0, sx, sy);
      if (core[k].Count() == 0)
      {
        core[k] = region[k];
      }
      allowed[k] = Dilate(region[k], 5.0, sx, sy);
    }
  }
  for (unsigned int k = 0; k < S; ++k)
  {
    if (!inRun[k])
    {
      int nearest = seedSlice;
      for (unsigned int j = 0; j < S; ++j)
      {
        if (inRun[j] && std::abs(static_cast<int>(j) - static_cast<int>(k)) < std::abs(nearest - static_cast<int>(k)))
        {
          nearest = static_cast<int>(j);
        }
      }
      core[k] = core[nearest];
    }
  }

  // Pass 2: per frame, the blood area of each run slice and the mean core intensity of every slice.
  std::vector<std::vector<double>> area(S, std::vector<double>(T, 0.0)), coreIntensity(S, std::vector<double>(T, 0.0));
  for (unsigned int t = 0; t < T; ++t)
  {
    const auto frame = SequenceFrameExtractor<SequenceType>::Extract(m_Sequence, t);
    for (unsigned int k = 0; k < S; ++k)
    {
      const auto values = crop(frameValues(frame, k), 0, false);
      coreIntensity[k][t] = MaskedMean(values, core[k]);
      if (!inRun[k])
      {
        continue;
      }
      area[k][t] = sectionOf(values, threshold[k], allowed[k], core[k], openRing[k]).Count() * sx * sy;
    }
  }
  // The LV slices: those whose blood area follows the mid-ventricle's.
  std::vector<double> reference(T, 0.0);
  for (int k = seedSlice - 1; k <= seedSlice + 1; ++k)
  {
    if (k >= 0 && k < static_cast<int>(S) && inRun[k])
    {
      for (unsigned int t = 0; t < T; ++t)
      {
        reference[t] += area[k][t];
      }
    }
  }
  int lvFirst = seedSlice, lvLast = seedSlice;
  while (lvFirst - 1 >= 0 && inRun[lvFirst - 1] && Correlation(area[lvFirst - 1], reference) > 0.3)
  {
    --lvFirst;
  }
  while (lvLast + 1 < static_cast<int>(S) && inRun[lvLast + 1] && Correlation(area[lvLast + 1], reference) > 0.3)
  {
    ++lvLast;
  }
  m_BloodVolumeCurve.assign(T, 0.0);
  for (int k = lvFirst; k <= lvLast; ++k)
  {
    for (unsigned int t = 0; t < T; ++t)
    {
      m_BloodVolumeCurve[t] += area[k][t] * sz;
    }
  }
  m_EndDiastolicFrame = static_cast<unsigned int>(
    std::max_element(m_BloodVolumeCurve.begin(), m_BloodVolumeCurve.end()) - m_BloodVolumeCurve.begin());
  m_EndSystolicFrame = static_cast<unsigned int>(
    std::min_element(m_BloodVolumeCurve.begin(), m_BloodVolumeCurve.end()) - m_BloodVolumeCurve.begin());
  const unsigned int ed = m_EndDiastolicFrame;

  // Which end is the base: where the run met blood that fills out of phase (the atria), else where the sections
  // are larger (the cavity narrows to the apex), else the anatomical orientation (base right, posterior,
  // superior of the apex in the patient's LPS frame).
  const auto sliceNormal = [&]() {
    VectorType n;
    for (unsigned int i = 0; i < 3; ++i)
    {
      n[i] = m_Sequence->GetDirection()(i, 2);
    }
    return n;
  }();
  double evidence = 0.0; // > 0: the base is at the high slice indices
  // Only blood that fills out of phase counts: a run that goes on into an apical slice whose small section
  // merely does not follow the mid-ventricle (weak contraction there, a low EF) says nothing.
  const auto outOfPhase = [&](int k) {
    return k >= 0 && k < static_cast<int>(S) && inRun[k] && Correlation(area[k], reference) < -0.3;
  };
  if (outOfPhase(lvLast + 1))
  {
    evidence += 2.0;
  }
  if (outOfPhase(lvFirst - 1))
  {
    evidence -= 2.0;
  }
  const double areaLow = area[lvFirst][ed] + (lvFirst + 1 <= lvLast ? area[lvFirst + 1][ed] : 0.0);
  const double areaHigh = area[lvLast][ed] + (lvLast - 1 >= lvFirst ? area[lvLast - 1][ed] : 0.0);
  // Sections twice as large at one end are decisive (the cavity narrows to the apex; a basal section is not
  // halved by the valve plane), else a hint.
  const auto areaCue = [](double larger, double smaller) {
    return larger > 2.0 * smaller ? 3.0 : larger > 1.15 * smaller ? 1.0 : 0.0;
  };
  evidence += areaCue(areaHigh, areaLow) - areaCue(areaLow, areaHigh);
  evidence += 0.5 * ((-sliceNormal[0] + sliceNormal[1] + sliceNormal[2]) > 0 ? 1.0 : -1.0);
  const int toBase = evidence > 0 ? 1 : -1;
  // At the apex the sections are small and their curves noisy: only blood filling out of phase ends the
  // ventricle there (the atria are at the other end).
  if (toBase > 0)
  {
    while (lvFirst - 1 >= 0 && inRun[lvFirst - 1] && Correlation(area[lvFirst - 1], reference) > -0.3)
    {
      --lvFirst;
    }
  }
  else
  {
    while (lvLast + 1 < static_cast<int>(S) && inRun[lvLast + 1] && Correlation(area[lvLast + 1], reference) > -0.3)
    {
      ++lvLast;
    }
  }
  m_BasalSlice = static_cast<unsigned int>(toBase > 0 ? lvLast : lvFirst);
  m_ApicalSlice = static_cast<unsigned int>(toBase > 0 ? lvFirst : lvLast);
  // The outlines start from the middle of the LV's slices, not from the seed: which of the LV's sections seeded
  // changed the chain of limits below, and with it the fits (on a real heart the ED contour distance by 0.14 mm).
  const int centreSlice = (lvFirst + lvLast) / 2;

  // End-diastole: each slice's cavity at the half-way level, from the middle slice outwards. The myocardium's level is
  // read in a ring 2-5 mm outside the cavity (at least from half a pixel to two pixels out, for coarse grids).
  const double ringInner = std::max(2.0, 0.6 * std::max(sx, sy)), ringOuter = std::max(5.0, 2.2 * std::max(sx, sy));
  const auto   edFrame = SequenceFrameExtractor<SequenceType>::Extract(m_Sequence, ed);
  std::vector<SliceMask> cavity(S);
  std::vector<double>    bloodValues, myocardiumValues;
  std::vector<double>    sliceLevel(S, 0.0), sliceWeight(S, 0.0); // the bright class's level per slice with cavity
  for (const int step : { toBase, -toBase })
  {
    for (int k = (step == toBase ? centreSlice : centreSlice - toBase); k >= lvFirst && k <= lvLast; k += step)
    {
      const auto values = crop(frameValues(edFrame, k), 0, false);
      // Apical sections lie within their basal neighbour; basal ones may widen a little.
      const int previous = k - step;
      SliceMask limit = allowed[k];
      if (previous >= lvFirst && previous <= lvLast && cavity[previous].Count() > 0)
      {
        limit = limit.And(Dilate(cavity[previous], step == toBase ? 8.0 : 3.0, sx, sy));
      }
      // A first outline at the slice's Otsu level gives the levels of this frame: blood in its core, myocardium
      // in a ring 2-5 mm outside it; then the outline at the half-way level.
      // Coil shading: in bright blood the level follows the blood pool's own intensity trend across the slice (a
      // plane fitted to its core, relative to its median), since blood is homogeneous. Flat until the first outline
      // is known, and flat in dark blood: its blood lies near the noise floor (an SNR of 1.5-2 on the SPECT and
      // black-blood phantoms), where the plane is noise, and dividing by it opened the myocardial ring of 7 of the
      // SPECT phantom's 17 slices at the half-way level. A plane fitted to the myocardial ring instead follows the
      // wall's thickness more than the coil (SPECT phantom tracked: EF 58.8 %, exact 54.8).
      std::vector<double> gain(values.size(), 1.0);
      const auto          outline = [&](double level) {
        std::vector<double> shaded(values.size());
        for (size_t i = 0; i < values.size(); ++i)
        {
          shaded[i] = values[i] / gain[i];
        }
        const SliceMask section = sectionOf(shaded, level, limit, core[k], openRing[k]);
        return section.Count() == 0 ? section : ConvexHull(StarShape(FillHoles(section), sx, sy));
      };
      const SliceMask first = outline(threshold[k]);
      if (first.Count() == 0)
      {
        continue;
      }
      std::vector<double> coreValues, ringValues;
      SliceMask           firstCore = Erode(first, 2.0, sx, sy);
      if (firstCore.Count() == 0)
      {
        firstCore = first;
      }
      const SliceMask ring = Dilate(first, ringOuter, sx, sy).Minus(Dilate(first, ringInner, sx, sy));
      for (size_t i = 0; i < values.size(); ++i)
      {
        if (firstCore.M[i])
        {
          coreValues.push_back(values[i]);
        }
        if (ring.M[i])
        {
          ringValues.push_back(values[i]);
        }
      }
      const double blood = Median(coreValues), myocardium = Mode(ringValues);
      sliceLevel[k] = bright ? blood : myocardium;
      sliceWeight[k] = static_cast<double>(bright ? coreValues.size() : ringValues.size());
      if (bright)
      {
        Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
        Eigen::Vector3d right = Eigen::Vector3d::Zero();
        for (size_t i = 0; i < values.size(); ++i)
        {
          if (firstCore.M[i])
          {
            const Eigen::Vector3d row(1.0, static_cast<double>(i % W), static_cast<double>(i / W));
            normal += row * row.transpose();
            right += values[i] * row;
          }
        }
        const Eigen::Vector3d plane = normal.ldlt().solve(right);
        if (plane.allFinite() && firstCore.Count() >= 20 && blood > 0.0)
        {
          for (size_t i = 0; i < values.size(); ++i)
          {
            const double g =
              (plane[0] + plane[1] * static_cast<double>(i % W) + plane[2] * static_cast<double>(i / W)) / blood;
            gain[i] = std::min(2.0, std::max(0.5, g));
          }
        }
      }
      cavity[k] = outline(0.5 * (blood + myocardium));
      if (cavity[k].Count() == 0)
      {
        continue;
      }
      bloodValues.insert(bloodValues.end(), coreValues.begin(), coreValues.end());
      const SliceMask outer = Dilate(cavity[k], ringOuter, sx, sy).Minus(Dilate(cavity[k], ringInner, sx, sy));
      for (size_t i = 0; i < values.size(); ++i)
      {
        if (outer.M[i])
        {
          myocardiumValues.push_back(values[i]);
        }
      }
    }
  }
  m_BloodIntensity = Median(bloodValues);
  m_MyocardiumIntensity = Mode(myocardiumValues);
  // Coil shading across the stack: each slice's own level, unless it is more than 10 % off the smooth trend of the
  // others (ln(level) quadratic in the slice index, weighted by the pixels measured), as the partial-volume section
  // at the apex, which then takes the trend's; beyond the slices with cavity the end values.
  {
    // Weighted least squares of ln(level) = c0 + c1 k + c2 k^2 (a straight line with fewer than 4 slices).
    const auto fit = [&](const std::vector<bool> & use) {
      Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
      Eigen::Vector3d right = Eigen::Vector3d::Zero();
      unsigned int    count = 0;
      for (unsigned int k = 0; k < S; ++k)
      {
        if (use[k])
        {
          const Eigen::Vector3d basis(1.0, k, static_cast<double>(k) * k);
          normal += sliceWeight[k] * basis * basis.transpose();
          right += sliceWeight[k] * std::log(sliceLevel[k]) * basis;
          ++count;
        }
      }
      const int       terms = count >= 4 ? 3 : count >= 2 ? 2 : 1;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      c.head(terms) = normal.topLeftCorner(terms, terms).ldlt().solve(right.head(terms));
      return c;
    };
    const auto        trend = [](const Eigen::Vector3d & c, double k) { return c[0] + c[1] * k + c[2] * k * k; };
    std::vector<bool> use(S);
    for (unsigned int k = 0; k < S; ++k)
    {
      use[k] = sliceLevel[k] > 0.0 && sliceWeight[k] > 0.0;
    }
    Eigen::Vector3d c = fit(use);
    for (unsigned int k = 0; k < S; ++k)
    {
      use[k] = use[k] && std::abs(std::log(sliceLevel[k]) - trend(c, k)) <= std::log(1.1);
    }
    c = fit(use);
    int first = -1, last = -1;
    for (unsigned int k = 0; k < S; ++k)
    {
      if (sliceLevel[k] > 0.0)
      {
        first = first < 0 ? static_cast<int>(k) : first;
        last = static_cast<int>(k);
      }
    }
    const auto level = [&](int k) { return use[k] ? sliceLevel[k] : std::exp(trend(c, k)); };
    m_SliceIntensityScales.assign(S, 1.0);
    const double middle = std::exp(trend(c, 0.5 * (first + last)));
    for (int k = 0; k < static_cast<int>(S) && first >= 0 && std::isfinite(middle) && middle > 0.0; ++k)
    {
      m_SliceIntensityScales[k] = level(std::min(last, std::max(first, k))) / middle;
    }
  }

  // Geometry: slice centroids and areas in physical space.
  const auto physical = [&](double x, double y, double k) {
    typename SequenceType::PointType p;
    ContinuousIndex<double, 4>       index;
    index[0] = x + bx0;
    index[1] = y + by0;
    index[2] = k;
    index[3] = largest.GetIndex(3);
    m_Sequence->TransformContinuousIndexToPhysicalPoint(index, p);
    PointType q;
    for (unsigned int i = 0; i < 3; ++i)
    {
      q[i] = p[i];
    }
    return q;
  };
  std::vector<Eigen::Vector3d> centroids;
  std::vector<double>          areas;
  Eigen::Vector3d              centre = Eigen::Vector3d::Zero();
  double                       totalArea = 0.0;
  for (int k = lvFirst; k <= lvLast; ++k)
  {
    const Shape shape = Measure(cavity[k], sx, sy);
    if (shape.Area == 0)
    {
      continue;
    }
    const PointType p = physical(shape.X, shape.Y, k);
    centroids.emplace_back(p[0], p[1], p[2]);
    areas.push_back(shape.Area);
    centre += shape.Area * centroids.back();
    totalArea += shape.Area;
  }
  if (centroids.size() < 2)
  {
    itkExceptionMacro("the LV cavity was found on " << centroids.size() << " slice(s) only; 2 are needed for an axis");
  }
  centre /= totalArea;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < centroids.size(); ++i)
  {
    scatter += areas[i] * (centroids[i] - centre) * (centroids[i] - centre).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d                                axis = eigen.eigenvectors().col(2);
  const Eigen::Vector3d baseDirection(toBase * sliceNormal[0], toBase * sliceNormal[1], toBase * sliceNormal[2]);
  if (axis.dot(baseDirection) < 0.0)
  {
    axis = -axis;
  }
  for (unsigned int i = 0; i < 3; ++i)
  {
    m_Centre[i] = centre[i];
    m_LongAxis[i] = axis[i];
    m_BasePlaneNormal[i] = baseDirection[i];
  }
  // The apex's bound, as the base's: the apical edge of the most apical slice that holds cavity, on the axis.
  {
    const PointType       q = physical(0, 0, m_ApicalSlice - 0.5 * toBase);
    const Eigen::Vector3d edge(q[0], q[1], q[2]);
    const Eigen::Vector3d onAxis = centre + axis * ((edge - centre).dot(baseDirection) / axis.dot(baseDirection));
    for (unsigned int i = 0; i < 3; ++i)
    {
      m_ApexPlanePoint[i] = onAxis[i];
    }
  }

  // The cavity's spheroid, A(s) = pi rs^2 (1 - (s - s0)^2 / rl^2) along the axis, fitted to the section areas
  // with its tip where the sections vanish: near a spheroid's tip the area is linear in s, so the tip is where
  // the two most apical sections extrapolate to zero (within one and a half slices beyond the last).
  std::vector<std::pair<double, double>> profile; // (s, area across the axis)
  for (size_t i = 0; i < centroids.size(); ++i)
  {
    profile.emplace_back((centroids[i] - centre).dot(axis), areas[i] * std::abs(axis.dot(baseDirection)));
  }
  std::sort(profile.begin(), profile.end());
  const double step = sz * std::abs(axis.dot(baseDirection));
  double       tip = profile.front().first - 0.5 * step;
  if (profile.size() >= 2 && profile[1].second > profile[0].second)
  {
    const double slope = (profile[1].second - profile[0].second) / (profile[1].first - profile[0].first);
    tip =
      std::max(profile[0].first - 1.5 * step, std::min(profile[0].first, profile[0].first - profile[0].second / slope));
  }
  const double sBase =
    (Eigen::Vector3d(
       physical(0, 0, m_BasalSlice)[0], physical(0, 0, m_BasalSlice)[1], physical(0, 0, m_BasalSlice)[2]) -
     centre)
      .dot(axis) +
    0.5 * step;
  const double length = std::max(step, sBase - tip);
  // For each centre s0 (from a third to the full length above the tip) the best rs^2 is linear least squares;
  // keep the s0 of least residual.
  double best = std::numeric_limits<double>::max(), s0 = tip + 0.6 * length, peak = 0.0;
  for (int i = 0; i <= 200; ++i)
  {
    const double        c = tip + (0.33 + 0.67 * i / 200.0) * length, rl = c - tip;
    double              sgg = 0, sag = 0;
    std::vector<double> g(profile.size());
    for (size_t k = 0; k < profile.size(); ++k)
    {
      g[k] = std::max(0.0, 1.0 - (profile[k].first - c) * (profile[k].first - c) / (rl * rl));
      sgg += g[k] * g[k];
      sag += profile[k].second * g[k];
    }
    if (!(sgg > 0))
    {
      continue;
    }
    const double amplitude = sag / sgg;
    double       residual = 0;
    for (size_t k = 0; k < profile.size(); ++k)
    {
      residual += (profile[k].second - amplitude * g[k]) * (profile[k].second - amplitude * g[k]);
    }
    if (residual < best)
    {
      best = residual;
      s0 = c;
      peak = amplitude;
    }
  }
  const double maxArea = std::max_element(profile.begin(), profile.end(), [](const auto & a, const auto & b) {
                           return a.second < b.second;
                         })->second;
  m_EndocardialRadius = std::sqrt(std::max(peak, maxArea) / Pi);
  m_EndocardialLongRadius = s0 - tip;
  m_SpheroidCentreOffset = s0;
  // The model's base: the basal edge of the most basal slice with cavity at end-diastole (refined below).
  m_BaseHeight = std::min(0.9 * m_EndocardialLongRadius, std::max(0.1 * m_EndocardialLongRadius, sBase - s0));

  // Wall thickness: along rays from the cavity's centroid in the middle slices, the run of myocardial values
  // beyond the cavity.
  {
    std::vector<double> runs;
    const double        low = bright ? 0.5 * m_MyocardiumIntensity : 0.5 * (m_MyocardiumIntensity + m_BloodIntensity);
    const double        high =
      bright ? 0.5 * (m_MyocardiumIntensity + m_BloodIntensity) : 1.5 * m_MyocardiumIntensity - 0.5 * m_BloodIntensity;
    const int third = (lvLast - lvFirst + 1) / 3;
    for (int k = lvFirst + third; k <= lvLast - third; ++k)
    {
      const Shape shape = Measure(cavity[k], sx, sy);
      if (shape.Area == 0)
      {
        continue;
      }
      const auto values = crop(frameValues(edFrame, k), 0, false);
      for (int r = 0; r < 36; ++r)
      {
        const double angle = 2.0 * Pi * r / 36, cx = std::cos(angle) / sx, cy = std::sin(angle) / sy;
        double       d = 0.0, start = -1.0;
        for (; d < 80.0; d += 0.5)
        {
          const long x = std::lround(shape.X + d * cx), y = std::lround(shape.Y + d * cy);
          if (x < 0 || y < 0 || x >= static_cast<long>(W) || y >= static_cast<long>(H))
          {
            break;
          }
          const double v = values[static_cast<size_t>(y) * W + x];
          if (start < 0.0)
          {
            if (!cavity[k](x, y))
            {
              start = d;
            }
          }
          else if (d - start > 1.0 && (v < low || v > high))
          {
            break;
          }
        }
        if (start >= 0.0 && d < 80.0)
        {
          runs.push_back(d - start);
        }
      }
    }
    // The measurement's range; a median at either end is a measurement that failed (the SPECT phantom at 2.25 mm
    // voxels: its runs start in the blood, inside the outline held near the end-systolic cavity), and the start
    // model would carry it: said, not hidden.
    constexpr double thinnest = 4.0, thickest = 20.0;
    const double     median = runs.empty() ? 0.0 : Median(runs);
    m_WallThickness = runs.empty() ? 8.0 : std::min(thickest, std::max(thinnest, median));
    std::ostringstream text;
    if (runs.empty())
    {
      text << "no wall run was measured beyond the end-diastolic cavity; the start model's wall is the default 8 mm";
    }
    else if (median <= thinnest || median >= thickest)
    {
      text << "the wall measured beyond the end-diastolic cavity (median " << median << " mm over " << runs.size()
           << " rays) is at a bound of the measurement, " << m_WallThickness
           << " mm, which the start model takes: check the fitted wall";
    }
    m_WallWarning = text.str();
  }

  // Base planes per frame: the basal edge of the most basal slice holding cavity, moved by the partial volume of
  // the slice beyond (a base within a slice).
  std::vector<int> basalAt(T); // per frame, the most basal slice holding cavity
  for (unsigned int t = 0; t < T; ++t)
  {
    int kb = static_cast<int>(m_BasalSlice);
    while (kb != static_cast<int>(m_ApicalSlice) && area[kb][t] < 0.25 * area[kb][ed])
    {
      kb -= toBase;
    }
    basalAt[t] = kb;
  }
  // On dark-blood images what lies beyond the base is about as dark as the blood, so the core's partial volume
  // does not show the base; the bright myocardium, which ends there with the cavity, does. Its level is read on a
  // band of wall taken from a slice that the base never reaches (next to the lowest basal slice): there, the wall
  // that is myocardium at every phase (brighter than the slice's blood threshold in every frame) within half a
  // wall of the end-diastolic cavity. The same band on the slices towards the base reads their partial volume
  // without choosing, in them, the pixels that the base leaves last.
  std::vector<std::vector<double>> level = coreIntensity;
  SliceMask                        band; // none on bright blood
  if (!bright)
  {
    const int    lowest = toBase > 0 ? *std::min_element(basalAt.begin(), basalAt.end())
                                     : *std::max_element(basalAt.begin(), basalAt.end());
    const int    j = lowest != static_cast<int>(m_ApicalSlice) ? lowest - toBase : lowest;
    const double widest = *std::max_element(area[j].begin(), area[j].end());
    // The region is the cavity at its smallest (temporal maximum): grown to end-diastole's, then into the wall.
    const double grow =
      std::max(0.0, std::sqrt(widest / Pi) - std::sqrt(static_cast<double>(region[j].Count()) * sx * sy / Pi));
    const auto always = crop(minimum, static_cast<unsigned int>(j), true);
    band = Dilate(region[j], grow + 0.5 * m_WallThickness, sx, sy);
    for (size_t i = 0; i < always.size(); ++i)
    {
      band.M[i] = band.M[i] && always[i] > threshold[j];
    }
  }
  // Where no pixel is myocardium at every phase (SPECT's 4.5 mm pixels mix the moving wall with blood), the core's
  // level is kept.
  const bool   fromWall = band.Count() > 0;
  const double insideLevel = fromWall ? m_MyocardiumIntensity : m_BloodIntensity; // of a slice past the stack's end
  if (fromWall)
  {
    for (unsigned int t = 0; t < T; ++t)
    {
      const auto frame = SequenceFrameExtractor<SequenceType>::Extract(m_Sequence, t);
      for (unsigned int k = 0; k < S; ++k)
      {
        level[k][t] = MaskedMean(crop(frameValues(frame, k), 0, false), band);
      }
    }
  }
  m_BasePlanePoints.assign(T, PointType());
  const Shape mid = Measure(cavity[centreSlice], sx, sy);
  for (unsigned int t = 0; t < T; ++t)
  {
    const int  kb = basalAt[t];
    double     position = kb + 0.5 * toBase; // slice-index coordinate of the plane
    const int  beyond = kb + toBase;
    const int  inner = kb - toBase;
    const bool inside = beyond >= 0 && beyond < static_cast<int>(S);
    // In phase with the ventricle: more blood there when the ventricle is fuller (atria fill out of phase). The
    // myocardium's band is not asked: its slices towards the base hold some of the wider end-diastolic cavity, so
    // its level there need not follow the volume, and an atrium's thin wall adds little.
    const double blood = inner >= 0 && inner < static_cast<int>(S) ? level[inner][ed] : insideLevel;
    const bool   inPhase = inside && (fromWall || Correlation(level[beyond], m_BloodVolumeCurve) *
                                                    (blood >= level[beyond][m_EndSystolicFrame] ? 1.0 : -1.0) >
                                                  0.3);
    if (inPhase)
    {
      // Level of what lies beyond the base: the value of the slice beyond (or the one after) that is farthest
      // from the inner slice's, over the cycle (when the base has left that slice).
      const double full = inner >= 0 && inner < static_cast<int>(S) ? level[inner][t] : insideLevel;
      double       outside = full;
      for (const int k : { beyond, beyond + toBase })
      {
        if (k >= 0 && k < static_cast<int>(S))
        {
          for (const double v : level[k])
          {
            if (std::abs(v - full) > std::abs(outside - full))
            {
              outside = v;
            }
          }
        }
      }
      const double contrast = full - outside;
      if (std::abs(contrast) > 0.3 * std::abs(m_BloodIntensity - m_MyocardiumIntensity))
      {
        const auto fraction = [&](int k) { return std::min(1.0, std::max(0.0, (level[k][t] - outside) / contrast)); };
        position = kb - 0.5 * toBase + toBase * (fraction(kb) + fraction(beyond));
      }
    }
    m_BasePlanePoints[t] = physical(mid.X, mid.Y, position);
  }
  {
    const double sPlane =
      (Eigen::Vector3d(m_BasePlanePoints[ed][0], m_BasePlanePoints[ed][1], m_BasePlanePoints[ed][2]) - centre)
        .dot(baseDirection);
    m_BaseHeight =
      std::min(0.9 * m_EndocardialLongRadius, std::max(0.1 * m_EndocardialLongRadius, sPlane - m_SpheroidCentreOffset));
  }

  // The end-diastolic cavity on the sequence's grid.
  m_EndDiastolicMask = MaskType::New();
  typename MaskType::RegionType maskRegion;
  for (unsigned int i = 0; i < 3; ++i)
  {
    maskRegion.SetIndex(i, largest.GetIndex(i));
    maskRegion.SetSize(i, largest.GetSize(i));
  }
  m_EndDiastolicMask->SetRegions(maskRegion);
  m_EndDiastolicMask->SetSpacing(edFrame->GetSpacing());
  m_EndDiastolicMask->SetOrigin(edFrame->GetOrigin());
  m_EndDiastolicMask->SetDirection(edFrame->GetDirection());
  m_EndDiastolicMask->Allocate(true);
  unsigned char * mask = m_EndDiastolicMask->GetBufferPointer();
  for (int k = lvFirst; k <= lvLast; ++k)
  {
    for (unsigned int y = 0; y < H && cavity[k].W > 0; ++y)
      for (unsigned int x = 0; x < W; ++x)
        mask[k * sliceSize + (y + by0) * X + (x + bx0)] = cavity[k](x, y) ? 1 : 0;
  }
  m_Computed = true;

  // Near-isotropic volumes (SPECT, 3D cine) are not planned along the heart: analyse them again on a short-axis
  // grid along the axis found, as SPECT is reoriented clinically. (Thick slices are left as they are: resampling
  // across them would blur.)
  const double angle =
    std::acos(std::min(1.0, std::abs(axis.dot(Eigen::Vector3d(sliceNormal[0], sliceNormal[1], sliceNormal[2])))));
  if (m_Reorient && sz <= 1.5 * std::max(sx, sy) && angle > 10.0 * Pi / 180.0)
  {
    this->AnalyseReoriented();
  }
}

template <typename TSequence>
void
LeftVentricleInitializer<TSequence>::AnalyseReoriented()
{
  // The grid: in-plane spacing everywhere, third axis along the LV axis, covering the cavity and its wall with
  // 25 mm to spare (more towards the apex, which may lie beyond the cavity found).
  const double          h = std::min(m_Sequence->GetSpacing()[0], m_Sequence->GetSpacing()[1]);
  const Eigen::Vector3d axis(m_LongAxis[0], m_LongAxis[1], m_LongAxis[2]);
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  const double          radius = m_EndocardialRadius + m_WallThickness + 25.0;
  const double          below = m_EndocardialLongRadius - m_BaseHeight + m_WallThickness + 30.0;
  const double          above = 2.0 * m_BaseHeight + 25.0;
  const Eigen::Vector3d spheroidCentre =
    Eigen::Vector3d(m_Centre[0], m_Centre[1], m_Centre[2]) + m_SpheroidCentreOffset * axis;
  const unsigned int    nxy = static_cast<unsigned int>(std::ceil(2.0 * radius / h)) + 1;
  const unsigned int    nz = static_cast<unsigned int>(std::ceil((below + above) / h)) + 1;
  const unsigned int    T = static_cast<unsigned int>(m_Sequence->GetLargestPossibleRegion().GetSize(3));
  const Eigen::Vector3d origin =
    spheroidCentre - radius * e1 - radius * e2 - m_BaseHeight * axis - below * axis + m_BaseHeight * axis;
  auto                                 reoriented = SequenceType::New();
  typename SequenceType::SizeType      size = { { nxy, nxy, nz, T } };
  typename SequenceType::SpacingType   spacing;
  typename SequenceType::PointType     point;
  typename SequenceType::DirectionType direction;
  direction.SetIdentity();
  for (unsigned int i = 0; i < 3; ++i)
  {
    spacing[i] = h;
    point[i] = origin[i];
    direction(i, 0) = e1[i];
    direction(i, 1) = e2[i];
    direction(i, 2) = axis[i];
  }
  spacing[3] = m_Sequence->GetSpacing()[3];
  point[3] = m_Sequence->GetOrigin()[3];
  reoriented->SetRegions(size);
  reoriented->SetSpacing(spacing);
  reoriented->SetOrigin(point);
  reoriented->SetDirection(direction);
  reoriented->Allocate(true);
  typename SequenceType::PixelType * out = reoriented->GetBufferPointer();
  for (unsigned int t = 0; t < T; ++t)
  {
    const auto frame = SequenceFrameExtractor<SequenceType>::Extract(m_Sequence, t);
    auto       interpolator = LinearInterpolateImageFunction<FrameType, double>::New();
    interpolator->SetInputImage(frame);
    for (unsigned int z = 0; z < nz; ++z)
      for (unsigned int y = 0; y < nxy; ++y)
        for (unsigned int x = 0; x < nxy; ++x)
        {
          const Eigen::Vector3d         q = origin + (x * h) * e1 + (y * h) * e2 + (z * h) * axis;
          typename FrameType::PointType p;
          p[0] = q[0];
          p[1] = q[1];
          p[2] = q[2];
          const size_t i = ((static_cast<size_t>(t) * nz + z) * nxy + y) * nxy + x;
          out[i] = interpolator->IsInsideBuffer(p)
                     ? static_cast<typename SequenceType::PixelType>(interpolator->Evaluate(p))
                     : typename SequenceType::PixelType{};
        }
  }
  auto nested = Self::New();
  nested->m_Reorient = false;
  nested->SetSequence(reoriented);
  nested->SetModality(m_Modality);
  nested->Compute();
  m_EndDiastolicFrame = nested->m_EndDiastolicFrame;
  m_EndSystolicFrame = nested->m_EndSystolicFrame;
  m_BloodVolumeCurve = nested->m_BloodVolumeCurve;
  m_ApicalSlice = nested->m_ApicalSlice;
  m_BasalSlice = nested->m_BasalSlice;
  m_Centre = nested->m_Centre;
  m_LongAxis = nested->m_LongAxis;
  m_EndocardialRadius = nested->m_EndocardialRadius;
  m_EndocardialLongRadius = nested->m_EndocardialLongRadius;
  m_BaseHeight = nested->m_BaseHeight;
  m_WallThickness = nested->m_WallThickness;
  m_WallWarning = nested->m_WallWarning;
  m_BloodIntensity = nested->m_BloodIntensity;
  m_MyocardiumIntensity = nested->m_MyocardiumIntensity;
  m_SpheroidCentreOffset = nested->m_SpheroidCentreOffset;
  m_BasePlanePoints = nested->m_BasePlanePoints;
  m_BasePlaneNormal = nested->m_BasePlaneNormal;
  m_ApexPlanePoint = nested->m_ApexPlanePoint;
  // The nested slices are not the sequence's: no per-slice correction (a near-isotropic volume has no stack shading).
  m_SliceIntensityScales.assign(m_Sequence->GetLargestPossibleRegion().GetSize(2), 1.0);
  // The cavity back on the sequence's grid (nearest voxel of the reoriented one).
  const MaskType * mask = nested->GetEndDiastolicMask();
  for (ImageRegionIteratorWithIndex<MaskType> it(m_EndDiastolicMask, m_EndDiastolicMask->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    typename MaskType::PointType p;
    m_EndDiastolicMask->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    typename MaskType::IndexType index;
    it.Set(mask->TransformPhysicalPointToIndex(p, index) ? mask->GetPixel(index) : 0);
  }
}

template <typename TSequence>
void
LeftVentricleInitializer<TSequence>::ConfigureModelSource(LeftVentricleModelSource * source) const
{
  if (!m_Computed)
  {
    itkExceptionMacro("Compute() first");
  }
  source->SetEndocardialShortRadius(m_EndocardialRadius);
  source->SetEndocardialLongRadius(m_EndocardialLongRadius);
  source->SetEpicardialShortRadius(m_EndocardialRadius + m_WallThickness);
  source->SetEpicardialLongRadius(m_EndocardialLongRadius + m_WallThickness);
  source->SetBaseHeight(m_BaseHeight);
}

template <typename TSequence>
auto
LeftVentricleInitializer<TSequence>::ComputeInitialTransform(const BiomechanicalModel * model) const ->
  typename TransformType::Pointer
{
  if (!m_Computed)
  {
    itkExceptionMacro("Compute() first");
  }
  // The model's own cavity axis and the point of it at the base plane; mapped onto the measured axis with the
  // model's base plane on the measured one (at end-diastole).
  const TetrahedralMeshTopology topology(model);
  const auto                    from = VentricularFunction::ComputeLongAxis(model, topology);
  const auto                    rim = VentricularFunction::BasalRimCentroid(model);
  const Eigen::Vector3d         a(from.Direction[0], from.Direction[1], from.Direction[2]);
  const Eigen::Vector3d         b(m_LongAxis[0], m_LongAxis[1], m_LongAxis[2]);
  // Anterior: the model's +y; the patient's anterior is -y in DICOM's LPS frame.
  Eigen::Vector3d modelAnterior = Eigen::Vector3d::UnitY() - a * a.y();
  Eigen::Vector3d imageAnterior = -Eigen::Vector3d::UnitY() - b * (-b.y());
  if (modelAnterior.norm() < 1e-6 || imageAnterior.norm() < 1e-6)
  {
    modelAnterior = a.unitOrthogonal();
    imageAnterior = b.unitOrthogonal();
  }
  modelAnterior.normalize();
  imageAnterior.normalize();
  Eigen::Matrix3d from3, to3;
  from3 << a, modelAnterior, a.cross(modelAnterior);
  to3 << b, imageAnterior, b.cross(imageAnterior);
  const Eigen::Matrix3d R = to3 * from3.transpose();
  // Base point: the model's rim centroid goes to the measured axis at the end-diastolic base plane.
  const Eigen::Vector3d rimPoint(rim[0], rim[1], rim[2]);
  const Eigen::Vector3d centre(m_Centre[0], m_Centre[1], m_Centre[2]);
  const Eigen::Vector3d normal(m_BasePlaneNormal[0], m_BasePlaneNormal[1], m_BasePlaneNormal[2]);
  const auto &          plane = m_BasePlanePoints[m_EndDiastolicFrame];
  const double          along = (Eigen::Vector3d(plane[0], plane[1], plane[2]) - centre).dot(normal) / b.dot(normal);
  const Eigen::Vector3d target = centre + along * b;
  const Eigen::Vector3d t = target - R * rimPoint;
  auto                  transform = TransformType::New();
  typename TransformType::MatrixType       matrix;
  typename TransformType::OutputVectorType offset;
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
    {
      matrix(i, j) = R(i, j);
    }
    offset[i] = t[i];
  }
  transform->SetMatrix(matrix);
  transform->SetOffset(offset);
  return transform;
}

template <typename TSequence>
template <typename TImage>
void
LeftVentricleInitializer<TSequence>::ConfigureBoundarySearch(BoundaryPointSearch<TImage> * search, double extent) const
{
  if (!m_Computed)
  {
    itkExceptionMacro("Compute() first");
  }
  using SearchType = BoundaryPointSearch<TImage>;
  typename SearchType::SurfaceParameters endo, epi;
  const double                           blood = m_BloodIntensity, myocardium = m_MyocardiumIntensity;
  const double                           contrast = std::abs(blood - myocardium);
  // An edge of this contrast, blurred over about two pixels, has a gradient of about contrast / (2.5 spacing);
  // a quarter of that is the threshold, which noise of a tenth of the contrast does not reach once smoothed.
  const double spacing = std::max(m_Sequence->GetSpacing()[0], m_Sequence->GetSpacing()[1]);
  const double gradient = 0.25 * contrast / (2.5 * spacing);
  endo.Extent = epi.Extent = extent;
  endo.GradientThreshold = gradient;
  epi.GradientThreshold = 0.5 * gradient;
  if (m_Modality == ModalityType::BrightBloodMR)
  {
    // Myocardium (dark) on the model's side; blood beyond the endocardium, fat or lung beyond the epicardium.
    endo.GradientSign = +1;
    epi.GradientSign = 0;
    endo.InsideMinimum = epi.InsideMinimum = 0.4 * myocardium;
    endo.InsideMaximum = epi.InsideMaximum = 0.5 * (blood + myocardium);
  }
  else
  {
    // Myocardium bright, blood dark (black-blood MR, SPECT).
    endo.GradientSign = -1;
    epi.GradientSign = m_Modality == ModalityType::SPECT ? -1 : 0;
    endo.InsideMinimum = epi.InsideMinimum = 0.5 * (blood + myocardium);
    endo.InsideMaximum = epi.InsideMaximum = myocardium + contrast;
  }
  // A match leaves at least a pixel of myocardium before the wall's other side: no thinner wall shows as a dark
  // (or bright) band between its two edges, and without it the endocardium takes the outer edge of epicardial fat.
  search->SetMinimumWallThickness(spacing);
  search->SetSurfaceParameters(SearchType::SurfaceClass::EndocardiumLV, endo);
  search->SetSurfaceParameters(SearchType::SurfaceClass::Epicardium, epi);
}

template <typename TSequence>
void
LeftVentricleInitializer<TSequence>::PrintSelf(std::ostream & os, Indent indent) const
{
  using namespace print_helper;
  Superclass::PrintSelf(os, indent);
  os << indent << "Modality: " << m_Modality << std::endl;
  if (!m_Computed)
  {
    os << indent << "(not computed)" << std::endl;
    return;
  }
  os << indent << "ED frame: " << m_EndDiastolicFrame << ", ES frame: " << m_EndSystolicFrame << std::endl;
  os << indent << "Slices: apical " << m_ApicalSlice << ", basal " << m_BasalSlice << std::endl;
  os << indent << "Planes: base normal " << m_BasePlaneNormal << ", apex bound at " << m_ApexPlanePoint << std::endl;
  os << indent << "SliceIntensityScales: " << m_SliceIntensityScales << std::endl;
  os << indent << "Centre: " << m_Centre << ", LongAxis: " << m_LongAxis << std::endl;
  os << indent << "Cavity: radius " << m_EndocardialRadius << " mm, long radius " << m_EndocardialLongRadius
     << " mm, base height " << m_BaseHeight << " mm, wall " << m_WallThickness << " mm" << std::endl;
  os << indent << "Levels: blood " << m_BloodIntensity << ", myocardium " << m_MyocardiumIntensity << std::endl;
  os << indent << "ModalityWarning: " << (m_ModalityWarning.empty() ? "(none)" : m_ModalityWarning) << std::endl;
  os << indent << "WallWarning: " << (m_WallWarning.empty() ? "(none)" : m_WallWarning) << std::endl;
}
} // namespace itk

#endif
