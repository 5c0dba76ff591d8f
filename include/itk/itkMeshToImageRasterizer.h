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
#ifndef itkMeshToImageRasterizer_h
#define itkMeshToImageRasterizer_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkImageSource.h"
#include "itkTetrahedronRasterization.h"

#include <ostream>

namespace itk
{
/** \class MeshToImageRasterizerEnums
 * \brief The enumerations of MeshToImageRasterizer, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class MeshToImageRasterizerEnums
{
public:
  enum class OutputMode
  {
    TetrahedronId,
    CellValue,
    Coverage
  };
};
/** Prints the enumerator as itk::MeshToImageRasterizerEnums::OutputMode::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const MeshToImageRasterizerEnums::OutputMode value);

/** \class MeshToImageRasterizer
 * \brief Rasterizes a tetrahedral BiomechanicalModel onto an image grid: for every voxel, the tetrahedron
 * that contains its centre (Sermesant et al. 2003, section 4), or a value stored in the model painted into
 * the voxels (the inverse mapping of section 4: an image generated from the mesh), or the exact part of
 * each voxel covered by the mesh.
 *
 * Grid: copied from a reference image (SetReferenceImage: origin, spacing, direction cosines, largest
 * region) or set explicitly (Size, Spacing, Origin, Direction); oblique directions and anisotropic spacing
 * work, since rasterization happens in continuous-index space.
 *
 * Voxel v belongs to tetrahedron T when v's centre is inside T. The scanline of the paper (per z-plane of
 * voxel centres the cross-section polygon, per y-line the x-span, edge intersections updated incrementally)
 * finds the candidates, and an exact integer predicate with a half-open tie rule decides centres that lie on
 * a face, edge or vertex (see TetrahedronRasterization): every centre inside a conforming mesh is given to
 * exactly one tetrahedron, none outside the mesh to any. Vertices are snapped to 1/65536 voxel first.
 *
 * OutputMode:
 * - TetrahedronId (default): the tetrahedron's cell id; OutsideValue (default -1: use a signed pixel type)
 *   elsewhere;
 * - CellValue: component CellArrayComponent of the model's cell array CellArrayName (e.g. "RegionLabel");
 *   OutsideValue elsewhere;
 * - Coverage: the fraction of each voxel's volume inside the mesh, from exact tetrahedron-voxel intersection
 *   volumes (beyond the paper; cf. r3d, Powell and Abel 2015); 1 for a voxel fully inside, 0 outside.
 *
 * Threaded over the output region (DynamicThreadedGenerateData) and streamable: any requested region gives
 * exactly the voxels of the whole. A mesh partly or wholly outside the grid rasterizes what lies inside (wholly
 * outside: every voxel is OutsideValue, no error). Errors: no input, no cells, an inverted or zero-volume
 * tetrahedron or a non-finite coordinate (named), a non-positive spacing, a missing cell array, and what the
 * pixel type cannot hold: ids beyond its range, an OutsideValue that is also an id, cell values out of its
 * range (or fractional, for an integer type), coverage into an integer type.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TOutputImage>
class ITK_TEMPLATE_EXPORT MeshToImageRasterizer : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(MeshToImageRasterizer);

  using Self = MeshToImageRasterizer;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(MeshToImageRasterizer, ImageSource);

  static_assert(TOutputImage::ImageDimension == 3, "the rasterizer writes 3D images");
  using OutputImageType = TOutputImage;
  using OutputRegionType = typename TOutputImage::RegionType;
  using PixelType = typename TOutputImage::PixelType;
  using SizeType = typename TOutputImage::SizeType;
  using SpacingType = typename TOutputImage::SpacingType;
  using PointType = typename TOutputImage::PointType;
  using DirectionType = typename TOutputImage::DirectionType;
  using ModelType = BiomechanicalModel;

  using OutputModeType = MeshToImageRasterizerEnums::OutputMode;

  using Superclass::SetInput;
  void
  SetInput(const ModelType * model);
  const ModelType *
  GetInput() const;

  /** Take the output grid from this image (origin, spacing, direction, largest region): an optional named input
   * "ReferenceImage", so that its information comes through the pipeline (a reader need not be updated first) and a
   * change of it re-runs the rasterizer. Only the output's requested region of it is requested. */
  itkSetInputMacro(ReferenceImage, ImageBase<3>);
  itkGetInputMacro(ReferenceImage, ImageBase<3>);

  itkSetMacro(Size, SizeType);
  itkGetConstMacro(Size, SizeType);
  itkSetMacro(Spacing, SpacingType);
  itkGetConstMacro(Spacing, SpacingType);
  itkSetMacro(Origin, PointType);
  itkGetConstMacro(Origin, PointType);
  itkSetMacro(Direction, DirectionType);
  itkGetConstMacro(Direction, DirectionType);

  itkSetEnumMacro(OutputMode, OutputModeType);
  itkGetEnumMacro(OutputMode, OutputModeType);
  itkSetStringMacro(CellArrayName);
  itkGetStringMacro(CellArrayName);
  itkSetMacro(CellArrayComponent, unsigned int);
  itkGetConstMacro(CellArrayComponent, unsigned int);
  itkSetMacro(OutsideValue, PixelType);
  itkGetConstMacro(OutsideValue, PixelType);

protected:
  MeshToImageRasterizer();
  ~MeshToImageRasterizer() override = default;
  void
  GenerateOutputInformation() override;
  void
  GenerateInputRequestedRegion() override;
  void
  BeforeThreadedGenerateData() override;
  void
  DynamicThreadedGenerateData(const OutputRegionType & region) override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  SizeType                                           m_Size;
  SpacingType                                        m_Spacing;
  PointType                                          m_Origin;
  DirectionType                                      m_Direction;
  OutputModeType                                     m_OutputMode{ OutputModeType::TetrahedronId };
  std::string                                        m_CellArrayName;
  unsigned int                                       m_CellArrayComponent{ 0 };
  PixelType                                          m_OutsideValue;
  std::vector<TetrahedronRasterization::Tetrahedron> m_Tetrahedra;
  std::vector<std::vector<IdentifierType>>           m_Planes; // per z index: the tetrahedra spanning it
  std::vector<long long>                             m_FirstPlane;
  long long                                          m_PlaneOffset{ 0 };
  std::vector<double>                                m_CellValues;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkMeshToImageRasterizer.hxx"
#endif

#endif
