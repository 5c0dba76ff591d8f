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
#ifndef itkVTKFileScreening_h
#define itkVTKFileScreening_h

// Private to the module's library. VTK 9.1's unstructured grid readers trust the counts a file declares:
// a legacy CELLS size smaller than its cells overflows a heap buffer, decreasing OFFSETS index out of
// range, a .vtu header claiming 4e9 points allocates 96 GB, two arrays of one name or a negative component
// count crash. These functions read the file's structure (never its values, except the cell layout) and
// check every declared count against the file's size and against each other, before VTK sees the file.

#include "itkMacro.h"

#include <cstdint>
#include <string>

namespace itk
{
namespace VTKFileScreening
{
/** Largest number of points accepted in one cell. A model holds linear tetrahedra; this bound only keeps
 * other cells (reported later by cell type) from reaching VTK's fixed-size cell buffers. */
constexpr std::int64_t MaximumPointsPerCell = 64;

/** Largest number of components accepted in one array (VTK's own writers use at most 9 for tensors). */
constexpr std::int64_t MaximumComponents = 1024;

/** Largest ratio of uncompressed data to file size accepted for a compressed .vtu (zlib's limit is 1032:1;
 * coordinates and labels of a valid model compress far less). */
constexpr std::int64_t MaximumCompressionRatio = 1100;

/** Checks a legacy .vtk unstructured grid held in `bytes`; throws an itk::ExceptionObject naming `fileName`,
 * the section and the offending value. */
void
ScreenLegacy(const std::string & bytes, const std::string & fileName);

/** Checks the XML structure of a .vtu held in `bytes` (up to its appended data); throws likewise. */
void
ScreenXML(const std::string & bytes, const std::string & fileName);

/** Reads the file and screens it by its extension (.vtk legacy, .vtu XML). */
void
ScreenFile(const std::string & fileName, bool isXML);
} // namespace VTKFileScreening
} // namespace itk

#endif
