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
#include "itkImageToModelDataFilter.h"

namespace itk
{
std::ostream &
operator<<(std::ostream & out, const ImageToModelDataFilterEnums::Statistic value)
{
  return out << [value] {
    switch (value)
    {
      case ImageToModelDataFilterEnums::Statistic::Mean:
        return "itk::ImageToModelDataFilterEnums::Statistic::Mean";
      case ImageToModelDataFilterEnums::Statistic::Median:
        return "itk::ImageToModelDataFilterEnums::Statistic::Median";
      case ImageToModelDataFilterEnums::Statistic::MajorityLabel:
        return "itk::ImageToModelDataFilterEnums::Statistic::MajorityLabel";
      case ImageToModelDataFilterEnums::Statistic::Count:
        return "itk::ImageToModelDataFilterEnums::Statistic::Count";
      case ImageToModelDataFilterEnums::Statistic::PrincipalDirection:
        return "itk::ImageToModelDataFilterEnums::Statistic::PrincipalDirection";
      case ImageToModelDataFilterEnums::Statistic::VertexLinear:
        return "itk::ImageToModelDataFilterEnums::Statistic::VertexLinear";
      case ImageToModelDataFilterEnums::Statistic::VertexNearest:
        return "itk::ImageToModelDataFilterEnums::Statistic::VertexNearest";
      default:
        return "INVALID VALUE FOR itk::ImageToModelDataFilterEnums::Statistic";
    }
  }();
}
} // namespace itk
