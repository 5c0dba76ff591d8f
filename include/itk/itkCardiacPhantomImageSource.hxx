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
#ifndef itkCardiacPhantomImageSource_hxx
#define itkCardiacPhantomImageSource_hxx

#include "itkCardiacPhantomImageSource.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <algorithm>
#include <cmath>

namespace itk
{
template <typename TOutputImage>
CardiacPhantomImageSource<TOutputImage>::CardiacPhantomImageSource()
  : m_Phantom(CardiacPhantom::New())
{
  this->SetGridPreset(GridPresetType::BFFE256x256x18);
}

template <typename TOutputImage>
void
CardiacPhantomImageSource<TOutputImage>::SetGridPreset(GridPresetType preset)
{
  const CardiacPhantom::VectorType axis = m_Phantom->GetLongAxis();
  Vector<double, 3>                e1, e2, e3;
  if (preset == GridPresetType::SPECT64)
  {
    // SPECT is reconstructed in the scanner's axes.
    m_Direction.SetIdentity();
    m_Size.Fill(64);
    m_Spacing.Fill(4.5);
    m_NumberOfFrames = 8;
    m_Modality = ModalityType::SPECT;
  }
  else
  {
    // Short-axis slices: normal about 8.5 degrees off the true long axis, as a planned scan would be.
    e3 = axis;
    e3[0] += 0.15;
    e3.Normalize();
    e1.Fill(0.0);
    e1[std::abs(e3[0]) < 0.9 ? 0 : 1] = 1.0;
    e1 -= e3 * (e1 * e3);
    e1.Normalize();
    e2[0] = e3[1] * e1[2] - e3[2] * e1[1];
    e2[1] = e3[2] * e1[0] - e3[0] * e1[2];
    e2[2] = e3[0] * e1[1] - e3[1] * e1[0];
    for (unsigned int i = 0; i < 3; ++i)
    {
      m_Direction(i, 0) = e1[i];
      m_Direction(i, 1) = e2[i];
      m_Direction(i, 2) = e3[i];
    }
    if (preset == GridPresetType::BlackBlood256x256x9)
    {
      m_Size[0] = 256;
      m_Size[1] = 256;
      m_Size[2] = 9;
      m_Spacing[0] = m_Spacing[1] = 1.2;
      m_Spacing[2] = 10.0;
      m_NumberOfFrames = 5;
      m_Modality = ModalityType::BlackBloodMR;
    }
    else
    {
      m_Size[0] = 256;
      m_Size[1] = 256;
      m_Size[2] = 18;
      m_Spacing[0] = m_Spacing[1] = 1.3;
      m_Spacing[2] = 6.0;
      m_NumberOfFrames = 15;
      m_Modality = ModalityType::BrightBloodMR;
    }
  }
  // Grid centre 10 mm and 7 mm off the heart's centre in plane, and down the long axis by a fifth of the LV.
  PointType3 centre = m_Phantom->GetCenter();
  for (unsigned int i = 0; i < 3; ++i)
  {
    centre[i] +=
      -10.0 * m_Direction(i, 0) + 7.0 * m_Direction(i, 1) - 0.2 * m_Phantom->GetEpicardialLongRadius() * axis[i];
  }
  for (unsigned int i = 0; i < 3; ++i)
  {
    double offset = 0.0;
    for (unsigned int j = 0; j < 3; ++j)
    {
      offset += m_Direction(i, j) * m_Spacing[j] * 0.5 * (static_cast<double>(m_Size[j]) - 1.0);
    }
    m_Origin[i] = centre[i] - offset;
  }
  this->Modified();
}

template <typename TOutputImage>
void
CardiacPhantomImageSource<TOutputImage>::SetSizeKeepingCentre(const SizeType3 & size)
{
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
    {
      m_Origin[i] +=
        m_Direction(i, j) * m_Spacing[j] * 0.5 * (static_cast<double>(m_Size[j]) - static_cast<double>(size[j]));
    }
  }
  m_Size = size;
  this->Modified();
}

template <typename TOutputImage>
double
CardiacPhantomImageSource<TOutputImage>::GetTissueIntensity(CardiacPhantom::Tissue tissue) const
{
  // Background, LV cavity, LV myocardium, RV cavity, RV myocardium, chest wall, papillary muscle.
  static constexpr double brightBlood[7] = { 100.0, 800.0, 250.0, 750.0, 250.0, 650.0, 250.0 };
  static constexpr double blackBlood[7] = { 150.0, 60.0, 600.0, 60.0, 600.0, 850.0, 600.0 };
  static constexpr double spect[7] = { 80.0, 150.0, 1000.0, 90.0, 110.0, 80.0, 700.0 };
  const int               k = static_cast<int>(tissue);
  switch (m_Modality)
  {
    case ModalityType::BrightBloodMR:
      return brightBlood[k];
    case ModalityType::BlackBloodMR:
      return blackBlood[k];
    case ModalityType::SPECT:
      return spect[k];
    default:
      return static_cast<double>(k);
  }
}

template <typename TOutputImage>
void
CardiacPhantomImageSource<TOutputImage>::GenerateOutputInformation()
{
  OutputImageType * output = this->GetOutput();
  m_Phantom->Validate();
  typename OutputImageType::SizeType      size;
  typename OutputImageType::SpacingType   spacing;
  typename OutputImageType::PointType     origin;
  typename OutputImageType::DirectionType direction;
  direction.SetIdentity();
  for (unsigned int i = 0; i < 3; ++i)
  {
    if (m_Size[i] == 0)
    {
      itkExceptionMacro("grid size " << m_Size << " has an empty axis");
    }
    if (!(m_Spacing[i] > 0.0) || !std::isfinite(m_Spacing[i]))
    {
      itkExceptionMacro("spacing " << m_Spacing << " must be positive and finite");
    }
    size[i] = m_Size[i];
    spacing[i] = m_Spacing[i];
    origin[i] = m_Origin[i];
    for (unsigned int j = 0; j < 3; ++j)
    {
      direction(i, j) = m_Direction(i, j);
    }
  }
  if (ImageDimension == 4)
  {
    if (m_NumberOfFrames == 0)
    {
      itkExceptionMacro("a 4D sequence needs at least one frame");
    }
    size[ImageDimension - 1] = m_NumberOfFrames;
    spacing[ImageDimension - 1] = m_Phantom->GetCycleDuration() / m_NumberOfFrames;
    origin[ImageDimension - 1] = 0.0;
  }
  const DirectionType3 gram = DirectionType3(m_Direction.GetTranspose()) * m_Direction;
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
    {
      if (std::abs(gram(i, j) - (i == j ? 1.0 : 0.0)) > 1e-6)
      {
        itkExceptionMacro("direction " << m_Direction << " is not orthonormal");
      }
    }
  }
  if (m_Supersampling == 0)
  {
    itkExceptionMacro("supersampling must be at least 1");
  }
  if (m_Noise != NoiseType::None && !(m_SignalToNoiseRatio > 0.0))
  {
    itkExceptionMacro("signal-to-noise ratio " << m_SignalToNoiseRatio << " must be positive");
  }
  OutputRegionType region;
  region.SetSize(size);
  output->SetLargestPossibleRegion(region);
  output->SetSpacing(spacing);
  output->SetOrigin(origin);
  output->SetDirection(direction);
}

template <typename TOutputImage>
void
CardiacPhantomImageSource<TOutputImage>::BeforeThreadedGenerateData()
{
  m_Phantom->Validate();
}

namespace CardiacPhantomImageSourceDetail
{
// splitmix64: a stateless hash, so each voxel's noise depends on (seed, voxel) only.
inline uint64_t
Mix(uint64_t x)
{
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
inline double
Uniform(uint64_t x)
{
  return (static_cast<double>(x >> 11) + 0.5) * (1.0 / 9007199254740992.0); // (0, 1)
}
} // namespace CardiacPhantomImageSourceDetail

template <typename TOutputImage>
void
CardiacPhantomImageSource<TOutputImage>::DynamicThreadedGenerateData(const OutputRegionType & region)
{
  using namespace CardiacPhantomImageSourceDetail;
  OutputImageType *  output = this->GetOutput();
  const auto         largest = output->GetLargestPossibleRegion();
  const bool         labels = m_Modality == ModalityType::TissueLabels;
  const unsigned int n = labels ? 1 : m_Supersampling;
  const double       reference = m_Modality == ModalityType::BrightBloodMR
                                   ? this->GetTissueIntensity(CardiacPhantom::Tissue::LVCavity)
                                   : this->GetTissueIntensity(CardiacPhantom::Tissue::LVMyocardium);
  const double       sigma = m_Noise == NoiseType::None ? 0.0 : reference / m_SignalToNoiseRatio;
  ImageRegionIteratorWithIndex<OutputImageType> it(output, region);
  for (; !it.IsAtEnd(); ++it)
  {
    const auto   index = it.GetIndex();
    const double phase =
      ImageDimension == 4 ? this->GetFramePhase(static_cast<unsigned int>(index[ImageDimension - 1])) : m_Phase;
    double sum = 0.0;
    double shading = 1.0;
    for (unsigned int a = 0; a < n; ++a)
    {
      for (unsigned int b = 0; b < n; ++b)
      {
        for (unsigned int c = 0; c < n; ++c)
        {
          const double offset[3] = { (a + 0.5) / n - 0.5, (b + 0.5) / n - 0.5, (c + 0.5) / n - 0.5 };
          PointType3   p = m_Origin;
          for (unsigned int i = 0; i < 3; ++i)
          {
            for (unsigned int j = 0; j < 3; ++j)
            {
              p[i] += m_Direction(i, j) * m_Spacing[j] * (static_cast<double>(index[j]) + offset[j]);
            }
          }
          sum += this->GetTissueIntensity(m_Phantom->TissueAt(p, phase));
          if (a == 0 && b == 0 && c == 0 && m_ShadingAmplitude != 0.0)
          {
            shading = 1.0 + m_ShadingAmplitude * (0.5 - m_Phantom->GetLongAxisPosition(p));
          }
        }
      }
    }
    double value = shading * sum / (n * n * n);
    if (sigma > 0.0)
    {
      // Voxel's linear index in the whole output: independent of the region split.
      uint64_t linear = 0;
      uint64_t stride = 1;
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        linear += static_cast<uint64_t>(index[d] - largest.GetIndex(d)) * stride;
        stride *= largest.GetSize(d);
      }
      const uint64_t h = Mix(m_Seed ^ Mix(linear));
      const double   u1 = Uniform(h);
      const double   u2 = Uniform(Mix(h));
      const double   radius = std::sqrt(-2.0 * std::log(u1));
      const double   n1 = sigma * radius * std::cos(2.0 * 3.14159265358979323846 * u2);
      const double   n2 = sigma * radius * std::sin(2.0 * 3.14159265358979323846 * u2);
      value = m_Noise == NoiseType::Gaussian ? value + n1 : std::sqrt((value + n1) * (value + n1) + n2 * n2);
    }
    it.Set(static_cast<PixelType>(value));
  }
}

template <typename TOutputImage>
ModifiedTimeType
CardiacPhantomImageSource<TOutputImage>::GetMTime() const
{
  ModifiedTimeType t = Superclass::GetMTime();
  t = std::max(t, m_Phantom->GetMTime());
  return t;
}

template <typename TOutputImage>
void
CardiacPhantomImageSource<TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Modality: " << m_Modality << std::endl;
  os << indent << "Size: " << m_Size << ", Spacing: " << m_Spacing << ", Origin: " << m_Origin << std::endl;
  os << indent << "Direction: " << m_Direction << std::endl;
  os << indent << "Phase: " << m_Phase << ", NumberOfFrames: " << m_NumberOfFrames << std::endl;
  os << indent << "Supersampling: " << m_Supersampling << ", Noise: " << m_Noise << ", SNR: " << m_SignalToNoiseRatio
     << ", ShadingAmplitude: " << m_ShadingAmplitude << ", Seed: " << m_Seed << std::endl;
  m_Phantom->Print(os, indent.GetNextIndent());
}
} // namespace itk

#endif
