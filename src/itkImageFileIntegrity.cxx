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
#include "itkImageFileIntegrity.h"

#include "itkImageIOFactory.h"
#include "itk_zlib.h"
#include "itksys/SystemTools.hxx"

#include <vector>

namespace itk
{
namespace
{
bool
EndsWith(const std::string & text, const std::string & end)
{
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// Decompressed bytes of a gzip file, counted up to `enough`; throws if the stream is corrupt or cut short
// before that.
SizeValueType
DecompressedSize(const std::string & fileName, SizeValueType enough)
{
  gzFile file = gzopen(fileName.c_str(), "rb");
  if (file == nullptr)
  {
    itkGenericExceptionMacro("cannot open '" << fileName << "' for reading");
  }
  std::vector<char> buffer(1 << 20);
  SizeValueType     total = 0;
  while (total < enough)
  {
    const int n = gzread(file, buffer.data(), static_cast<unsigned int>(buffer.size()));
    if (n < 0)
    {
      int               code = 0;
      const char *      message = gzerror(file, &code);
      const std::string text = message != nullptr ? message : "";
      gzclose(file);
      itkGenericExceptionMacro("'" << fileName << "' is not a valid gzip stream after " << total
                                   << " decompressed bytes: " << text);
    }
    if (n == 0)
    {
      break;
    }
    total += static_cast<SizeValueType>(n);
  }
  gzclose(file);
  return total;
}
} // namespace

void
ImageFileIntegrity::CheckReadable(const std::string & fileName)
{
  if (!itksys::SystemTools::FileExists(fileName, true))
  {
    itkGenericExceptionMacro("cannot read '" << fileName << "': no such file");
  }
  ImageIOBase::Pointer io = ImageIOFactory::CreateImageIO(fileName.c_str(), ImageIOFactory::FileModeEnum::ReadMode);
  if (io.IsNull())
  {
    itkGenericExceptionMacro("cannot read '" << fileName << "' as an image (no ITK image IO recognises it)");
  }
  io->SetFileName(fileName);
  io->ReadImageInformation();
  const std::string lower = itksys::SystemTools::LowerCase(fileName);
  // A single-file NIfTI-1 image keeps its data at vox_offset >= 352 (the 348-byte header, 4 bytes of extension
  // flags); a larger offset only makes this bound weaker, never wrong.
  const SizeValueType header = EndsWith(lower, ".nii") || EndsWith(lower, ".nii.gz") ? 352 : 0;
  const SizeValueType declared = static_cast<SizeValueType>(io->GetImageSizeInBytes());
  SizeValueType       held = 0;
  if (EndsWith(lower, ".gz"))
  {
    held = DecompressedSize(fileName, header + declared);
  }
  else if (EndsWith(lower, ".nii"))
  {
    held = static_cast<SizeValueType>(itksys::SystemTools::FileLength(fileName));
  }
  else
  {
    return;
  }
  if (held < header + declared)
  {
    itkGenericExceptionMacro("'" << fileName << "' is cut short: it holds " << held << " bytes"
                                 << (EndsWith(lower, ".gz") ? " once decompressed" : "") << ", but its header declares "
                                 << declared << " bytes of pixel data (" << io->GetImageSizeInPixels()
                                 << " pixels) after a header of " << header << " bytes");
  }
}

void
ImageFileIntegrity::PrepareForWriting(const std::string & fileName)
{
  if (fileName.empty())
  {
    itkGenericExceptionMacro("no output file name");
  }
  if (itksys::SystemTools::FileIsDirectory(fileName))
  {
    itkGenericExceptionMacro("cannot write '" << fileName << "': it is a directory");
  }
  if (itksys::SystemTools::FileExists(fileName, true))
  {
    itksys::SystemTools::RemoveFile(fileName);
  }
}

void
ImageFileIntegrity::CheckWritten(const std::string & fileName)
{
  if (!itksys::SystemTools::FileExists(fileName, true) || itksys::SystemTools::FileIsDirectory(fileName) ||
      itksys::SystemTools::FileLength(fileName) == 0)
  {
    itkGenericExceptionMacro("cannot write '" << fileName
                                              << "': the writer reported no error, but the file is missing or empty "
                                                 "(a folder that does not exist or cannot be written?)");
  }
}
} // namespace itk
