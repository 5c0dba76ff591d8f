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
#include "itkHugePageAdvice.h"

#include <cstdint>

#if defined(__linux__)
#  include <sys/mman.h>
#endif

namespace itk
{
constexpr SizeValueType HugePageAdvice::MinimumBytes;

bool
HugePageAdvice::Advise(void * begin, SizeValueType bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (begin == nullptr || bytes < MinimumBytes)
  {
    return false;
  }
  constexpr std::uintptr_t huge = std::uintptr_t(1) << 21;
  const std::uintptr_t     first = (reinterpret_cast<std::uintptr_t>(begin) + huge - 1) / huge * huge;
  const std::uintptr_t     last = (reinterpret_cast<std::uintptr_t>(begin) + bytes) / huge * huge;
  return last > first && madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE) == 0;
#else
  (void)begin;
  (void)bytes;
  return false;
#endif
}
} // namespace itk
