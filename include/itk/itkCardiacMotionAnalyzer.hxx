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
#ifndef itkCardiacMotionAnalyzer_hxx
#define itkCardiacMotionAnalyzer_hxx

#include "itkCardiacMotionAnalyzer.h"

#include "itkPrintHelper.h"
#include "itkTetrahedralMeshTopology.h"

#include <algorithm>
#include <sstream>

namespace itk
{
template <typename TSequence>
CardiacMotionAnalyzer<TSequence>::CardiacMotionAnalyzer()
  : m_Initializer(InitializerType::New())
  , m_ModelSource(LeftVentricleModelSource::New())
  , m_Tracker(TrackerType::New())
  , m_Normalization(NormalizationType::New())
{
  // The two passes at once: the same results, the tracking 45 % faster on two cores.
  m_Tracker->ConcurrentPassesOn();
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::Initialize()
{
  if (!m_Sequence)
  {
    itkExceptionMacro("no sequence to analyse (SetSequence)");
  }
  if (!(m_SearchExtent > 0.0) || !std::isfinite(m_SearchExtent))
  {
    itkExceptionMacro("search extent " << m_SearchExtent << " mm must be positive");
  }
  if (!(m_EpicardialNeighbourhoodTolerance >= 0.0) || !std::isfinite(m_EpicardialNeighbourhoodTolerance))
  {
    itkExceptionMacro("epicardial neighbourhood tolerance " << m_EpicardialNeighbourhoodTolerance
                                                            << " must be non-negative and finite (spacings; 0: off)");
  }
  m_Initializer->SetSequence(m_Sequence);
  m_Initializer->SetModality(m_Modality);
  // Compute() brings the sequence's information up to date (its size may be unknown before, when streamed).
  m_Initializer->Compute();
  this->StartWarnings();
  // The fit reads the sequence through the slice normalisation, streamed frame by frame like the sequence itself.
  const SequenceType * analysed = m_Sequence;
  const auto &         scales = m_Initializer->GetSliceIntensityScales();
  m_Normalization->SetScales({});
  if (m_NormalizeSliceIntensities &&
      std::any_of(scales.begin(), scales.end(), [](double scale) { return scale != 1.0; }))
  {
    m_Normalization->SetInput(m_Sequence);
    m_Normalization->SetScales(scales);
    analysed = m_Normalization->GetOutput();
    // Measured again on the even slices: the levels the boundary criteria use are then every slice's.
    m_Initializer->SetSequence(analysed);
    m_Initializer->Compute();
    this->StartWarnings();
  }
  const unsigned int frames = static_cast<unsigned int>(m_Sequence->GetLargestPossibleRegion().GetSize(3));
  if (m_StartFrame >= static_cast<int>(frames))
  {
    itkExceptionMacro("start frame " << m_StartFrame << " is beyond the sequence's " << frames << " frames");
  }
  if (!m_StartModel)
  {
    m_Initializer->ConfigureModelSource(m_ModelSource);
    m_ModelSource->Update();
  }
  std::vector<typename TrackerType::Plane> planes(frames);
  for (unsigned int t = 0; t < frames; ++t)
  {
    planes[t].Point = m_Initializer->GetBasePlanePoints()[t];
    planes[t].Normal = m_Initializer->GetBasePlaneNormal();
  }
  m_Tracker->SetImage(analysed);
  m_Tracker->SetStartFrame(m_StartFrame >= 0 ? static_cast<unsigned int>(m_StartFrame)
                                             : m_Initializer->GetEndDiastolicFrame());
  if (m_StartModel)
  {
    m_Tracker->SetInput(m_StartModel);
    m_Tracker->SetInitialTransform(nullptr);
  }
  else
  {
    m_Tracker->SetInput(m_ModelSource->GetOutput());
    m_Tracker->SetInitialTransform(m_Initializer->ComputeInitialTransform(m_ModelSource->GetOutput()));
  }
  m_Tracker->SetBasePlanes(planes);
  auto * registration = m_Tracker->GetModifiableRegistration();
  m_Initializer->ConfigureBoundarySearch(registration->GetModifiableBoundarySearch(), 2.0 * m_SearchExtent);
  registration->SetMaximumIterationsPerStage(100);
  auto * deform = m_Tracker->GetModifiableDeformableFilter();
  m_Initializer->ConfigureBoundarySearch(deform->GetModifiableBoundarySearch(), m_SearchExtent);
  {
    using SurfaceClass = typename TrackerType::DeformableFilterType::SearchType::SurfaceClass;
    auto * search = deform->GetModifiableBoundarySearch();
    auto   epicardium = search->GetSurfaceParameters(SurfaceClass::Epicardium);
    epicardium.NeighbourhoodTolerance = m_EpicardialNeighbourhoodTolerance;
    search->SetSurfaceParameters(SurfaceClass::Epicardium, epicardium);
  }
  // Relative to the local stiffness: strong enough to follow the walls at cine MR's in-plane resolution
  // (1.5 mm or finer); on coarser grids a match is less certain, in proportion to the voxel, and weighs less
  // (on the 4.5 mm SPECT phantom 0.2 gives an EF 1.8 points high, 0.067 within 0.4).
  const double inPlane = std::min(m_Sequence->GetSpacing()[0], m_Sequence->GetSpacing()[1]);
  deform->SetExternalWeight(0.2 * std::min(1.0, 1.5 / inPlane));
  // A light damping with the quench settles the wall's sliding along itself, which the image forces (normal to
  // the walls) do not hold and a heavy damping (1) left short: on the phantom the mid-ventricle lagged 2-3 mm
  // behind the base's descent and the basal segments' end-systolic Err came out up to 0.18 high, 0.07 with it.
  // The window lets a shape whose noisy matches flip converge.
  deform->SetDamping(0.1);
  deform->VelocityQuenchOn();
  deform->SetConvergenceWindow(10);
  // Vertices whose match flips across them run limit cycles that kept 11 and 17 of the Sunnybrook patients' 40
  // fits from converging; slowed at each flip they settle (4 and 9 left at the cap, still creeping).
  deform->MatchFlipDampingOn();
  deform->SetMatchReuseDistance(m_MatchReuseDistance);
  // Two rest-shape updates close what elasticity holds back from the previous frame (the systolic lag: on the
  // phantom the end-systolic volume is 2.9 % too large without them, 0.5 % with); the cap leaves room for them.
  deform->SetMaximumNumberOfIterations(1000);
  deform->SetConvergenceTolerance(1e-3);
  deform->SetNumberOfRestShapeUpdates(2);
  if (m_SlabPartialVolume)
  {
    // A quarter of an in-plane match's weight: at the full weight the held cap kept the black-blood phantom's
    // systolic walls from contracting (end-systolic volume 9.6 % large, 7 fits at their cap); at a quarter 4.5 %.
    for (auto * search : { registration->GetModifiableBoundarySearch(), deform->GetModifiableBoundarySearch() })
    {
      using SurfaceClass = typename TrackerType::DeformableFilterType::SearchType::SurfaceClass;
      auto endocardium = search->GetSurfaceParameters(SurfaceClass::EndocardiumLV);
      endocardium.SlabBeyondLevel = m_Initializer->GetBloodIntensity();
      endocardium.SlabInsideLevel = m_Initializer->GetMyocardiumIntensity();
      search->SetSurfaceParameters(SurfaceClass::EndocardiumLV, endocardium);
      search->SetSlabWeight(0.25);
    }
  }
  if (m_HoldApex && m_Modality != ModalityType::SPECT)
  {
    // The cavity ends within the most apical slice that shows it: across thick slices little else holds the apex.
    // Not in SPECT, whose blurred apical wall hides the cavity's tip: the plane lies short of it.
    registration->SetApexPlane(m_Initializer->GetApexPlanePoint(), m_Initializer->GetBasePlaneNormal());
    deform->SetApexPlane(m_Initializer->GetApexPlanePoint(), m_Initializer->GetBasePlaneNormal());
  }
  else
  {
    registration->RemoveApexPlane();
    deform->RemoveApexPlane();
  }
  m_Initialized = true;
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::StartWarnings()
{
  // The voxels tell MR from SPECT where the image cannot (LeftVentricleInitializer::GetModalityWarning).
  m_Warnings.clear();
  if (!m_Initializer->GetModalityWarning().empty())
  {
    m_Warnings.push_back(m_Initializer->GetModalityWarning());
  }
  // A wall the initialiser could not measure is the start model's, when the model is built from it.
  if (!m_StartModel && !m_Initializer->GetWallWarning().empty())
  {
    m_Warnings.push_back(m_Initializer->GetWallWarning());
  }
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::Track()
{
  if (!m_Initialized)
  {
    itkExceptionMacro("Initialize() first");
  }
  m_Tracker->Update();
  this->StartWarnings();
  for (const unsigned int t : m_Tracker->GetFramesAtIterationCap())
  {
    std::ostringstream text;
    text << "frame " << t << ": a fit stopped at its iteration cap";
    m_Warnings.push_back(text.str());
  }
  for (const unsigned int t : m_Tracker->GetFramesFittedInSubSteps())
  {
    std::ostringstream text;
    text << "frame " << t << ": the fit held the base in sub-steps (its plane moved too far from the last frame's)";
    m_Warnings.push_back(text.str());
  }
  for (const unsigned int t : m_Tracker->GetFramesNotBlended())
  {
    std::ostringstream text;
    text << "frame " << t << ": the forward and backward fits could not be blended; the nearer one is used";
    m_Warnings.push_back(text.str());
  }
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::SlicePlane(unsigned int slice, Point<double, 3> & point,
                                             Vector<double, 3> & normal) const
{
  ContinuousIndex<double, 4> index;
  index.Fill(0.0);
  for (unsigned int i = 0; i < 4; ++i)
  {
    index[i] = m_Sequence->GetLargestPossibleRegion().GetIndex(i);
  }
  index[2] += slice;
  typename SequenceType::PointType p;
  m_Sequence->TransformContinuousIndexToPhysicalPoint(index, p);
  for (unsigned int i = 0; i < 3; ++i)
  {
    point[i] = p[i];
    normal[i] = m_Sequence->GetDirection()(i, 2);
  }
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::Quantify()
{
  if (!m_Initialized)
  {
    itkExceptionMacro("Initialize() first");
  }
  const unsigned int N = m_Tracker->GetNumberOfFrames();
  const unsigned int ed = m_Tracker->GetStartFrame();
  const unsigned int S = static_cast<unsigned int>(m_Sequence->GetLargestPossibleRegion().GetSize(2));
  const double       h = m_Sequence->GetSpacing()[2];
  Point<double, 3>   first;
  Vector<double, 3>  normal;
  this->SlicePlane(0, first, normal);
  m_Models.assign(N, nullptr);
  m_CavityVolumes.assign(N, 0.0);
  m_ImagedCavityVolumes.assign(N, 0.0);
  m_MyocardiumVolumes.assign(N, 0.0);
  m_SegmentStrains.assign(N, {});
  m_GlobalStrains.assign(N, StrainMeans());
  for (unsigned int t = 0; t < N; ++t)
  {
    auto strain = MyocardialStrainFilter::New();
    strain->SetInput(m_Tracker->GetOutput(t));
    strain->SetReference(m_Tracker->GetOutput(ed));
    strain->SetMaterials(m_Tracker->GetModifiableDeformableFilter()->GetMaterials());
    strain->SetAverageDeformationGradient(m_AverageDeformationGradient);
    strain->Update();
    m_Models[t] = strain->GetOutput();
    m_Models[t]->DisconnectPipeline();
    m_SegmentStrains[t] = strain->GetSegmentMeans();
    m_GlobalStrains[t] = strain->GetGlobalMeans();
    const TetrahedralMeshTopology topology(m_Models[t]);
    m_CavityVolumes[t] = VentricularFunction::CavityVolume(m_Models[t], topology);
    m_ImagedCavityVolumes[t] =
      VentricularFunction::CavityVolumeInSlab(m_Models[t], topology, first, normal, -0.5 * h, (S - 0.5) * h);
    m_MyocardiumVolumes[t] = VentricularFunction::MyocardiumVolume(m_Models[t]);
  }
  m_Summary.Closed = VentricularFunction::SummarizeVolumeCurve(m_CavityVolumes);
  m_Summary.Imaged = VentricularFunction::SummarizeVolumeCurve(m_ImagedCavityVolumes);
  m_Summary.Mass = VentricularFunction::MyocardialMass(m_Models[ed]);
  const auto & es = m_GlobalStrains[m_Summary.Closed.EndSystolicFrame];
  m_Summary.GLS = 100.0 * es.Longitudinal;
  m_Summary.GCS = 100.0 * es.Circumferential;
  m_Summary.GRS = 100.0 * es.Radial;
}

template <typename TSequence>
auto
CardiacMotionAnalyzer<TSequence>::GetModel(unsigned int frame) const -> const ModelType *
{
  if (frame >= m_Models.size())
  {
    itkExceptionMacro("frame " << frame << " of " << m_Models.size() << " (Quantify() first)");
  }
  return m_Models[frame];
}

template <typename TSequence>
std::vector<double>
CardiacMotionAnalyzer<TSequence>::GetFrameTimes() const
{
  std::vector<double> times;
  for (unsigned int t = 0; t < m_Sequence->GetLargestPossibleRegion().GetSize(3); ++t)
  {
    times.push_back(m_Sequence->GetOrigin()[3] + t * m_Sequence->GetSpacing()[3]);
  }
  return times;
}

template <typename TSequence>
auto
CardiacMotionAnalyzer<TSequence>::GetSegmentStrains(unsigned int frame) const -> const std::map<int, StrainMeans> &
{
  (void)this->GetModel(frame);
  return m_SegmentStrains[frame];
}

template <typename TSequence>
auto
CardiacMotionAnalyzer<TSequence>::GetGlobalStrain(unsigned int frame) const -> const StrainMeans &
{
  (void)this->GetModel(frame);
  return m_GlobalStrains[frame];
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::CheckSlice(unsigned int slice) const
{
  const auto slices = m_Sequence->GetLargestPossibleRegion().GetSize(2);
  if (slice >= slices)
  {
    itkExceptionMacro("slice " << slice << " is beyond the sequence's " << slices << " slices");
  }
}

template <typename TSequence>
std::vector<double>
CardiacMotionAnalyzer<TSequence>::SliceSectionAreas(unsigned int frame) const
{
  const ModelType *   model = this->GetModel(frame);
  const auto          surface = VentricularFunction::ClosedCavitySurface(model, TetrahedralMeshTopology(model));
  std::vector<double> areas(m_Sequence->GetLargestPossibleRegion().GetSize(2));
  for (unsigned int k = 0; k < areas.size(); ++k)
  {
    Point<double, 3>  point;
    Vector<double, 3> normal;
    this->SlicePlane(k, point, normal);
    areas[k] = VentricularFunction::SectionArea(surface, point, normal);
  }
  return areas;
}

template <typename TSequence>
double
CardiacMotionAnalyzer<TSequence>::SliceSectionArea(unsigned int frame, unsigned int slice) const
{
  this->CheckSlice(slice);
  return this->SliceSectionAreas(frame)[slice];
}

template <typename TSequence>
double
CardiacMotionAnalyzer<TSequence>::DiscSummationVolume(unsigned int                      frame,
                                                      const std::vector<unsigned int> & slices) const
{
  const auto areas = this->SliceSectionAreas(frame);
  double     volume = 0.0;
  for (const unsigned int k : slices)
  {
    this->CheckSlice(k);
    volume += areas[k] * m_Sequence->GetSpacing()[2];
  }
  return volume;
}

template <typename TSequence>
void
CardiacMotionAnalyzer<TSequence>::PrintSelf(std::ostream & os, Indent indent) const
{
  using namespace print_helper;
  Superclass::PrintSelf(os, indent);
  os << indent << "SearchExtent: " << m_SearchExtent << " mm" << std::endl;
  os << indent << "EpicardialNeighbourhoodTolerance: " << m_EpicardialNeighbourhoodTolerance << std::endl;
  os << indent << "HoldApex: " << m_HoldApex << std::endl;
  os << indent << "SlabPartialVolume: " << m_SlabPartialVolume << std::endl;
  os << indent << "MatchReuseDistance: " << m_MatchReuseDistance << " mm" << std::endl;
  os << indent << "NormalizeSliceIntensities: " << m_NormalizeSliceIntensities << std::endl;
  os << indent << "AverageDeformationGradient: " << m_AverageDeformationGradient << std::endl;
  os << indent << "SliceIntensityScales: " << m_Normalization->GetScales() << std::endl;
  os << indent << "StartModel: " << (m_StartModel ? "given" : "generic, fitted to the start frame") << std::endl;
  os << indent << "StartFrame: " << m_StartFrame << std::endl;
  os << indent << "Warnings: " << m_Warnings.size() << std::endl;
  for (const auto & w : m_Warnings)
  {
    os << indent.GetNextIndent() << w << std::endl;
  }
  if (!m_Models.empty())
  {
    os << indent << "EDV " << m_Summary.Closed.EndDiastolicVolume / 1000 << " mL, ESV "
       << m_Summary.Closed.EndSystolicVolume / 1000 << " mL, EF " << 100 * m_Summary.Closed.EjectionFraction << " %"
       << std::endl;
  }
  m_Initializer->Print(os, indent.GetNextIndent());
}
} // namespace itk

#endif
