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
#include "itkCardiacPhantomImageSource.h"

namespace itk
{
std::ostream &
operator<<(std::ostream & out, const CardiacPhantomImageSourceEnums::Modality value)
{
  return out << [value] {
    switch (value)
    {
      case CardiacPhantomImageSourceEnums::Modality::BrightBloodMR:
        return "itk::CardiacPhantomImageSourceEnums::Modality::BrightBloodMR";
      case CardiacPhantomImageSourceEnums::Modality::BlackBloodMR:
        return "itk::CardiacPhantomImageSourceEnums::Modality::BlackBloodMR";
      case CardiacPhantomImageSourceEnums::Modality::SPECT:
        return "itk::CardiacPhantomImageSourceEnums::Modality::SPECT";
      case CardiacPhantomImageSourceEnums::Modality::TissueLabels:
        return "itk::CardiacPhantomImageSourceEnums::Modality::TissueLabels";
      default:
        return "INVALID VALUE FOR itk::CardiacPhantomImageSourceEnums::Modality";
    }
  }();
}

std::ostream &
operator<<(std::ostream & out, const CardiacPhantomImageSourceEnums::GridPreset value)
{
  return out << [value] {
    switch (value)
    {
      case CardiacPhantomImageSourceEnums::GridPreset::SPECT64:
        return "itk::CardiacPhantomImageSourceEnums::GridPreset::SPECT64";
      case CardiacPhantomImageSourceEnums::GridPreset::BlackBlood256x256x9:
        return "itk::CardiacPhantomImageSourceEnums::GridPreset::BlackBlood256x256x9";
      case CardiacPhantomImageSourceEnums::GridPreset::BFFE256x256x18:
        return "itk::CardiacPhantomImageSourceEnums::GridPreset::BFFE256x256x18";
      default:
        return "INVALID VALUE FOR itk::CardiacPhantomImageSourceEnums::GridPreset";
    }
  }();
}

std::ostream &
operator<<(std::ostream & out, const CardiacPhantomImageSourceEnums::Noise value)
{
  return out << [value] {
    switch (value)
    {
      case CardiacPhantomImageSourceEnums::Noise::None:
        return "itk::CardiacPhantomImageSourceEnums::Noise::None";
      case CardiacPhantomImageSourceEnums::Noise::Gaussian:
        return "itk::CardiacPhantomImageSourceEnums::Noise::Gaussian";
      case CardiacPhantomImageSourceEnums::Noise::Rician:
        return "itk::CardiacPhantomImageSourceEnums::Noise::Rician";
      default:
        return "INVALID VALUE FOR itk::CardiacPhantomImageSourceEnums::Noise";
    }
  }();
}
} // namespace itk
