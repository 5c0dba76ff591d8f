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
#ifndef itkHugePageAdvice_h
#define itkHugePageAdvice_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkIntTypes.h"

namespace itk
{
/** \class HugePageAdvice
 * \brief Asks the operating system to back a large buffer with huge pages before it is first written.
 *
 * Not from the paper: a measured cost. The stages that fill whole images (VoronoiLabelFill's 4 arrays of a
 * 256^3 grid, about 300 MB) spent most of their time in page faults on first touch (one per 4 KB page; about 15
 * microseconds each on a virtual machine), and the faults of one thread are serial. On Linux, where transparent
 * huge pages are enabled in "madvise" mode by default, madvise(MADV_HUGEPAGE) on the buffer's 2 MB-aligned
 * interior makes one fault per 2 MB. Elsewhere, or when the kernel refuses, nothing changes: the advice never
 * alters what the buffer holds, only how it is mapped.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT HugePageAdvice
{
public:
  /** Buffers smaller than this (bytes) are left alone: huge pages pay off only for large buffers. */
  static constexpr SizeValueType MinimumBytes = SizeValueType(8) << 20;

  /** Advises the 2 MB-aligned pages inside [begin, begin + bytes) to be huge pages; true when the kernel took the
   * advice for a non-empty range. Call it before the buffer is first written. */
  static bool
  Advise(void * begin, SizeValueType bytes);
};
} // namespace itk

#endif
