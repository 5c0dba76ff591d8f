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
#ifndef itkModelImageOverlap_h
#define itkModelImageOverlap_h

#include "itkBiomechanicalModel.h"
#include "itkContinuousIndex.h"
#include "itkImageRegionConstIterator.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace itk
{
/** \class ModelImageOverlap
 * \brief The checks a stage that reads an image at a model runs first: the model must overlap the image and
 * the image must hold finite values.
 *
 * A model entirely outside the image made the boundary search find nothing (a fit "converged" without moving)
 * and the image statistics quote the border voxel for every tetrahedron; an all-NaN image made every profile
 * NaN. Both are errors that say what was wrong, with the model's and the image's bounds in mm.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class ModelImageOverlap
{
public:
  /** Throws unless the bounding box of the model's vertices meets the image's buffered region (voxels as
   * their whole extent, centre +- half a voxel, in the image's own index space: oblique directions count). */
  template <typename TImage>
  static void
  Check(const BiomechanicalModel * model, const TImage * image, const std::string & who)
  {
    if (model == nullptr)
    {
      return;
    }
    std::vector<BiomechanicalModel::PointType> points;
    points.reserve(model->GetNumberOfPoints());
    for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
    {
      points.push_back(it.Value());
    }
    CheckPoints(points, image, who);
  }

  /** The same for points where the model is now (a fit's current positions). */
  template <typename TPoint, typename TImage>
  static void
  CheckPoints(const std::vector<TPoint> & points, const TImage * image, const std::string & who)
  {
    if (image == nullptr || points.empty())
    {
      return;
    }
    constexpr unsigned int D = TImage::ImageDimension;
    double                 low[D], high[D];
    double                 worldLow[3], worldHigh[3];
    for (unsigned int d = 0; d < D; ++d)
    {
      low[d] = std::numeric_limits<double>::infinity();
      high[d] = -low[d];
    }
    for (unsigned int d = 0; d < 3; ++d)
    {
      worldLow[d] = std::numeric_limits<double>::infinity();
      worldHigh[d] = -worldLow[d];
    }
    for (const TPoint & q : points)
    {
      typename TImage::PointType p;
      p.Fill(0.0);
      for (unsigned int d = 0; d < 3 && d < D; ++d)
      {
        p[d] = q[d];
      }
      for (unsigned int d = 0; d < 3; ++d)
      {
        worldLow[d] = std::min(worldLow[d], static_cast<double>(q[d]));
        worldHigh[d] = std::max(worldHigh[d], static_cast<double>(q[d]));
      }
      const auto c = image->template TransformPhysicalPointToContinuousIndex<double>(p);
      for (unsigned int d = 0; d < D; ++d)
      {
        low[d] = std::min(low[d], c[d]);
        high[d] = std::max(high[d], c[d]);
      }
    }
    const auto region = image->GetBufferedRegion();
    bool       overlaps = true;
    for (unsigned int d = 0; d < D; ++d)
    {
      const double first = static_cast<double>(region.GetIndex(d)) - 0.5;
      const double last =
        static_cast<double>(region.GetIndex(d) + static_cast<IndexValueType>(region.GetSize(d))) - 0.5;
      overlaps = overlaps && high[d] >= first && low[d] <= last;
    }
    if (!overlaps)
    {
      typename TImage::PointType a, b;
      image->TransformIndexToPhysicalPoint(region.GetIndex(), a);
      image->TransformIndexToPhysicalPoint(region.GetUpperIndex(), b);
      std::ostringstream text;
      text << who << ": the model (vertices from (" << worldLow[0] << ", " << worldLow[1] << ", " << worldLow[2]
           << ") to (" << worldHigh[0] << ", " << worldHigh[1] << ", " << worldHigh[2]
           << ") mm) lies entirely outside the image (voxel centres from " << a << " to " << b
           << " mm): wrong image, wrong model, or a model not yet placed in the image's space";
      itkGenericExceptionMacro(<< text.str());
    }
  }

  /** Throws if a scalar image holds no finite value at all (every pixel NaN or infinite). */
  template <typename TImage>
  static void
  CheckFinite(const TImage * image, const std::string & who)
  {
    CheckFiniteImpl(image, who, std::is_arithmetic<typename TImage::PixelType>());
  }

private:
  template <typename TImage>
  static void
  CheckFiniteImpl(const TImage * image, const std::string & who, std::true_type)
  {
    if (image == nullptr)
    {
      return;
    }
    for (ImageRegionConstIterator<TImage> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    {
      if (std::isfinite(static_cast<double>(it.Get())))
      {
        return;
      }
    }
    itkGenericExceptionMacro(<< who << ": the image holds no finite value (all "
                             << image->GetBufferedRegion().GetNumberOfPixels() << " pixels are NaN or infinite)");
  }
  template <typename TImage>
  static void
  CheckFiniteImpl(const TImage *, const std::string &, std::false_type)
  {}
};
} // namespace itk

#endif
