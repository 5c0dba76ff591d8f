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
#ifndef itkSliceIntensityNormalizationImageFilter_hxx
#define itkSliceIntensityNormalizationImageFilter_hxx

#include "itkSliceIntensityNormalizationImageFilter.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkPrintHelper.h"

#include <cmath>

namespace itk
{
template <typename TImage>
SliceIntensityNormalizationImageFilter<TImage>::SliceIntensityNormalizationImageFilter()
{
  this->DynamicMultiThreadingOn();
}

template <typename TImage>
void
SliceIntensityNormalizationImageFilter<TImage>::BeforeThreadedGenerateData()
{
  if (m_SliceDimension >= ImageDimension)
  {
    itkExceptionMacro("slice dimension " << m_SliceDimension << " is beyond the image's " << ImageDimension
                                         << " dimensions");
  }
  const auto slices = this->GetInput()->GetLargestPossibleRegion().GetSize(m_SliceDimension);
  if (m_Scales.size() != slices)
  {
    itkExceptionMacro(<< m_Scales.size() << " slice scales for an image of " << slices << " slices");
  }
  for (size_t k = 0; k < m_Scales.size(); ++k)
  {
    if (!(m_Scales[k] > 0.0) || !std::isfinite(m_Scales[k]))
    {
      itkExceptionMacro("the scale of slice " << k << " is " << m_Scales[k] << "; scales must be finite and positive");
    }
  }
}

template <typename TImage>
void
SliceIntensityNormalizationImageFilter<TImage>::DynamicThreadedGenerateData(const RegionType & region)
{
  const ImageType *                            input = this->GetInput();
  const IndexValueType                         start = input->GetLargestPossibleRegion().GetIndex(m_SliceDimension);
  ImageRegionConstIteratorWithIndex<ImageType> in(input, region);
  ImageRegionIterator<ImageType>               out(this->GetOutput(), region);
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    const double scale = m_Scales[static_cast<size_t>(in.GetIndex()[m_SliceDimension] - start)];
    out.Set(static_cast<typename ImageType::PixelType>(in.Get() / scale));
  }
}

template <typename TImage>
void
SliceIntensityNormalizationImageFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SliceDimension: " << m_SliceDimension << std::endl;
  using namespace print_helper;
  os << indent << "Scales: " << m_Scales << std::endl;
}
} // namespace itk

#endif
