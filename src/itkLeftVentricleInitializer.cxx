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
#include "itkLeftVentricleInitializer.h"

namespace itk
{
std::ostream &
operator<<(std::ostream & out, const LeftVentricleInitializerEnums::Modality value)
{
  return out << [value] {
    switch (value)
    {
      case LeftVentricleInitializerEnums::Modality::BrightBloodMR:
        return "itk::LeftVentricleInitializerEnums::Modality::BrightBloodMR";
      case LeftVentricleInitializerEnums::Modality::BlackBloodMR:
        return "itk::LeftVentricleInitializerEnums::Modality::BlackBloodMR";
      case LeftVentricleInitializerEnums::Modality::SPECT:
        return "itk::LeftVentricleInitializerEnums::Modality::SPECT";
      default:
        return "INVALID VALUE FOR itk::LeftVentricleInitializerEnums::Modality";
    }
  }();
}
} // namespace itk
