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
#include "dbmTestHelpers.h"
#include "itkCardiacPhantom.h"
#include "itkCardiacPhantomImageSource.h"

#include "itkImageRegionConstIterator.h"
#include "itkStreamingImageFilter.h"
#include "vnl/vnl_det.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace
{
using PhantomType = itk::CardiacPhantom;
using PointType = PhantomType::PointType;
using Tissue = PhantomType::Tissue;
using FrameType = itk::Image<float, 3>;
using SequenceType = itk::Image<float, 4>;
using FrameSourceType = itk::CardiacPhantomImageSource<FrameType>;

// Random points in a box around the heart (world coordinates).
std::vector<PointType>
RandomPoints(const PhantomType * phantom, unsigned int count, unsigned int seed)
{
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(-70.0, 70.0);
  std::vector<PointType>                 points;
  for (unsigned int i = 0; i < count; ++i)
  {
    PointType p = phantom->GetCenter();
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] += u(rng);
    }
    points.push_back(p);
  }
  return points;
}

// World point of phantom-frame coordinates (x along the frame's x axis, y its y axis, z the long axis).
PointType
FramePoint(const PhantomType * phantom, double x, double y, double z)
{
  const auto             axis = phantom->GetLongAxis();
  itk::Vector<double, 3> ex;
  ex.Fill(0.0);
  ex[0] = 1.0;
  ex -= axis * (ex * axis);
  ex.Normalize();
  itk::Vector<double, 3> ey;
  ey[0] = axis[1] * ex[2] - axis[2] * ex[1];
  ey[1] = axis[2] * ex[0] - axis[0] * ex[2];
  ey[2] = axis[0] * ex[1] - axis[1] * ex[0];
  return phantom->GetCenter() + ex * x + ey * y + axis * z;
}

// Voxel-count volume of every tissue at a phase, on a fine axis-aligned grid around the heart.
std::map<Tissue, double>
CountedVolumes(const PhantomType * phantom, double phase, double h)
{
  std::map<Tissue, double> volume;
  const double             half = 75.0;
  for (double x = -half; x < half; x += h)
  {
    for (double y = -half; y < half; y += h)
    {
      for (double z = -half; z < half; z += h)
      {
        PointType p = phantom->GetCenter();
        p[0] += x + 0.5 * h;
        p[1] += y + 0.5 * h;
        p[2] += z + 0.5 * h;
        volume[phantom->TissueAt(p, phase)] += h * h * h;
      }
    }
  }
  return volume;
}
} // namespace

TEST(CardiacPhantom, MotionAtEndDiastoleIsTheIdentity)
{
  auto phantom = PhantomType::New();
  for (const auto & p : RandomPoints(phantom, 500, 1))
  {
    EXPECT_LT(phantom->MapToPhase(p, 0.0).EuclideanDistanceTo(p), 1e-12);
    const auto f = phantom->GetDeformationGradient(p, 0.0);
    for (unsigned int i = 0; i < 3; ++i)
    {
      for (unsigned int j = 0; j < 3; ++j)
      {
        EXPECT_NEAR(f(i, j), i == j ? 1.0 : 0.0, 1e-12);
      }
    }
  }
  EXPECT_DOUBLE_EQ(phantom->GetActivation(0.0), 0.0);
  EXPECT_DOUBLE_EQ(phantom->GetActivation(phantom->GetEndSystolicPhase()), 1.0);
}

TEST(CardiacPhantom, InverseMapUndoesTheMotion)
{
  auto phantom = PhantomType::New();
  for (const double phase : { 0.1, 0.35, 0.6, 0.9 })
  {
    for (const auto & p : RandomPoints(phantom, 500, 2))
    {
      const PointType moved = phantom->MapToPhase(p, phase);
      EXPECT_LT(phantom->MapToReference(moved, phase).EuclideanDistanceTo(p), 1e-9) << "phase " << phase;
    }
  }
}

TEST(CardiacPhantom, DeformationGradientMatchesFiniteDifferences)
{
  auto         phantom = PhantomType::New();
  const double h = 1e-6;
  for (const auto & p : RandomPoints(phantom, 200, 3))
  {
    const auto f = phantom->GetDeformationGradient(p, 0.3);
    for (unsigned int j = 0; j < 3; ++j)
    {
      PointType a = p, b = p;
      a[j] -= h;
      b[j] += h;
      const auto column = (phantom->MapToPhase(b, 0.3) - phantom->MapToPhase(a, 0.3)) / (2 * h);
      for (unsigned int i = 0; i < 3; ++i)
      {
        // Central differences are accurate to about 1e-8 away from the tissue interfaces (where the map kinks).
        EXPECT_NEAR(f(i, j), column[i], 1e-5) << "point " << p;
      }
    }
  }
}

TEST(CardiacPhantom, EjectionFractionAndVolumeCurve)
{
  auto phantom = PhantomType::New();
  phantom->SetEjectionFraction(0.44);
  EXPECT_NEAR(phantom->GetTrueEjectionFraction(), 0.44, 1e-12);
  double minimum = 1e30, maximum = 0.0, argmin = -1.0;
  for (int k = 0; k < 1000; ++k)
  {
    const double v = phantom->GetCavityVolume(k / 1000.0);
    if (v < minimum)
    {
      minimum = v;
      argmin = k / 1000.0;
    }
    maximum = std::max(maximum, v);
  }
  EXPECT_NEAR(argmin, phantom->GetEndSystolicPhase(), 1e-3);
  EXPECT_NEAR((maximum - minimum) / maximum, 0.44, 1e-9);
  // Exact end-diastolic cavity: e pi rs^2 [(zb + rl) - (zb^3 + rl^3) / (3 rl^2)] with the defaults.
  const double rs = 27.0, rl = 52.0, zb = 28.0, e = 0.88;
  EXPECT_NEAR(phantom->GetCavityVolume(0.0),
              e * M_PI * rs * rs * ((zb + rl) - (zb * zb * zb + rl * rl * rl) / (3 * rl * rl)),
              1e-9);
}

TEST(CardiacPhantom, RenderedTissueVolumesMatchTheExactVolumes)
{
  // Counting voxel centres on a 0.75 mm grid: the partial-volume error of such a count is well below 0.5 %.
  auto phantom = PhantomType::New();
  for (const double phase : { 0.0, 0.35 })
  {
    auto         counted = CountedVolumes(phantom, phase, 0.75);
    const double cavity = counted[Tissue::LVCavity] + counted[Tissue::PapillaryMuscle];
    EXPECT_NEAR(cavity / phantom->GetCavityVolume(phase), 1.0, 0.005) << "phase " << phase;
    EXPECT_NEAR(counted[Tissue::LVMyocardium] / phantom->GetMyocardiumVolume(), 1.0, 0.005) << "phase " << phase;
    EXPECT_GT(counted[Tissue::PapillaryMuscle], 0.0);
    EXPECT_GT(counted[Tissue::RVCavity], 0.0);
    std::cout << "phase " << phase << ": cavity counted/exact - 1 = " << cavity / phantom->GetCavityVolume(phase) - 1
              << ", myocardium " << counted[Tissue::LVMyocardium] / phantom->GetMyocardiumVolume() - 1 << std::endl;
  }
}

TEST(CardiacPhantom, MyocardiumIsIncompressible)
{
  auto         phantom = PhantomType::New();
  unsigned int checked = 0;
  for (const auto & p : RandomPoints(phantom, 4000, 4))
  {
    if (phantom->TissueAt(p, 0.0) == Tissue::LVMyocardium)
    {
      const auto f = phantom->GetDeformationGradient(p, 0.35);
      EXPECT_NEAR(vnl_det(f.GetVnlMatrix()), 1.0, 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50u);
}

TEST(CardiacPhantom, StrainOfPureRadialThickening)
{
  auto phantom = PhantomType::New();
  phantom->SetLongitudinalShortening(0.0);
  phantom->SetTwist(0.0);
  phantom->SetEllipticity(1.0);
  phantom->SetEjectionFraction(0.5);
  // Hand derivation at end-systole, equatorial plane z = 0, radius r in the wall: lambda = 1, alpha^2 = 0.5,
  // r'^2 = alpha^2 R^2 + r^2 - R^2 with R = 27 the endocardial radius; dR/dz = 0 there, so
  // E_rr = ((r / r')^2 - 1) / 2, E_cc = ((r' / r)^2 - 1) / 2, E_ll = 0, no shear.
  const double R = 27.0;
  for (const double r : { 28.0, 32.0, 36.0 })
  {
    const double rNew = std::sqrt(0.5 * R * R + r * r - R * R);
    for (const double angle : { 0.0, 1.0, 2.5 })
    {
      const PointType p = FramePoint(phantom, r * std::cos(angle), r * std::sin(angle), 0.0);
      ASSERT_EQ(phantom->TissueAt(p, 0.0), Tissue::LVMyocardium);
      const auto e = phantom->GetGreenLagrangeStrain(p, 0.35);
      const auto radial = (FramePoint(phantom, std::cos(angle), std::sin(angle), 0.0) - phantom->GetCenter());
      const auto circ = (FramePoint(phantom, -std::sin(angle), std::cos(angle), 0.0) - phantom->GetCenter());
      const auto along = phantom->GetLongAxis();
      const auto project = [&](const itk::Vector<double, 3> & a, const itk::Vector<double, 3> & b) {
        return a * (e * b);
      };
      EXPECT_NEAR(project(radial, radial), 0.5 * ((r / rNew) * (r / rNew) - 1.0), 1e-12);
      EXPECT_NEAR(project(circ, circ), 0.5 * ((rNew / r) * (rNew / r) - 1.0), 1e-12);
      EXPECT_NEAR(project(along, along), 0.0, 1e-12);
      EXPECT_NEAR(project(radial, circ), 0.0, 1e-12);
      EXPECT_NEAR(project(radial, along), 0.0, 1e-12);
    }
  }
}

TEST(CardiacPhantom, BadParametersGiveClearErrors)
{
  auto phantom = PhantomType::New();
  phantom->SetEjectionFraction(1.2);
  EXPECT_NE(dbm_test::ExceptionText([&] { phantom->Validate(); }).find("ejection fraction 1.2"), std::string::npos);
  phantom = PhantomType::New();
  phantom->SetEpicardialShortRadius(10.0);
  EXPECT_NE(dbm_test::ExceptionText([&] { phantom->Validate(); }).find("epicardium 10"), std::string::npos);
  itk::Vector<double, 3> zero;
  zero.Fill(0.0);
  EXPECT_NE(dbm_test::ExceptionText([&] { phantom->SetLongAxis(zero); }).find("long axis"), std::string::npos);
}

TEST(CardiacPhantomImageSource, ModalitiesRenderTheirContrast)
{
  auto source = FrameSourceType::New();
  source->SetSupersampling(1);
  itk::Size<3> size = { { 1, 1, 1 } };
  source->SetSize(size);
  // One voxel at the cavity centre (mid-cavity, away from the papillary muscles), one in the lateral wall.
  auto * phantom = source->GetModifiablePhantom();
  for (const auto & c : { std::make_pair(FramePoint(phantom, -5.0, 0.0, 0.0), Tissue::LVCavity),
                          std::make_pair(FramePoint(phantom, 28.0, 0.0, 0.0), Tissue::LVMyocardium) })
  {
    source->SetOrigin(c.first);
    for (const auto modality : { FrameSourceType::ModalityType::BrightBloodMR,
                                 FrameSourceType::ModalityType::BlackBloodMR,
                                 FrameSourceType::ModalityType::SPECT,
                                 FrameSourceType::ModalityType::TissueLabels })
    {
      source->SetModality(modality);
      source->Update();
      EXPECT_EQ(source->GetOutput()->GetPixel({ { 0, 0, 0 } }),
                static_cast<float>(source->GetTissueIntensity(c.second)));
    }
  }
  source->SetModality(FrameSourceType::ModalityType::BrightBloodMR);
  EXPECT_GT(source->GetTissueIntensity(Tissue::LVCavity), 2 * source->GetTissueIntensity(Tissue::LVMyocardium));
  source->SetModality(FrameSourceType::ModalityType::BlackBloodMR);
  EXPECT_LT(2 * source->GetTissueIntensity(Tissue::LVCavity), source->GetTissueIntensity(Tissue::LVMyocardium));
}

TEST(CardiacPhantomImageSource, LabelImageCavityVolumeOnTheScannerGrid)
{
  // On the bFFE grid (1.3 x 1.3 x 6 mm voxels, oblique) the count of cavity voxel centres errs by the partial
  // volume of the voxels the surface cuts; these errors mostly cancel: within 2 % at ED and ES (measured 0.01 % and 1.4
  // %).
  auto source = FrameSourceType::New();
  source->SetModality(FrameSourceType::ModalityType::TissueLabels);
  const auto   spacing = source->GetSpacing();
  const double voxel = spacing[0] * spacing[1] * spacing[2];
  for (const double phase : { 0.0, 0.35 })
  {
    source->SetPhase(phase);
    source->Update();
    double                                   cavity = 0.0;
    itk::ImageRegionConstIterator<FrameType> it(source->GetOutput(), source->GetOutput()->GetLargestPossibleRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      const auto t = static_cast<Tissue>(static_cast<int>(it.Get()));
      cavity += (t == Tissue::LVCavity || t == Tissue::PapillaryMuscle) ? voxel : 0.0;
    }
    const double exact = source->GetModifiablePhantom()->GetCavityVolume(phase);
    EXPECT_NEAR(cavity / exact, 1.0, 0.02) << "phase " << phase;
    std::cout << "bFFE grid, phase " << phase << ": counted " << cavity / 1000 << " mL, exact " << exact / 1000 << " mL"
              << std::endl;
  }
}

TEST(CardiacPhantomImageSource, NoiseIsDeterministicStreamableAndHasTheSetLevel)
{
  const auto make = [](uint64_t seed, FrameSourceType::NoiseType noise) {
    auto source = FrameSourceType::New();
    source->SetGridPreset(FrameSourceType::GridPresetType::SPECT64);
    source->SetSupersampling(1);
    source->SetNoise(noise);
    source->SetSignalToNoiseRatio(10.0);
    source->SetSeed(seed);
    return source;
  };
  auto clean = make(1, FrameSourceType::NoiseType::None);
  clean->Update();
  auto noisy = make(7, FrameSourceType::NoiseType::Gaussian);
  noisy->Update();
  auto again = make(7, FrameSourceType::NoiseType::Gaussian);
  auto streamer = itk::StreamingImageFilter<FrameType, FrameType>::New();
  streamer->SetInput(again->GetOutput());
  streamer->SetNumberOfStreamDivisions(5);
  streamer->Update();
  auto other = make(8, FrameSourceType::NoiseType::Gaussian);
  other->Update();
  const auto                               region = clean->GetOutput()->GetLargestPossibleRegion();
  itk::ImageRegionConstIterator<FrameType> c(clean->GetOutput(), region), n(noisy->GetOutput(), region),
    s(streamer->GetOutput(), region), o(other->GetOutput(), region);
  double       sum = 0.0, sum2 = 0.0;
  unsigned int same = 0, differ = 0, count = 0;
  for (; !c.IsAtEnd(); ++c, ++n, ++s, ++o)
  {
    same += n.Get() == s.Get();
    differ += n.Get() != o.Get();
    const double d = n.Get() - c.Get();
    sum += d;
    sum2 += d * d;
    ++count;
  }
  EXPECT_EQ(same, count);
  EXPECT_GT(differ, count * 0.99);
  const double sigma = 1000.0 / 10.0; // SPECT myocardium / SNR
  EXPECT_NEAR(sum / count, 0.0, 4.0 * sigma / std::sqrt(count));
  EXPECT_NEAR(std::sqrt(sum2 / count), sigma, 0.02 * sigma);

  // Rician noise: the magnitude M of the signal A plus complex Gaussian noise has E[M^2] = A^2 + 2 sigma^2
  // exactly, whatever A, so the mean of M^2 - A^2 over all voxels is 2 sigma^2.
  auto rician = make(9, FrameSourceType::NoiseType::Rician);
  rician->Update();
  itk::ImageRegionConstIterator<FrameType> r(rician->GetOutput(), region);
  double                                   excess = 0.0;
  for (c.GoToBegin(); !c.IsAtEnd(); ++c, ++r)
  {
    excess += (static_cast<double>(r.Get()) * r.Get() - static_cast<double>(c.Get()) * c.Get()) / count;
  }
  EXPECT_NEAR(excess, 2.0 * sigma * sigma, 0.03 * 2.0 * sigma * sigma);
}

TEST(CardiacPhantomImageSource, SequenceFramesEqualSingleFrames)
{
  auto sequence = itk::CardiacPhantomImageSource<SequenceType>::New();
  sequence->SetGridPreset(itk::CardiacPhantomImageSource<SequenceType>::GridPresetType::BlackBlood256x256x9);
  itk::Size<3> size = { { 40, 36, 9 } };
  sequence->SetSize(size);
  sequence->SetSupersampling(2);
  sequence->Update();
  const SequenceType * seq = sequence->GetOutput();
  ASSERT_EQ(seq->GetLargestPossibleRegion().GetSize(3), 5u);
  EXPECT_DOUBLE_EQ(seq->GetSpacing()[3], 800.0 / 5);
  auto frame = FrameSourceType::New();
  frame->SetGridPreset(FrameSourceType::GridPresetType::BlackBlood256x256x9);
  frame->SetSize(size);
  frame->SetSupersampling(2);
  for (unsigned int f = 0; f < 5; ++f)
  {
    frame->SetPhase(sequence->GetFramePhase(f));
    frame->Update();
    unsigned int differ = 0;
    for (itk::IndexValueType z = 0; z < 9; ++z)
      for (itk::IndexValueType y = 0; y < 36; ++y)
        for (itk::IndexValueType x = 0; x < 40; ++x)
        {
          differ += frame->GetOutput()->GetPixel({ { x, y, z } }) != seq->GetPixel({ { x, y, z, f } });
        }
    EXPECT_EQ(differ, 0u) << "frame " << f;
  }
  // The 3D part of the 4D geometry is the frame's.
  for (unsigned int i = 0; i < 3; ++i)
  {
    EXPECT_EQ(seq->GetSpacing()[i], frame->GetOutput()->GetSpacing()[i]);
    EXPECT_EQ(seq->GetOrigin()[i], frame->GetOutput()->GetOrigin()[i]);
    for (unsigned int j = 0; j < 3; ++j)
    {
      EXPECT_EQ(seq->GetDirection()(i, j), frame->GetOutput()->GetDirection()(i, j));
    }
  }
}

TEST(CardiacPhantomImageSource, BadGridGivesClearErrors)
{
  auto                          source = FrameSourceType::New();
  FrameSourceType::SpacingType3 spacing;
  spacing[0] = 1.0;
  spacing[1] = 0.0;
  spacing[2] = 1.0;
  source->SetSpacing(spacing);
  EXPECT_NE(dbm_test::ExceptionText([&] { source->Update(); }).find("spacing"), std::string::npos);
  source = FrameSourceType::New();
  source->GetModifiablePhantom()->SetEjectionFraction(-0.1);
  EXPECT_NE(dbm_test::ExceptionText([&] { source->Update(); }).find("ejection fraction -0.1"), std::string::npos);
}

TEST(CardiacPhantomImageSource, ChangingTheOwnedPhantomRendersAgain)
{
  auto source = FrameSourceType::New();
  source->SetGridPreset(FrameSourceType::GridPresetType::SPECT64);
  dbm_test::RunCounter runs(source);
  source->Update();
  source->Update();
  EXPECT_EQ(runs.Runs(), 1u);
  source->GetModifiablePhantom()->SetEjectionFraction(0.4);
  source->Update();
  EXPECT_EQ(runs.Runs(), 2u);
  source->Update();
  EXPECT_EQ(runs.Runs(), 2u);
}
