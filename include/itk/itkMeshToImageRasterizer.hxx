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

#include "itkImageRegionIterator.h"

#include <cmath>
#include <type_traits>

namespace itk
{
template <typename TOutputImage>
MeshToImageRasterizer<TOutputImage>::MeshToImageRasterizer()
{
  this->SetNumberOfRequiredInputs(1);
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
  return dynamic_cast<const ModelType *>(this->ProcessObject::GetInput(0));
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::SetReferenceImage(const ImageBase<3> * image)
{
  if (m_ReferenceImage != image)
  {
    m_ReferenceImage = image;
    this->Modified();
  }
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::GenerateOutputInformation()
{
  OutputImageType * output = this->GetOutput();
  OutputRegionType  region;
  if (m_ReferenceImage)
  {
    region = m_ReferenceImage->GetLargestPossibleRegion();
    output->SetSpacing(m_ReferenceImage->GetSpacing());
    output->SetOrigin(m_ReferenceImage->GetOrigin());
    output->SetDirection(m_ReferenceImage->GetDirection());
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
  model->CheckTetrahedra();
  const auto tets = model->GetTetrahedra();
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
    }
  }
  const OutputImageType *                           output = this->GetOutput();
  std::vector<TetrahedronRasterization::Coordinate> index(model->GetNumberOfPoints());
  for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
  {
    const auto c = output->template TransformPhysicalPointToContinuousIndex<double>(it.Value());
    index.at(it.Index()) = { c[0], c[1], c[2] };
  }
  m_Tetrahedra.resize(tets.size());
  m_Bounds.resize(tets.size());
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    m_Tetrahedra[c] = TetrahedronRasterization::Prepare(
      { index[tets[c][0]], index[tets[c][1]], index[tets[c][2]], index[tets[c][3]] }, tets[c]);
    const auto & v = m_Tetrahedra[c].Original; // snapping moves vertices by far less than the margins used
    for (unsigned int d = 0; d < 3; ++d)
    {
      m_Bounds[c][d] = std::min({ v[0][d], v[1][d], v[2][d], v[3][d] }) - 1e-3;
      m_Bounds[c][d + 3] = std::max({ v[0][d], v[1][d], v[2][d], v[3][d] }) + 1e-3;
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
    ImageRegionIterator<OutputImageType> it(output, region);
    const PixelType                      outside = coverage ? PixelType{} : m_OutsideValue;
    for (; !it.IsAtEnd(); ++it)
    {
      it.Set(outside);
    }
  }
  // The tetrahedra whose bounding box (grown by half a voxel for coverage) meets this region.
  const double margin = coverage ? 0.5 : 0.0;
  for (SizeValueType c = 0; c < m_Tetrahedra.size(); ++c)
  {
    bool overlaps = true;
    for (unsigned int d = 0; d < 3 && overlaps; ++d)
    {
      const double lo = static_cast<double>(region.GetIndex(d));
      const double hi = lo + static_cast<double>(region.GetSize(d)) - 1.0;
      overlaps = m_Bounds[c][d + 3] + margin >= lo && m_Bounds[c][d] - margin <= hi;
    }
    if (!overlaps)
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
      const PixelType value =
        m_OutputMode == OutputModeType::CellValue ? static_cast<PixelType>(m_CellValues[c]) : static_cast<PixelType>(c);
      TetrahedronRasterization::ForEachVoxelCentre(
        m_Tetrahedra[c], region, [output, value](const Index<3> & idx) { output->SetPixel(idx, value); });
    }
  }
}

template <typename TOutputImage>
void
MeshToImageRasterizer<TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "OutputMode: " << static_cast<int>(m_OutputMode) << std::endl;
  os << indent << "CellArrayName: " << m_CellArrayName << " [" << m_CellArrayComponent << "]" << std::endl;
  os << indent << "OutsideValue: " << static_cast<typename NumericTraits<PixelType>::PrintType>(m_OutsideValue)
     << std::endl;
  os << indent << "ReferenceImage: " << m_ReferenceImage.GetPointer() << std::endl;
  os << indent << "Size: " << m_Size << ", Spacing: " << m_Spacing << ", Origin: " << m_Origin << std::endl;
}
} // namespace itk

#endif
