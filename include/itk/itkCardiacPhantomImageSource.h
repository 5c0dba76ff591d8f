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
#ifndef itkCardiacPhantomImageSource_h
#define itkCardiacPhantomImageSource_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkCardiacPhantom.h"
#include "itkImageSource.h"

#include <array>
#include <ostream>

namespace itk
{
/** \class CardiacPhantomImageSourceEnums
 * \brief The enumerations of CardiacPhantomImageSource, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class CardiacPhantomImageSourceEnums
{
public:
  enum class Modality
  {
    BrightBloodMR,
    BlackBloodMR,
    SPECT,
    TissueLabels
  };
  enum class GridPreset
  {
    SPECT64,
    BlackBlood256x256x9,
    BFFE256x256x18
  };
  enum class Noise
  {
    None,
    Gaussian,
    Rician
  };
};
/** Prints the enumerator as itk::CardiacPhantomImageSourceEnums::Modality::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const CardiacPhantomImageSourceEnums::Modality value);
/** Prints the enumerator as itk::CardiacPhantomImageSourceEnums::GridPreset::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const CardiacPhantomImageSourceEnums::GridPreset value);
/** Prints the enumerator as itk::CardiacPhantomImageSourceEnums::Noise::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const CardiacPhantomImageSourceEnums::Noise value);

/** \class CardiacPhantomImageSource
 * \brief Renders a CardiacPhantom into a 3D frame (TOutputImage of dimension 3, at Phase) or a 4D sequence
 * (dimension 4: NumberOfFrames frames evenly spaced over the cycle, time spacing CycleDuration / frames ms),
 * as the cardiac images of Sermesant et al. 2003, section 5: gated SPECT, black-blood MR, bright-blood
 * (balanced FFE) cine MR.
 *
 * Modality: BrightBloodMR (blood bright, myocardium dark grey), BlackBloodMR (myocardium bright, blood dark),
 * SPECT (myocardium bright, blood dark, right ventricle not visible, no chest wall contrast) or TissueLabels
 * (the CardiacPhantom::Tissue value of each voxel centre; no noise, shading or averaging).
 *
 * Grid: Size, Spacing, Origin and Direction of the 3D part, or a preset (SetGridPreset) that also sets the
 * modality and number of frames of the paper's sequences, placed around the phantom with slices almost
 * perpendicular to its long axis (oblique to the world axes, the heart off the grid centre):
 * SPECT64 (8 x 64^3 at 4.5 mm, axis-aligned), BlackBlood256x256x9 (5 frames, 1.2 x 1.2 x 10 mm) and
 * BFFE256x256x18 (15 frames, 1.3 x 1.3 x 6 mm).
 *
 * Realism: partial volume by averaging Supersampling^3 samples per voxel; Gaussian or Rician noise with
 * standard deviation (brightest LV tissue intensity) / SNR; long-axis intensity shading (apex brighter by
 * ShadingAmplitude / 2, base darker by as much, as the paper's MR sequences); papillary muscles, a right
 * ventricle and a chest wall from the phantom. Noise comes from a hash of (Seed, voxel index), so the output
 * is deterministic for a seed and identical whatever the threading or streaming.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TOutputImage>
class ITK_TEMPLATE_EXPORT CardiacPhantomImageSource : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CardiacPhantomImageSource);

  using Self = CardiacPhantomImageSource;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CardiacPhantomImageSource, ImageSource);

  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;
  static_assert(ImageDimension == 3 || ImageDimension == 4, "a 3D frame or a 4D sequence");
  using OutputImageType = TOutputImage;
  using OutputRegionType = typename TOutputImage::RegionType;
  using PixelType = typename TOutputImage::PixelType;
  using SizeType3 = Size<3>;
  using SpacingType3 = Vector<double, 3>;
  using PointType3 = Point<double, 3>;
  using DirectionType3 = Matrix<double, 3, 3>;

  using ModalityType = CardiacPhantomImageSourceEnums::Modality;
  using GridPresetType = CardiacPhantomImageSourceEnums::GridPreset;
  using NoiseType = CardiacPhantomImageSourceEnums::Noise;

  /** The phantom rendered (a default one is created; modify it or set another). */
  itkSetObjectMacro(Phantom, CardiacPhantom);
  itkGetModifiableObjectMacro(Phantom, CardiacPhantom);

  /** The filter's own time and that of the objects it owns or was given (the phantom), so that changing one of
   * them through its accessor re-runs the filter. */
  ModifiedTimeType
  GetMTime() const override;

  itkSetEnumMacro(Modality, ModalityType);
  itkGetEnumMacro(Modality, ModalityType);
  itkSetMacro(Size, SizeType3);
  itkGetConstMacro(Size, SizeType3);
  itkSetMacro(Spacing, SpacingType3);
  itkGetConstMacro(Spacing, SpacingType3);
  itkSetMacro(Origin, PointType3);
  itkGetConstMacro(Origin, PointType3);
  itkSetMacro(Direction, DirectionType3);
  itkGetConstMacro(Direction, DirectionType3);
  /** Cycle phase in [0, 1) of a 3D frame (0: end-diastole). */
  itkSetMacro(Phase, double);
  itkGetConstMacro(Phase, double);
  /** Frames of a 4D sequence. */
  itkSetMacro(NumberOfFrames, unsigned int);
  itkGetConstMacro(NumberOfFrames, unsigned int);
  /** Samples per voxel and axis for partial-volume averaging (1: voxel centres). */
  itkSetMacro(Supersampling, unsigned int);
  itkGetConstMacro(Supersampling, unsigned int);
  itkSetEnumMacro(Noise, NoiseType);
  itkGetEnumMacro(Noise, NoiseType);
  itkSetMacro(SignalToNoiseRatio, double);
  itkGetConstMacro(SignalToNoiseRatio, double);
  itkSetMacro(ShadingAmplitude, double);
  itkGetConstMacro(ShadingAmplitude, double);
  itkSetMacro(Seed, uint64_t);
  itkGetConstMacro(Seed, uint64_t);

  /** Sets grid, modality and number of frames of one of the paper's sequences (see the class comment). */
  void
  SetGridPreset(GridPresetType preset);

  /** Change the grid size keeping the grid's centre where it is (e.g. to crop a preset around the heart). */
  void
  SetSizeKeepingCentre(const SizeType3 & size);

  /** Phase of frame f of a 4D sequence: f / NumberOfFrames. */
  double
  GetFramePhase(unsigned int frame) const
  {
    return static_cast<double>(frame) / m_NumberOfFrames;
  }

  /** Intensity of a tissue in the current modality (before shading and noise). */
  double
  GetTissueIntensity(CardiacPhantom::Tissue tissue) const;

protected:
  CardiacPhantomImageSource();
  ~CardiacPhantomImageSource() override = default;
  void
  GenerateOutputInformation() override;
  void
  BeforeThreadedGenerateData() override;
  void
  DynamicThreadedGenerateData(const OutputRegionType & region) override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  CardiacPhantom::Pointer m_Phantom;
  ModalityType            m_Modality{ ModalityType::BrightBloodMR };
  SizeType3               m_Size;
  SpacingType3            m_Spacing;
  PointType3              m_Origin;
  DirectionType3          m_Direction;
  double                  m_Phase{ 0.0 };
  unsigned int            m_NumberOfFrames{ 15 };
  unsigned int            m_Supersampling{ 2 };
  NoiseType               m_Noise{ NoiseType::None };
  double                  m_SignalToNoiseRatio{ 20.0 };
  double                  m_ShadingAmplitude{ 0.0 };
  uint64_t                m_Seed{ 2003 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCardiacPhantomImageSource.hxx"
#endif

#endif
