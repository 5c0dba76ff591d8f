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
#ifndef itkCineImageSeriesReader_hxx
#define itkCineImageSeriesReader_hxx

#include "itkCineImageSeriesReader.h"

#include "itkGDCMImageIO.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMetaDataObject.h"

namespace itk
{
template <typename TOutputImage>
void
CineImageSeriesReader<TOutputImage>::GenerateOutputInformation()
{
  m_Index = CineStudyIndex::Scan(m_Directory, m_SeriesInstanceUID, m_SliceSpacingTolerance);
  OutputImageType *                       output = this->GetOutput();
  typename OutputImageType::SizeType      size;
  typename OutputImageType::SpacingType   spacing;
  typename OutputImageType::PointType     origin;
  typename OutputImageType::DirectionType direction;
  size[0] = m_Index.Columns;
  size[1] = m_Index.Rows;
  size[2] = m_Index.GetNumberOfSlices();
  size[3] = m_Index.GetNumberOfPhases();
  direction.SetIdentity();
  for (unsigned int i = 0; i < 3; ++i)
  {
    spacing[i] = m_Index.Spacing[i];
    origin[i] = m_Index.Origin[i];
    for (unsigned int j = 0; j < 3; ++j)
    {
      direction(i, j) = m_Index.Direction(i, j);
    }
  }
  spacing[3] = m_Index.FrameInterval;
  origin[3] = m_Index.FirstTriggerTime;
  OutputRegionType region;
  region.SetSize(size);
  output->SetLargestPossibleRegion(region);
  output->SetSpacing(spacing);
  output->SetOrigin(origin);
  output->SetDirection(direction);
  std::vector<std::string> sliceFiles;
  for (const auto & slice : m_Index.Files)
  {
    sliceFiles.push_back(slice.front());
  }
  MetaDataDictionary & dictionary = output->GetMetaDataDictionary();
  EncapsulateMetaData<std::vector<double>>(dictionary, "TriggerTimes", m_Index.PhaseTimes);
  EncapsulateMetaData<std::vector<std::string>>(dictionary, "SliceFiles", sliceFiles);
  EncapsulateMetaData<std::vector<std::string>>(dictionary, "SeriesInstanceUIDs", m_Index.SeriesInstanceUIDs);
  EncapsulateMetaData<unsigned int>(dictionary, "NumberOfFilesSkipped", m_Index.NumberOfFilesSkipped);
}

template <typename TOutputImage>
void
CineImageSeriesReader<TOutputImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  // Files hold whole slices: read every slice of the requested phases.
  auto *           image = static_cast<OutputImageType *>(output);
  OutputRegionType region = image->GetLargestPossibleRegion();
  const auto &     requested = image->GetRequestedRegion();
  region.SetIndex(3, requested.GetIndex(3));
  region.SetSize(3, requested.GetSize(3));
  image->SetRequestedRegion(region);
}

template <typename TOutputImage>
void
CineImageSeriesReader<TOutputImage>::GenerateData()
{
  using FileImageType = Image<PixelType, 3>;
  OutputImageType * output = this->GetOutput();
  const auto        region = output->GetRequestedRegion();
  output->SetBufferedRegion(region);
  output->Allocate();
  const IndexValueType firstPhase = region.GetIndex(3);
  const SizeValueType  phases = region.GetSize(3);
  for (SizeValueType p = 0; p < phases; ++p)
  {
    for (SizeValueType k = 0; k < m_Index.Files.size(); ++k)
    {
      const std::string & path = m_Index.Files[k][firstPhase + p];
      CineStudyIndex::CheckPixelData(path);
      auto reader = ImageFileReader<FileImageType>::New();
      reader->SetImageIO(GDCMImageIO::New());
      reader->SetFileName(path);
      try
      {
        reader->Update();
      }
      catch (const ExceptionObject & e)
      {
        itkExceptionMacro("cine reader: the pixels of " << path << " cannot be read: " << e.GetDescription());
      }
      const FileImageType * slice = reader->GetOutput();
      const auto            size = slice->GetLargestPossibleRegion().GetSize();
      if (size[0] != m_Index.Columns || size[1] != m_Index.Rows || size[2] != 1)
      {
        itkExceptionMacro("cine reader: file " << path << " has size " << size << ", the stack " << m_Index.Columns
                                               << " x " << m_Index.Rows);
      }
      OutputRegionType target = region;
      target.SetIndex(2, static_cast<IndexValueType>(k));
      target.SetSize(2, 1);
      target.SetIndex(3, firstPhase + static_cast<IndexValueType>(p));
      target.SetSize(3, 1);
      ImageRegionConstIterator<FileImageType> in(slice, slice->GetLargestPossibleRegion());
      ImageRegionIterator<OutputImageType>    out(output, target);
      for (; !in.IsAtEnd(); ++in, ++out)
      {
        out.Set(in.Get());
      }
    }
    this->UpdateProgress(static_cast<float>(p + 1) / phases);
  }
}

template <typename TOutputImage>
void
CineImageSeriesReader<TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Directory: " << m_Directory << std::endl;
  os << indent << "SeriesInstanceUID: " << (m_SeriesInstanceUID.empty() ? "(largest stack)" : m_SeriesInstanceUID)
     << std::endl;
  os << indent << "SliceSpacingTolerance: " << m_SliceSpacingTolerance << std::endl;
  os << indent << "Slices: " << m_Index.GetNumberOfSlices() << ", phases: " << m_Index.GetNumberOfPhases() << std::endl;
}
} // namespace itk

#endif
