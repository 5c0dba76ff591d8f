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
#ifndef itkCardiacMotionAnalyzer_h
#define itkCardiacMotionAnalyzer_h

#include "itkLeftVentricleInitializer.h"
#include "itkLeftVentricleModelSource.h"
#include "itkMyocardialStrainFilter.h"
#include "itkSliceIntensityNormalizationImageFilter.h"
#include "itkTemporalMeshTracker.h"
#include "itkVentricularFunction.h"

#include <map>
#include <string>
#include <vector>

namespace itk
{
/** \class CardiacMotionAnalyzer
 * \brief The whole method of Sermesant et al. 2003 on a cine study: the LV found and the generic model set up
 * from the image (LeftVentricleInitializer), the start (end-diastolic) frame fitted (affine ICP, section 3.2,
 * then the tensor-mass deformable model, section 3.3), the cycle tracked (TemporalMeshTracker, section 5), and
 * cardiac function quantified (section 6): cavity volumes, EDV, ESV, SV, EF, myocardial mass, and strain relative
 * to end-diastole per tetrahedron, per AHA segment and globally (GLS, GCS, GRS).
 *
 * Initialize() runs the initialiser, evens out the slices' intensity levels (coil shading across the stack, from
 * the initialiser's per-slice levels, then the initialiser runs again on the corrected sequence), builds the
 * generic model with the measured cavity and wall, and configures
 * the tracker: the model's initial transform, the boundary criteria from the measured intensity levels, and
 * per-frame base planes, so that the basal rim stays at the most basal slice that holds LV cavity on both the
 * ICP and the local fit. The tracker runs its two passes at once (TemporalMeshTracker::ConcurrentPasses, on here:
 * the same results in less wall time). Between Initialize() and Track() every stage can be adjusted
 * (GetModifiableTracker, GetModifiableModelSource). Quantify() measures every frame. Compute() runs the three.
 *
 * Volumes: the cavity is the endocardium closed at its basal rim (section 6); it is also reported clipped to the
 * imaged slab (from half a slice below the first slice to half a slice above the last), and DiscSummationVolume
 * measures it as expert contours are measured, the fitted cavity's section on given slices times the slice
 * spacing.
 *
 * Warnings (GetWarnings) say when a stage stopped at its iteration cap, or a frame's blend was not used; from
 * Initialize() on, also when the voxels do not fit the modality (LeftVentricleInitializer::GetModalityWarning:
 * SPECT read as bright blood is otherwise fitted inside out without a word), and when the start model's wall is
 * not a measurement (LeftVentricleInitializer::GetWallWarning).
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TSequence>
class ITK_TEMPLATE_EXPORT CardiacMotionAnalyzer : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CardiacMotionAnalyzer);

  using Self = CardiacMotionAnalyzer;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CardiacMotionAnalyzer, Object);

  using SequenceType = TSequence;
  using InitializerType = LeftVentricleInitializer<TSequence>;
  using TrackerType = TemporalMeshTracker<TSequence>;
  using NormalizationType = SliceIntensityNormalizationImageFilter<TSequence>;
  using ModalityType = typename InitializerType::ModalityType;
  using ModelType = BiomechanicalModel;
  using StrainMeans = MyocardialStrainFilter::StrainMeans;

  void
  SetSequence(const SequenceType * sequence)
  {
    m_Sequence = sequence;
    this->Modified();
  }
  itkSetEnumMacro(Modality, ModalityType);
  itkGetEnumMacro(Modality, ModalityType);
  /** Search distance of the local fit along the normals, mm (default 10; the ICP searches twice as far). */
  itkSetMacro(SearchExtent, double);
  itkGetConstMacro(SearchExtent, double);
  /** The local fit drops an epicardial match that lies farther along the normal from its surface neighbours'
   * matches than this many image spacings along the normal (BoundaryPointSearch::SurfaceParameters::
   * NeighbourhoodTolerance; default 0: no check). Off by default: at 4 it holds an epicardial vertex that on one
   * noise draw of the bFFE phantom rose 7-11 mm off the epicardium (worst segment Err error 0.192 to 0.086), but on
   * the default phantom it leaves two fits at their step cap, where without it none is (see the README). */
  itkSetMacro(EpicardialNeighbourhoodTolerance, double);
  itkGetConstMacro(EpicardialNeighbourhoodTolerance, double);
  /** Bound the cavity's apex by the initialiser's apex plane (the apical edge of the most apical slice with
   * cavity; SymmetricAffineICPRegistration::SetApexPlane, TensorMassDeformableMeshFilter::SetApexPlane) in the
   * start-frame registration and in every fit (default on). Without it the apical vertices, which see no image
   * beyond the last slice, follow the affine stage's stretch: on Sunnybrook SCD0000201 the apex went a slice past
   * the image and the disc EDV and ESV were 258 and 201 mL (experts 242 and 180), 246 and 193 mL with it; the
   * volumes of SCD0000101, whose apex stays inside, are the same either way. MR only: in SPECT the blurred apical
   * wall hides the cavity's tip, the plane lies short of it, and the apex held there is compressed until the fit
   * diverges (the SPECT phantom, frame 1); the bound is then not set. Set by Initialize(). */
  itkSetMacro(HoldApex, bool);
  itkGetConstMacro(HoldApex, bool);
  itkBooleanMacro(HoldApex);
  /** Place the LV endocardium where it crosses thick slices (the apical cap) by the slices' partial volume
   * (BoundaryPointSearch::SurfaceParameters::SlabBeyondLevel, with the initialiser's blood and myocardium levels),
   * not only by the profiles' gradient, which across a 10 mm slab follows the cavity's widest section in it (default
   * off). Measured on the black-blood phantom (10 mm slices): EF 53.3 % (exact 54.3; 52.0 without), worst frame
   * volume 4.5 % (6.4), worst mean surface distance 0.72 mm (2.05). On both Sunnybrook patients (bright blood) the
   * study's levels do not hold at the apex and the fits got worse (SCD0000201's ED contour distance 2.78 mm against
   * 2.44), hence off; see the README. Set by Initialize(). */
  itkSetMacro(SlabPartialVolume, bool);
  itkGetConstMacro(SlabPartialVolume, bool);
  itkBooleanMacro(SlabPartialVolume);
  /** Let the local fit keep a vertex's match while its profile has moved by at most this much (mm), instead of
   * searching again at every step (TensorMassDeformableMeshFilter::SetMatchReuseDistance; default 0: every step).
   * At 0.05 mm (a tenth of the profile step) the tracking of the bFFE benchmark phantom searches about a third as
   * many vertices and takes a third less time, with its figures within their tests' bounds; on Sunnybrook
   * SCD0000201 14 of the 40 fits then run to their cap (9 without), hence off; see the README. Set by Initialize(). */
  itkSetMacro(MatchReuseDistance, double);
  itkGetConstMacro(MatchReuseDistance, double);
  /** Divide each slice by the initialiser's level for it before the fit (LeftVentricleInitializer::
   * GetSliceIntensityScales, SliceIntensityNormalizationImageFilter), so that the boundary criteria, measured once
   * for the heart, hold on every slice (default on). On Sunnybrook SCD0000201, whose blood pool is twice as bright
   * at the apex as at the base, the apical myocardium read as blood and the cavity grew onto the wall. */
  itkSetMacro(NormalizeSliceIntensities, bool);
  itkGetConstMacro(NormalizeSliceIntensities, bool);
  itkBooleanMacro(NormalizeSliceIntensities);
  /** Segment and global strains (GLS, GCS, GRS) as the strain of the mean local deformation gradient (on, the
   * default) or the mean of the per-tetrahedron strain (off); MyocardialStrainFilter::AverageDeformationGradient.
   * A fit that follows noisy edges ripples, and the mean of the strain then reads stretch where the wall
   * contracts: on Sunnybrook SCD0000201, GCS +1.9 % and GLS +6.4 % at ES with the mean of the strain. Used by
   * Quantify(). */
  itkSetMacro(AverageDeformationGradient, bool);
  itkGetConstMacro(AverageDeformationGradient, bool);
  itkBooleanMacro(AverageDeformationGradient);
  /** The scales the fit's sequence was divided by, one per slice (empty when not normalised); set by Initialize(). */
  const std::vector<double> &
  GetSliceIntensityScales() const
  {
    return m_Normalization->GetScales();
  }

  /** Optional: a model already fitted to the start frame (e.g. by hand or by DeformModel). Initialize() then
   * tracks from it as it is: no generic model, no start-frame fit. */
  void
  SetStartModel(const ModelType * model)
  {
    m_StartModel = model;
    this->Modified();
  }
  /** The start frame of the tracking, -1 (default): the end-diastolic frame found by the initialiser. */
  itkSetMacro(StartFrame, int);
  itkGetConstMacro(StartFrame, int);

  itkGetModifiableObjectMacro(Initializer, InitializerType);
  itkGetModifiableObjectMacro(ModelSource, LeftVentricleModelSource);
  itkGetModifiableObjectMacro(Tracker, TrackerType);

  void
  Initialize();
  void
  Track();
  void
  Quantify();
  void
  Compute()
  {
    this->Initialize();
    this->Track();
    this->Quantify();
  }

  /** After Quantify(): the model of frame t with the strain and stress arrays (relative to end-diastole). */
  const ModelType *
  GetModel(unsigned int frame) const;
  unsigned int
  GetNumberOfFrames() const
  {
    return static_cast<unsigned int>(m_Models.size());
  }
  /** Per frame (mm^3): the cavity closed at the basal rim, the same clipped to the imaged slab, the myocardium. */
  const std::vector<double> &
  GetCavityVolumes() const
  {
    return m_CavityVolumes;
  }
  const std::vector<double> &
  GetImagedCavityVolumes() const
  {
    return m_ImagedCavityVolumes;
  }
  const std::vector<double> &
  GetMyocardiumVolumes() const
  {
    return m_MyocardiumVolumes;
  }
  /** Frame times (ms from the sequence's time origin). */
  std::vector<double>
  GetFrameTimes() const;

  struct Summary
  {
    VentricularFunction::VolumeCurveSummary Closed;                       // from the cavity closed at the rim
    VentricularFunction::VolumeCurveSummary Imaged;                       // from the cavity within the imaged slab
    double                                  Mass{ 0 };                    // g, at end-diastole
    double                                  GLS{ 0 }, GCS{ 0 }, GRS{ 0 }; // percent, at end-systole
  };
  const Summary &
  GetSummary() const
  {
    return m_Summary;
  }
  /** Segment (RegionLabel) means of the strain components at frame t. */
  const std::map<int, StrainMeans> &
  GetSegmentStrains(unsigned int frame) const;
  const StrainMeans &
  GetGlobalStrain(unsigned int frame) const;
  /** The fitted cavity measured as disc summation: the sum over the given slices of the cavity's section by the
   * slice's plane, times the slice spacing (mm^3). */
  double
  DiscSummationVolume(unsigned int frame, const std::vector<unsigned int> & slices) const;
  /** The cavity's section by the plane of slice k of the sequence (mm^2): what an expert's contour on that slice
   * encloses, for a slice-by-slice comparison. A slice beyond the sequence's is an exception. */
  double
  SliceSectionArea(unsigned int frame, unsigned int slice) const;
  /** The sections by every slice of the sequence, in slice order (the program writes them in slices.csv). */
  std::vector<double>
  SliceSectionAreas(unsigned int frame) const;
  const std::vector<std::string> &
  GetWarnings() const
  {
    return m_Warnings;
  }

protected:
  CardiacMotionAnalyzer();
  ~CardiacMotionAnalyzer() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  void
  SlicePlane(unsigned int slice, Point<double, 3> & point, Vector<double, 3> & normal) const;
  void
  CheckSlice(unsigned int slice) const;
  /** The warnings from Initialize() on (the initializer's modality warning), which Track() adds to. */
  void
  StartWarnings();

  typename SequenceType::ConstPointer     m_Sequence;
  ModalityType                            m_Modality{ ModalityType::BrightBloodMR };
  double                                  m_SearchExtent{ 10.0 };
  double                                  m_EpicardialNeighbourhoodTolerance{ 0.0 };
  bool                                    m_HoldApex{ true };
  bool                                    m_SlabPartialVolume{ false };
  double                                  m_MatchReuseDistance{ 0.0 };
  bool                                    m_NormalizeSliceIntensities{ true };
  bool                                    m_AverageDeformationGradient{ true };
  ModelType::ConstPointer                 m_StartModel;
  int                                     m_StartFrame{ -1 };
  typename InitializerType::Pointer       m_Initializer;
  LeftVentricleModelSource::Pointer       m_ModelSource;
  typename TrackerType::Pointer           m_Tracker;
  typename NormalizationType::Pointer     m_Normalization;
  std::vector<ModelType::Pointer>         m_Models;
  std::vector<double>                     m_CavityVolumes;
  std::vector<double>                     m_ImagedCavityVolumes;
  std::vector<double>                     m_MyocardiumVolumes;
  std::vector<std::map<int, StrainMeans>> m_SegmentStrains;
  std::vector<StrainMeans>                m_GlobalStrains;
  Summary                                 m_Summary;
  std::vector<std::string>                m_Warnings;
  bool                                    m_Initialized{ false };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCardiacMotionAnalyzer.hxx"
#endif

#endif
