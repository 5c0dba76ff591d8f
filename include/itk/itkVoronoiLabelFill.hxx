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
#ifndef itkVoronoiLabelFill_hxx
#define itkVoronoiLabelFill_hxx

#include "itkVoronoiLabelFill.h"

#include "itkHugePageAdvice.h"
#include "itkImageScanlineConstIterator.h"
#include "itkImageScanlineIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkProgressReporter.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

namespace itk
{
// Out-of-class definitions: C++14 needs them where the constants are bound to references (std::min, vector).
template <typename TLabelImage, typename TMaskImage>
constexpr
  typename VoronoiLabelFill<TLabelImage, TMaskImage>::FeatureType VoronoiLabelFill<TLabelImage, TMaskImage>::NoFeature;
template <typename TLabelImage, typename TMaskImage>
constexpr SizeValueType VoronoiLabelFill<TLabelImage, TMaskImage>::BlockSize;

template <typename TLabelImage, typename TMaskImage>
VoronoiLabelFill<TLabelImage, TMaskImage>::VoronoiLabelFill()
{
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
  this->AddOptionalInputName("MaskImage");
}

template <typename TLabelImage, typename TMaskImage>
DataObject::Pointer
VoronoiLabelFill<TLabelImage, TMaskImage>::MakeOutput(DataObjectPointerArraySizeType idx)
{
  if (idx == 1)
  {
    return DistanceImageType::New().GetPointer();
  }
  return Superclass::MakeOutput(idx);
}

template <typename TLabelImage, typename TMaskImage>
auto
VoronoiLabelFill<TLabelImage, TMaskImage>::GetDistanceMap() -> DistanceImageType *
{
  return dynamic_cast<DistanceImageType *>(this->ProcessObject::GetOutput(1));
}

template <typename TLabelImage, typename TMaskImage>
void
VoronoiLabelFill<TLabelImage, TMaskImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The nearest seed of a voxel can be anywhere: the whole input is needed.
  if (auto * input = const_cast<LabelImageType *>(this->GetInput()))
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
  if (auto * mask = const_cast<MaskImageType *>(this->GetMaskImage()))
  {
    mask->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TLabelImage, typename TMaskImage>
void
VoronoiLabelFill<TLabelImage, TMaskImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

template <typename TLabelImage, typename TMaskImage>
void
VoronoiLabelFill<TLabelImage, TMaskImage>::GenerateData()
{
  const LabelImageType * input = this->GetInput();
  const MaskImageType *  mask = this->GetMaskImage();
  LabelImageType *       output = this->GetOutput();
  DistanceImageType *    distanceMap = this->GetDistanceMap();

  const auto region = input->GetLargestPossibleRegion();
  const auto size = region.GetSize();
  const auto spacing = input->GetSpacing();
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    if (!(spacing[d] > 0.0) || !std::isfinite(spacing[d]))
    {
      itkExceptionMacro("spacing along axis " << d << " is " << spacing[d] << "; it must be positive and finite");
    }
  }
  if (region.GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("the input label image is empty (size " << size << ")");
  }
  // The seeds are read by linear index over the whole grid, which the requested region asks for; an input
  // that was given with only part of its grid in memory (no source to regenerate it) cannot be filled.
  if (input->GetBufferedRegion() != region)
  {
    itkExceptionMacro("the input label image holds the region " << input->GetBufferedRegion()
                                                                << " in memory, not its whole grid " << region);
  }
  if (mask != nullptr && mask->GetLargestPossibleRegion() != region)
  {
    itkExceptionMacro("the mask's region " << mask->GetLargestPossibleRegion() << " differs from the input's "
                                           << region);
  }
  if (mask != nullptr && !mask->GetBufferedRegion().IsInside(region))
  {
    itkExceptionMacro("the mask holds the region " << mask->GetBufferedRegion() << " in memory, not the whole grid "
                                                   << region);
  }
  if (!(m_MaximumDistance >= 0.0))
  {
    itkExceptionMacro("the maximum distance is " << m_MaximumDistance << "; it must be non-negative");
  }

  const SizeValueType numberOfPixels = region.GetNumberOfPixels();
  if (numberOfPixels >= static_cast<SizeValueType>(std::numeric_limits<FeatureType>::max()))
  {
    itkExceptionMacro("the image has " << numberOfPixels << " voxels; at most "
                                       << std::numeric_limits<FeatureType>::max() - 1 << " are supported");
  }
  constexpr double    infinity = std::numeric_limits<double>::infinity();
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  // Contiguous ranges of voxels, several per work unit, for the passes that read or write every voxel once.
  const SizeValueType rangeLength =
    std::max<SizeValueType>(4096, numberOfPixels / (8 * this->GetNumberOfWorkUnits() + 1));
  const SizeValueType numberOfRanges = (numberOfPixels + rangeLength - 1) / rangeLength;
  // Per voxel: the nearest seed found so far (linear index; NoFeature for none) and its squared distance over
  // the axes processed so far. 32-bit features halve the memory traffic of the strided passes. Left
  // uninitialised here, advised to huge pages and filled by the threads: first touching some 200 MB (256^3) in
  // 4 KB pages, one thread at a time, took most of the filter's time.
  std::unique_ptr<FeatureType[]> featureBuffer(new FeatureType[numberOfPixels]);
  std::unique_ptr<double[]>      distanceBuffer(new double[numberOfPixels]);
  FeatureType * const            feature = featureBuffer.get();
  double * const                 distance2 = distanceBuffer.get();
  HugePageAdvice::Advise(feature, numberOfPixels * sizeof(FeatureType));
  HugePageAdvice::Advise(distance2, numberOfPixels * sizeof(double));
  const LabelType * labels = input->GetBufferPointer(); // buffered region == region (checked above)
  {
    std::atomic<SizeValueType> seeds{ 0 };
    threader->ParallelizeArray(
      0,
      numberOfRanges,
      [&](SizeValueType r) {
        SizeValueType found = 0;
        for (SizeValueType i = r * rangeLength; i < std::min(numberOfPixels, (r + 1) * rangeLength); ++i)
        {
          const bool seed = labels[i] != m_BackgroundValue;
          feature[i] = seed ? static_cast<FeatureType>(i) : NoFeature;
          distance2[i] = seed ? 0.0 : infinity;
          found += seed;
        }
        seeds += found;
      },
      nullptr);
    if (seeds == 0)
    {
      itkExceptionMacro("the label image has no labelled voxel: every voxel equals the background value "
                        << static_cast<typename NumericTraits<LabelType>::PrintType>(m_BackgroundValue));
    }
  }

  ProgressReporter progress(this, 0, ImageDimension);
  SizeValueType    stride = 1;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    const SizeValueType n = size[d];
    const SizeValueType numberOfLines = numberOfPixels / n;
    const double        w2 = spacing[d] * spacing[d];
    // Lines along axis d are gathered in blocks of up to BlockSize neighbours, which are adjacent in memory
    // when stride > 1, so that each cache line read serves the whole block.
    const SizeValueType blockSize = stride == 1 ? 1 : std::min<SizeValueType>(BlockSize, stride);
    // Line l along axis d starts at: (l mod stride) + (l / stride) * stride * n.
    const auto processLines = [&](SizeValueType first, SizeValueType last) {
      std::vector<double>        f(n * blockSize), z(n + 1), outDistance(n * blockSize);
      std::vector<FeatureType>   featureOfLine(n * blockSize), outFeature(n * blockSize);
      std::vector<SizeValueType> v(n);
      for (SizeValueType line = first; line < last;)
      {
        const SizeValueType start = (line % stride) + (line / stride) * stride * n;
        const SizeValueType count = std::min({ blockSize, last - line, stride - line % stride });
        for (SizeValueType q = 0; q < n; ++q)
        {
          const SizeValueType row = start + q * stride;
          for (SizeValueType b = 0; b < count; ++b)
          {
            f[b * n + q] = distance2[row + b];
            featureOfLine[b * n + q] = feature[row + b];
          }
        }
        for (SizeValueType b = 0; b < count; ++b)
        {
          const double *      fb = f.data() + b * n;
          const FeatureType * featureB = featureOfLine.data() + b * n;
          // Lower envelope of the parabolas y = f(q) + w2 (p - q)^2 of the positions that have a seed.
          long k = -1;
          for (SizeValueType q = 0; q < n; ++q)
          {
            if (featureB[q] == NoFeature)
            {
              continue;
            }
            const double qq = static_cast<double>(q);
            double       s = -infinity;
            while (k >= 0)
            {
              const double vq = static_cast<double>(v[k]);
              s = ((fb[q] + w2 * qq * qq) - (fb[v[k]] + w2 * vq * vq)) / (2.0 * w2 * (qq - vq));
              if (s <= z[k])
              {
                --k; // the new parabola is lower everywhere the top one was lowest
              }
              else
              {
                break;
              }
            }
            ++k;
            v[k] = q;
            z[k] = k == 0 ? -infinity : s;
          }
          if (k < 0)
          {
            std::copy_n(fb, n, outDistance.data() + b * n); // no seed reaches this line yet
            std::copy_n(featureB, n, outFeature.data() + b * n);
            continue;
          }
          z[k + 1] = infinity;
          long j = 0;
          for (SizeValueType p = 0; p < n; ++p)
          {
            const double pp = static_cast<double>(p);
            while (z[j + 1] < pp)
            {
              ++j;
            }
            const double dp = pp - static_cast<double>(v[j]);
            outDistance[b * n + p] = fb[v[j]] + w2 * dp * dp;
            outFeature[b * n + p] = featureB[v[j]];
          }
        }
        for (SizeValueType q = 0; q < n; ++q)
        {
          const SizeValueType row = start + q * stride;
          for (SizeValueType b = 0; b < count; ++b)
          {
            distance2[row + b] = outDistance[b * n + q];
            feature[row + b] = outFeature[b * n + q];
          }
        }
        line += count;
      }
    };
    const SizeValueType chunk =
      blockSize * std::max<SizeValueType>(1, numberOfLines / (blockSize * (8 * this->GetNumberOfWorkUnits() + 1)));
    const SizeValueType numberOfChunks = (numberOfLines + chunk - 1) / chunk;
    threader->ParallelizeArray(
      0,
      numberOfChunks,
      [&](SizeValueType c) { processLines(c * chunk, std::min(numberOfLines, (c + 1) * chunk)); },
      nullptr);
    stride *= n;
    progress.CompletedPixel();
  }

  this->AllocateOutputs(); // both outputs' requested regions are the whole grid (EnlargeOutputRequestedRegion)
  HugePageAdvice::Advise(output->GetBufferPointer(), numberOfPixels * sizeof(LabelType));
  HugePageAdvice::Advise(distanceMap->GetBufferPointer(), numberOfPixels * sizeof(float));
  const double maximum2 = m_MaximumDistance * m_MaximumDistance;
  // Written by the threads, line by line: the outputs are first touched in parallel too. A voxel's linear index
  // is its offset in the input's buffer, which holds exactly the region (checked above).
  threader->template ParallelizeImageRegion<ImageDimension>(
    region,
    [&](const typename LabelImageType::RegionType & piece) {
      ImageScanlineIterator<LabelImageType>     ot(output, piece);
      ImageScanlineIterator<DistanceImageType>  dt(distanceMap, piece);
      ImageScanlineConstIterator<MaskImageType> mt;
      if (mask != nullptr)
      {
        mt = ImageScanlineConstIterator<MaskImageType>(mask, piece);
      }
      while (!ot.IsAtEnd())
      {
        SizeValueType i = static_cast<SizeValueType>(input->ComputeOffset(ot.GetIndex()));
        for (; !ot.IsAtEndOfLine(); ++ot, ++dt, ++i)
        {
          bool fill = distance2[i] <= maximum2;
          if (mask != nullptr)
          {
            fill = fill && mt.Get() != NumericTraits<typename MaskImageType::PixelType>::ZeroValue();
            ++mt;
          }
          ot.Set(fill ? labels[feature[i]] : labels[i]);
          dt.Set(static_cast<float>(std::sqrt(distance2[i])));
        }
        ot.NextLine();
        dt.NextLine();
        if (mask != nullptr)
        {
          mt.NextLine();
        }
      }
    },
    nullptr);
}

template <typename TLabelImage, typename TMaskImage>
void
VoronoiLabelFill<TLabelImage, TMaskImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "BackgroundValue: " << static_cast<typename NumericTraits<LabelType>::PrintType>(m_BackgroundValue)
     << std::endl;
  os << indent << "MaximumDistance: " << m_MaximumDistance << std::endl;
}
} // namespace itk

#endif
