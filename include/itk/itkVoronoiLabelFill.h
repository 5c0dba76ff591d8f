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
#ifndef itkVoronoiLabelFill_h
#define itkVoronoiLabelFill_h

#include "itkImage.h"
#include "itkImageToImageFilter.h"

#include <cstdint>
#include <limits>

namespace itk
{
/** \class VoronoiLabelFill
 * \brief Gives every background voxel the label of the nearest labelled voxel, in exact physical
 * (spacing-aware) Euclidean distance: the discrete Voronoi diagram of the labels (Sermesant et al. 2003,
 * section 4.1.1).
 *
 * Before labels are read from an image into the model, every voxel must carry one, so that tetrahedra the
 * registration left slightly off the labelled region still get the nearest label. The fill is exact, not
 * Danielsson's vector-propagation approximation (which ITK's DanielssonDistanceMapImageFilter uses and
 * which can pick a farther seed): a separable exact Euclidean feature transform, one pass per axis, each
 * pass taking the lower envelope of parabolas along every line (Felzenszwalb and Huttenlocher, "Distance
 * transforms of sampled functions", Theory of Computing 8, 2012), carrying the nearest seed through the
 * passes as Maurer, Qi and Raghavan (IEEE TPAMI 25(2), 2003) do. Time and memory are linear in the number
 * of voxels; lines are processed in parallel with ITK's threader.
 *
 * Ties: when several seeds are at exactly the same distance, one of them is chosen deterministically by
 * the scan order (the same input gives the same output whatever the number of threads); the chosen label
 * is always one of those at the minimal distance.
 *
 * Options: a mask (voxels where the mask is zero keep their input value; seeds outside the mask still
 * count), a maximum distance (background voxels farther than it from every seed stay background), and a
 * second output, the distance map (distance in physical units to the nearest seed, 0 at seeds).
 *
 * The filter needs the whole input: it requests the largest possible region of its inputs and produces
 * the largest possible region of its outputs, so it composes correctly downstream of a streaming reader
 * and upstream of a StreamingImageFilter (which then receives the whole image at its first piece).
 *
 * Errors (itk::ExceptionObject): no labelled voxel at all, a non-positive or non-finite spacing, a mask whose
 * grid differs from the input's, a negative maximum distance.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TLabelImage, typename TMaskImage = Image<unsigned char, TLabelImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT VoronoiLabelFill : public ImageToImageFilter<TLabelImage, TLabelImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VoronoiLabelFill);

  using Self = VoronoiLabelFill;
  using Superclass = ImageToImageFilter<TLabelImage, TLabelImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(VoronoiLabelFill, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TLabelImage::ImageDimension;
  using LabelImageType = TLabelImage;
  using LabelType = typename TLabelImage::PixelType;
  using MaskImageType = TMaskImage;
  using DistanceImageType = Image<float, ImageDimension>;
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;

  /** Label value that means "no label" (default 0). */
  itkSetMacro(BackgroundValue, LabelType);
  itkGetConstMacro(BackgroundValue, LabelType);

  /** Background voxels farther than this (physical units) from every seed stay background. Default: no limit. */
  itkSetMacro(MaximumDistance, double);
  itkGetConstMacro(MaximumDistance, double);

  /** Optional mask: only voxels where it is non-zero are filled. */
  itkSetInputMacro(MaskImage, MaskImageType);
  itkGetInputMacro(MaskImage, MaskImageType);

  /** Second output: Euclidean distance (physical units) to the nearest seed; seeds have 0. Voxels beyond the
   * maximum distance hold the true distance all the same. */
  DistanceImageType *
  GetDistanceMap();

protected:
  VoronoiLabelFill();
  ~VoronoiLabelFill() override = default;

  using Superclass::MakeOutput;
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

  void
  GenerateInputRequestedRegion() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using FeatureType = uint32_t;
  static constexpr FeatureType   NoFeature = std::numeric_limits<FeatureType>::max();
  static constexpr SizeValueType BlockSize = 16;

  LabelType m_BackgroundValue{};
  double    m_MaximumDistance{ NumericTraits<double>::max() };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkVoronoiLabelFill.hxx"
#endif

#endif
