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
#ifndef itkLeftVentricleInitializer_h
#define itkLeftVentricleInitializer_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkAffineTransform.h"
#include "itkBiomechanicalModel.h"
#include "itkBoundaryPointSearch.h"
#include "itkImage.h"
#include "itkLeftVentricleModelSource.h"
#include "itkObject.h"

#include <ostream>
#include <string>
#include <vector>

namespace itk
{
/** \class LeftVentricleInitializerEnums
 * \brief The enumerations of LeftVentricleInitializer, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class LeftVentricleInitializerEnums
{
public:
  enum class Modality
  {
    BrightBloodMR,
    BlackBloodMR,
    SPECT
  };
};
/** Prints the enumerator as itk::LeftVentricleInitializerEnums::Modality::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const LeftVentricleInitializerEnums::Modality value);

/** \class LeftVentricleInitializer
 * \brief Finds the left ventricle in a 4D cardiac sequence and sets up the fit of the generic model, with no
 * user input: the "initial alignment ... given by the correspondence of the image and model axes and a rough
 * superimposition of the ventricles" of Sermesant et al. 2003 (section 3.2), derived from the image.
 *
 * The sequence (3D + time, slices along the image's third axis, e.g. a short-axis cine stack) is read frame by
 * frame (SequenceFrameExtractor), twice, so a streaming upstream never holds it whole. Steps:
 * - the temporal mean and the amplitude of the first temporal harmonic of every voxel; the heart is where the
 *   harmonic is largest (the moving walls), and the search is limited to 70 mm around it in each slice;
 * - per slice of the mean image, the blood class (bright for BrightBloodMR; dark, the cavity inside the bright
 *   myocardium, for BlackBloodMR and SPECT) split by Otsu's threshold, opened, and labelled; the LV cavity is
 *   seeded in the middle half of the slices at the component that is round, convex and surrounded by
 *   myocardium and that a neighbouring slice continues with a component at least half as LV-like (a round blob
 *   one slice alone shows, such as a ventricle cut obliquely at the base, is not the LV's section), then followed
 *   through the slices by overlap (a component that merges with a neighbour is cut to the previous slice's
 *   cavity grown by 5 mm, and the cavity ends where it vanishes or is no longer surrounded by myocardium; on
 *   dark-blood images a ring that opens, as where an oblique slice leaves the LV through its base, gives the
 *   dark pixels within the previous cavity grown by 5 mm, if at least half surrounded by myocardium, and ends
 *   the run there); a bright-blood seed that is a ring around a dark core (more than a quarter of its filled
 *   area) is myocardium around dark blood: an error, as the modality does not fit the image;
 * - per frame, the blood area of each followed slice: the slices whose area varies in phase with the
 *   mid-ventricle's (correlation above 0.3) are the LV; atrial slices, which fill while the ventricle empties,
 *   are not. The blood volume curve gives the ED (largest) and ES (smallest) frames, and its ends the apical
 *   and basal slices; the base is the end with the larger sections (anatomical orientation as a tie-break);
 * - at ED, each slice's cavity at the half-way level between its blood and myocardium intensities (in bright
 *   blood after dividing by the blood pool's in-plane trend; dark blood lies near the noise floor, where such a
 *   trend is noise), from the middle LV slice outwards (so that which LV section seeded does not matter), apical
 *   sections kept within their basal neighbour grown by 3 mm (the cavity narrows to the apex), holes filled and the
 *   outline made star-shaped about its centroid: the centre (area-weighted centroid), the long axis (line through
 *   the slice centroids, apex to base), the intensity levels (median of the cavity cores; the mode of a 2-5 mm ring
 *   outside the cavity for the myocardium), the wall thickness (median run of myocardial intensity along rays in
 *   the mid slices), and the cavity's spheroid (the section areas fitted by pi rs^2 (1 - (s - s0)^2 / rl^2) along
 *   the axis);
 * - per frame, the base plane: the basal edge of the most basal slice that holds cavity, plus the partial
 *   volume of the next slice when it follows the ventricle's phase (a base moving within a slice), so that the
 *   model's basal rim stays where the image shows the base.
 *
 * Results are then turned into the fit's set-up: ConfigureModelSource (a generic model with the measured
 * cavity and wall), ComputeInitialTransform (the model's cavity axis and centre onto the measured ones),
 * ConfigureBoundarySearch (intensity ranges and gradient thresholds from the measured levels, per modality, and a
 * minimum wall of one in-plane pixel that matches may not cross).
 * Every value can be overridden by the caller. Errors (itk::ExceptionObject): no sequence, fewer than 3
 * frames or 2 slices, a sequence whose values are not finite, images missing (a frame blank on every slice, a
 * slice blank in every frame between slices that are not, an image blank between its two neighbours; blank slices
 * at the stack's ends are padding), no LV-like cavity in the middle slices, a bright-blood seed that is a ring
 * around a dark core.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TSequence>
class ITK_TEMPLATE_EXPORT LeftVentricleInitializer : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(LeftVentricleInitializer);

  using Self = LeftVentricleInitializer;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(LeftVentricleInitializer, Object);

  static_assert(TSequence::ImageDimension == 4, "LeftVentricleInitializer needs a 4D (3D + time) sequence");
  using SequenceType = TSequence;
  using FrameType = Image<typename TSequence::PixelType, 3>;
  using MaskType = Image<unsigned char, 3>;
  using PointType = Point<double, 3>;
  using VectorType = Vector<double, 3>;
  using TransformType = AffineTransform<double, 3>;

  using ModalityType = LeftVentricleInitializerEnums::Modality;

  void
  SetSequence(const SequenceType * sequence)
  {
    m_Sequence = sequence;
    this->Modified();
  }
  itkSetEnumMacro(Modality, ModalityType);
  itkGetEnumMacro(Modality, ModalityType);

  /** Runs the analysis (reads the sequence twice, frame by frame). */
  void
  Compute();

  /** Results. Frames and slices are 0-based indices of the sequence. */
  itkGetConstMacro(EndDiastolicFrame, unsigned int);
  itkGetConstMacro(EndSystolicFrame, unsigned int);
  /** Blood-pool volume of the LV slices per frame (mm^3): what ED and ES come from. */
  const std::vector<double> &
  GetBloodVolumeCurve() const
  {
    return m_BloodVolumeCurve;
  }
  /** Most apical and most basal slices that hold LV cavity at end-diastole. */
  itkGetConstMacro(ApicalSlice, unsigned int);
  itkGetConstMacro(BasalSlice, unsigned int);
  /** Centroid of the end-diastolic cavity and the long axis through it, unit, from apex to base. */
  itkGetConstReferenceMacro(Centre, PointType);
  itkGetConstReferenceMacro(LongAxis, VectorType);
  /** The cavity's spheroid at end-diastole: short radius, long radius, and the base plane's height above the
   * spheroid's centre (mm), as LeftVentricleModelSource takes them; its volume (mm^3). */
  itkGetConstMacro(EndocardialRadius, double);
  itkGetConstMacro(EndocardialLongRadius, double);
  itkGetConstMacro(BaseHeight, double);
  double
  GetCavityLength() const
  {
    return m_BaseHeight + m_EndocardialLongRadius;
  }
  double
  GetEndDiastolicVolume() const
  {
    return LeftVentricleModelSource::TruncatedSpheroidVolume(
      m_EndocardialRadius, m_EndocardialLongRadius, m_BaseHeight);
  }
  itkGetConstMacro(WallThickness, double);
  /** Empty, or why the wall thickness is not a measurement: no ray measured it, or its median lies at a bound of
   * the measurement (4 or 20 mm) and was clamped there, as on SPECT at 2.25 mm voxels, where the runs start in the
   * blood. */
  itkGetConstReferenceMacro(WallWarning, std::string);
  /** Empty, or why the voxels do not fit the modality: cine MR is acquired with in-plane pixels of 3 mm at most
   * (under 2 mm by the usual protocols), SPECT with voxels of 3-7 mm, so pixels coarser than 3.5 mm read as MR, or
   * finer than 2 mm read as SPECT, are probably the wrong modality. The image does not always tell: SPECT read as
   * bright blood seeds on the bright apical wall, without holes, and would be fitted inside out without a word. */
  itkGetConstReferenceMacro(ModalityWarning, std::string);
  /** Median intensities of the blood pool and of the myocardium at end-diastole. */
  itkGetConstMacro(BloodIntensity, double);
  itkGetConstMacro(MyocardiumIntensity, double);
  /** Per frame, a point of the base plane; the plane's unit normal, pointing from apex to base. The plane is the
   * basal edge of the most basal slice with cavity, moved into the slice beyond by its partial volume: the blood
   * pool's in bright blood, the myocardium's in dark blood (where what lies beyond the base is as dark as the
   * blood); whole slices when that cannot be read (SPECT's coarse pixels). */
  const std::vector<PointType> &
  GetBasePlanePoints() const
  {
    return m_BasePlanePoints;
  }
  itkGetConstReferenceMacro(BasePlaneNormal, VectorType);
  /** A point of the plane that bounds the cavity at the apex (normal: BasePlaneNormal), on the long axis: the
   * apical edge of the most apical slice that holds cavity at end-diastole, as the base plane is the basal edge
   * of the most basal one. */
  itkGetConstReferenceMacro(ApexPlanePoint, PointType);
  /** Per slice of the sequence (its third axis), the coil shading across the stack at end-diastole: the level of
   * the bright class (the blood pool for BrightBloodMR, the myocardium otherwise) in each slice with cavity, or,
   * for a slice more than 10 % off the trend of the others (ln(level) quadratic in the slice index, weighted by the
   * pixels measured; the partial-volume apex), the trend's; relative to the trend at the ventricle's middle. Dividing
   * each slice by its scale (SliceIntensityNormalizationImageFilter) gives every slice the levels
   * ConfigureBoundarySearch uses. Beyond the slices with cavity the scale stays at the end values; all 1 when the
   * sequence was analysed on a reoriented grid. */
  const std::vector<double> &
  GetSliceIntensityScales() const
  {
    return m_SliceIntensityScales;
  }
  /** The end-diastolic LV cavity (1) on the sequence's spatial grid. */
  itkGetConstObjectMacro(EndDiastolicMask, MaskType);

  /** A generic model with the measured cavity (radius, long radius, base height) and wall. */
  void
  ConfigureModelSource(LeftVentricleModelSource * source) const;
  /** The rigid transform that puts the model's cavity (its inertia axis and spheroid centre, from the model's
   * own geometry) onto the measured ones, the model's anterior (+y) towards the image's anterior (-y of the
   * patient's LPS frame, projected orthogonally to the axis). */
  typename TransformType::Pointer
  ComputeInitialTransform(const BiomechanicalModel * model) const;
  /** Endocardial and epicardial criteria from the measured levels (the modality sets the gradient signs), and the
   * search's MinimumWallThickness: the larger in-plane spacing. */
  template <typename TImage>
  void
  ConfigureBoundarySearch(BoundaryPointSearch<TImage> * search, double extent) const;

protected:
  LeftVentricleInitializer() = default;
  ~LeftVentricleInitializer() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** Compute() again on the sequence resampled to a short-axis grid along the axis found. */
  void
  AnalyseReoriented();

  typename SequenceType::ConstPointer m_Sequence;
  ModalityType                        m_Modality{ ModalityType::BrightBloodMR };
  unsigned int                        m_EndDiastolicFrame{ 0 };
  unsigned int                        m_EndSystolicFrame{ 0 };
  std::vector<double>                 m_BloodVolumeCurve;
  unsigned int                        m_ApicalSlice{ 0 };
  unsigned int                        m_BasalSlice{ 0 };
  PointType                           m_Centre;
  VectorType                          m_LongAxis;
  double                              m_EndocardialRadius{ 0.0 };
  double                              m_EndocardialLongRadius{ 0.0 };
  double                              m_BaseHeight{ 0.0 };
  double                              m_WallThickness{ 0.0 };
  std::string                         m_ModalityWarning;
  std::string                         m_WallWarning;
  double                              m_BloodIntensity{ 0.0 };
  double                              m_MyocardiumIntensity{ 0.0 };
  double                              m_SpheroidCentreOffset{ 0.0 }; // along the axis from m_Centre
  std::vector<PointType>              m_BasePlanePoints;
  VectorType                          m_BasePlaneNormal;
  PointType                           m_ApexPlanePoint;
  std::vector<double>                 m_SliceIntensityScales;
  typename MaskType::Pointer          m_EndDiastolicMask;
  bool                                m_Computed{ false };
  bool                                m_Reorient{ true };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkLeftVentricleInitializer.hxx"
#endif

#endif
