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
#ifndef itkSequenceFrameExtractor_h
#define itkSequenceFrameExtractor_h

#include "itkImage.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMacro.h"

namespace itk
{
/** \class SequenceFrameExtractor
 * \brief One 3D frame of a 4D sequence (3D + time, time along dimension 3), brought from upstream by a requested
 * region of one frame, as StreamingImageFilter brings pieces: a reader or source that can stream produces that
 * frame only. Shared by TemporalMeshTracker and LeftVentricleInitializer (Sermesant et al. 2003, section 5),
 * which go through a study frame by frame and never hold it whole.
 *
 * The frame keeps the sequence's spatial geometry (the 3x3 block of the direction, the spatial origin and
 * spacing). Errors: a frame beyond the sequence, a direction that couples time and space, an upstream that does
 * not deliver the requested frame.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TSequence>
class SequenceFrameExtractor
{
public:
  static_assert(TSequence::ImageDimension == 4, "a 4D (3D + time) sequence");
  using SequenceType = TSequence;
  using FrameType = Image<typename TSequence::PixelType, 3>;

  /** The region of frame t (the whole space, one time sample). */
  static typename SequenceType::RegionType
  FrameRegion(const SequenceType * sequence, unsigned int frame)
  {
    typename SequenceType::RegionType region = sequence->GetLargestPossibleRegion();
    if (frame >= region.GetSize(3))
    {
      itkGenericExceptionMacro("frame " << frame << " is beyond the sequence's " << region.GetSize(3) << " frames");
    }
    region.SetIndex(3, region.GetIndex(3) + static_cast<IndexValueType>(frame));
    region.SetSize(3, 1);
    return region;
  }

  /** Requests frame t from the sequence's upstream and copies it into a 3D image. */
  static typename FrameType::Pointer
  Extract(const SequenceType * input, unsigned int frame)
  {
    auto *     sequence = const_cast<SequenceType *>(input);
    const auto region = FrameRegion(sequence, frame);
    sequence->SetRequestedRegion(region);
    sequence->PropagateRequestedRegion();
    sequence->UpdateOutputData();
    if (!sequence->GetBufferedRegion().IsInside(region))
    {
      itkGenericExceptionMacro("frame " << frame << " is not available: buffered region "
                                        << sequence->GetBufferedRegion());
    }
    const auto & direction = sequence->GetDirection();
    for (unsigned int i = 0; i < 3; ++i)
    {
      if (direction(i, 3) != 0.0 || direction(3, i) != 0.0)
      {
        itkGenericExceptionMacro("the 4D image's direction couples time and space: " << direction);
      }
    }
    auto                              image = FrameType::New();
    typename FrameType::RegionType    frameRegion;
    typename FrameType::SpacingType   spacing;
    typename FrameType::PointType     origin;
    typename FrameType::DirectionType frameDirection;
    for (unsigned int i = 0; i < 3; ++i)
    {
      frameRegion.SetIndex(i, region.GetIndex(i));
      frameRegion.SetSize(i, region.GetSize(i));
      spacing[i] = sequence->GetSpacing()[i];
      origin[i] = sequence->GetOrigin()[i];
      for (unsigned int j = 0; j < 3; ++j)
      {
        frameDirection(i, j) = direction(i, j);
      }
    }
    image->SetRegions(frameRegion);
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirection(frameDirection);
    image->Allocate();
    // Both run x fastest, then y, z; the region has one time sample.
    ImageRegionConstIterator<SequenceType> in(sequence, region);
    ImageRegionIterator<FrameType>         out(image, frameRegion);
    for (; !in.IsAtEnd(); ++in, ++out)
    {
      out.Set(in.Get());
    }
    return image;
  }
};
} // namespace itk

#endif
