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
#ifndef itkImageToModelDataFilter_h
#define itkImageToModelDataFilter_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkContinuousIndex.h"
#include "itkModelAndImageToModelFilter.h"

#include <ostream>

namespace itk
{
/** \class ImageToModelDataFilterEnums
 * \brief The enumerations of ImageToModelDataFilter, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class ImageToModelDataFilterEnums
{
public:
  enum class Statistic
  {
    Mean,
    Median,
    MajorityLabel,
    Count,
    PrincipalDirection,
    VertexLinear,
    VertexNearest
  };
};
/** Prints the enumerator as itk::ImageToModelDataFilterEnums::Statistic::Name (as ITK prints its enumerations).
 */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const ImageToModelDataFilterEnums::Statistic value);

/** \class ImageToModelDataFilter
 * \brief Image-to-mesh information assignment (Sermesant et al. 2003, section 4 and 4.1.2-4.1.3): reads an
 * image into a new per-tetrahedron or per-vertex array of the model.
 *
 * Per tetrahedron, from the voxels whose centres it contains (the rasterization of MeshToImageRasterizer,
 * same rule), or with VolumeWeighted from every voxel it overlaps weighted by the exact intersection volume:
 * - Mean: component-wise (weighted) mean;
 * - Median: the (weighted) lower median of a scalar image;
 * - MajorityLabel: the label with the most voxels (or volume), ties to the smallest label;
 * - Count: the number of voxel centres inside (an integer array; no fallback);
 * - PrincipalDirection: a sign-invariant mean direction for DTI (section 4.1.2): the unit principal
 *   eigenvector of the summed outer products v v^T of a 3-component vector image, or of the mean tensor of a
 *   6-component (SymmetricSecondRankTensor) or 9-component tensor image; its sign makes the largest component
 *   positive. Vectors and tensors are taken in physical coordinates.
 * A tetrahedron that contains no voxel centre (a small one in a coarse image) gets the value at its
 * barycentre: the nearest voxel for Median and MajorityLabel (a value the image holds, e.g. a label),
 * trilinear interpolation for Mean and PrincipalDirection, never an undefined value;
 * points outside the image take the nearest voxel on its border.
 *
 * Per vertex: VertexLinear (trilinear, for quantitative images) or VertexNearest (nearest voxel, for
 * labels), all components.
 *
 * The output is the input model (points and cells shared, arrays copied) with one more array, named
 * OutputArrayName (default by statistic: ImageMean, ImageMedian, ImageMajorityLabel, ImageVoxelCount,
 * FibreDirection, ImageValue). The image is needed whole (its largest region is requested). Threaded over
 * tetrahedra. Errors: no model or image, an empty image, no cells, inverted or degenerate tetrahedra, a
 * statistic that does not apply to the pixel type (Median or MajorityLabel of a multi-component image,
 * PrincipalDirection of anything but 3, 6 or 9 components).
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT ImageToModelDataFilter : public ModelAndImageToModelFilter<TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ImageToModelDataFilter);

  using Self = ImageToModelDataFilter;
  using Superclass = ModelAndImageToModelFilter<TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(ImageToModelDataFilter, ModelAndImageToModelFilter);

  using ImageType = TImage;
  using PixelType = typename TImage::PixelType;
  using ModelType = BiomechanicalModel;

  using StatisticType = ImageToModelDataFilterEnums::Statistic;

  itkSetEnumMacro(Statistic, StatisticType);
  itkGetEnumMacro(Statistic, StatisticType);
  itkSetMacro(VolumeWeighted, bool);
  itkGetConstMacro(VolumeWeighted, bool);
  itkBooleanMacro(VolumeWeighted);
  /** Name of the array written; empty for the statistic's default. */
  itkSetStringMacro(OutputArrayName);
  itkGetStringMacro(OutputArrayName);

  /** The array name that will be written. */
  std::string
  GetEffectiveOutputArrayName() const;

protected:
  ImageToModelDataFilter();
  ~ImageToModelDataFilter() override = default;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  unsigned int
  NumberOfComponents() const;
  /** Calls visit(index, weight) for the voxels of nearest-neighbour or trilinear interpolation at a
   * continuous index clamped to the image. */
  template <typename TVisitor>
  void
  ForEachInterpolationSample(const ContinuousIndex<double, 3> & index, bool nearest, TVisitor && visit) const;

  StatisticType m_Statistic{ StatisticType::Mean };
  bool          m_VolumeWeighted{ false };
  std::string   m_OutputArrayName;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkImageToModelDataFilter.hxx"
#endif

#endif
