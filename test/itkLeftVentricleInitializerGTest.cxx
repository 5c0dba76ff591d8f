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
#include "dbmRegistrationHelpers.h"
#include "dbmSunnybrook.h"
#include "dbmTestHelpers.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkLeftVentricleInitializer.h"
#include "itkLeftVentricleModelSource.h"
#include "itkVentricularFunction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <tuple>

namespace
{
using SequenceType = itk::Image<float, 4>;
using SourceType = itk::CardiacPhantomImageSource<SequenceType>;
using InitializerType = itk::LeftVentricleInitializer<SequenceType>;

struct Case
{
  const char *                  Name;
  SourceType::GridPresetType    Preset;
  InitializerType::ModalityType Modality;
  double                        Shift; // mm, the heart moved in the grid
  double                        Tilt;  // degrees, the long axis turned away from the slices' normal
  double                        Scale; // heart size
  // Slices planned on the default axis, and the heart's axis then turned by Tilt from it (towards the world's z):
  // the slices are oblique to the heart by the tilt and the preset's 8.5 degrees of planning error combined (25
  // degrees for the case below; the test prints it).
  bool Misplanned = false;
  // mm, the worst distance of a frame's base plane from the exact base on the axis: what each case reaches (the
  // misplanned ones' base crosses several slices, which a plane parallel to them does not follow).
  double BasePlane = 1.0;
};

// The phantom's sequence as the tests' scanner gives it (dbm_registration::AsScanned).
SequenceType::Pointer
Render(SourceType * source, bool spect)
{
  dbm_registration::AsScanned(source, spect);
  source->Update();
  SequenceType::Pointer sequence = source->GetOutput();
  sequence->DisconnectPipeline();
  return sequence;
}

// The truncated spheroid's centroid along its axis (phantom frame): z = integral z A(z) dz / V over [-rl, zb].
double
CavityCentroid(double rl, double zb)
{
  const auto moment = [rl](double z, int k) {
    return std::pow(z, k + 1) / (k + 1) - std::pow(z, k + 3) / ((k + 3) * rl * rl);
  };
  return (moment(zb, 1) - moment(-rl, 1)) / (moment(zb, 0) - moment(-rl, 0));
}

// GoogleTest prints a parameter as its bytes otherwise (here a pointer among them): the case's name.
void
PrintTo(const Case & c, std::ostream * os)
{
  *os << c.Name;
}
} // namespace

class LeftVentricleInitializerOnThePhantom : public ::testing::TestWithParam<Case>
{};

TEST_P(LeftVentricleInitializerOnThePhantom, FindsTheVentricleFromTheImageAlone)
{
  const Case c = GetParam();
  auto       source = SourceType::New();
  auto *     phantom = source->GetModifiablePhantom();
  phantom->SetEndocardialShortRadius(27.0 * c.Scale);
  phantom->SetEndocardialLongRadius(52.0 * c.Scale);
  phantom->SetEpicardialShortRadius(27.0 * c.Scale + 10.0);
  phantom->SetEpicardialLongRadius(52.0 * c.Scale + 9.0);
  phantom->SetBaseHeight(28.0 * c.Scale);
  itk::Vector<double, 3> axis = phantom->GetLongAxis();
  itk::Vector<double, 3> across;
  across[0] = axis[1];
  across[1] = -axis[0];
  across[2] = 0.0;
  across.Normalize();
  if (c.Misplanned)
  {
    source->SetGridPreset(c.Preset);
    across = itk::CrossProduct(across, axis);
  }
  const double tilt = c.Tilt * M_PI / 180.0;
  phantom->SetLongAxis(axis * std::cos(tilt) + across * std::sin(tilt));
  if (!c.Misplanned)
  {
    source->SetGridPreset(c.Preset); // the slices planned on the tilted heart (8.5 degrees off its axis)
  }
  auto centre = phantom->GetCenter();
  centre[0] += c.Shift;
  centre[1] -= 0.5 * c.Shift;
  phantom->SetCenter(centre);
  source->SetShadingAmplitude(0.3);
  const auto sequence = Render(source, c.Preset == SourceType::GridPresetType::SPECT64);
  auto       initializer = InitializerType::New();
  initializer->SetSequence(sequence);
  initializer->SetModality(c.Modality);
  initializer->Compute();

  // Exact: the cavity's centroid and axis, the end-diastolic volume, the ED and ES frames.
  const double zc = CavityCentroid(phantom->GetEndocardialLongRadius(), phantom->GetBaseHeight());
  const auto   trueCentre = phantom->GetCenter() + phantom->GetLongAxis() * zc;
  const double centreError = initializer->GetCentre().EuclideanDistanceTo(trueCentre);
  const double axisError = std::acos(std::min(1.0, initializer->GetLongAxis() * phantom->GetLongAxis())) * 180.0 / M_PI;
  const double volumeError = initializer->GetEndDiastolicVolume() / phantom->GetCavityVolume(0.0) - 1.0;
  unsigned int es = 0;
  for (unsigned int t = 1; t < source->GetNumberOfFrames(); ++t)
    if (phantom->GetCavityVolume(source->GetFramePhase(t)) < phantom->GetCavityVolume(source->GetFramePhase(es)))
      es = t;
  std::cout << c.Name << ": centre " << centreError << " mm (along the axis "
            << (initializer->GetCentre() - trueCentre) * phantom->GetLongAxis() << "), axis " << axisError
            << " deg, ED volume " << 100 * volumeError << " %, ED/ES " << initializer->GetEndDiastolicFrame() << "/"
            << initializer->GetEndSystolicFrame() << " (exact 0/" << es << "), blood "
            << initializer->GetBloodIntensity() << ", myocardium " << initializer->GetMyocardiumIntensity() << ", wall "
            << initializer->GetWallThickness() << " mm, cavity " << initializer->GetEndocardialRadius() << " / "
            << initializer->GetEndocardialLongRadius() << " / " << initializer->GetBaseHeight() << " mm (exact "
            << phantom->GetEndocardialShortRadius() << " / " << phantom->GetEndocardialLongRadius() << " / "
            << phantom->GetBaseHeight() << "), slices " << initializer->GetApicalSlice() << "-"
            << initializer->GetBasalSlice() << std::endl;
  // SPECT's voxels are 4.5 mm and its ring is open at the base, whose last sections are lost: there the centre is
  // asked to within a voxel and a half (6.75 mm). On MR, 3 mm or a third of a slice: the sections' centroid counts
  // the apical slice's partial-volume section at the slice's centre (179 mm^2 on 10 mm black-blood slices, where
  // the exact section is none), 3.1 mm apical of the cavity's centroid there.
  const bool   spect = c.Preset == SourceType::GridPresetType::SPECT64;
  const double slice = sequence->GetSpacing()[2];
  EXPECT_LT(centreError, spect ? 1.5 * 4.5 : std::max(3.0, slice / 3.0));
  // The centroids of a spheroid's parallel sections lie on its diameter conjugate to them, which leans from the
  // axis by atan((rs / rl)^2 tan(obliquity)) (7.2 degrees for the misplanned case, 2.2 for the preset's planning):
  // the axis, a line through the slice centroids, is asked within 4 degrees of that lean, or 10.
  itk::Vector<double, 3> sliceNormal;
  for (unsigned int i = 0; i < 3; ++i)
    sliceNormal[i] = sequence->GetDirection()(i, 2);
  const double obliquity = std::acos(std::min(1.0, std::abs(sliceNormal * phantom->GetLongAxis())));
  const double ratio = phantom->GetEndocardialShortRadius() / phantom->GetEndocardialLongRadius();
  const double lean = std::atan(ratio * ratio * std::tan(obliquity)) * 180.0 / M_PI;
  std::cout << c.Name << ": slices " << obliquity * 180.0 / M_PI << " deg oblique to the axis, centroid line lean "
            << lean << " deg" << std::endl;
  EXPECT_LT(axisError, std::max(10.0, lean + 4.0));
  EXPECT_LT(std::abs(volumeError), 0.15);
  EXPECT_EQ(initializer->GetModalityWarning(), "");
  EXPECT_EQ(initializer->GetWallWarning(), "");
  EXPECT_EQ(initializer->GetEndDiastolicFrame(), 0u);
  EXPECT_EQ(initializer->GetEndSystolicFrame(), es);
  // Levels within 20 % of the tissues' (shading moves them about the mean by up to 15 %).
  EXPECT_NEAR(
    initializer->GetBloodIntensity() / source->GetTissueIntensity(itk::CardiacPhantom::Tissue::LVCavity), 1.0, 0.2);
  EXPECT_NEAR(initializer->GetMyocardiumIntensity() /
                source->GetTissueIntensity(itk::CardiacPhantom::Tissue::LVMyocardium),
              1.0,
              0.2);
  // The apex plane bounds the cavity at the apical edge of the most apical slice that shows it: the exact tip is
  // within a slice of it (the tip lies between that slice's centre and the next one's), and its point is on the
  // measured axis. SPECT within two: its run of slices is found on the temporal maximum, where only what is blood
  // at every phase is dark, and the section of the slice beyond can fall short of the 100 mm^2 a candidate needs
  // (SPECT shifted: the tip 7.7 mm beyond the plane). The analyzer sets no apex bound on SPECT.
  const auto   trueTip = phantom->GetCenter() - phantom->GetLongAxis() * phantom->GetEndocardialLongRadius();
  const double tipToPlane = (trueTip - initializer->GetApexPlanePoint()) * initializer->GetBasePlaneNormal();
  const auto   fromCentre = initializer->GetApexPlanePoint() - initializer->GetCentre();
  std::cout << c.Name << ": exact cavity tip " << tipToPlane << " mm from the apex plane (slices "
            << sequence->GetSpacing()[2] << " mm)" << std::endl;
  EXPECT_LE(std::abs(tipToPlane), (spect ? 2.0 : 1.0) * slice);
  EXPECT_LT((fromCentre - initializer->GetLongAxis() * (fromCentre * initializer->GetLongAxis())).GetNorm(), 1e-9);
  // Each frame's base plane against the exact base where the phantom's axis meets it, along the plane's normal (the
  // slices' normal): the plane moves into the slice beyond by its partial volume (of the blood pool in bright
  // blood, of the myocardium in dark blood).
  double worstBase = 0.0;
  for (unsigned int t = 0; t < source->GetNumberOfFrames(); ++t)
  {
    const auto onAxis = phantom->GetCenter() + phantom->GetLongAxis() * phantom->GetBaseHeight();
    const auto exactBase = onAxis + phantom->GetDisplacement(onAxis, source->GetFramePhase(t));
    worstBase = std::max(
      worstBase, std::abs((initializer->GetBasePlanePoints()[t] - exactBase) * initializer->GetBasePlaneNormal()));
  }
  std::cout << c.Name << ": worst base plane error " << worstBase << " mm" << std::endl;
  EXPECT_LT(worstBase, c.BasePlane);
  // The generic model set up from the measurements holds the measured cavity, aligned to it.
  auto model = itk::LeftVentricleModelSource::New();
  initializer->ConfigureModelSource(model);
  model->Update();
  const auto transform = initializer->ComputeInitialTransform(model->GetOutput());
  auto       moved = itk::BiomechanicalModel::New();
  moved->DeepCopy(model->GetOutput());
  for (itk::IdentifierType v = 0; v < moved->GetNumberOfPoints(); ++v)
    moved->SetPoint(v, transform->TransformPoint(moved->GetPoint(v)));
  const auto movedAxis = itk::VentricularFunction::ComputeLongAxis(moved, itk::TetrahedralMeshTopology(moved));
  EXPECT_LT(std::acos(std::min(1.0, movedAxis.Direction * initializer->GetLongAxis())), 1e-6);
  EXPECT_LT(movedAxis.Centre.EuclideanDistanceTo(trueCentre), spect ? 8.0 : 6.0);
}

INSTANTIATE_TEST_SUITE_P(
  Modalities, LeftVentricleInitializerOnThePhantom,
  ::testing::Values(
    Case{ "bFFE", SourceType::GridPresetType::BFFE256x256x18, InitializerType::ModalityType::BrightBloodMR, 0, 0, 1 },
    Case{ "bFFE shifted tilted small",
          SourceType::GridPresetType::BFFE256x256x18,
          InitializerType::ModalityType::BrightBloodMR,
          18,
          12,
          0.8 },
    Case{ "bFFE misplanned",
          SourceType::GridPresetType::BFFE256x256x18,
          InitializerType::ModalityType::BrightBloodMR,
          0,
          19.3,
          1,
          true,
          7.5 },
    // Dark blood: the planes read the myocardium's partial volume (the blood's has no contrast with what lies
    // beyond the base); before, they were whole slices, 7.8 mm off here (9.6 and 12.1 in the next two cases).
    Case{ "black blood",
          SourceType::GridPresetType::BlackBlood256x256x9,
          InitializerType::ModalityType::BlackBloodMR,
          0,
          0,
          1,
          false,
          1.5 },
    Case{ "black blood shifted tilted large",
          SourceType::GridPresetType::BlackBlood256x256x9,
          InitializerType::ModalityType::BlackBloodMR,
          -12,
          8,
          1.05,
          false,
          2.5 },
    // 14 degrees oblique: the basal slice's ring opens into the background above the base, at every frame.
    Case{ "black blood shifted tilted large misplanned",
          SourceType::GridPresetType::BlackBlood256x256x9,
          InitializerType::ModalityType::BlackBloodMR,
          -12,
          8,
          1.05,
          true,
          5.0 },
    // SPECT's 4.5 mm pixels mix the moving wall with blood: few pixels, if any, are myocardium at every phase, and
    // the planes stay at or near whole slices.
    Case{ "SPECT", SourceType::GridPresetType::SPECT64, InitializerType::ModalityType::SPECT, 0, 0, 1, false, 5.0 },
    Case{ "SPECT shifted",
          SourceType::GridPresetType::SPECT64,
          InitializerType::ModalityType::SPECT,
          10,
          5,
          0.9,
          false,
          2.0 }),
  [](const ::testing::TestParamInfo<Case> & testCase) {
    std::string name = testCase.param.Name;
    for (auto & ch : name)
      if (!std::isalnum(static_cast<unsigned char>(ch)))
        ch = '_';
    return name;
  });

TEST(LeftVentricleInitializer, MeasuresTheShadingAcrossTheStack)
{
  // The phantom's long-axis shading, 1 + A (0.5 - u) at long-axis position u, is uniform over each slice of the
  // untilted heart: each LV slice's scale relative to the middle one's is the exact ratio of the shading at the
  // slices' centres on the axis (A = 0.3: the apex 1.35 times as bright as the base; Rician noise, SNR 20), the
  // partial-volume apical section included (its own blood level reads 25 % dim, so it takes the trend's).
  auto source = SourceType::New();
  source->SetGridPreset(SourceType::GridPresetType::BFFE256x256x18);
  const double amplitude = 0.3;
  source->SetShadingAmplitude(amplitude);
  const auto sequence = Render(source, false);
  auto       initializer = InitializerType::New();
  initializer->SetSequence(sequence);
  initializer->Compute();
  const auto & scales = initializer->GetSliceIntensityScales();
  ASSERT_EQ(scales.size(), sequence->GetLargestPossibleRegion().GetSize(2));
  const auto shading = [&](unsigned int k) {
    // The slice's point on the phantom's axis.
    itk::ContinuousIndex<double, 4> index;
    index[0] = index[1] = 0.0;
    index[2] = k;
    index[3] = 0.0;
    SequenceType::PointType p4;
    sequence->TransformContinuousIndexToPhysicalPoint(index, p4);
    itk::CardiacPhantom::PointType p;
    for (unsigned int i = 0; i < 3; ++i)
      p[i] = p4[i];
    const auto & phantom = *source->GetModifiablePhantom();
    const auto   onAxis =
      phantom.GetCenter() + phantom.GetLongAxis() * ((p - phantom.GetCenter()) * phantom.GetLongAxis());
    return 1.0 + amplitude * (0.5 - phantom.GetLongAxisPosition(onAxis));
  };
  const unsigned int lo = std::min(initializer->GetApicalSlice(), initializer->GetBasalSlice());
  const unsigned int hi = std::max(initializer->GetApicalSlice(), initializer->GetBasalSlice());
  const unsigned int mid = (lo + hi) / 2;
  double             worst = 0.0;
  for (unsigned int k = lo; k <= hi; ++k)
  {
    const double measured = scales[k] / scales[mid], exact = shading(k) / shading(mid);
    std::cout << "slice " << k << ": scale ratio " << measured << " (exact " << exact << ")" << std::endl;
    worst = std::max(worst, std::abs(measured / exact - 1.0));
  }
  EXPECT_LT(worst, 0.03);
}

TEST(LeftVentricleInitializer, FindsTheVentricleOfTheSunnybrookPatients)
{
  if (!dbm_sunnybrook::Available())
  {
    GTEST_SKIP() << "the Sunnybrook data are not at " << dbm_sunnybrook::Root();
  }
  for (const char * name : { "SCD0000101", "SCD0000201" })
  {
    const auto p = dbm_sunnybrook::Load(name);
    auto       initializer = InitializerType::New();
    initializer->SetSequence(p.Sequence);
    initializer->Compute();
    EXPECT_EQ(initializer->GetWallWarning(), "") << name; // its wall is a measurement (9.5 and 5.5 mm)
    // The experts' cavity at ED: area-weighted centroid of the contours, and the line through their centroids.
    const double                 sx = p.Sequence->GetSpacing()[0], sy = p.Sequence->GetSpacing()[1];
    Eigen::Vector3d              centre = Eigen::Vector3d::Zero();
    double                       total = 0;
    std::vector<Eigen::Vector3d> centroids;
    std::vector<double>          blood, myocardium;
    for (const auto & contour : p.Endocardium)
    {
      if (contour.first.second != p.EndDiastolicPhase)
        continue;
      const unsigned int k = contour.first.first;
      const auto         ac = dbm_sunnybrook::AreaAndCentroid(contour.second);
      const auto         q = dbm_sunnybrook::Physical(p.Sequence, ac[1], ac[2], k);
      centroids.emplace_back(q[0], q[1], q[2]);
      centre += ac[0] * sx * sy * centroids.back();
      total += ac[0] * sx * sy;
      const auto epicardium = p.Epicardium.find(contour.first);
      for (unsigned int y = 0; y < 256; ++y)
        for (unsigned int x = 0; x < 256; ++x)
        {
          const float v = p.Sequence->GetPixel({ { x, y, k, p.EndDiastolicPhase } });
          const bool  in = dbm_sunnybrook::Inside(contour.second, x, y);
          if (in)
            blood.push_back(v);
          else if (epicardium != p.Epicardium.end() && dbm_sunnybrook::Inside(epicardium->second, x, y))
            myocardium.push_back(v);
        }
    }
    centre /= total;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto & c : centroids)
      mean += c / centroids.size();
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const auto & c : centroids)
      scatter += (c - mean) * (c - mean).transpose();
    const Eigen::Vector3d expertAxis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
    const auto            median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    const Eigen::Vector3d found(initializer->GetCentre()[0], initializer->GetCentre()[1], initializer->GetCentre()[2]);
    const Eigen::Vector3d axis(
      initializer->GetLongAxis()[0], initializer->GetLongAxis()[1], initializer->GetLongAxis()[2]);
    const double       centreError = (found - centre).norm();
    const double       axisError = std::acos(std::min(1.0, std::abs(axis.dot(expertAxis)))) * 180.0 / M_PI;
    const auto &       curve = initializer->GetBloodVolumeCurve();
    const unsigned int ed = initializer->GetEndDiastolicFrame(), es = initializer->GetEndSystolicFrame();
    std::cout << name << ": centre " << centreError << " mm, axis " << axisError << " deg, blood "
              << initializer->GetBloodIntensity() << " (experts " << median(blood) << "), myocardium "
              << initializer->GetMyocardiumIntensity() << " (" << median(myocardium) << "), ED/ES " << ed << "/" << es
              << " (README " << p.EndDiastolicPhase << "/" << p.EndSystolicPhase << "), slices "
              << initializer->GetApicalSlice() << "-" << initializer->GetBasalSlice() << ", wall "
              << initializer->GetWallThickness() << " mm" << std::endl;
    EXPECT_LT(centreError, 5.0);
    EXPECT_LT(axisError, 15.0);
    EXPECT_EQ(initializer->GetModalityWarning(), "") << name;
    EXPECT_NEAR(initializer->GetBloodIntensity() / median(blood), 1.0, 0.2);
    EXPECT_NEAR(initializer->GetMyocardiumIntensity() / median(myocardium), 1.0, 0.2);
    // The README's frames, or a neighbour whose blood volume is within 3 %.
    const auto near = [&](unsigned int frame, unsigned int expected) {
      const int d = std::abs(static_cast<int>(frame) - static_cast<int>(expected));
      return frame == expected || ((d == 1 || d == 19) && std::abs(curve[frame] / curve[expected] - 1.0) < 0.03);
    };
    EXPECT_TRUE(near(ed, p.EndDiastolicPhase)) << curve[ed] << " vs " << curve[p.EndDiastolicPhase];
    EXPECT_TRUE(near(es, p.EndSystolicPhase)) << curve[es] << " vs " << curve[p.EndSystolicPhase];
    // The base is towards the atria: the basal slice is among the experts' most basal ones.
    EXPECT_GT(initializer->GetLongAxis() * initializer->GetBasePlaneNormal(), 0.9);
  }
}

TEST(LeftVentricleInitializer, SequencesItCannotReadAreErrors)
{
  auto        initializer = InitializerType::New();
  std::string text = dbm_test::ExceptionText([&] { initializer->Compute(); });
  EXPECT_NE(text.find("no sequence"), std::string::npos) << text;
  auto still = SequenceType::New();
  still->SetRegions(SequenceType::SizeType{ { 32, 32, 4, 5 } });
  still->Allocate(true);
  initializer->SetSequence(still);
  text = dbm_test::ExceptionText([&] { initializer->Compute(); });
  EXPECT_NE(text.find("does not change over time"), std::string::npos) << text;
  auto shortSequence = SequenceType::New();
  shortSequence->SetRegions(SequenceType::SizeType{ { 32, 32, 4, 2 } });
  shortSequence->Allocate(true);
  initializer->SetSequence(shortSequence);
  text = dbm_test::ExceptionText([&] { initializer->Compute(); });
  EXPECT_NE(text.find("3 frames"), std::string::npos) << text;
  auto model = itk::LeftVentricleModelSource::New();
  text = dbm_test::ExceptionText([&] { initializer->ConfigureModelSource(model); });
  EXPECT_NE(text.find("Compute() first"), std::string::npos) << text;
}

TEST(LeftVentricleInitializer, AModalityThatDoesNotFitTheImageIsAnError)
{
  // Bright blood is the default: a black-blood study read so would take its bright myocardial ring for the cavity
  // (measured before the check: ED and ES frames swapped, the ED volume 1.5 times the exact). Dark blood asked of a
  // bright-blood study finds no dark cavity enclosed by bright myocardium. Both say what they found.
  using PresetType = SourceType::GridPresetType;
  using ModalityType = InitializerType::ModalityType;
  for (const auto & c : { std::make_tuple(PresetType::BlackBlood256x256x9, ModalityType::BrightBloodMR, "ring around"),
                          std::make_tuple(PresetType::BFFE256x256x18, ModalityType::BlackBloodMR, "no LV-like cavity"),
                          std::make_tuple(PresetType::BFFE256x256x18, ModalityType::SPECT, "no LV-like cavity") })
  {
    auto source = SourceType::New();
    source->SetGridPreset(std::get<0>(c));
    const auto sequence = Render(source, false);
    auto       initializer = InitializerType::New();
    initializer->SetSequence(sequence);
    initializer->SetModality(std::get<1>(c));
    const std::string text = dbm_test::ExceptionText([&] { initializer->Compute(); });
    EXPECT_NE(text.find(std::get<2>(c)), std::string::npos) << text;
    EXPECT_NE(text.find("modality"), std::string::npos) << text;
  }
}

TEST(LeftVentricleInitializer, SaysWhenTheWallIsNotAMeasurement)
{
  // The wall is measured between 4 and 20 mm. A phantom whose wall is 2.5 mm (under the bound) gets the bound and
  // a warning that says so; its 10 mm wall gets neither.
  for (const double wall : { 2.5, 10.0 })
  {
    auto source = SourceType::New();
    source->SetGridPreset(SourceType::GridPresetType::BFFE256x256x18);
    auto * phantom = source->GetModifiablePhantom();
    phantom->SetEpicardialShortRadius(phantom->GetEndocardialShortRadius() + wall);
    phantom->SetEpicardialLongRadius(phantom->GetEndocardialLongRadius() + wall);
    const auto sequence = Render(source, false);
    auto       initializer = InitializerType::New();
    initializer->SetSequence(sequence);
    initializer->Compute();
    std::cout << "wall " << wall << " mm: measured " << initializer->GetWallThickness() << " mm, warning \""
              << initializer->GetWallWarning() << "\"" << std::endl;
    if (wall < 4.0)
    {
      EXPECT_EQ(initializer->GetWallThickness(), 4.0);
      EXPECT_NE(initializer->GetWallWarning().find("at a bound of the measurement, 4 mm"), std::string::npos)
        << initializer->GetWallWarning();
    }
    else
    {
      EXPECT_NEAR(initializer->GetWallThickness(), wall, 1.5);
      EXPECT_EQ(initializer->GetWallWarning(), "");
    }
  }
}

TEST(LeftVentricleInitializer, MissingImagesAreErrors)
{
  // A blank image (one value throughout) is data missing from the study. Before the check, the bFFE phantom with
  // its middle slice blanked went through CardiacMotionAnalysis to EDV 46 mL and EF 38.6 % (exact 120.8 mL,
  // 54.7 %), and with a frame blanked its fit diverged with a message about the material. Blank slices at the
  // stack's ends are padding and change nothing.
  auto source = SourceType::New();
  source->SetGridPreset(SourceType::GridPresetType::BFFE256x256x18);
  const auto sequence = Render(source, false);
  const auto size = sequence->GetLargestPossibleRegion().GetSize();
  // blank(slice, frame)
  const auto blanked = [&](const std::function<bool(unsigned int, unsigned int)> & blank, float value) {
    return dbm_test::WithVoxelsSet(
      sequence.GetPointer(),
      [&](const SequenceType::IndexType & i) {
        return blank(static_cast<unsigned int>(i[2]), static_cast<unsigned int>(i[3]));
      },
      value);
  };
  const auto computed = [](const SequenceType * s) {
    auto initializer = InitializerType::New();
    initializer->SetSequence(s);
    return initializer;
  };
  const unsigned int middle = size[2] / 2;
  for (const auto & c :
       { std::make_pair(blanked([](unsigned int, unsigned int t) { return t == 2; }, 0.0f),
                        std::string("frame 2 is blank (every pixel 0): a phase is missing")),
         std::make_pair(blanked([&](unsigned int k, unsigned int) { return k == middle; }, 7.0f),
                        "slice " + std::to_string(middle) +
                          " is blank in every frame (every pixel 7), between slices 0 and " +
                          std::to_string(size[2] - 1)),
         std::make_pair(blanked([&](unsigned int k, unsigned int t) { return k == middle && t == 1; }, 0.0f),
                        "slice " + std::to_string(middle) + " of frame 1 is blank (every pixel 0), between slices " +
                          std::to_string(middle - 1) + " and " + std::to_string(middle + 1)) })
  {
    auto              initializer = computed(c.first);
    const std::string text = dbm_test::ExceptionText([&] { initializer->Compute(); });
    EXPECT_NE(text.find(c.second), std::string::npos) << text;
  }
  // Padding: a blank slice at each end of the stack. The ventricle found is the one found without them.
  auto whole = computed(sequence);
  whole->Compute();
  auto padded = computed(blanked([&](unsigned int k, unsigned int) { return k == 0 || k == size[2] - 1; }, 0.0f));
  EXPECT_NO_THROW(padded->Compute());
  EXPECT_LT(padded->GetCentre().EuclideanDistanceTo(whole->GetCentre()), 1e-9);
  EXPECT_NEAR(padded->GetEndDiastolicVolume(), whole->GetEndDiastolicVolume(), 1e-9);
  // A non-finite value is named with its frame.
  auto nan = computed(
    blanked([](unsigned int k, unsigned int t) { return k == 4 && t == 3; }, std::numeric_limits<float>::quiet_NaN()));
  const std::string text = dbm_test::ExceptionText([&] { nan->Compute(); });
  EXPECT_NE(text.find("non-finite value at frame 3"), std::string::npos) << text;
}
