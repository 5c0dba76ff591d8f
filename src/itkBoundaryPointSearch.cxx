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
#include "itkBoundaryPointSearch.h"

namespace itk
{
std::ostream &
operator<<(std::ostream & out, const BoundaryPointSearchEnums::SurfaceClass value)
{
  return out << [value] {
    switch (value)
    {
      case BoundaryPointSearchEnums::SurfaceClass::EndocardiumLV:
        return "itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumLV";
      case BoundaryPointSearchEnums::SurfaceClass::EndocardiumRV:
        return "itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumRV";
      case BoundaryPointSearchEnums::SurfaceClass::Epicardium:
        return "itk::BoundaryPointSearchEnums::SurfaceClass::Epicardium";
      case BoundaryPointSearchEnums::SurfaceClass::Base:
        return "itk::BoundaryPointSearchEnums::SurfaceClass::Base";
      case BoundaryPointSearchEnums::SurfaceClass::Untagged:
        return "itk::BoundaryPointSearchEnums::SurfaceClass::Untagged";
      default:
        return "INVALID VALUE FOR itk::BoundaryPointSearchEnums::SurfaceClass";
    }
  }();
}
} // namespace itk
