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
#include "dbmStrainHelpers.h"
#include "dbmSunnybrook.h"
#include "dbmTestHelpers.h"
#include "dbmTrackingHelpers.h"
#include "itkCardiacMotionAnalyzer.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMath.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
using AnalyzerType = itk::CardiacMotionAnalyzer<dbm_tracking::SequenceType>;
using Vector3 = itk::TensorMassStiffness::Vector3;
using Matrix3 = itk::TensorMassStiffness::Matrix3;

AnalyzerType::ModalityType
AnalyzerModality(dbm_registration::Modality m)
{
  return m == dbm_registration::Modality::BrightBlood  ? AnalyzerType::ModalityType::BrightBloodMR
         : m == dbm_registration::Modality::BlackBlood ? AnalyzerType::ModalityType::BlackBloodMR
                                                       : AnalyzerType::ModalityType::SPECT;
}

// The phantom's exact cavity volume at each frame of its sequence.
std::vector<double>
ExactCavityVolumes(dbm_tracking::SequenceSourceType * sequence)
{
  std::vector<double> exact(sequence->GetNumberOfFrames());
  for (unsigned int t = 0; t < exact.size(); ++t)
    exact[t] = sequence->GetModifiablePhantom()->GetCavityVolume(sequence->GetFramePhase(t));
  return exact;
}

// The analyzer's end-systolic segment means against the exact ones of the sequence's phantom (ExactSegmentStrain
// on the analyzer's ED model, at its ES frame's phase, averaged as the analyzer averages), printed; per segment the
// signed errors of Err, Ecc, Ell.
std::map<int, std::array<double, 3>>
SegmentStrainErrors(const AnalyzerType * analyzer, dbm_tracking::SequenceSourceType * sequence)
{
  const auto &                         s = analyzer->GetSummary().Closed;
  const auto                           exact = dbm_strain::ExactSegmentStrain(analyzer->GetModel(s.EndDiastolicFrame),
                                                    sequence->GetModifiablePhantom(),
                                                    sequence->GetFramePhase(s.EndSystolicFrame),
                                                    analyzer->GetAverageDeformationGradient());
  std::map<int, std::array<double, 3>> errors;
  for (const auto & segment : analyzer->GetSegmentStrains(s.EndSystolicFrame))
  {
    const auto found = exact.find(segment.first);
    if (found == exact.end())
      continue;
    std::cout << "  segment " << segment.first << ": Err " << segment.second.Radial << " (exact " << found->second[0]
              << "), Ecc " << segment.second.Circumferential << " (" << found->second[1] << "), Ell "
              << segment.second.Longitudinal << " (" << found->second[2] << ")" << std::endl;
    errors[segment.first] = { { segment.second.Radial - found->second[0],
                                segment.second.Circumferential - found->second[1],
                                segment.second.Longitudinal - found->second[2] } };
  }
  return errors;
}

// The phantom's exact LV cavity section by the plane of slice k (mm^2), by brute force: its tissue sampled on a
// quarter-pixel grid of the slice, over the fitted model's extent in the slice and 10 pixels around.
double
ExactSectionArea(const dbm_tracking::SequenceType * sequence, const itk::CardiacPhantom * phantom, double phase,
                 unsigned int k, const itk::BiomechanicalModel * model)
{
  double low[2] = { 1e300, 1e300 }, high[2] = { -1e300, -1e300 };
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    dbm_tracking::SequenceType::PointType p;
    for (unsigned int i = 0; i < 3; ++i)
      p[i] = model->GetPoint(v)[i];
    p[3] = sequence->GetOrigin()[3];
    itk::ContinuousIndex<double, 4> index;
    sequence->TransformPhysicalPointToContinuousIndex(p, index);
    for (unsigned int i = 0; i < 2; ++i)
    {
      low[i] = std::min(low[i], index[i] - 10.0);
      high[i] = std::max(high[i], index[i] + 10.0);
    }
  }
  const double step = 0.25;
  unsigned int inside = 0;
  for (double y = low[1]; y <= high[1]; y += step)
    for (double x = low[0]; x <= high[0]; x += step)
    {
      itk::ContinuousIndex<double, 4> index;
      index[0] = x;
      index[1] = y;
      index[2] = k;
      index[3] = 0.0;
      dbm_tracking::SequenceType::PointType p;
      sequence->TransformContinuousIndexToPhysicalPoint(index, p);
      itk::CardiacPhantom::PointType q;
      for (unsigned int i = 0; i < 3; ++i)
        q[i] = p[i];
      inside += phantom->TissueAt(q, phase) == itk::CardiacPhantom::Tissue::LVCavity;
    }
  return inside * step * step * sequence->GetSpacing()[0] * sequence->GetSpacing()[1];
}

// Tolerances per modality: issue 15's targets where the method meets them (bFFE: EF 1 point, every frame's
// volume 2 %, mean surface distance half a voxel), what it reaches otherwise, so that a regression fails.
struct PhantomCase
{
  dbm_registration::Modality Modality;
  double                     EjectionFraction; // points
  double                     Volume;           // relative, every frame
  double                     Distance;         // mean surface distance, voxels
  double                     Strain[3];        // worst ES segment mean error: Err, Ecc, Ell
  double                     Myocardium;       // relative, every frame
  double                     Closure;          // cycle-closure error, voxels
  bool                       SubSteps;         // whether a frame's base must be brought to its plane in sub-steps
  unsigned int               FitsAtCap;        // fits that may stop at their iteration cap instead of settling
  double                     Section;          // relative, each slice's section inside the cavity at ED and ES
  bool                       SlabPartialVolume{ false }; // CardiacMotionAnalyzer::SlabPartialVolume
};

// GoogleTest prints a parameter as its bytes otherwise: the modality (also the case's name).
void
PrintTo(const PhantomCase & c, std::ostream * os)
{
  dbm_registration::PrintTo(c.Modality, os);
  if (c.SlabPartialVolume)
    *os << "SlabPartialVolume";
}

class CardiacMotionAnalyzerOnThePhantom : public ::testing::TestWithParam<PhantomCase>
{};
} // namespace

TEST_P(CardiacMotionAnalyzerOnThePhantom, TracksTheCycleToTheExactVolumesAndSurfaces)
{
  // The whole method with no hint but the modality: initialise, fit the start frame, track, quantify. Against
  // the phantom's exact volumes, surfaces and strain (noise and shading as in dbm_tracking::Sequence).
  const PhantomCase c = GetParam();
  const auto        modality = c.Modality;
  auto              sequence = dbm_tracking::Sequence(modality);
  sequence->UpdateOutputInformation();
  const itk::CardiacPhantom * phantom = sequence->GetModifiablePhantom();
  auto                        analyzer = AnalyzerType::New();
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->SetModality(AnalyzerModality(modality));
  analyzer->SetSlabPartialVolume(c.SlabPartialVolume);
  analyzer->Compute();
  const unsigned int N = analyzer->GetNumberOfFrames();
  ASSERT_EQ(N, sequence->GetNumberOfFrames());
  const auto   exact = ExactCavityVolumes(sequence);
  const auto   truth = itk::VentricularFunction::SummarizeVolumeCurve(exact);
  const auto & s = analyzer->GetSummary();
  const double spacing = std::min(sequence->GetSpacing()[0], sequence->GetSpacing()[1]);
  EXPECT_EQ(analyzer->GetModifiableInitializer()->GetEndDiastolicFrame(), truth.EndDiastolicFrame);
  EXPECT_NEAR(100 * s.Closed.EjectionFraction, 100 * truth.EjectionFraction, c.EjectionFraction);
  double worstVolume = 0.0, worstDistance = 0.0;
  for (unsigned int t = 0; t < N; ++t)
  {
    const double error = analyzer->GetCavityVolumes()[t] / exact[t] - 1.0;
    const double distance =
      dbm_registration::MeanSurfaceDistance(analyzer->GetModel(t), phantom, sequence->GetFramePhase(t));
    worstVolume = std::max(worstVolume, std::abs(error));
    worstDistance = std::max(worstDistance, distance);
    EXPECT_LT(std::abs(error), c.Volume) << "frame " << t;
    EXPECT_LT(distance, c.Distance * spacing) << "frame " << t;
  }
  // Drift round the loop.
  EXPECT_LT(analyzer->GetModifiableTracker()->GetCycleClosureError(), c.Closure * spacing);
  // The myocardium is incompressible in the phantom: its volume stays constant through the cycle.
  for (unsigned int t = 0; t < N; ++t)
    EXPECT_NEAR(analyzer->GetMyocardiumVolumes()[t] / phantom->GetMyocardiumVolume(), 1.0, c.Myocardium)
      << "frame " << t;
  EXPECT_EQ(!analyzer->GetModifiableTracker()->GetFramesFittedInSubSteps().empty(), c.SubSteps);
  // The fits settle: each stops by convergence, not at its cap (on bFFE 5 of 29 did while a fit circling its
  // minimum, quenched every 4 steps, was never taken for converged).
  EXPECT_LE(analyzer->GetModifiableTracker()->GetFramesAtIterationCap().size(), c.FitsAtCap);
  // Each slice's section of the fitted cavity at ED and ES (what a contour on that slice encloses) against the
  // phantom's exact section, on the slices inside the cavity (a neighbour on each side with cavity) where the
  // section is at least half the largest. The apical and basal slices are printed, not bounded: the cavity's tip
  // and its base cross them, which the thick slices do not resolve.
  const unsigned int es = s.Closed.EndSystolicFrame;
  const unsigned int slices = static_cast<unsigned int>(sequence->GetOutput()->GetLargestPossibleRegion().GetSize(2));
  double             worstSection = 0.0;
  unsigned int       compared = 0;
  for (const unsigned int t : { s.Closed.EndDiastolicFrame, es })
  {
    const auto section = analyzer->SliceSectionAreas(t);
    ASSERT_EQ(section.size(), slices);
    std::vector<double> exactSection(slices);
    for (unsigned int k = 0; k < slices; ++k)
    {
      exactSection[k] =
        ExactSectionArea(sequence->GetOutput(), phantom, sequence->GetFramePhase(t), k, analyzer->GetModel(t));
      std::cout << "  frame " << t << " slice " << k << ": section " << section[k] << " mm^2 (exact " << exactSection[k]
                << ")" << std::endl;
    }
    const auto largest = std::max_element(exactSection.begin(), exactSection.end());
    // The one-slice accessor gives the same section.
    EXPECT_EQ(analyzer->SliceSectionArea(t, static_cast<unsigned int>(largest - exactSection.begin())),
              section[largest - exactSection.begin()]);
    for (unsigned int k = 1; k + 1 < slices; ++k)
    {
      if (exactSection[k - 1] > 0.0 && exactSection[k + 1] > 0.0 && exactSection[k] >= 0.5 * *largest)
      {
        ++compared;
        worstSection = std::max(worstSection, std::abs(section[k] / exactSection[k] - 1.0));
        EXPECT_NEAR(section[k] / exactSection[k], 1.0, c.Section) << "frame " << t << " slice " << k;
      }
    }
  }
  EXPECT_GE(compared, 8u); // the middle of the cavity at both frames
  const std::string beyond = "slice " + std::to_string(slices) + " is beyond the sequence's " + std::to_string(slices);
  EXPECT_NE(dbm_test::ExceptionText([&] { analyzer->SliceSectionArea(es, slices); }).find(beyond), std::string::npos);
  EXPECT_NE(dbm_test::ExceptionText([&] {
              analyzer->DiscSummationVolume(es, { 0, slices });
            }).find(beyond),
            std::string::npos);
  std::cout << "phantom: worst slice section error " << 100 * worstSection << " %" << std::endl;
  // End-systolic strain per AHA segment against the exact strain.
  const auto strainErrors = SegmentStrainErrors(analyzer, sequence);
  EXPECT_EQ(strainErrors.size(), 17u);
  double worst[3] = { 0, 0, 0 };
  for (const auto & segment : strainErrors)
    for (unsigned int k = 0; k < 3; ++k)
      worst[k] = std::max(worst[k], std::abs(segment.second[k]));
  std::cout << "phantom: EF " << 100 * s.Closed.EjectionFraction << " % (exact " << 100 * truth.EjectionFraction
            << "), worst frame volume error " << 100 * worstVolume << " %, worst mean surface distance "
            << worstDistance << " mm, cycle closure " << analyzer->GetModifiableTracker()->GetCycleClosureError()
            << " mm, worst ES segment strain error Err " << worst[0] << " Ecc " << worst[1] << " Ell " << worst[2]
            << std::endl;
  for (unsigned int k = 0; k < 3; ++k)
    EXPECT_LT(worst[k], c.Strain[k]) << "component " << k << " (Err, Ecc, Ell)";
}

// Only bright-blood MR (the cine MR of the users) meets issue 15's targets today. Black-blood MR with 10 mm
// slices and 5 frames is here with what it reaches: EF 2.5 points low (ED within 1.3 %, ES 6.7 % large: the
// apical cap does not contract), volumes within 6.7 %, 2.13 mm (2.05 before the match flip damping, which slows
// vertices whose through-plane matches flip within a slab), 3 fits at their cap. Its base planes, read from the
// myocardium's partial volume, are within 1.3 mm of the exact base, so none jumps a slice (the sub-steps are
// tested below, with planes snapped to the slices). Its cycle closure is 8.78 mm: the forward pass's fit of the
// last frame, whose cavity grows by 42 % in one frame, turns the model by 7-8 mm round its axis and ends 17 %
// small (the blended result, 4/5 from the backward pass there, is within the volume bound). SPECT (8 frames, 4.5 mm
// voxels, 20 % shading): EF within 0.3 point and 0.46 mm (a tenth of a voxel), but the volumes 1.8-8.5 % small
// (a wall a tenth of a voxel too far in over the whole endocardium), the closure 5.5 mm, 3 fits at their cap. Before
// the initialiser stopped dividing dark blood by its in-plane shading, the ED fit was 16 % large and its
// myocardium 39 % small.
// Strain: issue 10 asks 0.03 per segment. Averaged as the analyzer does by default (the strain of each segment's
// mean deformation, against the exact strain averaged the same way), measured on bFFE Err 0.074, Ecc 0.065, Ell
// 0.079 (the apical cap, segment 17, whose material slides along walls that barely move), on black-blood 0.18, 0.12,
// 0.21, on SPECT 0.16, 0.10, 0.11: bounds just above. As the mean of the strain they were 0.070, 0.059, 0.074; 0.17,
// 0.12, 0.21; 0.15, 0.10, 0.08: segments 1-12 are as close or closer now (bFFE 0.063, 0.022, 0.017 against 0.070,
// 0.025, 0.023), the apical ones further off (SPECT's cap Ell -0.011 against the exact -0.120, was -0.034 against
// -0.108). With the mean of the strain the bFFE Err bound held over 8 noise draws (worst Err 0.065-0.138; doc/
// CardiacMotionAnalysis-measurements.md). Most of the systematic part is sliding along the walls that the image
// does not show (RecoversTheSegmentStrainWhereTheWallsShowTheMotion, below).
// Fits at their cap: bFFE none, black-blood 3, SPECT 3.
// Black blood again with the apical cap placed by the slices' partial volume (CardiacMotionAnalyzer::
// SlabPartialVolume, off by default): EF 53.2 %, volumes within 4.5 %, 0.78 mm, at most 4 fits at their cap (3
// before the match flip damping); its apical cap's strain is further off (segment 17 Ell 0.17 against the exact -0.11:
// the tip is held where it is, the epicardial apex below the stack is not seen).
INSTANTIATE_TEST_SUITE_P(
  Modalities, CardiacMotionAnalyzerOnThePhantom,
  // Per case: EF, volume, distance, strain (Err, Ecc, Ell), myocardium, closure, sub-steps, fits at cap, section.
  ::testing::Values(
    PhantomCase{ dbm_registration::Modality::BrightBlood,
                 1.0,
                 0.02,
                 0.5,
                 { 0.09, 0.075, 0.10 },
                 0.05,
                 2.0,
                 false,
                 0,
                 0.05 },
    PhantomCase{ dbm_registration::Modality::BlackBlood,
                 3.0,
                 0.07,
                 1.8,
                 { 0.20, 0.14, 0.22 },
                 0.09,
                 8.0,
                 false,
                 3,
                 0.07 },
    PhantomCase{ dbm_registration::Modality::SPECT, 1.0, 0.09, 0.15, { 0.17, 0.11, 0.12 }, 0.07, 1.5, false, 3, 0.08 },
    PhantomCase{ dbm_registration::Modality::BlackBlood,
                 1.5,
                 0.055,
                 0.75,
                 { 0.20, 0.18, 0.29 },
                 0.05,
                 8.0,
                 false,
                 4,
                 0.07,
                 true }),
  ::testing::PrintToStringParamName());

namespace
{
// The same study on another grid of the same space: the slices stored in reverse order (the slice axis pointing
// the other way, so a left-handed grid, as NIfTI files often are), the columns mirrored likewise, and the cine
// starting `roll` frames later.
dbm_tracking::SequenceType::Pointer
Reordered(const dbm_tracking::SequenceType * study, bool reverseSlices, bool mirrorColumns, unsigned int roll)
{
  using ImageType = dbm_tracking::SequenceType;
  const auto size = study->GetLargestPossibleRegion().GetSize();
  auto       reordered = ImageType::New();
  reordered->CopyInformation(study);
  reordered->SetRegions(study->GetLargestPossibleRegion());
  reordered->Allocate();
  ImageType::IndexType corner = study->GetLargestPossibleRegion().GetIndex();
  auto                 direction = study->GetDirection();
  for (const unsigned int axis : { 0u, 2u })
  {
    if (axis == 0 ? mirrorColumns : reverseSlices)
    {
      corner[axis] += size[axis] - 1;
      for (unsigned int i = 0; i < 3; ++i)
        direction(i, axis) = -direction(i, axis);
    }
  }
  ImageType::PointType origin;
  study->TransformIndexToPhysicalPoint(corner, origin);
  origin[3] = study->GetOrigin()[3];
  reordered->SetOrigin(origin);
  reordered->SetDirection(direction);
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(reordered, reordered->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    ImageType::IndexType from = it.GetIndex();
    if (mirrorColumns)
      from[0] = size[0] - 1 - from[0];
    if (reverseSlices)
      from[2] = size[2] - 1 - from[2];
    from[3] = (from[3] + roll) % size[3];
    it.Set(study->GetPixel(from));
  }
  return reordered;
}
} // namespace

// The tracker's sub-steps (TemporalMeshTracker::Track): base planes that move by a whole slice between frames, as
// an estimate that does not resolve the base within a 10 mm slice gives, are reached in sub-steps, where the plain
// fit diverged. Here the black-blood phantom's planes snapped to the nearest slice edge below them: 75 mm at ED,
// 65 mm in systole (the exact base moves by 11 mm).
TEST(TemporalMeshTracker, BringsABaseThatJumpsASliceToItsPlaneInSubSteps)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "accuracy run of ten seconds: checked in the optimised build, not under the sanitizers";
#endif
  auto sequence = dbm_tracking::Sequence(dbm_registration::Modality::BlackBlood);
  sequence->UpdateOutputInformation();
  auto analyzer = AnalyzerType::New();
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->SetModality(AnalyzerType::ModalityType::BlackBloodMR);
  analyzer->Initialize();
  auto                planes = analyzer->GetModifiableTracker()->GetBasePlanes();
  const auto *        image = sequence->GetOutput();
  const double        sz = image->GetSpacing()[2];
  std::vector<double> heights;
  for (auto & plane : planes)
  {
    double s = 0.0;
    for (unsigned int i = 0; i < 3; ++i)
      s += (plane.Point[i] - image->GetOrigin()[i]) * plane.Normal[i];
    const double snapped = (std::floor(s / sz - 0.5) + 0.5) * sz;
    plane.Point += plane.Normal * (snapped - s);
    heights.push_back(snapped);
  }
  analyzer->GetModifiableTracker()->SetBasePlanes(planes);
  analyzer->Track();
  analyzer->Quantify();
  const auto & sub = analyzer->GetModifiableTracker()->GetFramesFittedInSubSteps();
  ASSERT_FALSE(sub.empty());
  const unsigned int N = analyzer->GetNumberOfFrames();
  for (const unsigned int t : sub)
  {
    // Only a frame whose plane is a slice from a neighbour's needs them.
    const double jump =
      std::max(std::abs(heights[t] - heights[(t + 1) % N]), std::abs(heights[t] - heights[(t + N - 1) % N]));
    EXPECT_NEAR(jump, sz, 1e-6) << "frame " << t;
  }
  // And the result is the tracking's, not a fit held short: within 10 % of the exact volume at every frame.
  const auto exact = ExactCavityVolumes(sequence);
  for (unsigned int t = 0; t < N; ++t)
    EXPECT_NEAR(analyzer->GetCavityVolumes()[t] / exact[t], 1.0, 0.1) << "frame " << t;
  std::cout << "sub-stepped frames " << sub.size() << ", EF " << 100 * analyzer->GetSummary().Closed.EjectionFraction
            << " % (exact " << 100 * itk::VentricularFunction::SummarizeVolumeCurve(exact).EjectionFraction << ")"
            << std::endl;
}

TEST(CardiacMotionAnalyzer, GivesTheSameResultWhateverTheOrderOfTheGrid)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "accuracy run of half a minute: checked in the optimised build, not under the sanitizers";
#endif
  // How a study is stored is not the heart: the same images with the slices in reverse order and the cine started
  // two frames later give the same volumes frame for frame. The columns mirrored are a mirrored heart, which the
  // (chiral) generic mesh meets differently: there the figures are asked within 1 point of EF and 2 % of volume.
  auto source = dbm_tracking::Sequence(dbm_registration::Modality::BlackBlood);
  source->Update();
  const dbm_tracking::SequenceType * study = source->GetOutput();
  const unsigned int                 T = static_cast<unsigned int>(study->GetLargestPossibleRegion().GetSize(3));
  const unsigned int                 roll = 2;
  const auto                         analyse = [](const dbm_tracking::SequenceType * sequence) {
    auto analyzer = AnalyzerType::New();
    analyzer->SetSequence(sequence);
    analyzer->SetModality(AnalyzerType::ModalityType::BlackBloodMR);
    analyzer->Compute();
    return analyzer;
  };
  const auto   stored = analyse(study);
  const auto   reversed = analyse(Reordered(study, true, false, roll));
  const auto   mirrored = analyse(Reordered(study, false, true, 0));
  const auto & s = stored->GetSummary().Closed;
  std::cout << "as stored: EF " << 100 * s.EjectionFraction << " %, ED / ES frames " << s.EndDiastolicFrame << " / "
            << s.EndSystolicFrame << "; slices reversed, started " << roll << " frames later: EF "
            << 100 * reversed->GetSummary().Closed.EjectionFraction << " %, ED / ES "
            << reversed->GetSummary().Closed.EndDiastolicFrame << " / "
            << reversed->GetSummary().Closed.EndSystolicFrame << "; columns mirrored: EF "
            << 100 * mirrored->GetSummary().Closed.EjectionFraction << " %" << std::endl;
  EXPECT_EQ((reversed->GetSummary().Closed.EndDiastolicFrame + roll) % T, s.EndDiastolicFrame);
  EXPECT_EQ((reversed->GetSummary().Closed.EndSystolicFrame + roll) % T, s.EndSystolicFrame);
  EXPECT_NEAR(reversed->GetSummary().Closed.EjectionFraction, s.EjectionFraction, 1e-9);
  EXPECT_NEAR(100 * mirrored->GetSummary().Closed.EjectionFraction, 100 * s.EjectionFraction, 1.0);
  for (unsigned int t = 0; t < T; ++t)
  {
    const double volume = stored->GetCavityVolumes()[t];
    EXPECT_NEAR(reversed->GetCavityVolumes()[(t + T - roll) % T] / volume, 1.0, 1e-9) << "frame " << t;
    EXPECT_NEAR(mirrored->GetCavityVolumes()[t] / volume, 1.0, 0.02) << "frame " << t;
    EXPECT_NEAR(reversed->GetMyocardiumVolumes()[(t + T - roll) % T] / stored->GetMyocardiumVolumes()[t], 1.0, 1e-9)
      << "frame " << t;
  }
}

TEST(CardiacMotionAnalyzer, GivesBackOtherEjectionFractionsAndHeartRates)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "accuracy run of several minutes: checked in the optimised build, not under the sanitizers";
#endif
  // Nothing is tuned to the default phantom (EF 0.55, 800 ms, 15 frames): a failing heart at a fast rate and a
  // hyperdynamic one at a slow rate come out with their own EF.
  for (const auto & c : { std::array<double, 3>{ { 0.35, 600.0, 10 } }, std::array<double, 3>{ { 0.65, 1100.0, 12 } } })
  {
    auto sequence = dbm_tracking::Sequence(dbm_registration::Modality::BrightBlood);
    sequence->GetModifiablePhantom()->SetEjectionFraction(c[0]);
    sequence->GetModifiablePhantom()->SetCycleDuration(c[1]);
    sequence->SetNumberOfFrames(static_cast<unsigned int>(c[2]));
    auto analyzer = AnalyzerType::New();
    analyzer->SetSequence(sequence->GetOutput());
    analyzer->Compute();
    const double truth = itk::VentricularFunction::SummarizeVolumeCurve(ExactCavityVolumes(sequence)).EjectionFraction;
    std::cout << "phantom EF " << c[0] << ", " << c[1] << " ms: EF "
              << 100 * analyzer->GetSummary().Closed.EjectionFraction << " % (exact at the frames " << 100 * truth
              << ")" << std::endl;
    EXPECT_NEAR(100 * analyzer->GetSummary().Closed.EjectionFraction, 100 * truth, 1.0) << c[0];
    EXPECT_NEAR(analyzer->GetFrameTimes()[1] - analyzer->GetFrameTimes()[0], c[1] / c[2], 1e-9);
  }
}

TEST(CardiacMotionAnalyzer, RecoversTheSegmentStrainWhereTheWallsShowTheMotion)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "accuracy run of a minute: checked in the optimised build, not under the sanitizers";
#endif
  // What the segment strain of an untagged image can be asked for (issue 10 asks 0.03 per segment): the image shows
  // each wall's motion along its normal only. The phantom moves its points along rays from the axis in the frame
  // where its sections are circles; on its elliptical sections those rays are not the normals, and the fit slides
  // otherwise (doc/CardiacMotionAnalysis-measurements.md, "Where the segment strain error comes from"). With
  // circular sections and no noise, segments 1-12 measure the method's own error (Err 0.036, Ecc 0.007, Ell
  // 0.015; as the mean of the strain 0.034, 0.008, 0.014). The apical segments are printed, not bounded: there the
  // phantom's material slides along walls that barely move, which the image does not show either.
  auto sequence = dbm_tracking::Sequence(dbm_registration::Modality::BrightBlood);
  sequence->SetNoise(dbm_tracking::SequenceSourceType::NoiseType::None);
  sequence->GetModifiablePhantom()->SetEllipticity(1.0);
  auto analyzer = AnalyzerType::New();
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->SetModality(AnalyzerModality(dbm_registration::Modality::BrightBlood));
  analyzer->Compute();
  const auto errors = SegmentStrainErrors(analyzer, sequence);
  ASSERT_EQ(errors.size(), 17u);
  const double bound[3] = { 0.04, 0.012, 0.02 };
  for (const auto & segment : errors)
    for (unsigned int k = 0; k < 3 && segment.first <= 12; ++k)
      EXPECT_LT(std::abs(segment.second[k]), bound[k])
        << "segment " << segment.first << ", component " << k << " (Err, Ecc, Ell)";
}

TEST(CardiacMotionAnalyzer, AReflectedModelTracksAnUntwistedPhantomWithoutTurning)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "accuracy run of a minute: checked in the optimised build, not under the sanitizers";
#endif
  // The phantom without twist, the model split by the reflected (mirror-symmetric) subdivision: at every frame the
  // mean turn of the endocardium about the fitted ED long axis, on each third of its height, is about zero. The
  // default Kuhn model turns by -5.8 to -6.8 degrees at ES here (LeftVentricleModelSource's class comment).
  auto sequence = dbm_tracking::Sequence(dbm_registration::Modality::BrightBlood);
  sequence->GetModifiablePhantom()->SetTwist(0.0);
  auto analyzer = AnalyzerType::New();
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->SetModality(AnalyzerModality(dbm_registration::Modality::BrightBlood));
  analyzer->GetModifiableModelSource()->SetSubdivision(itk::LeftVentricleModelSource::SubdivisionType::Reflected);
  analyzer->Compute();
  const auto *                       start = analyzer->GetModel(analyzer->GetModifiableTracker()->GetStartFrame());
  const itk::TetrahedralMeshTopology topology(start);
  const auto                         axis = itk::VentricularFunction::ComputeLongAxis(start, topology);
  const Vector3                      el(axis.Direction[0], axis.Direction[1], axis.Direction[2]);
  const Vector3                      c(axis.Centre[0], axis.Centre[1], axis.Centre[2]);
  const int                          endo = static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV);
  const int                          base = static_cast<int>(itk::SurfaceTagFlag::Base);
  // The endocardium's height range along the axis, cut in thirds.
  double low = 1e300, high = -1e300;
  for (const auto v : topology.GetSurfaceVertices())
  {
    const auto p = start->GetPoint(v);
    if ((start->GetSurfaceTag(v) & endo) && !(start->GetSurfaceTag(v) & base))
    {
      const double h = el.dot(Vector3(p[0], p[1], p[2]) - c);
      low = std::min(low, h);
      high = std::max(high, h);
    }
  }
  double worst = 0.0;
  for (unsigned int t = 0; t < analyzer->GetNumberOfFrames(); ++t)
  {
    const auto * model = analyzer->GetModel(t);
    double       turn[3] = { 0.0, 0.0, 0.0 };
    int          count[3] = { 0, 0, 0 };
    for (const auto v : topology.GetSurfaceVertices())
    {
      if (!(start->GetSurfaceTag(v) & endo) || (start->GetSurfaceTag(v) & base))
        continue;
      const auto    p = start->GetPoint(v), q = model->GetPoint(v);
      const Vector3 X(p[0], p[1], p[2]), x(q[0], q[1], q[2]);
      const Vector3 r = (X - c) - el * el.dot(X - c), s = (x - c) - el * el.dot(x - c);
      if (r.norm() < 5.0) // near the axis the angle is ill-defined
        continue;
      const int level = std::min(2, static_cast<int>(3.0 * (el.dot(X - c) - low) / (high - low)));
      turn[level] += std::atan2(el.dot(r.cross(s)), r.dot(s)) * 180.0 / itk::Math::pi;
      ++count[level];
    }
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_GT(count[k], 0);
      worst = std::max(worst, std::abs(turn[k] / count[k]));
    }
  }
  std::cout << "untwisted phantom, reflected model: largest mean turn of a third of the endocardium " << worst << " deg"
            << std::endl;
  EXPECT_LT(worst, 0.75);
}

TEST(CardiacMotionAnalyzer, SetsUpBothStagesFromTheInitializer)
{
  // The apex plane (HoldApex) and the minimum wall, on the affine stage and on the local fit.
  auto sequence = dbm_tracking::Sequence(dbm_registration::Modality::BrightBlood);
  sequence->SetNumberOfFrames(5);
  auto analyzer = AnalyzerType::New();
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->SetModality(AnalyzerModality(dbm_registration::Modality::BrightBlood));
  EXPECT_TRUE(analyzer->GetHoldApex());
  analyzer->Initialize();
  auto *       tracker = analyzer->GetModifiableTracker();
  const auto * init = analyzer->GetModifiableInitializer();
  EXPECT_TRUE(tracker->GetModifiableRegistration()->GetHasApexPlane());
  ASSERT_TRUE(tracker->GetModifiableDeformableFilter()->GetHasApexPlane());
  EXPECT_EQ(tracker->GetModifiableDeformableFilter()->GetApexPlanePoint(), init->GetApexPlanePoint());
  EXPECT_LT((tracker->GetModifiableDeformableFilter()->GetApexPlaneNormal() - init->GetBasePlaneNormal()).GetNorm(),
            1e-12);
  // The minimum wall is the image's in-plane resolution: the larger in-plane spacing.
  const auto & spacing = sequence->GetOutput()->GetSpacing();
  const double pixel = std::max(spacing[0], spacing[1]);
  EXPECT_GT(pixel, 0.0);
  EXPECT_DOUBLE_EQ(tracker->GetModifiableRegistration()->GetModifiableBoundarySearch()->GetMinimumWallThickness(),
                   pixel);
  EXPECT_DOUBLE_EQ(tracker->GetModifiableDeformableFilter()->GetModifiableBoundarySearch()->GetMinimumWallThickness(),
                   pixel);
  EXPECT_TRUE(analyzer->GetWarnings().empty());
  analyzer->HoldApexOff();
  analyzer->Initialize();
  EXPECT_FALSE(tracker->GetModifiableRegistration()->GetHasApexPlane());
  EXPECT_FALSE(tracker->GetModifiableDeformableFilter()->GetHasApexPlane());
  // SPECT does not show the cavity's tip: no bound even when asked for.
  auto spect = dbm_tracking::Sequence(dbm_registration::Modality::SPECT);
  spect->SetNumberOfFrames(5);
  analyzer->SetSequence(spect->GetOutput());
  analyzer->SetModality(AnalyzerModality(dbm_registration::Modality::SPECT));
  analyzer->HoldApexOn();
  analyzer->Initialize();
  EXPECT_FALSE(tracker->GetModifiableRegistration()->GetHasApexPlane());
  EXPECT_FALSE(tracker->GetModifiableDeformableFilter()->GetHasApexPlane());
  EXPECT_TRUE(analyzer->GetWarnings().empty());
  // SPECT read as bright blood is not told by the image (its seed is the bright apical wall, without holes): the
  // voxels, 4.5 mm against at most 3 in cine MR, are, and the warning says so from Initialize() on.
  analyzer->SetModality(AnalyzerModality(dbm_registration::Modality::BrightBlood));
  analyzer->Initialize();
  ASSERT_EQ(analyzer->GetWarnings().size(), 1u);
  EXPECT_NE(analyzer->GetWarnings()[0].find("the pixels are 4.5 mm in-plane, coarser than cine MR"), std::string::npos)
    << analyzer->GetWarnings()[0];
  EXPECT_NE(analyzer->GetWarnings()[0].find("set the modality to SPECT"), std::string::npos);
  // And black-blood MR read as SPECT (both show a dark cavity in a bright wall) the other way round.
  auto black = dbm_tracking::Sequence(dbm_registration::Modality::BlackBlood);
  analyzer->SetSequence(black->GetOutput());
  analyzer->SetModality(AnalyzerModality(dbm_registration::Modality::SPECT));
  analyzer->Initialize();
  ASSERT_EQ(analyzer->GetWarnings().size(), 1u);
  EXPECT_NE(analyzer->GetWarnings()[0].find("mm in-plane, finer than SPECT"), std::string::npos)
    << analyzer->GetWarnings()[0];
}

TEST(CardiacMotionAnalyzer, WarnsOfAStartWallThatIsNotAMeasurement)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "a start fit of half a minute: checked in the optimised build, not under the sanitizers";
#endif
  // A wall under the initialiser's 4 mm bound is clamped to it, and the start model built from it carries it: the
  // analyzer's warnings say so (the program writes them to summary.json); a start model given by the user is not
  // the initialiser's, and is not warned of.
  auto   sequence = dbm_tracking::Sequence(dbm_registration::Modality::BrightBlood);
  auto * phantom = sequence->GetModifiablePhantom();
  phantom->SetEpicardialShortRadius(phantom->GetEndocardialShortRadius() + 2.5);
  phantom->SetEpicardialLongRadius(phantom->GetEndocardialLongRadius() + 2.5);
  auto analyzer = AnalyzerType::New();
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->Initialize();
  const std::string wall = analyzer->GetModifiableInitializer()->GetWallWarning();
  EXPECT_NE(wall.find("at a bound of the measurement"), std::string::npos) << wall;
  const auto & warnings = analyzer->GetWarnings();
  EXPECT_NE(std::find(warnings.begin(), warnings.end(), wall), warnings.end());
  auto given = AnalyzerType::New();
  given->SetSequence(sequence->GetOutput());
  given->SetStartModel(analyzer->GetModifiableModelSource()->GetOutput());
  given->Initialize();
  EXPECT_EQ(std::find(given->GetWarnings().begin(), given->GetWarnings().end(), wall), given->GetWarnings().end());
}

TEST(CardiacMotionAnalyzer, UsageErrorsAreExplained)
{
  auto analyzer = AnalyzerType::New();
  EXPECT_NE(dbm_test::ExceptionText([&] { analyzer->Initialize(); }).find("no sequence"), std::string::npos);
  EXPECT_NE(dbm_test::ExceptionText([&] { analyzer->Track(); }).find("Initialize() first"), std::string::npos);
  EXPECT_NE(dbm_test::ExceptionText([&] { analyzer->GetModel(0); }).find("Quantify() first"), std::string::npos);
  auto sequence = dbm_tracking::Sequence(dbm_registration::Modality::SPECT);
  analyzer->SetSequence(sequence->GetOutput());
  analyzer->SetSearchExtent(-1.0);
  EXPECT_NE(dbm_test::ExceptionText([&] { analyzer->Initialize(); }).find("search extent -1"), std::string::npos);
  analyzer->SetSearchExtent(10.0);
  analyzer->SetEpicardialNeighbourhoodTolerance(-2.0);
  EXPECT_NE(dbm_test::ExceptionText([&] { analyzer->Initialize(); }).find("epicardial neighbourhood tolerance -2"),
            std::string::npos);
  // A valid tolerance reaches the local fit's epicardial search, and only that surface's.
  using SurfaceClass = AnalyzerType::TrackerType::DeformableFilterType::SearchType::SurfaceClass;
  analyzer->SetEpicardialNeighbourhoodTolerance(4.0);
  analyzer->Initialize();
  const auto * search =
    analyzer->GetModifiableTracker()->GetModifiableDeformableFilter()->GetModifiableBoundarySearch();
  EXPECT_EQ(search->GetSurfaceParameters(SurfaceClass::Epicardium).NeighbourhoodTolerance, 4.0);
  EXPECT_EQ(search->GetSurfaceParameters(SurfaceClass::EndocardiumLV).NeighbourhoodTolerance, 0.0);
}

namespace
{
// Distance from p to triangle (a, b, c): the closest point by regions of the triangle's plane (Ericson, Real-Time
// Collision Detection, 5.1.5).
double
PointTriangleDistance(const Vector3 & p, const Vector3 & a, const Vector3 & b, const Vector3 & c)
{
  const Vector3 ab = b - a, ac = c - a, ap = p - a;
  const double  d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0)
    return ap.norm();
  const Vector3 bp = p - b;
  const double  d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3)
    return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vector3 cp = p - c;
  const double  d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6)
    return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denominator) + ac * (vc * denominator))).norm();
}

// Mean distance (mm) of the expert endocardial contour points of a phase to the fitted LV endocardium.
double
ContourDistance(const dbm_sunnybrook::Patient & patient, const itk::BiomechanicalModel * model, unsigned int phase)
{
  const auto triangles = itk::VentricularFunction::SurfaceTriangles(
    model, itk::TetrahedralMeshTopology(model), itk::SurfaceTagFlag::EndocardiumLV);
  double       total = 0.0;
  unsigned int count = 0;
  for (const auto & contour : patient.Endocardium)
  {
    if (contour.first.second != phase)
      continue;
    for (const auto & xy : contour.second)
    {
      const auto    q = dbm_sunnybrook::Physical(patient.Sequence, xy[0], xy[1], contour.first.first);
      const Vector3 e(q[0], q[1], q[2]);
      double        best = 1e300;
      for (const auto & t : triangles)
        best = std::min(best,
                        PointTriangleDistance(e,
                                              Vector3(t[0][0], t[0][1], t[0][2]),
                                              Vector3(t[1][0], t[1][1], t[1][2]),
                                              Vector3(t[2][0], t[2][1], t[2][2])));
      total += best;
      ++count;
    }
  }
  return total / count;
}
} // namespace

TEST(CardiacMotionAnalyzer, MeasuresTheSunnybrookPatientsAsTheExpertsDo)
{
#ifdef DBM_SANITIZED
  GTEST_SKIP() << "accuracy run of several minutes: checked in the optimised build, not under the sanitizers";
#endif
  // Real hearts, nothing given but the study: volumes by disc summation over the slices the experts contoured
  // (the fitted cavity's section on each slice times the slice spacing), EF, and the distance of the expert
  // endocardial contour points to the fitted endocardium at ED and ES.
  // SCD0000201 is held to issue 15's targets (EF within 5 points, volumes within 10 %, 2.5 mm); SCD0000101, which
  // does not meet them yet, to what the method reaches today (see the README's table), so that a change that
  // makes it worse fails.
  if (!dbm_sunnybrook::Available())
  {
    GTEST_SKIP() << "the Sunnybrook data are not at " << dbm_sunnybrook::Root();
  }
  struct Bound
  {
    const char * name;
    double       volume, ef, distance;
    unsigned int capped; // fits that may stop at their cap, of 40
  };
  // With the defaults (slices' intensities evened out, apex held, matches that do not cross the wall) SCD0000201
  // meets the targets: EDV +1.3 %, ESV +2.0 %, EF 0.5 points low, 2.48 / 2.16 mm. The first patient's
  // cavity is 20-24 % small (3.2 mm from the contours: trabeculae the experts leave in the cavity), EF 3.0 high.
  // Without the match flip damping 11 and 17 fits stopped at their cap; with it 4 and 9 (still creeping).
  for (const Bound & bound : { Bound{ "SCD0000101", 0.26, 4.0, 3.5, 6 }, Bound{ "SCD0000201", 0.10, 5.0, 2.5, 12 } })
  {
    const auto patient = dbm_sunnybrook::Load(bound.name);
    auto       analyzer = AnalyzerType::New();
    analyzer->SetSequence(patient.Sequence);
    analyzer->Compute();
    // The start model's wall is measured on the evened slices too, not clamped.
    EXPECT_EQ(analyzer->GetModifiableInitializer()->GetWallWarning(), "") << bound.name;
    std::vector<unsigned int> ed, es;
    for (const auto & c : patient.Endocardium)
    {
      if (c.first.second == patient.EndDiastolicPhase)
        ed.push_back(c.first.first);
      if (c.first.second == patient.EndSystolicPhase)
        es.push_back(c.first.first);
    }
    const double edv = analyzer->DiscSummationVolume(patient.EndDiastolicPhase, ed) / 1000;
    const double esv = analyzer->DiscSummationVolume(patient.EndSystolicPhase, es) / 1000;
    const double ef = 100 * (edv - esv) / edv;
    const double dED =
      ContourDistance(patient, analyzer->GetModel(patient.EndDiastolicPhase), patient.EndDiastolicPhase);
    const double dES = ContourDistance(patient, analyzer->GetModel(patient.EndSystolicPhase), patient.EndSystolicPhase);
    std::cout << bound.name << ": disc EDV " << edv << " mL (experts " << patient.EndDiastolicVolume << "), ESV " << esv
              << " (" << patient.EndSystolicVolume << "), EF " << ef << " % (" << patient.EjectionFraction
              << "); contour distance " << dED << " mm at ED, " << dES << " mm at ES; closed-cavity EF "
              << 100 * analyzer->GetSummary().Closed.EjectionFraction << " %, ED/ES frames "
              << analyzer->GetSummary().Closed.EndDiastolicFrame << "/"
              << analyzer->GetSummary().Closed.EndSystolicFrame << "; fits at their cap "
              << analyzer->GetModifiableTracker()->GetFramesAtIterationCap().size() << std::endl;
    // Slice by slice (printed: where the cavity differs from the experts'), the fitted section against the area
    // the expert's polygon encloses.
    for (const auto & contour : patient.Endocardium)
    {
      const double expert = dbm_sunnybrook::AreaAndCentroid(contour.second)[0] * patient.Sequence->GetSpacing()[0] *
                            patient.Sequence->GetSpacing()[1];
      std::cout << "  phase " << contour.first.second << " slice " << contour.first.first << ": section "
                << analyzer->SliceSectionArea(contour.first.second, contour.first.first) << " mm^2 (expert " << expert
                << ")" << std::endl;
    }
    EXPECT_NEAR(edv / patient.EndDiastolicVolume, 1.0, bound.volume) << bound.name;
    EXPECT_NEAR(esv / patient.EndSystolicVolume, 1.0, bound.volume) << bound.name;
    EXPECT_NEAR(ef, patient.EjectionFraction, bound.ef) << bound.name;
    EXPECT_LT(dED, bound.distance) << bound.name;
    EXPECT_LT(dES, bound.distance) << bound.name;
    EXPECT_LE(analyzer->GetModifiableTracker()->GetFramesAtIterationCap().size(), bound.capped) << bound.name;
    // Every vertex stays within half a slice of the imaged slab (the base is held at the basal slice).
    const auto   size = patient.Sequence->GetLargestPossibleRegion().GetSize();
    const double h = patient.Sequence->GetSpacing()[2];
    for (unsigned int t = 0; t < analyzer->GetNumberOfFrames(); ++t)
    {
      const auto * model = analyzer->GetModel(t);
      double       beyond = 0.0;
      for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
      {
        itk::ContinuousIndex<double, 4>       index;
        dbm_tracking::SequenceType::PointType p;
        for (unsigned int i = 0; i < 3; ++i)
          p[i] = model->GetPoint(v)[i];
        p[3] = patient.Sequence->GetOrigin()[3];
        patient.Sequence->TransformPhysicalPointToContinuousIndex(p, index);
        beyond = std::max({ beyond, (-0.5 - index[2]) * h, (index[2] - (size[2] - 0.5)) * h });
      }
      EXPECT_LE(beyond, 0.5 * h) << bound.name << " frame " << t;
    }
  }
}
