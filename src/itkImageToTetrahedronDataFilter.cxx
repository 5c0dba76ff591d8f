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
#include "itkImageToTetrahedronDataFilter.h"

namespace itk
{
std::ostream &
operator<<(std::ostream & out, const ImageToTetrahedronDataFilterEnums::Statistic value)
{
  return out << [value] {
    switch (value)
    {
      case ImageToTetrahedronDataFilterEnums::Statistic::Mean:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::Mean";
      case ImageToTetrahedronDataFilterEnums::Statistic::Median:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::Median";
      case ImageToTetrahedronDataFilterEnums::Statistic::MajorityLabel:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::MajorityLabel";
      case ImageToTetrahedronDataFilterEnums::Statistic::Count:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::Count";
      case ImageToTetrahedronDataFilterEnums::Statistic::PrincipalDirection:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::PrincipalDirection";
      case ImageToTetrahedronDataFilterEnums::Statistic::VertexLinear:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::VertexLinear";
      case ImageToTetrahedronDataFilterEnums::Statistic::VertexNearest:
        return "itk::ImageToTetrahedronDataFilterEnums::Statistic::VertexNearest";
      default:
        return "INVALID VALUE FOR itk::ImageToTetrahedronDataFilterEnums::Statistic";
    }
  }();
}
} // namespace itk
