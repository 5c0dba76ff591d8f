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
#ifndef itkBiomechanicalModelFileWriter_h
#define itkBiomechanicalModelFileWriter_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkProcessObject.h"

namespace itk
{
/** \class BiomechanicalModelFileWriter
 * \brief Writes a BiomechanicalModel as a binary VTK unstructured grid (.vtu XML or legacy .vtk, chosen by
 * the extension), every model array as a VTK array of the same name, so ParaView shows each by name.
 *
 * Binary encoding keeps every double bit for bit. The model is checked first (linear tetrahedra, finite
 * coordinates, positive volumes, array sizes): a bad model throws and no file is written.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT BiomechanicalModelFileWriter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BiomechanicalModelFileWriter);

  using Self = BiomechanicalModelFileWriter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(BiomechanicalModelFileWriter, ProcessObject);

  using Superclass::SetInput;
  void
  SetInput(const BiomechanicalModel * model);
  const BiomechanicalModel *
  GetInput() const;

  itkSetStringMacro(FileName);
  itkGetStringMacro(FileName);

  /** Bring the input up to date and write it. */
  void
  Write();
  void
  Update() override
  {
    this->Write();
  }

protected:
  BiomechanicalModelFileWriter();
  ~BiomechanicalModelFileWriter() override = default;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::string m_FileName;
};
} // namespace itk

#endif
