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
#include "itkCardiacPhantomImageSource.h"
#include "itkCineImageSeriesReader.h"

#include "itkGDCMImageIO.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMetaDataObject.h"
#include "itksys/Directory.hxx"
#include "itksys/SystemTools.hxx"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

namespace
{
using SequenceType = itk::Image<float, 4>;
using StoredSequenceType = itk::Image<short, 4>;
using SliceType = itk::Image<short, 3>;
using ReaderType = itk::CineImageSeriesReader<SequenceType>;

// The phantom's bFFE sequence, small, with noise, as the integers a scanner stores.
StoredSequenceType::Pointer
PhantomStudy()
{
  auto source = itk::CardiacPhantomImageSource<StoredSequenceType>::New();
  source->SetGridPreset(itk::CardiacPhantomImageSource<StoredSequenceType>::GridPresetType::BFFE256x256x18);
  itk::Size<3> size;
  size[0] = 40;
  size[1] = 36;
  size[2] = 7;
  source->SetSpacing(itk::Vector<double, 3>(std::array<double, 3>{ { 3.1, 3.1, 8.0 } }.data()));
  source->SetSizeKeepingCentre(size);
  source->SetNumberOfFrames(5);
  source->SetNoise(itk::CardiacPhantomImageSource<StoredSequenceType>::NoiseType::Rician);
  source->SetSupersampling(1);
  source->Update();
  return source->GetOutput();
}

struct WriteOptions
{
  bool         seriesPerSlice{ false };
  double       triggerJitter{ 0.0 }; // ms, per slice, as scanners record per-slice trigger times
  std::string  series{ "1.2.826.0.1.3680043.2.1125.7.1" };
  unsigned int skipSlice{ 1000 };   // not written
  unsigned int skipPhaseOf{ 1000 }; // this slice loses its last phase
  bool         shear{ false };      // slice 3 moved in plane
  bool         duplicate{ false };  // slice 2 phase 1 written twice at the same trigger time
  bool         keepFolder{ false }; // add to what the folder holds
  std::string  prefix{ "IM" };      // of the file names
};

// Writes every (slice, phase) of the study as one DICOM file with its position, orientation, trigger time and
// instance number, under random names so that nothing can come from the file order.
void
WriteStudy(const StoredSequenceType * study, const std::string & folder, const WriteOptions & o)
{
  if (!o.keepFolder)
    itksys::SystemTools::RemoveADirectory(folder);
  itksys::SystemTools::MakeDirectory(folder);
  const auto   size = study->GetLargestPossibleRegion().GetSize();
  std::mt19937 rng(7);
  unsigned int written = 0;
  for (unsigned int k = 0; k < size[2]; ++k)
  {
    if (k == o.skipSlice)
      continue;
    for (unsigned int p = 0; p < size[3]; ++p)
    {
      if (k == o.skipPhaseOf && p + 1 == size[3])
        continue;
      auto                slice = SliceType::New();
      SliceType::SizeType sliceSize = { { size[0], size[1], 1 } };
      slice->SetRegions(sliceSize);
      SliceType::SpacingType   spacing;
      SliceType::PointType     origin;
      SliceType::DirectionType direction;
      for (unsigned int i = 0; i < 3; ++i)
      {
        spacing[i] = study->GetSpacing()[i];
        origin[i] = study->GetOrigin()[i] + study->GetDirection()(i, 2) * study->GetSpacing()[2] * k;
        if (o.shear && k == 3)
          origin[i] += 2.0 * study->GetDirection()(i, 0);
        for (unsigned int j = 0; j < 3; ++j)
          direction(i, j) = study->GetDirection()(i, j);
      }
      slice->SetSpacing(spacing);
      slice->SetOrigin(origin);
      slice->SetDirection(direction);
      slice->Allocate();
      for (unsigned int y = 0; y < size[1]; ++y)
        for (unsigned int x = 0; x < size[0]; ++x)
          slice->SetPixel({ { x, y, 0 } }, study->GetPixel({ { x, y, k, p } }));
      const double      trigger = p * study->GetSpacing()[3] + 10.0 + o.triggerJitter * k;
      const int         instance = static_cast<int>(k * size[3] + p + 1);
      auto &            dictionary = slice->GetMetaDataDictionary();
      const std::string series = o.seriesPerSlice ? o.series + "." + std::to_string(k) : o.series;
      itk::EncapsulateMetaData<std::string>(dictionary, "0008|0060", "MR");
      itk::EncapsulateMetaData<std::string>(dictionary, "0020|000d", "1.2.826.0.1.3680043.2.1125.7");
      itk::EncapsulateMetaData<std::string>(dictionary, "0020|000e", series);
      itk::EncapsulateMetaData<std::string>(
        dictionary, "0008|0018", "1.2.826.0.1.3680043.2.1125.7.2." + std::to_string(instance));
      itk::EncapsulateMetaData<std::string>(dictionary, "0018|1060", std::to_string(trigger));
      itk::EncapsulateMetaData<std::string>(dictionary, "0020|0013", std::to_string(instance));
      auto io = itk::GDCMImageIO::New();
      io->KeepOriginalUIDOn();
      auto writer = itk::ImageFileWriter<SliceType>::New();
      writer->SetImageIO(io);
      writer->SetInput(slice);
      const std::string name =
        folder + "/" + o.prefix + std::to_string(rng() % 1000000) + "_" + std::to_string(written++);
      writer->SetFileName(name);
      writer->Update();
      if (o.duplicate && k == 2 && p == 1)
      {
        writer->SetFileName(name + "dup");
        writer->Update();
      }
    }
  }
}

std::string
ReadError(const std::string & folder, const std::string & series = "")
{
  auto reader = ReaderType::New();
  reader->SetDirectory(folder);
  reader->SetSeriesInstanceUID(series);
  return dbm_test::ExceptionText([&] { reader->Update(); });
}
} // namespace

class CineImageSeriesReaderLayouts : public ::testing::TestWithParam<bool>
{};

TEST_P(CineImageSeriesReaderLayouts, ReadsThePhantomStudyWithItsExactGeometryAndVoxels)
{
  const auto   study = PhantomStudy();
  const bool   seriesPerSlice = GetParam();
  std::string  folder = dbm_test::ScratchPath(seriesPerSlice ? "cine-per-slice" : "cine-one-series");
  WriteOptions o;
  o.seriesPerSlice = seriesPerSlice;
  o.triggerJitter = 0.7;
  WriteStudy(study, folder, o);
  // A long-axis series of two phases and a text file in the same folder: neither is read.
  {
    auto                slice = SliceType::New();
    SliceType::SizeType s = { { 20, 20, 1 } };
    slice->SetRegions(s);
    slice->Allocate(true);
    SliceType::DirectionType d;
    d.Fill(0.0);
    d(0, 0) = 1.0;
    d(2, 1) = 1.0;
    d(1, 2) = -1.0;
    slice->SetDirection(d);
    for (const int p : { 0, 1 })
    {
      itk::EncapsulateMetaData<std::string>(slice->GetMetaDataDictionary(), "0018|1060", std::to_string(30.0 * p));
      itk::EncapsulateMetaData<std::string>(slice->GetMetaDataDictionary(), "0020|000e", "9.9.9");
      auto writer = itk::ImageFileWriter<SliceType>::New();
      auto io = itk::GDCMImageIO::New();
      writer->SetImageIO(io);
      writer->SetInput(slice);
      writer->SetFileName(folder + "/longaxis" + std::to_string(p));
      writer->Update();
    }
    std::ofstream(folder + "/README.txt") << "not an image\n";
  }
  auto reader = ReaderType::New();
  reader->SetDirectory(folder);
  reader->Update();
  const SequenceType * image = reader->GetOutput();
  ASSERT_EQ(image->GetLargestPossibleRegion().GetSize(), study->GetLargestPossibleRegion().GetSize());
  for (unsigned int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(image->GetSpacing()[i], study->GetSpacing()[i], 1e-6);
    EXPECT_NEAR(image->GetOrigin()[i], study->GetOrigin()[i], 1e-4);
    for (unsigned int j = 0; j < 3; ++j)
      EXPECT_NEAR(image->GetDirection()(i, j), study->GetDirection()(i, j), 1e-6);
  }
  // The mean frame interval (each slice's trigger times are shifted by the jitter, not stretched).
  EXPECT_NEAR(image->GetSpacing()[3], study->GetSpacing()[3], 1e-6);
  EXPECT_NEAR(image->GetOrigin()[3], 10.0 + 0.7 * 3, 1e-6);
  std::vector<double> times;
  ASSERT_TRUE(itk::ExposeMetaData(image->GetMetaDataDictionary(), "TriggerTimes", times));
  ASSERT_EQ(times.size(), 5u);
  EXPECT_NEAR(times[4] - times[0], 4 * study->GetSpacing()[3], 1e-6);
  unsigned int skipped = 0;
  itk::ExposeMetaData(image->GetMetaDataDictionary(), "NumberOfFilesSkipped", skipped);
  EXPECT_EQ(skipped, 1u); // README.txt
  itk::SizeValueType differ = 0;
  for (itk::ImageRegionConstIteratorWithIndex<StoredSequenceType> it(study, study->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
    differ += image->GetPixel(it.GetIndex()) != static_cast<float>(it.Get());
  EXPECT_EQ(differ, 0u);
  // Streamed: one phase read, the same voxels.
  auto streamed = ReaderType::New();
  streamed->SetDirectory(folder);
  streamed->UpdateOutputInformation();
  auto region = streamed->GetOutput()->GetLargestPossibleRegion();
  region.SetIndex(3, 3);
  region.SetSize(3, 1);
  streamed->GetOutput()->SetRequestedRegion(region);
  streamed->Update();
  EXPECT_EQ(streamed->GetOutput()->GetBufferedRegion(), region);
  differ = 0;
  for (itk::ImageRegionConstIteratorWithIndex<SequenceType> it(streamed->GetOutput(), region); !it.IsAtEnd(); ++it)
    differ += it.Get() != image->GetPixel(it.GetIndex());
  EXPECT_EQ(differ, 0u);
}

INSTANTIATE_TEST_SUITE_P(OneSeriesAndSeriesPerSlice, CineImageSeriesReaderLayouts, ::testing::Values(false, true));

TEST(CineImageSeriesReader, BadStudiesAreErrorsThatNameTheFileOrSlice)
{
  const auto        study = PhantomStudy();
  const std::string folder = dbm_test::ScratchPath("cine-bad");
  WriteOptions      o;
  o.skipSlice = 4;
  WriteStudy(study, folder, o);
  std::string text = ReadError(folder);
  EXPECT_NE(text.find("the gap between slice 3"), std::string::npos) << text;
  EXPECT_NE(text.find("is 16 mm, the mean gap"), std::string::npos) << text;

  o = WriteOptions();
  o.skipPhaseOf = 2;
  WriteStudy(study, folder, o);
  text = ReadError(folder);
  EXPECT_NE(text.find("slice 2"), std::string::npos) << text;
  EXPECT_NE(text.find("has 4 phases, slice 0"), std::string::npos) << text;

  o = WriteOptions();
  o.shear = true;
  WriteStudy(study, folder, o);
  text = ReadError(folder);
  EXPECT_NE(text.find("slice 3"), std::string::npos) << text;
  EXPECT_NE(text.find("shifted in plane by 2 mm"), std::string::npos) << text;

  o = WriteOptions();
  o.duplicate = true;
  WriteStudy(study, folder, o);
  text = ReadError(folder);
  EXPECT_NE(text.find("are at the same slice"), std::string::npos) << text;

  // The same stack acquired twice, as two series in one folder: which to read is the user's choice, and the
  // message says how to make it; either series alone reads.
  WriteStudy(study, folder, WriteOptions());
  o = WriteOptions();
  o.series += ".2";
  o.keepFolder = true;
  o.prefix = "IMB";
  WriteStudy(study, folder, o);
  text = ReadError(folder);
  EXPECT_NE(text.find("are at the same slice"), std::string::npos) << text;
  EXPECT_NE(text.find("(they belong to series "), std::string::npos) << text;
  EXPECT_NE(text.find(o.series), std::string::npos) << text;
  EXPECT_NE(text.find("choose one with SetSeriesInstanceUID"), std::string::npos) << text;
  for (const std::string & series : { WriteOptions().series, o.series })
  {
    auto reader = ReaderType::New();
    reader->SetDirectory(folder);
    reader->SetSeriesInstanceUID(series);
    ASSERT_NO_THROW(reader->Update()) << series;
    EXPECT_EQ(reader->GetOutput()->GetLargestPossibleRegion().GetSize(), study->GetLargestPossibleRegion().GetSize());
  }

  // A series that no file has; a series with two orientations.
  WriteStudy(study, folder, WriteOptions());
  text = ReadError(folder, "1.2.3.4");
  EXPECT_NE(text.find("no file of series 1.2.3.4"), std::string::npos) << text;
  {
    auto                slice = SliceType::New();
    SliceType::SizeType s = { { 20, 20, 1 } };
    slice->SetRegions(s);
    slice->Allocate(true);
    itk::EncapsulateMetaData<std::string>(slice->GetMetaDataDictionary(), "0020|000e", WriteOptions().series);
    auto writer = itk::ImageFileWriter<SliceType>::New();
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    writer->SetImageIO(io);
    writer->SetInput(slice);
    writer->SetFileName(folder + "/other-orientation");
    writer->Update();
  }
  text = ReadError(folder, WriteOptions().series);
  EXPECT_NE(text.find("mixes orientations or image sizes"), std::string::npos) << text;
  EXPECT_NE(text.find("other-orientation"), std::string::npos) << text;

  // A DICOM file cut short: its pixels are missing.
  WriteStudy(study, folder, WriteOptions());
  itksys::Directory directory;
  directory.Load(folder);
  std::string victim;
  for (unsigned long i = 0; i < directory.GetNumberOfFiles() && victim.empty(); ++i)
    if (std::string(directory.GetFile(i)).rfind("IM", 0) == 0)
      victim = folder + "/" + directory.GetFile(i);
  {
    std::ifstream     in(victim, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(victim, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 1500);
  }
  text = ReadError(folder);
  EXPECT_NE(text.find(victim), std::string::npos) << text;

  const std::string empty = dbm_test::ScratchPath("cine-empty");
  itksys::SystemTools::MakeDirectory(empty);
  text = ReadError(empty);
  EXPECT_NE(text.find("no DICOM image in"), std::string::npos) << text;
  text = ReadError(empty + "/missing");
  EXPECT_NE(text.find("is not a folder"), std::string::npos) << text;
}

TEST(CineImageSeriesReader, ReadsTheSunnybrookStudies)
{
  const std::string root = std::string(DBM_SHARED_DATA_DIR) + "/sunnybrook";
  if (!itksys::SystemTools::FileIsDirectory(root))
  {
    GTEST_SKIP() << "the Sunnybrook data are not at " << root;
  }
  for (const auto & patient : { std::make_pair("SCD0000101", 12u), std::make_pair("SCD0000201", 13u) })
  {
    const std::string folder = root + "/" + patient.first + "/dicom";
    auto              reader = ReaderType::New();
    reader->SetDirectory(folder);
    reader->Update();
    const SequenceType * image = reader->GetOutput();
    const auto           size = image->GetLargestPossibleRegion().GetSize();
    EXPECT_EQ(size[0], 256u);
    EXPECT_EQ(size[1], 256u);
    EXPECT_EQ(size[2], patient.second);
    EXPECT_EQ(size[3], 20u);
    EXPECT_NEAR(image->GetSpacing()[0], 1.367188, 1e-6);
    // 10 mm between slices along the normal, where SliceLocation steps by 6.7 mm.
    EXPECT_NEAR(image->GetSpacing()[2], 10.0, 0.01);
    EXPECT_GT(image->GetSpacing()[3], 20.0);
    EXPECT_LT(image->GetSpacing()[3], 60.0);
    // Each (slice, phase) holds its file's voxels; phases in trigger order.
    itk::SizeValueType differ = 0;
    for (unsigned int k = 0; k < size[2]; ++k)
    {
      for (unsigned int p = 0; p < size[3]; ++p)
      {
        auto file = itk::ImageFileReader<itk::Image<float, 3>>::New();
        file->SetImageIO(itk::GDCMImageIO::New());
        file->SetFileName(reader->GetStudyIndex().Files[k][p]);
        file->Update();
        for (unsigned int y = 0; y < 256; y += 3)
          for (unsigned int x = 0; x < 256; x += 3)
            differ += file->GetOutput()->GetPixel({ { x, y, 0 } }) != image->GetPixel({ { x, y, k, p } });
        if (p > 0)
        {
          EXPECT_GT(reader->GetStudyIndex().TriggerTimes[k][p], reader->GetStudyIndex().TriggerTimes[k][p - 1]);
        }
      }
      // The slice's origin is its position along the normal.
      const auto origin = image->GetOrigin();
      auto       d = image->GetDirection();
      auto       first = itk::ImageFileReader<itk::Image<float, 3>>::New();
      first->SetImageIO(itk::GDCMImageIO::New());
      first->SetFileName(reader->GetStudyIndex().Files[k][0]);
      first->Update();
      for (unsigned int i = 0; i < 3; ++i)
        EXPECT_NEAR(first->GetOutput()->GetOrigin()[i], origin[i] + d(i, 2) * image->GetSpacing()[2] * k, 0.05);
    }
    EXPECT_EQ(differ, 0u);
  }
}
