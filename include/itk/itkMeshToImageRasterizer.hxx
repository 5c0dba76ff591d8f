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
#ifndef itkMeshToImageRasterizer_hxx
#define itkMeshToImageRasterizer_hxx

#include "itkMeshToImageRasterizer.h"

#include "itkImageScanlineIterator.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace itk
{
template <typename TOutputImage>
MeshToImageRasterizer<TOutputImage>::MeshToImageRasterizer()
{
  this->SetNumberOfRequiredInputs(1);
  this->AddOptionalInputName("ReferenceImage");
  m_Size.Fill(0);
  m_Spacing.Fill(1.0);
  m_Origin.Fill(0.0);
  m_Direction.SetIdentity();
  // -1 marks "outside" for signed pixel types; unsigned types default to 0.
  m_OutsideValue = std::is_signed<PixelType>::value ? static_cast<PixelType>(-1) : PixelType{};
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::SetInput(const ModelType * model)
{
  this->ProcessObject::SetNthInput(0, const_cast<ModelType *>(model));
}

template <typename TOutputImage>
auto
MeshToImageRasterizer<TOutputImage>::GetInput() const -> const ModelType *
{
  return ModelType::FromInput(this->ProcessObject::GetInput(0), "rasterizer's input model");
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  // The reference image is on the output's grid: ask for the piece being made, so that it streams with the output.
  if (auto * reference = const_cast<ImageBase<3> *>(this->GetReferenceImage()))
  {
    reference->SetRequestedRegion(this->GetOutput()->GetRequestedRegion());
  }
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::GenerateOutputInformation()
{
  OutputImageType * output = this->GetOutput();
  OutputRegionType  region;
  if (const ImageBase<3> * reference = this->GetReferenceImage())
  {
    region = reference->GetLargestPossibleRegion();
    output->SetSpacing(reference->GetSpacing());
    output->SetOrigin(reference->GetOrigin());
    output->SetDirection(reference->GetDirection());
  }
  else
  {
    region.SetSize(m_Size);
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!(m_Spacing[d] > 0.0) || !std::isfinite(m_Spacing[d]))
      {
        itkExceptionMacro("spacing along axis " << d << " is " << m_Spacing[d] << "; it must be positive and finite");
      }
    }
    output->SetSpacing(m_Spacing);
    output->SetOrigin(m_Origin);
    output->SetDirection(m_Direction);
  }
  if (region.GetNumberOfPixels() == 0)
  {
    itkExceptionMacro("the output grid is empty (size " << region.GetSize() << ")");
  }
  output->SetLargestPossibleRegion(region);
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::BeforeThreadedGenerateData()
{
  const ModelType * model = this->GetInput();
  if (model == nullptr)
  {
    itkExceptionMacro("no input model");
  }
  if (model->GetNumberOfCells() == 0)
  {
    itkExceptionMacro("the input model has no cells");
  }
  const auto tets = model->GetCheckedTetrahedra();
  m_CellValues.clear();
  if (m_OutputMode == OutputModeType::CellValue)
  {
    if (!model->HasCellArray(m_CellArrayName))
    {
      itkExceptionMacro("the model has no cell array named '" << m_CellArrayName << "' to paint");
    }
    const ModelDataArray & array = model->GetCellArray(m_CellArrayName);
    if (m_CellArrayComponent >= array.NumberOfComponents)
    {
      itkExceptionMacro("cell array '" << m_CellArrayName << "' has " << array.NumberOfComponents
                                       << " components; component " << m_CellArrayComponent << " requested");
    }
    m_CellValues.resize(tets.size());
    for (SizeValueType c = 0; c < tets.size(); ++c)
    {
      m_CellValues[c] = array(c, m_CellArrayComponent);
      // A value the pixel type cannot hold would be truncated or wrapped into another label.
      const double value = m_CellValues[c];
      if (!(value >= static_cast<double>(NumericTraits<PixelType>::NonpositiveMin()) &&
            value <= static_cast<double>(NumericTraits<PixelType>::max())) ||
          (NumericTraits<PixelType>::is_integer && value != std::floor(value)))
      {
        itkExceptionMacro("cell array '" << m_CellArrayName << "' holds " << value << " at tetrahedron " << c
                                         << ", which the output pixel type cannot hold (values "
                                         << static_cast<double>(NumericTraits<PixelType>::NonpositiveMin()) << " to "
                                         << static_cast<double>(NumericTraits<PixelType>::max())
                                         << (NumericTraits<PixelType>::is_integer ? ", integers" : "") << ")");
      }
    }
  }
  else if (m_OutputMode == OutputModeType::Coverage && NumericTraits<PixelType>::is_integer)
  {
    itkExceptionMacro("coverage is a fraction of each voxel (0 to 1) and needs a floating-point pixel type; this "
                      "output's pixel type is an integer type");
  }
  else if (m_OutputMode == OutputModeType::TetrahedronId)
  {
    const double lastId = static_cast<double>(tets.size() - 1);
    if (lastId > static_cast<double>(NumericTraits<PixelType>::max()))
    {
      itkExceptionMacro("the model has " << tets.size() << " tetrahedra, but the output pixel type holds ids up to "
                                         << static_cast<double>(NumericTraits<PixelType>::max()));
    }
    const double outside = static_cast<double>(m_OutsideValue);
    if (outside >= 0.0 && outside <= lastId && outside == std::floor(outside))
    {
      itkExceptionMacro("OutsideValue " << outside << " is also the id of tetrahedron " << outside
                                        << "; use a signed pixel type (OutsideValue -1 by default) or an "
                                           "OutsideValue outside 0.."
                                        << lastId);
    }
  }
  const OutputImageType *                           output = this->GetOutput();
  const auto                                        largest = output->GetLargestPossibleRegion();
  std::vector<TetrahedronRasterization::Coordinate> index(model->GetNumberOfPoints());
  for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
  {
    const auto c = output->template TransformPhysicalPointToContinuousIndex<double>(it.Value());
    index.at(it.Index()) = { c[0], c[1], c[2] };
  }
  // Cull: only tetrahedra whose box holds a voxel centre of the grid (or, for coverage, meets a voxel) are
  // prepared, in parallel, and filed under the z-planes they span, so that each output region visits only its
  // own tetrahedra.
  const bool                            coverage = m_OutputMode == OutputModeType::Coverage;
  const double                          grow = coverage ? 0.5 : 1e-6;
  std::vector<std::array<long long, 2>> planes(tets.size(), std::array<long long, 2>{ { 1, 0 } });
  m_Tetrahedra.resize(tets.size());
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    tets.size(),
    [&](SizeValueType c) {
      long long range[3][2];
      for (unsigned int d = 0; d < 3; ++d)
      {
        double lo = index[tets[c][0]][d], hi = lo;
        for (unsigned int k = 1; k < 4; ++k)
        {
          lo = std::min(lo, index[tets[c][k]][d]);
          hi = std::max(hi, index[tets[c][k]][d]);
        }
        range[d][0] = std::max<long long>(static_cast<long long>(std::ceil(lo - grow)), largest.GetIndex(d));
        range[d][1] = std::min<long long>(static_cast<long long>(std::floor(hi + grow)),
                                          largest.GetIndex(d) + static_cast<long long>(largest.GetSize(d)) - 1);
        if (range[d][0] > range[d][1])
        {
          return; // holds no centre of the grid (meets no voxel, for coverage)
        }
      }
      planes[c] = { { range[2][0], range[2][1] } };
      m_Tetrahedra[c] = TetrahedronRasterization::Prepare(
        { index[tets[c][0]], index[tets[c][1]], index[tets[c][2]], index[tets[c][3]] }, tets[c]);
    },
    nullptr);
  m_PlaneOffset = largest.GetIndex(2);
  m_Planes.assign(largest.GetSize(2), std::vector<IdentifierType>());
  m_FirstPlane.resize(tets.size());
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    m_FirstPlane[c] = planes[c][0];
    for (long long k = planes[c][0]; k <= planes[c][1]; ++k)
    {
      m_Planes[k - m_PlaneOffset].push_back(c);
    }
  }
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::DynamicThreadedGenerateData(const OutputRegionType & region)
{
  OutputImageType * output = this->GetOutput();
  const bool        coverage = m_OutputMode == OutputModeType::Coverage;
  {
    ImageScanlineIterator<OutputImageType> it(output, region);
    const PixelType                        outside = coverage ? PixelType{} : m_OutsideValue;
    for (; !it.IsAtEnd(); it.NextLine())
    {
      for (; !it.IsAtEndOfLine(); ++it)
      {
        it.Set(outside);
      }
    }
  }
  const long long zFirst = region.GetIndex(2);
  const long long zLast = zFirst + static_cast<long long>(region.GetSize(2)) - 1;
  for (long long k = zFirst; k <= zLast; ++k)
  {
    for (const IdentifierType c : m_Planes[k - m_PlaneOffset])
    {
      // Each tetrahedron once per region: at its first plane inside the region.
      if (k != std::max<long long>(m_FirstPlane[c], zFirst))
      {
        continue;
      }
      if (coverage)
      {
        TetrahedronRasterization::ForEachVoxelOverlap(
          m_Tetrahedra[c], region, [output](const Index<3> & idx, double volume) {
            output->SetPixel(idx, static_cast<PixelType>(output->GetPixel(idx) + volume));
          });
      }
      else
      {
        const PixelType value = m_OutputMode == OutputModeType::CellValue ? static_cast<PixelType>(m_CellValues[c])
                                                                          : static_cast<PixelType>(c);
        TetrahedronRasterization::ForEachVoxelCentre(
          m_Tetrahedra[c], region, [output, value](const Index<3> & idx) { output->SetPixel(idx, value); });
      }
    }
  }
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "OutputMode: " << m_OutputMode << std::endl;
  os << indent << "CellArrayName: " << m_CellArrayName << " [" << m_CellArrayComponent << "]" << std::endl;
  os << indent << "OutsideValue: " << static_cast<typename NumericTraits<PixelType>::PrintType>(m_OutsideValue)
     << std::endl;
  os << indent << "ReferenceImage: " << this->GetReferenceImage() << std::endl;
  os << indent << "Size: " << m_Size << ", Spacing: " << m_Spacing << ", Origin: " << m_Origin << std::endl;
  os << indent << "Direction: " << m_Direction << std::endl;
}
} // namespace itk

#endif
