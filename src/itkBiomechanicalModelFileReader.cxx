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
#include "itkBiomechanicalModelFileReader.h"
#include "itkVTKUnstructuredGridConversion.h"

namespace itk
{
void
BiomechanicalModelFileReader::GenerateData()
{
  if (m_FileName.empty())
  {
    itkExceptionMacro("no file name set");
  }
  auto grid = VTKUnstructuredGridConversion::ReadGrid(m_FileName);
  auto model = BiomechanicalModel::New();
  VTKUnstructuredGridConversion::GridToModel(grid, model, m_FileName);
  this->GetOutput()->Graft(model);
  this->GetOutput()->SetBufferedRegionToLargestPossibleRegion();
}

void
BiomechanicalModelFileReader::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << m_FileName << std::endl;
}
} // namespace itk
