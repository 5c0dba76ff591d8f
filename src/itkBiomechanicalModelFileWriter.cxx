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
#include "itkBiomechanicalModelFileWriter.h"
#include "itkVTKUnstructuredGridConversion.h"

namespace itk
{
BiomechanicalModelFileWriter::BiomechanicalModelFileWriter()
{
  this->SetNumberOfRequiredInputs(1);
}

void
BiomechanicalModelFileWriter::SetInput(const BiomechanicalModel * model)
{
  this->ProcessObject::SetNthInput(0, const_cast<BiomechanicalModel *>(model));
}

const BiomechanicalModel *
BiomechanicalModelFileWriter::GetInput() const
{
  return BiomechanicalModel::FromInput(this->ProcessObject::GetInput(0), "writer's input");
}

void
BiomechanicalModelFileWriter::Write()
{
  const BiomechanicalModel * input = this->GetInput();
  if (input == nullptr)
  {
    itkExceptionMacro("no input model to write");
  }
  const_cast<BiomechanicalModel *>(input)->Update();
  this->InvokeEvent(StartEvent());
  this->GenerateData();
  this->InvokeEvent(EndEvent());
}

void
BiomechanicalModelFileWriter::GenerateData()
{
  if (m_FileName.empty())
  {
    itkExceptionMacro("no file name set");
  }
  const BiomechanicalModel * input = this->GetInput();
  input->CheckTetrahedra();
  VTKUnstructuredGridConversion::WriteGrid(VTKUnstructuredGridConversion::ModelToGrid(input), m_FileName);
}

void
BiomechanicalModelFileWriter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << m_FileName << std::endl;
}
} // namespace itk
