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
#ifndef itkImageFileIntegrity_h
#define itkImageFileIntegrity_h

#include "DeformableBiomechanicalModelsExport.h"

#include "itkMacro.h"

#include <string>

namespace itk
{
/** \class ImageFileIntegrity
 * \brief Checks, before an image is read, that its file holds all the pixel data its header declares, and
 * after it is written, that the file is there.
 *
 * ITK 5.2's NIfTI reader fills a truncated .nii or .nii.gz with zeros and reports nothing, so a cut-off
 * study is analysed as if the heart vanished; a 200-byte header that declares 1024^3 voxels allocates 4 GB
 * before the read fails. ITK's NIfTI writer, given a directory or a place it cannot write, reports nothing
 * either. These checks are what the example programs run around every image they read and write; a C++
 * pipeline can call them the same way.
 *
 * Checked: .nii (file size against the 348-byte header plus the declared data) and gzip-compressed files
 * (.nii.gz and any other .gz: the decompressed size, counted without keeping it, and the stream's integrity).
 * A NIfTI-1 header's geometry too: a zero or non-finite voxel size (pixdim[1..3]), or an sform with a zero or
 * non-finite column, is an error naming the field and its value (ITK 5.2's reader reports the first as "ITK only
 * supports orthonormal direction cosines", without the file, or reads an image of zero spacing).
 * Other formats and DICOM folders are left to their readers.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT ImageFileIntegrity
{
public:
  /** Throws an itk::ExceptionObject naming the file, the bytes it holds and the bytes its header declares
   * when the file cannot hold the image; also when it is missing or not an image ITK can read. */
  static void
  CheckReadable(const std::string & fileName);

  /** Throws unless `fileName` is a directory-free path a writer can create: called before writing. The old
   * file, if any, is removed, so that CheckWritten() sees this write and not an earlier one. */
  static void
  PrepareForWriting(const std::string & fileName);

  /** Throws unless `fileName` now exists as a regular, non-empty file: called after writing. */
  static void
  CheckWritten(const std::string & fileName);

  /** Runs an ImageFileWriter (or any writer with GetFileName() and Update()) between the two checks. */
  template <typename TWriter>
  static void
  Write(TWriter * writer)
  {
    const std::string fileName = writer->GetFileName();
    PrepareForWriting(fileName);
    writer->Update();
    CheckWritten(fileName);
  }
};
} // namespace itk

#endif
