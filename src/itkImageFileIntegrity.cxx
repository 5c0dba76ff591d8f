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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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
// The first `count` bytes of a file, decompressed if it is gzip (fewer if the file is shorter).
std::string
LeadingBytes(const std::string & fileName, unsigned int count)
{
  gzFile file = gzopen(fileName.c_str(), "rb"); // reads a file that is not gzip as it is
  if (file == nullptr)
  {
    itkGenericExceptionMacro("cannot open '" << fileName << "' for reading");
  }
  std::string bytes(count, '\0');
  const int   n = gzread(file, &bytes[0], count);
  gzclose(file);
  bytes.resize(n > 0 ? static_cast<size_t>(n) : 0);
  return bytes;
}

// A NIfTI-1 header's voxel size and sform, which ITK 5.2 takes on trust: a zero voxel size makes its reader
// fail on "orthonormal direction cosines" or yields an image of zero spacing. Throws naming the field and value.
void
CheckNiftiGeometry(const std::string & fileName)
{
  const std::string header = LeadingBytes(fileName, 348);
  if (header.size() < 348)
  {
    return; // too short for a header: the reader says so
  }
  // A field of the header's type at its offset, in the file's byte order.
  bool       swap = false;
  const auto field = [&](auto type, size_t offset) {
    std::string bytes = header.substr(offset, sizeof(type));
    if (swap)
    {
      std::reverse(bytes.begin(), bytes.end());
    }
    std::memcpy(&type, bytes.data(), sizeof(type));
    return type;
  };
  if (field(int32_t{}, 0) != 348)
  {
    swap = true;
    if (field(int32_t{}, 0) != 348)
    {
      return; // not NIfTI-1 (NIfTI-2, Analyze): left to the reader
    }
  }
  const int dimensions = std::min<int>(3, field(int16_t{}, 40));
  for (int i = 1; i <= dimensions; ++i)
  {
    const double pixdim = field(float{}, 76 + 4 * i);
    if (!(std::abs(pixdim) > 0.0) || !std::isfinite(pixdim))
    {
      itkGenericExceptionMacro("'" << fileName << "' declares a voxel size of " << pixdim << " mm along axis " << i - 1
                                   << " (pixdim[" << i << "]); a voxel size must be finite and non-zero");
    }
  }
  if (field(int16_t{}, 254) > 0) // sform_code: the sform gives the geometry
  {
    for (int j = 0; j < dimensions; ++j)
    {
      double norm = 0.0;
      for (int row = 0; row < 3; ++row)
      {
        const double v = field(float{}, 280 + 16 * row + 4 * j);
        norm += v * v; // a NaN or infinite entry leaves it non-finite
      }
      if (!(norm > 0.0) || !std::isfinite(norm))
      {
        itkGenericExceptionMacro("'" << fileName << "' has an sform whose column " << j << " (the voxel axis " << j
                                     << " in millimetres) has length " << std::sqrt(norm)
                                     << "; it must be finite and non-zero");
      }
    }
  }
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
  const std::string lower = itksys::SystemTools::LowerCase(fileName);
  const bool        nifti = EndsWith(lower, ".nii") || EndsWith(lower, ".nii.gz");
  if (nifti)
  {
    CheckNiftiGeometry(fileName);
  }
  io->SetFileName(fileName);
  io->ReadImageInformation();
  // A single-file NIfTI-1 image keeps its data at vox_offset >= 352 (the 348-byte header, 4 bytes of extension
  // flags); a larger offset only makes this bound weaker, never wrong.
  const SizeValueType header = nifti ? 352 : 0;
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
