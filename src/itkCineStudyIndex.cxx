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
#include "itkCineStudyIndex.h"

#include "itkGDCMImageIO.h"
#include "itkMacro.h"
#include "itkMetaDataObject.h"
#include "itksys/Directory.hxx"
#include "itksys/SystemTools.hxx"

#include "gdcmReader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

namespace itk
{
namespace
{
struct FileHeader
{
  std::string  Path;
  double       Origin[3];
  double       Row[3];
  double       Column[3];
  double       Normal[3];
  double       Spacing[2];
  unsigned int Columns{ 0 };
  unsigned int Rows{ 0 };
  std::string  Series;
  double       Trigger{ std::numeric_limits<double>::quiet_NaN() };
  double       Instance{ std::numeric_limits<double>::quiet_NaN() };
  double       Position{ 0.0 };
};

inline void
ListFiles(const std::string & directory, unsigned int depth, std::vector<std::string> & files)
{
  itksys::Directory folder;
  if (!folder.Load(directory))
  {
    return;
  }
  std::vector<std::string> names;
  for (unsigned long i = 0; i < folder.GetNumberOfFiles(); ++i)
  {
    names.emplace_back(folder.GetFile(i));
  }
  std::sort(names.begin(), names.end());
  for (const auto & name : names)
  {
    if (name == "." || name == "..")
    {
      continue;
    }
    const std::string path = directory + "/" + name;
    if (itksys::SystemTools::FileIsDirectory(path))
    {
      if (depth > 0)
      {
        ListFiles(path, depth - 1, files);
      }
    }
    else
    {
      files.push_back(path);
    }
  }
}

// A decimal number of a DICOM string value (possibly padded); NaN when absent, an error when malformed.
inline double
ParseNumber(const std::string & text, const std::string & tag, const std::string & file)
{
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const std::string trimmed = text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
  char *            end = nullptr;
  const double      value = std::strtod(trimmed.c_str(), &end);
  if (end == trimmed.c_str() || *end != '\0' || !std::isfinite(value))
  {
    itkGenericExceptionMacro("cine reader: file " << file << " has a malformed value '" << trimmed << "' for tag "
                                                  << tag);
  }
  return value;
}

inline double
Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

CineStudyIndex
CineStudyIndex::Scan(const std::string & directory, const std::string & seriesInstanceUID, double sliceSpacingTolerance)
{
  CineStudyIndex index;
  if (directory.empty() || !itksys::SystemTools::FileIsDirectory(directory))
  {
    itkGenericExceptionMacro("cine reader: '" << directory << "' is not a folder");
  }
  std::vector<std::string> paths;
  ListFiles(directory, 4, paths);
  std::vector<FileHeader> headers;
  unsigned int            skipped = 0;
  for (const auto & path : paths)
  {
    auto io = GDCMImageIO::New();
    if (itksys::SystemTools::GetFilenameName(path) == "DICOMDIR" || !io->CanReadFile(path.c_str()))
    {
      ++skipped;
      continue;
    }
    io->SetFileName(path);
    try
    {
      io->ReadImageInformation();
    }
    catch (const ExceptionObject & e)
    {
      itkGenericExceptionMacro("cine reader: file " << path
                                                    << " is DICOM but not a readable image: " << e.GetDescription());
    }
    FileHeader h;
    h.Path = path;
    if (io->GetNumberOfDimensions() > 2 && io->GetDimensions(2) > 1)
    {
      itkGenericExceptionMacro("cine reader: file " << path << " holds " << io->GetDimensions(2)
                                                    << " frames; one image per file is expected");
    }
    h.Columns = static_cast<unsigned int>(io->GetDimensions(0));
    h.Rows = static_cast<unsigned int>(io->GetDimensions(1));
    for (unsigned int i = 0; i < 3; ++i)
    {
      h.Origin[i] = io->GetOrigin(i);
      h.Row[i] = io->GetDirection(0)[i];
      h.Column[i] = io->GetDirection(1)[i];
      h.Normal[i] = io->GetDirection(2)[i];
    }
    h.Spacing[0] = io->GetSpacing(0);
    h.Spacing[1] = io->GetSpacing(1);
    if (!(h.Spacing[0] > 0.0) || !(h.Spacing[1] > 0.0) || h.Columns == 0 || h.Rows == 0)
    {
      itkGenericExceptionMacro("cine reader: file " << path << " has pixel spacing " << h.Spacing[0] << " x "
                                                    << h.Spacing[1] << " and size " << h.Columns << " x " << h.Rows);
    }
    const auto & dictionary = io->GetMetaDataDictionary();
    std::string  value;
    if (ExposeMetaData<std::string>(dictionary, "0018|1060", value))
    {
      h.Trigger = ParseNumber(value, "TriggerTime (0018,1060)", path);
    }
    if (ExposeMetaData<std::string>(dictionary, "0020|0013", value))
    {
      h.Instance = ParseNumber(value, "InstanceNumber (0020,0013)", path);
    }
    if (ExposeMetaData<std::string>(dictionary, "0020|000e", value))
    {
      h.Series = value.substr(0, value.find_last_not_of(std::string(" \0", 2)) + 1);
    }
    h.Position = Dot(h.Origin, h.Normal);
    headers.push_back(h);
  }
  if (headers.empty())
  {
    itkGenericExceptionMacro("cine reader: no DICOM image in " << directory << " (" << paths.size() << " files)");
  }
  if (!seriesInstanceUID.empty())
  {
    std::vector<FileHeader> selected;
    for (const auto & h : headers)
    {
      if (h.Series == seriesInstanceUID)
      {
        selected.push_back(h);
      }
    }
    if (selected.empty())
    {
      itkGenericExceptionMacro("cine reader: no file of series " << seriesInstanceUID << " in " << directory);
    }
    headers.swap(selected);
  }

  // Stacks: same orientation, image size and pixel spacing.
  const auto sameStack = [](const FileHeader & a, const FileHeader & b) {
    for (unsigned int i = 0; i < 3; ++i)
    {
      if (std::abs(a.Row[i] - b.Row[i]) > 1e-3 || std::abs(a.Column[i] - b.Column[i]) > 1e-3)
      {
        return false;
      }
    }
    return a.Columns == b.Columns && a.Rows == b.Rows && std::abs(a.Spacing[0] - b.Spacing[0]) < 1e-4 * a.Spacing[0] &&
           std::abs(a.Spacing[1] - b.Spacing[1]) < 1e-4 * a.Spacing[1];
  };
  std::vector<std::vector<FileHeader>> stacks;
  for (const auto & h : headers)
  {
    auto stack = std::find_if(
      stacks.begin(), stacks.end(), [&](const std::vector<FileHeader> & s) { return sameStack(s.front(), h); });
    if (stack == stacks.end())
    {
      stacks.push_back({ h });
    }
    else
    {
      stack->push_back(h);
    }
  }
  const double positionTolerance = 0.05;
  const auto   slicePositions = [&](const std::vector<FileHeader> & stack) {
    std::vector<double> positions;
    for (const auto & h : stack)
    {
      positions.push_back(h.Position);
    }
    std::sort(positions.begin(), positions.end());
    std::vector<double> unique;
    for (const double p : positions)
    {
      if (unique.empty() || p - unique.back() > positionTolerance)
      {
        unique.push_back(p);
      }
    }
    return unique;
  };
  if (!seriesInstanceUID.empty() && stacks.size() > 1)
  {
    const auto & odd = stacks[1].front();
    itkGenericExceptionMacro("cine reader: series "
                             << seriesInstanceUID << " mixes orientations or image sizes: file " << odd.Path
                             << " has orientation (" << odd.Row[0] << ", " << odd.Row[1] << ", " << odd.Row[2] << ", "
                             << odd.Column[0] << ", " << odd.Column[1] << ", " << odd.Column[2] << ") and size "
                             << odd.Columns << " x " << odd.Rows << ", file " << stacks[0].front().Path << " ("
                             << stacks[0].front().Row[0] << ", " << stacks[0].front().Row[1] << ", "
                             << stacks[0].front().Row[2] << ", " << stacks[0].front().Column[0] << ", "
                             << stacks[0].front().Column[1] << ", " << stacks[0].front().Column[2] << ") and size "
                             << stacks[0].front().Columns << " x " << stacks[0].front().Rows);
  }
  // The stack with the most slices (the short-axis stack beside long-axis series); then the most files.
  const auto chosen = std::max_element(
    stacks.begin(), stacks.end(), [&](const std::vector<FileHeader> & a, const std::vector<FileHeader> & b) {
      const auto na = slicePositions(a).size(), nb = slicePositions(b).size();
      return na != nb ? na < nb : a.size() < b.size();
    });
  const std::vector<FileHeader> & stack = *chosen;
  const std::vector<double>       positions = slicePositions(stack);
  const SizeValueType             S = positions.size();

  // Slices, and in each the phases in trigger order.
  std::vector<std::vector<const FileHeader *>> slices(S);
  for (const auto & h : stack)
  {
    const auto it = std::lower_bound(positions.begin(), positions.end(), h.Position - positionTolerance);
    slices[it - positions.begin()].push_back(&h);
  }
  const FileHeader & first = *slices[0].front();
  index.Files.assign(S, {});
  index.TriggerTimes.assign(S, {});
  for (SizeValueType k = 0; k < S; ++k)
  {
    auto &     files = slices[k];
    const bool byTrigger =
      std::all_of(files.begin(), files.end(), [](const FileHeader * h) { return std::isfinite(h->Trigger); });
    std::sort(files.begin(), files.end(), [byTrigger](const FileHeader * a, const FileHeader * b) {
      const double ka = byTrigger ? a->Trigger : a->Instance, kb = byTrigger ? b->Trigger : b->Instance;
      return ka != kb ? ka < kb : a->Path < b->Path;
    });
    for (SizeValueType p = 0; p + 1 < files.size(); ++p)
    {
      const double ka = byTrigger ? files[p]->Trigger : files[p]->Instance;
      const double kb = byTrigger ? files[p + 1]->Trigger : files[p + 1]->Instance;
      if (ka == kb || (!byTrigger && !std::isfinite(ka)))
      {
        itkGenericExceptionMacro(
          "cine reader: files " << files[p]->Path << " and " << files[p + 1]->Path
                                << " are at the same slice (position " << positions[k] << " mm) and "
                                << (byTrigger ? "trigger time " : "instance number ") << ka
                                << "; which phase each is cannot be told"
                                << (files[p]->Series != files[p + 1]->Series
                                      ? " (they belong to series " + files[p]->Series + " and " + files[p + 1]->Series +
                                          ", acquired at the same position: choose one with "
                                          "SetSeriesInstanceUID, --series in the programs)"
                                      : std::string()));
      }
    }
    if (files.size() != slices[0].size())
    {
      itkGenericExceptionMacro("cine reader: slice " << k << " (position " << positions[k] << " mm, e.g. "
                                                     << files.front()->Path << ") has " << files.size()
                                                     << " phases, slice 0 (position " << positions[0] << " mm) has "
                                                     << slices[0].size());
    }
    // The stack must not be sheared: every slice's origin lies on the normal through the first one's.
    double offset[3];
    for (unsigned int i = 0; i < 3; ++i)
    {
      offset[i] = files.front()->Origin[i] - first.Origin[i];
    }
    const double along = Dot(offset, first.Normal);
    double       inPlane = 0.0;
    for (unsigned int i = 0; i < 3; ++i)
    {
      inPlane += (offset[i] - along * first.Normal[i]) * (offset[i] - along * first.Normal[i]);
    }
    inPlane = std::sqrt(inPlane);
    if (inPlane > 0.1 * std::min(first.Spacing[0], first.Spacing[1]))
    {
      itkGenericExceptionMacro("cine reader: slice " << k << " (" << files.front()->Path << ") is shifted in plane by "
                                                     << inPlane << " mm from slice 0: the stack is sheared");
    }
    for (const auto * h : files)
    {
      index.Files[k].push_back(h->Path);
      index.TriggerTimes[k].push_back(h->Trigger);
    }
  }
  const SizeValueType P = slices[0].size();
  double              gap = 1.0;
  if (S > 1)
  {
    gap = (positions.back() - positions.front()) / (S - 1);
    SizeValueType worst = 0;
    for (SizeValueType k = 1; k + 1 < S; ++k)
    {
      if (std::abs(positions[k + 1] - positions[k] - gap) > std::abs(positions[worst + 1] - positions[worst] - gap))
      {
        worst = k;
      }
    }
    {
      const SizeValueType k = worst;
      const double        g = positions[k + 1] - positions[k];
      if (std::abs(g - gap) > sliceSpacingTolerance * gap)
      {
        itkGenericExceptionMacro("cine reader: the gap between slice "
                                 << k << " (" << index.Files[k].front() << ") and slice " << k + 1 << " ("
                                 << index.Files[k + 1].front() << ") is " << g << " mm, the mean gap " << gap
                                 << " mm: non-uniform slice spacing or a missing slice");
      }
    }
  }
  // Time: the mean frame interval over the slices (trigger times differ a little from slice to slice).
  bool   timed = true;
  double interval = 0.0, start = 0.0;
  for (SizeValueType k = 0; k < S; ++k)
  {
    timed = timed && std::isfinite(index.TriggerTimes[k].front()) && std::isfinite(index.TriggerTimes[k].back());
    if (timed)
    {
      start += index.TriggerTimes[k].front() / S;
      interval += P > 1 ? (index.TriggerTimes[k].back() - index.TriggerTimes[k].front()) / (P - 1) / S : 0.0;
    }
  }
  if (!timed || !(interval > 0.0))
  {
    interval = 1.0; // no usable trigger times: one time unit per phase
    start = 0.0;
  }
  index.Columns = first.Columns;
  index.Rows = first.Rows;
  index.Spacing[0] = first.Spacing[0];
  index.Spacing[1] = first.Spacing[1];
  index.Spacing[2] = gap;
  index.FrameInterval = interval;
  index.FirstTriggerTime = start;
  index.NumberOfFilesSkipped = skipped;
  index.Direction.SetIdentity();
  for (unsigned int i = 0; i < 3; ++i)
  {
    index.Origin[i] = first.Origin[i];
    index.Direction(i, 0) = first.Row[i];
    index.Direction(i, 1) = first.Column[i];
    index.Direction(i, 2) = first.Normal[i];
  }
  index.PhaseTimes.assign(P, 0.0);
  for (SizeValueType k = 0; k < S; ++k)
  {
    for (SizeValueType p = 0; p < P; ++p)
    {
      index.PhaseTimes[p] += timed ? index.TriggerTimes[k][p] / S : (start + p * interval) / S;
    }
  }
  for (const auto & h : stack)
  {
    if (std::find(index.SeriesInstanceUIDs.begin(), index.SeriesInstanceUIDs.end(), h.Series) ==
        index.SeriesInstanceUIDs.end())
    {
      index.SeriesInstanceUIDs.push_back(h.Series);
    }
  }
  return index;
}

void
CineStudyIndex::CheckPixelData(const std::string & file)
{
  // GDCM reads a file whose pixel data were cut short with a warning and pads the buffer: compare where the
  // pixel data start plus their declared length with the file's size.
  const gdcm::Tag pixelData(0x7fe0, 0x0010);
  gdcm::Reader    header;
  header.SetFileName(file.c_str());
  if (!header.ReadUpToTag(pixelData, { pixelData }))
  {
    itkGenericExceptionMacro("cine reader: file " << file << " cannot be parsed as DICOM");
  }
  const size_t start = header.GetStreamCurrentPosition();
  gdcm::Reader whole;
  whole.SetFileName(file.c_str());
  if (!whole.Read() || !whole.GetFile().GetDataSet().FindDataElement(pixelData))
  {
    itkGenericExceptionMacro("cine reader: file " << file << " has no pixel data");
  }
  const gdcm::VL length = whole.GetFile().GetDataSet().GetDataElement(pixelData).GetVL();
  if (length.IsUndefined())
  {
    return; // encapsulated (compressed): the decoder checks its fragments
  }
  const auto size = static_cast<size_t>(itksys::SystemTools::FileLength(file));
  if (start == static_cast<size_t>(-1) || start + static_cast<size_t>(length) > size)
  {
    itkGenericExceptionMacro("cine reader: file " << file << " is cut short: its pixel data declare " << length
                                                  << " bytes from byte " << start << " but the file has " << size
                                                  << " bytes");
  }
}
} // namespace itk
