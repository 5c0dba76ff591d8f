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
#ifndef itkModelAndImageToModelFilter_h
#define itkModelAndImageToModelFilter_h

#include "itkBiomechanicalModel.h"
#include "itkMeshToMeshFilter.h"

namespace itk
{
/** \class ModelAndImageToModelFilter
 * \brief Base of the stages that read an image into a model (Sermesant et al. 2003, sections 3-4): the model is
 * input 0, the image the named input "Image", the output a model.
 *
 * It holds what those stages share, so that it is written once: the "Image" input (required unless a subclass
 * says otherwise) and the input model checked to be a BiomechanicalModel (a plain itk::Mesh is named in the
 * error rather than read as one). The image's whole largest region is requested, as ProcessObject does for
 * every input: the boundary search and the samplers need the image around every vertex, whichever region of
 * a downstream image is requested, and a mesh output has no region that would map to part of the image.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT ModelAndImageToModelFilter : public MeshToMeshFilter<BiomechanicalModel, BiomechanicalModel>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ModelAndImageToModelFilter);

  using Self = ModelAndImageToModelFilter;
  using Superclass = MeshToMeshFilter<BiomechanicalModel, BiomechanicalModel>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkTypeMacro(ModelAndImageToModelFilter, MeshToMeshFilter);

  static_assert(TImage::ImageDimension == 3, "the stages read 3D images");
  using ImageType = TImage;
  using ModelType = BiomechanicalModel;

  using Superclass::SetInput;
  /** The input model; an input that is not a BiomechanicalModel (e.g. a plain itk::Mesh given through
   * ProcessObject::SetInput) is an error that names the class and what it got. */
  const ModelType *
  GetInput() const;

  itkSetInputMacro(Image, ImageType);
  itkGetInputMacro(Image, ImageType);

protected:
  ModelAndImageToModelFilter();
  ~ModelAndImageToModelFilter() override = default;

  /** Whether the pipeline requires the "Image" input (default true; the deformable fit driven by fixed forces
   * needs none). */
  void
  SetImageRequired(bool required);

  /** The unit normal of a plane given by a point and a normal (the base and apex planes of the registration and
   * the fit; plane names it in the message); a non-finite point or normal, or a zero normal, is an error that
   * names both. */
  Vector<double, 3>
  CheckedUnitNormal(const char * plane, const Point<double, 3> & point, const Vector<double, 3> & normal) const;

  /** Checks the input model's class before MeshSource copies its information (which fails on a plain itk::Mesh
   * with a message that names neither the stage nor the class expected). */
  void
  GenerateOutputInformation() override;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkModelAndImageToModelFilter.hxx"
#endif

#endif
