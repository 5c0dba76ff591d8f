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
#ifndef itkVTKUnstructuredGridConversion_h
#define itkVTKUnstructuredGridConversion_h

// Private to the module's library: the one place where VTK objects are read, written and converted, so
// that the model reader/writer and the ITK MeshIO share one implementation and VTK stays out of headers.

#include "itkBiomechanicalModel.h"

#include <vtkDataArray.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <string>

namespace itk
{
namespace VTKUnstructuredGridConversion
{
enum class FileFormat
{
  XML,
  Legacy
};

/** .vtu is XML, .vtk is legacy; anything else is an error naming the file. */
FileFormat
FormatFromFileName(const std::string & fileName);

bool
HasSupportedExtension(const std::string & fileName);

/** Reads a .vtu or legacy .vtk unstructured grid with every point and cell array; throws an
 * itk::ExceptionObject with VTK's own error text when the file is missing, truncated or malformed. */
vtkSmartPointer<vtkUnstructuredGrid>
ReadGrid(const std::string & fileName);

/** Writes binary (bit-exact) .vtu or legacy .vtk; throws on failure. */
void
WriteGrid(vtkUnstructuredGrid * grid, const std::string & fileName);

/** Checks what every reader needs: cell point ids within the point range and finite coordinates. */
void
CheckGrid(vtkUnstructuredGrid * grid, const std::string & fileName);

vtkSmartPointer<vtkDataArray>
ToVTKArray(const ModelDataArray & array);

ModelDataArray
FromVTKArray(vtkDataArray * array);

vtkSmartPointer<vtkUnstructuredGrid>
ModelToGrid(const BiomechanicalModel * model);

/** Fills the model from the grid; cells other than linear tetrahedra, inverted or degenerate tetrahedra
 * are errors naming the cell and the file. */
void
GridToModel(vtkUnstructuredGrid * grid, BiomechanicalModel * model, const std::string & fileName);
} // namespace VTKUnstructuredGridConversion
} // namespace itk

#endif
