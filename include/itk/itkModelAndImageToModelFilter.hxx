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
#ifndef itkModelAndImageToModelFilter_hxx
#define itkModelAndImageToModelFilter_hxx

#include "itkModelAndImageToModelFilter.h"

#include <cmath>

namespace itk
{
template <typename TImage>
ModelAndImageToModelFilter<TImage>::ModelAndImageToModelFilter()
{
  this->AddRequiredInputName("Image");
}

template <typename TImage>
void
ModelAndImageToModelFilter<TImage>::SetImageRequired(bool required)
{
  if (required)
  {
    this->AddRequiredInputName("Image");
  }
  else
  {
    this->RemoveRequiredInputName("Image");
  }
}

template <typename TImage>
auto
ModelAndImageToModelFilter<TImage>::GetInput() const -> const ModelType *
{
  return ModelType::FromInput(this->ProcessObject::GetInput(0), std::string(this->GetNameOfClass()) + "'s input model");
}

template <typename TImage>
Vector<double, 3>
ModelAndImageToModelFilter<TImage>::CheckedUnitNormal(const char * plane, const Point<double, 3> & point,
                                                      const Vector<double, 3> & normal) const
{
  const double norm = normal.GetNorm();
  if (!(norm > 0.0) || !std::isfinite(norm) || !std::isfinite(point[0]) || !std::isfinite(point[1]) ||
      !std::isfinite(point[2]))
  {
    itkExceptionMacro(<< plane << " plane: point " << point << " and normal " << normal
                      << " must be finite, the normal non-zero");
  }
  return normal / norm;
}

template <typename TImage>
void
ModelAndImageToModelFilter<TImage>::GenerateOutputInformation()
{
  this->GetInput();
  Superclass::GenerateOutputInformation();
}
} // namespace itk

#endif
