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
#include "itkVTKUnstructuredGridMeshIOFactory.h"
#include "itkVTKUnstructuredGridMeshIO.h"
#include "itkVersion.h"

namespace itk
{
VTKUnstructuredGridMeshIOFactory::VTKUnstructuredGridMeshIOFactory()
{
  this->RegisterOverride("itkMeshIOBase",
                         "itkVTKUnstructuredGridMeshIO",
                         "VTK unstructured grid (.vtu, .vtk) mesh IO",
                         true,
                         CreateObjectFunction<VTKUnstructuredGridMeshIO>::New());
}

const char *
VTKUnstructuredGridMeshIOFactory::GetITKSourceVersion() const
{
  return ITK_SOURCE_VERSION;
}

const char *
VTKUnstructuredGridMeshIOFactory::GetDescription() const
{
  return "VTK unstructured grid MeshIO factory (DeformableBiomechanicalModels)";
}

void
VTKUnstructuredGridMeshIOFactory::RegisterOneFactory()
{
  for (auto * factory : ObjectFactoryBase::GetRegisteredFactories())
  {
    if (dynamic_cast<VTKUnstructuredGridMeshIOFactory *>(factory) != nullptr)
    {
      return;
    }
  }
  ObjectFactoryBase::RegisterFactory(VTKUnstructuredGridMeshIOFactory::New(),
                                     ObjectFactoryEnums::InsertionPosition::INSERT_AT_FRONT);
}

// Called by ITK's factory registration manager when the module is built inside ITK (FACTORY_NAMES).
static bool VTKUnstructuredGridMeshIOFactoryHasBeenRegistered;

void DeformableBiomechanicalModels_EXPORT
VTKUnstructuredGridMeshIOFactoryRegister__Private()
{
  if (!VTKUnstructuredGridMeshIOFactoryHasBeenRegistered)
  {
    VTKUnstructuredGridMeshIOFactoryHasBeenRegistered = true;
    VTKUnstructuredGridMeshIOFactory::RegisterOneFactory();
  }
}
} // namespace itk
