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
#ifndef itkCineStudyIndex_h
#define itkCineStudyIndex_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkMatrix.h"
#include "itkPoint.h"
#include "itkVector.h"

#include <string>
#include <vector>

namespace itk
{
/** \class CineStudyIndex
 * \brief The files of a cine (cardiac-gated) DICOM study arranged by slice and phase, with the stack's exact
 * geometry: what CineImageSeriesReader reads (the input of Sermesant et al. 2003, section 5).
 *
 * Scan() reads the header of every DICOM file under a folder (itk::GDCMImageIO; other files are skipped) and
 * groups them
 * - into stacks by orientation (ImageOrientationPatient), image size and pixel spacing, across series (some
 *   vendors write one series per slice): the stack with the most slice positions is kept, which is the
 *   short-axis stack when the folder also holds long-axis series; a SeriesInstanceUID restricts the files to
 *   one series;
 * - into slices by position along the slice normal n = row x column (ImagePositionPatient . n; never
 *   SliceLocation, which scanners write inconsistently);
 * - into phases by TriggerTime within each slice (InstanceNumber when a file of the slice has none).
 *
 * Geometry: origin the ImagePositionPatient of the first slice, direction columns the row and column cosines
 * and n (slices in increasing position, a right-handed frame), in-plane spacing PixelSpacing, slice spacing
 * the mean distance between consecutive positions, time spacing the mean interval between consecutive phases
 * (ms) and time origin the mean first trigger time (1 ms per phase from 0 when trigger times are missing).
 *
 * Errors (itk::ExceptionObject naming the folder, file or slice and the value): no DICOM image; a DICOM file
 * that is not a readable image or holds several frames; a malformed TriggerTime or InstanceNumber; a series
 * UID that no file has, or whose files have several orientations or sizes; a slice with another number of
 * phases; slice gaps that differ from their mean by more than the tolerance (non-uniform spacing or a missing
 * slice); slices shifted in plane (a sheared stack); two files at the same slice and trigger time.
 * CheckPixelData() tells a file whose pixel data are missing or cut short (GDCM reads such files with a
 * warning only).
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT CineStudyIndex
{
public:
  std::vector<std::vector<std::string>> Files;        // [slice][phase]
  std::vector<std::vector<double>>      TriggerTimes; // [slice][phase], ms, NaN where absent
  std::vector<double>                   PhaseTimes;   // per phase, the mean over slices
  std::vector<std::string>              SeriesInstanceUIDs;
  unsigned int                          Columns{ 0 };
  unsigned int                          Rows{ 0 };
  Point<double, 3>                      Origin;
  Vector<double, 3>                     Spacing; // column, row, slice spacing (mm)
  Matrix<double, 3, 3>                  Direction;
  double                                FrameInterval{ 1.0 }; // ms
  double                                FirstTriggerTime{ 0.0 };
  unsigned int                          NumberOfFilesSkipped{ 0 };

  unsigned int
  GetNumberOfSlices() const
  {
    return static_cast<unsigned int>(Files.size());
  }
  unsigned int
  GetNumberOfPhases() const
  {
    return Files.empty() ? 0u : static_cast<unsigned int>(Files.front().size());
  }

  /** Scans a folder (and its sub-folders, to a depth of 4). */
  static CineStudyIndex
  Scan(const std::string & directory, const std::string & seriesInstanceUID = "", double sliceSpacingTolerance = 0.05);

  /** Throws if the file's pixel data are absent or shorter than rows x columns x samples x bytes (uncompressed
   * transfer syntaxes; encapsulated data are checked by the decoder). */
  static void
  CheckPixelData(const std::string & file);
};
} // namespace itk

#endif
