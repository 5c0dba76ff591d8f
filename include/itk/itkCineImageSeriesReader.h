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
#ifndef itkCineImageSeriesReader_h
#define itkCineImageSeriesReader_h

#include "itkCineStudyIndex.h"
#include "itkImageSource.h"

#include <string>

namespace itk
{
/** \class CineImageSeriesReader
 * \brief Reads a cine (cardiac-gated) DICOM study from a folder as one 4D image, 3D + time, time along
 * dimension 3: the input of TemporalMeshTracker (Sermesant et al. 2003, section 5).
 *
 * The folder's files are arranged by CineStudyIndex (stacks by orientation across series, slices by position
 * along the slice normal, phases by TriggerTime; every inconsistency an error that names the file or slice),
 * which also gives the geometry: origin, direction (row, column, normal: slices in increasing position),
 * in-plane spacing from PixelSpacing, slice spacing from the positions, time spacing the mean frame interval
 * (ms) and time origin the mean first trigger time. Pixels are read with itk::GDCMImageIO (rescale slope and
 * intercept applied) after CineStudyIndex::CheckPixelData, so a file cut short is an error, not padding.
 *
 * The output's MetaDataDictionary holds "TriggerTimes" (std::vector<double>, per phase, the mean over
 * slices), "SliceFiles" (std::vector<std::string>, the file of each slice at phase 0), "SeriesInstanceUIDs" and
 * "NumberOfFilesSkipped" (the files under the folder that are not DICOM images).
 *
 * Streaming: only the phases of the requested region are read (all slices of each), so a tracker that asks
 * for one frame at a time reads the files of one phase at a time.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TOutputImage>
class ITK_TEMPLATE_EXPORT CineImageSeriesReader : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CineImageSeriesReader);

  using Self = CineImageSeriesReader;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CineImageSeriesReader, ImageSource);

  static_assert(TOutputImage::ImageDimension == 4, "a cine study is read as a 4D image (3D + time)");
  using OutputImageType = TOutputImage;
  using PixelType = typename TOutputImage::PixelType;
  using OutputRegionType = typename TOutputImage::RegionType;

  /** The folder to read (searched to a depth of 4 sub-folders). */
  itkSetStringMacro(Directory);
  itkGetStringMacro(Directory);
  /** Read only this series (empty, default: the largest stack of the folder, across series). */
  itkSetStringMacro(SeriesInstanceUID);
  itkGetStringMacro(SeriesInstanceUID);
  /** Largest relative deviation of a slice gap from the mean gap (default 0.05). */
  itkSetMacro(SliceSpacingTolerance, double);
  itkGetConstMacro(SliceSpacingTolerance, double);

  /** After UpdateOutputInformation: the study's files by slice and phase, trigger times and geometry. */
  const CineStudyIndex &
  GetStudyIndex() const
  {
    return m_Index;
  }

protected:
  CineImageSeriesReader() = default;
  ~CineImageSeriesReader() override = default;
  void
  GenerateOutputInformation() override;
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::string    m_Directory;
  std::string    m_SeriesInstanceUID;
  double         m_SliceSpacingTolerance{ 0.05 };
  CineStudyIndex m_Index;
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCineImageSeriesReader.hxx"
#endif

#endif
