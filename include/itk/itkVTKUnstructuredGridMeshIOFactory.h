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
#ifndef itkVTKUnstructuredGridMeshIOFactory_h
#define itkVTKUnstructuredGridMeshIOFactory_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkObjectFactoryBase.h"

namespace itk
{
/** \class VTKUnstructuredGridMeshIOFactory
 * \brief Creates VTKUnstructuredGridMeshIO for itk::MeshFileReader / itk::MeshFileWriter.
 *
 * Inside ITK's module system it is registered automatically (FACTORY_NAMES in itk-module.cmake); in a
 * standalone build call RegisterOneFactory() once before reading or writing. It is registered in front of
 * ITK's own mesh IO factories so that .vtk unstructured grids are not handed to the polydata IO.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT VTKUnstructuredGridMeshIOFactory : public ObjectFactoryBase
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VTKUnstructuredGridMeshIOFactory);

  using Self = VTKUnstructuredGridMeshIOFactory;
  using Superclass = ObjectFactoryBase;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  const char *
  GetITKSourceVersion() const override;
  const char *
  GetDescription() const override;

  itkFactorylessNewMacro(Self);
  itkTypeMacro(VTKUnstructuredGridMeshIOFactory, ObjectFactoryBase);

  /** Register one factory of this type, in front of the others; registering again does nothing. */
  static void
  RegisterOneFactory();

protected:
  VTKUnstructuredGridMeshIOFactory();
  ~VTKUnstructuredGridMeshIOFactory() override = default;
};
} // namespace itk

#endif
