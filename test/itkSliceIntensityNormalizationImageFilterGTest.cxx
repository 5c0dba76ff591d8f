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
#include "itkSequenceFrameExtractor.h"
#include "itkSliceIntensityNormalizationImageFilter.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace
{
using SequenceType = itk::Image<float, 4>;
using FilterType = itk::SliceIntensityNormalizationImageFilter<SequenceType>;

// A 6 x 5 x 4 slices x 3 frames sequence starting at index (2, -1, 3, 0), with a distinct value per voxel.
SequenceType::Pointer
Sequence()
{
  SequenceType::IndexType start{ { 2, -1, 3, 0 } };
  SequenceType::SizeType  size{ { 6, 5, 4, 3 } };
  auto                    image = SequenceType::New();
  image->SetRegions(SequenceType::RegionType(start, size));
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<SequenceType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto & i = it.GetIndex();
    it.Set(static_cast<float>(1 + i[0] + 10 * i[1] + 100 * i[2] + 1000 * i[3]));
  }
  return image;
}

// Exact: every voxel of image (the whole output, or one extracted frame) is the sequence's divided by its slice's
// scale; the sequence's slices start at index 3.
template <typename TImage>
void
ExpectDivided(const TImage * image, const SequenceType * sequence, const std::vector<double> & scales,
              itk::IndexValueType frame)
{
  for (itk::ImageRegionConstIteratorWithIndex<TImage> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto &            i = it.GetIndex();
    SequenceType::IndexType j{
      { i[0], i[1], i[2], TImage::ImageDimension == 4 ? i[TImage::ImageDimension - 1] : frame }
    };
    EXPECT_EQ(it.Get(), static_cast<float>(sequence->GetPixel(j) / scales[i[2] - 3])) << i;
  }
}

std::string
UpdateError(FilterType * filter)
{
  try
  {
    filter->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    return e.GetDescription();
  }
  return "no error";
}
} // namespace

TEST(SliceIntensityNormalizationImageFilter, DividesEachSliceByItsScale)
{
  const auto                sequence = Sequence();
  const std::vector<double> scales{ 0.5, 1.0, 1.25, 2.0 };
  auto                      filter = FilterType::New();
  filter->SetInput(sequence);
  filter->SetScales(scales);
  filter->Update();
  // Exact: the slice of index 3 + k is divided by scales[k], every voxel of every frame.
  EXPECT_EQ(filter->GetOutput()->GetBufferedRegion(), sequence->GetLargestPossibleRegion());
  ExpectDivided(filter->GetOutput(), sequence.GetPointer(), scales, 0);
}

TEST(SliceIntensityNormalizationImageFilter, StreamsOneFrameAtATime)
{
  // A tracker requests one frame: the filter computes that frame only, with the values of the whole update.
  const auto                sequence = Sequence();
  const std::vector<double> scales{ 4.0, 2.0, 1.0, 0.25 };
  auto                      filter = FilterType::New();
  filter->SetInput(sequence);
  filter->SetScales(scales);
  filter->UpdateOutputInformation();
  const auto frame = itk::SequenceFrameExtractor<SequenceType>::Extract(filter->GetOutput(), 2);
  EXPECT_EQ(filter->GetOutput()->GetBufferedRegion().GetSize(3), 1u);
  EXPECT_EQ(filter->GetOutput()->GetBufferedRegion().GetIndex(3), 2);
  ExpectDivided(frame.GetPointer(), sequence.GetPointer(), scales, 2);
}

TEST(SliceIntensityNormalizationImageFilter, AnySliceDimension)
{
  // Slices along the first axis (6 of them, from index 2).
  const auto                sequence = Sequence();
  const std::vector<double> scales{ 1, 2, 3, 4, 5, 6 };
  auto                      filter = FilterType::New();
  filter->SetInput(sequence);
  filter->SetSliceDimension(0);
  filter->SetScales(scales);
  filter->Update();
  SequenceType::IndexType i{ { 6, 2, 5, 1 } };
  EXPECT_EQ(filter->GetOutput()->GetPixel(i), static_cast<float>(sequence->GetPixel(i) / 5.0));
}

TEST(SliceIntensityNormalizationImageFilter, ScalesThatDoNotFitAreErrors)
{
  const auto sequence = Sequence();
  auto       filter = FilterType::New();
  filter->SetInput(sequence);
  const auto message = [&](const std::vector<double> & scales, unsigned int dimension = 2) {
    filter->SetScales(scales);
    filter->SetSliceDimension(dimension);
    return UpdateError(filter);
  };
  EXPECT_NE(message({}).find("0 slice scales for an image of 4 slices"), std::string::npos) << message({});
  EXPECT_NE(message({ 1, 2, 3 }).find("3 slice scales for an image of 4 slices"), std::string::npos);
  EXPECT_NE(message({ 1, 0, 1, 1 }).find("the scale of slice 1 is 0; scales must be finite and positive"),
            std::string::npos);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message({ 1, 1, 1, nan }).find("the scale of slice 3 is nan"), std::string::npos)
    << message({ 1, 1, 1, nan });
  EXPECT_NE(message({ 1, 1, -2, 1 }).find("the scale of slice 2 is -2"), std::string::npos);
  EXPECT_NE(message({ 1, 1, 1, 1 }, 4).find("slice dimension 4 is beyond the image's 4 dimensions"), std::string::npos)
    << message({ 1, 1, 1, 1 }, 4);
  EXPECT_EQ(message({ 1, 1, 1, 1 }), "no error");
}
