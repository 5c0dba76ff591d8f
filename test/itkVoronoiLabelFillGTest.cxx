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
#include "itkHugePageAdvice.h"
#include "itkVoronoiLabelFill.h"

#include "itkDanielssonDistanceMapImageFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageSource.h"
#include "itkStreamingImageFilter.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <random>
#include <vector>

using itk::SizeValueType;

namespace
{
template <unsigned int D>
using LabelImage = itk::Image<unsigned short, D>;

struct Seed
{
  std::array<double, 3> x; // physical position
  unsigned short        label;
};

template <unsigned int D>
typename LabelImage<D>::Pointer
RandomSeeds(const std::array<unsigned int, D> & size, const std::array<double, D> & spacing, unsigned int seeds,
            unsigned int labels, unsigned int rngSeed)
{
  auto                                image = LabelImage<D>::New();
  typename LabelImage<D>::SizeType    s;
  typename LabelImage<D>::SpacingType sp;
  for (unsigned int d = 0; d < D; ++d)
  {
    s[d] = size[d];
    sp[d] = spacing[d];
  }
  image->SetRegions(s);
  image->SetSpacing(sp);
  image->Allocate(true);
  std::mt19937 rng(rngSeed);
  for (unsigned int i = 0; i < seeds; ++i)
  {
    typename LabelImage<D>::IndexType idx;
    for (unsigned int d = 0; d < D; ++d)
    {
      idx[d] = static_cast<long>(rng() % size[d]);
    }
    image->SetPixel(idx, static_cast<unsigned short>(1 + rng() % labels));
  }
  return image;
}

// Squared physical distance from every voxel to the nearest seed, overall and per label (brute force).
template <unsigned int D>
void
BruteForce(const LabelImage<D> * image, std::vector<double> & nearest,
           std::map<unsigned short, std::vector<double>> & perLabel)
{
  const auto                                                                region = image->GetLargestPossibleRegion();
  std::vector<std::pair<typename LabelImage<D>::IndexType, unsigned short>> seeds;
  itk::ImageRegionConstIteratorWithIndex<LabelImage<D>>                     it(image, region);
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0)
    {
      seeds.emplace_back(it.GetIndex(), it.Get());
    }
  }
  nearest.assign(region.GetNumberOfPixels(), std::numeric_limits<double>::infinity());
  for (const auto & s : seeds)
  {
    perLabel[s.second].assign(region.GetNumberOfPixels(), std::numeric_limits<double>::infinity());
  }
  SizeValueType i = 0;
  for (it.GoToBegin(); !it.IsAtEnd(); ++it, ++i)
  {
    for (const auto & s : seeds)
    {
      double d2 = 0.0;
      for (unsigned int d = 0; d < D; ++d)
      {
        const double delta = (it.GetIndex()[d] - s.first[d]) * image->GetSpacing()[d];
        d2 += delta * delta;
      }
      nearest[i] = std::min(nearest[i], d2);
      perLabel[s.second][i] = std::min(perLabel[s.second][i], d2);
    }
  }
}

template <unsigned int D>
void
ExpectExact(const LabelImage<D> * input, unsigned int threads)
{
  using FilterType = itk::VoronoiLabelFill<LabelImage<D>>;
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetNumberOfWorkUnits(threads);
  filter->Update();
  std::vector<double>                           nearest;
  std::map<unsigned short, std::vector<double>> perLabel;
  BruteForce<D>(input, nearest, perLabel);
  itk::ImageRegionConstIterator<LabelImage<D>> ot(filter->GetOutput(), input->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<typename FilterType::DistanceImageType> dt(filter->GetDistanceMap(),
                                                                           input->GetLargestPossibleRegion());
  SizeValueType                                                         i = 0;
  SizeValueType                                                         wrong = 0;
  for (; !ot.IsAtEnd(); ++ot, ++dt, ++i)
  {
    ASSERT_TRUE(perLabel.count(ot.Get())) << "label " << ot.Get() << " at voxel " << i;
    // The assigned label has a seed at the minimal distance.
    if (std::abs(perLabel[ot.Get()][i] - nearest[i]) > 1e-9 * (1.0 + nearest[i]))
    {
      ++wrong;
    }
    EXPECT_NEAR(dt.Get(), std::sqrt(nearest[i]), 1e-5 * (1.0 + std::sqrt(nearest[i])));
  }
  EXPECT_EQ(wrong, 0u);
}
} // namespace

TEST(VoronoiLabelFill, ExactAgainstBruteForce2D)
{
  for (unsigned int seed = 1; seed <= 4; ++seed)
  {
    ExpectExact<2>(RandomSeeds<2>({ 61, 47 }, { 1.0, 1.0 }, 25, 5, seed), 1);
    ExpectExact<2>(RandomSeeds<2>({ 53, 64 }, { 0.7, 2.3 }, 30, 7, seed + 10), 2);
  }
}

TEST(VoronoiLabelFill, ExactAgainstBruteForce3D)
{
  for (unsigned int seed = 1; seed <= 3; ++seed)
  {
    ExpectExact<3>(RandomSeeds<3>({ 23, 19, 17 }, { 1.0, 1.0, 1.0 }, 40, 17, seed), 2);
    // Cine-MRI-like anisotropy: 1.37 mm in plane, 10 mm between slices.
    ExpectExact<3>(RandomSeeds<3>({ 29, 21, 9 }, { 1.37, 1.37, 10.0 }, 30, 17, seed + 20), 1);
  }
  // A single seed: every voxel gets its label.
  ExpectExact<3>(RandomSeeds<3>({ 9, 8, 7 }, { 1.0, 2.0, 3.0 }, 1, 1, 5), 2);
}

TEST(VoronoiLabelFill, FindsTheNearestSeedWhereDanielssonDoesNot)
{
  // Danielsson's vector propagation (ITK's DanielssonDistanceMapImageFilter) is approximate: search a fixed,
  // deterministic family of seed sets for a voxel where its Voronoi label is not at the minimal distance,
  // and check that this filter is exact there.
  bool found = false;
  for (unsigned int rngSeed = 1; rngSeed <= 200 && !found; ++rngSeed)
  {
    auto input = RandomSeeds<2>({ 48, 48 }, { 1.0, 1.0 }, 60, 60, rngSeed);
    using DanielssonType = itk::DanielssonDistanceMapImageFilter<LabelImage<2>, itk::Image<float, 2>, LabelImage<2>>;
    auto danielsson = DanielssonType::New();
    danielsson->SetInput(input);
    danielsson->InputIsBinaryOff();
    danielsson->UseImageSpacingOn();
    danielsson->Update();
    std::vector<double>                           nearest;
    std::map<unsigned short, std::vector<double>> perLabel;
    BruteForce<2>(input, nearest, perLabel);
    itk::ImageRegionConstIterator<LabelImage<2>> vt(danielsson->GetVoronoiMap(), input->GetLargestPossibleRegion());
    SizeValueType                                i = 0;
    for (; !vt.IsAtEnd(); ++vt, ++i)
    {
      if (perLabel.count(vt.Get()) && perLabel[vt.Get()][i] > nearest[i] + 1e-9)
      {
        found = true;
        break;
      }
    }
    if (found)
    {
      SCOPED_TRACE("seed set " + std::to_string(rngSeed) + ", voxel " + std::to_string(i));
      ExpectExact<2>(input, 2);
    }
  }
  EXPECT_TRUE(found) << "no Danielsson error found in the searched seed sets";
}

TEST(VoronoiLabelFill, MaskAndMaximumDistance)
{
  auto input = LabelImage<2>::New();
  input->SetRegions(itk::Size<2>{ { 40, 10 } });
  input->Allocate(true);
  input->SetPixel({ { 0, 5 } }, 3);
  input->SetPixel({ { 39, 5 } }, 7);
  auto mask = itk::Image<unsigned char, 2>::New();
  mask->SetRegions(input->GetLargestPossibleRegion());
  mask->Allocate(true);
  for (long x = 10; x < 30; ++x)
  {
    for (long y = 0; y < 10; ++y)
    {
      mask->SetPixel({ { x, y } }, 1);
    }
  }
  auto filter = itk::VoronoiLabelFill<LabelImage<2>>::New();
  filter->SetInput(input);
  filter->SetMaskImage(mask);
  filter->SetMaximumDistance(15.0);
  filter->Update();
  const LabelImage<2> * out = filter->GetOutput();
  EXPECT_EQ(out->GetPixel({ { 5, 5 } }), 0);  // outside the mask
  EXPECT_EQ(out->GetPixel({ { 12, 5 } }), 3); // inside, 12 from seed 3
  EXPECT_EQ(out->GetPixel({ { 27, 5 } }), 7); // inside, 12 from seed 7
  EXPECT_EQ(out->GetPixel({ { 18, 5 } }), 0); // inside, but 18 from the nearest seed > 15
  EXPECT_EQ(out->GetPixel({ { 0, 5 } }), 3);  // seeds outside the mask keep their label
  EXPECT_FLOAT_EQ(filter->GetDistanceMap()->GetPixel({ { 18, 5 } }), std::sqrt(18.0f * 18.0f));
  EXPECT_FLOAT_EQ(filter->GetDistanceMap()->GetPixel({ { 18, 0 } }), std::sqrt(18.0f * 18.0f + 25.0f));
}

TEST(VoronoiLabelFill, StreamedAndThreadedOutputsEqualTheWhole)
{
  auto input = RandomSeeds<3>({ 31, 27, 12 }, { 1.2, 1.2, 4.0 }, 50, 9, 77);
  auto whole = itk::VoronoiLabelFill<LabelImage<3>>::New();
  whole->SetInput(input);
  whole->SetNumberOfWorkUnits(1);
  whole->Update();
  for (unsigned int pieces : { 3u, 7u })
  {
    auto filter = itk::VoronoiLabelFill<LabelImage<3>>::New();
    filter->SetInput(input);
    filter->SetNumberOfWorkUnits(2);
    auto streamer = itk::StreamingImageFilter<LabelImage<3>, LabelImage<3>>::New();
    streamer->SetInput(filter->GetOutput());
    streamer->SetNumberOfStreamDivisions(pieces);
    streamer->Update();
    itk::ImageRegionConstIterator<LabelImage<3>> a(whole->GetOutput(), input->GetLargestPossibleRegion());
    itk::ImageRegionConstIterator<LabelImage<3>> b(streamer->GetOutput(), input->GetLargestPossibleRegion());
    SizeValueType                                differ = 0;
    for (; !a.IsAtEnd(); ++a, ++b)
    {
      differ += a.Get() != b.Get();
    }
    EXPECT_EQ(differ, 0u) << pieces << " pieces";
  }
}

TEST(VoronoiLabelFill, BadInputGivesClearErrors)
{
  auto empty = LabelImage<2>::New();
  empty->SetRegions(itk::Size<2>{ { 8, 8 } });
  empty->Allocate(true);
  auto filter = itk::VoronoiLabelFill<LabelImage<2>>::New();
  filter->SetInput(empty);
  std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("no labelled voxel"), std::string::npos) << text;

  auto                                       flat = RandomSeeds<2>({ 8, 8 }, { 1.0, 1.0 }, 3, 2, 1);
  itk::Image<unsigned short, 2>::SpacingType spacing;
  spacing[0] = 1.0;
  spacing[1] = 0.0;
  filter->SetInput(flat);
  // ITK itself refuses a zero spacing; a negative one reaches the filter, which refuses it.
  text = dbm_test::ExceptionText([&] {
    flat->SetSpacing(spacing);
    filter->Update();
  });
  EXPECT_NE(text.find("pacing"), std::string::npos) << text;
  EXPECT_NE(text.find("0"), std::string::npos) << text;
  spacing[1] = -2.0;
  text = dbm_test::ExceptionText([&] {
    flat->SetSpacing(spacing);
    filter->Update();
  });
  EXPECT_NE(text.find("-2"), std::string::npos) << text;

  auto ok = RandomSeeds<2>({ 8, 8 }, { 1.0, 1.0 }, 3, 2, 1);
  auto mask = itk::Image<unsigned char, 2>::New();
  mask->SetRegions(itk::Size<2>{ { 8, 9 } });
  mask->Allocate(true);
  filter->SetInput(ok);
  filter->SetMaskImage(mask);
  text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("mask"), std::string::npos) << text;
}

// A source that announces an 8x8 grid but produces only its first four rows: the fill reads the seeds by
// linear index over the whole grid, so it must refuse rather than read past the buffer. (A source-less image
// cannot show this: ITK makes its largest region its buffer.)
namespace
{
class HalfBufferedSource : public itk::ImageSource<LabelImage<2>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(HalfBufferedSource);
  using Self = HalfBufferedSource;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(HalfBufferedSource, ImageSource);

protected:
  HalfBufferedSource() = default;
  void
  GenerateOutputInformation() override
  {
    this->GetOutput()->SetLargestPossibleRegion(itk::ImageRegion<2>(itk::Size<2>{ { 8, 8 } }));
  }
  void
  GenerateData() override
  {
    auto * output = this->GetOutput();
    output->SetBufferedRegion(itk::ImageRegion<2>(itk::Size<2>{ { 8, 4 } }));
    output->Allocate(true);
    output->GetBufferPointer()[3] = 5;
  }
};
} // namespace

TEST(VoronoiLabelFill, AnInputBufferedOnlyInPartIsAnError)
{
  auto filter = itk::VoronoiLabelFill<LabelImage<2>>::New();
  auto source = HalfBufferedSource::New(); // kept: an output does not own its source
  filter->SetInput(source->GetOutput());
  const std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("holds the region"), std::string::npos) << text;
  EXPECT_NE(text.find("not its whole grid"), std::string::npos) << text;

  // The same seed with the whole grid in memory fills every voxel with its label.
  auto whole = LabelImage<2>::New();
  whole->SetRegions(itk::Size<2>{ { 8, 8 } });
  whole->Allocate(true);
  whole->GetBufferPointer()[3] = 5;
  filter->SetInput(whole);
  filter->Update();
  unsigned int five = 0;
  for (itk::SizeValueType i = 0; i < 64; ++i)
  {
    five += filter->GetOutput()->GetBufferPointer()[i] == 5;
  }
  EXPECT_EQ(five, 64u);
  EXPECT_EQ(filter->GetOutput()->GetBufferedRegion(), whole->GetLargestPossibleRegion());
  EXPECT_EQ(filter->GetDistanceMap()->GetBufferedRegion(), whole->GetLargestPossibleRegion());
}

TEST(HugePageAdvice, AdvisesTheAlignedInteriorOfLargeBuffersAndKeepsTheirContents)
{
  EXPECT_FALSE(itk::HugePageAdvice::Advise(nullptr, itk::SizeValueType(64) << 20));
  std::vector<unsigned char> small(1 << 20);
  EXPECT_FALSE(itk::HugePageAdvice::Advise(small.data(), small.size())); // below MinimumBytes: left alone
  // A large buffer, advised before its first write (as the filters do), then written and read back.
  const itk::SizeValueType         bytes = itk::HugePageAdvice::MinimumBytes * 2 + 12345;
  std::unique_ptr<unsigned char[]> buffer(new unsigned char[bytes]);
  const bool                       advised = itk::HugePageAdvice::Advise(buffer.get(), bytes);
#if defined(__linux__)
  EXPECT_TRUE(advised) << "madvise(MADV_HUGEPAGE) refused on a 2 MB-aligned interior";
#else
  EXPECT_FALSE(advised);
#endif
  for (itk::SizeValueType i = 0; i < bytes; ++i)
    buffer[i] = static_cast<unsigned char>(i * 131 + 7);
  itk::SizeValueType wrong = 0;
  for (itk::SizeValueType i = 0; i < bytes; ++i)
    wrong += buffer[i] != static_cast<unsigned char>(i * 131 + 7);
  EXPECT_EQ(wrong, 0u);
}
