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
#ifndef itkBiomechanicalModelFileReader_h
#define itkBiomechanicalModelFileReader_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkMeshSource.h"

namespace itk
{
/** \class BiomechanicalModelFileReader
 * \brief Reads a BiomechanicalModel from a VTK unstructured grid file (.vtu XML or legacy .vtk) with every
 * named point and cell array.
 *
 * Integer VTK arrays become integer model arrays, floating-point ones real arrays; the values are kept
 * exactly. The file must hold linear tetrahedra only, with finite coordinates and positive volumes:
 * otherwise Update() throws an itk::ExceptionObject naming the file, the cell and the value. A
 * missing, truncated or malformed file throws with VTK's own error text.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT BiomechanicalModelFileReader : public MeshSource<BiomechanicalModel>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BiomechanicalModelFileReader);

  using Self = BiomechanicalModelFileReader;
  using Superclass = MeshSource<BiomechanicalModel>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(BiomechanicalModelFileReader, MeshSource);

  itkSetStringMacro(FileName);
  itkGetStringMacro(FileName);

protected:
  BiomechanicalModelFileReader() = default;
  ~BiomechanicalModelFileReader() override = default;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::string m_FileName;
};
} // namespace itk

#endif
