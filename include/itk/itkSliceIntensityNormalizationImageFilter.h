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
#ifndef itkSliceIntensityNormalizationImageFilter_h
#define itkSliceIntensityNormalizationImageFilter_h

#include "itkImageToImageFilter.h"

#include <vector>

namespace itk
{
/** \class SliceIntensityNormalizationImageFilter
 * \brief Divides every slice of an image by its own scale: out(i) = in(i) / Scales[i_d - start_d] along the slice
 * dimension d (default 2, the slices of a short-axis stack, for 3D and 3D + time images alike).
 *
 * The receive coils of cardiac MR make a short-axis stack up to twice as bright at one end as at the other (the
 * blood pool of the two Sunnybrook studies in ../shared: 166 to 358 along the stack). The boundary search
 * compares intensities with levels measured once for the whole heart (Sermesant et al. 2003, section 3.3.2: the
 * region criterion), so on the bright slices it took the myocardium for blood. LeftVentricleInitializer measures
 * each slice's level; this filter evens them out before the fit. It streams: each requested region is computed
 * from the same region of the input, so a tracker requesting one frame gets one frame.
 *
 * Errors (itk::ExceptionObject): a number of scales other than the number of slices, a scale that is not finite
 * and positive, a slice dimension beyond the image's.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT SliceIntensityNormalizationImageFilter : public ImageToImageFilter<TImage, TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SliceIntensityNormalizationImageFilter);

  using Self = SliceIntensityNormalizationImageFilter;
  using Superclass = ImageToImageFilter<TImage, TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(SliceIntensityNormalizationImageFilter, ImageToImageFilter);

  using ImageType = TImage;
  using RegionType = typename ImageType::RegionType;
  static constexpr unsigned int ImageDimension = TImage::ImageDimension;

  /** One scale per slice of the input's largest possible region, in slice order (default: none, which is an
   * error at update). */
  void
  SetScales(const std::vector<double> & scales)
  {
    if (scales != m_Scales)
    {
      m_Scales = scales;
      this->Modified();
    }
  }
  const std::vector<double> &
  GetScales() const
  {
    return m_Scales;
  }
  /** The dimension along which the slices lie (default 2). */
  itkSetMacro(SliceDimension, unsigned int);
  itkGetConstMacro(SliceDimension, unsigned int);

protected:
  SliceIntensityNormalizationImageFilter();
  ~SliceIntensityNormalizationImageFilter() override = default;
  void
  BeforeThreadedGenerateData() override;
  void
  DynamicThreadedGenerateData(const RegionType & region) override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::vector<double> m_Scales;
  unsigned int        m_SliceDimension{ 2 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkSliceIntensityNormalizationImageFilter.hxx"
#endif

#endif
