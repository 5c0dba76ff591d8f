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
#ifndef itkVTKUnstructuredGridMeshIO_h
#define itkVTKUnstructuredGridMeshIO_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkMeshIOBase.h"

#include <memory>

namespace itk
{
/** \class VTKUnstructuredGridMeshIO
 * \brief ITK MeshIO for VTK unstructured grids (.vtu XML and legacy .vtk), so that plain
 * itk::MeshFileReader / itk::MeshFileWriter read and write tetrahedral itk::Meshes in existing pipelines.
 *
 * Cells: vertex, line, triangle, quadrilateral, polygon, tetrahedron and hexahedron. Point and cell data:
 * one array each, as ITK's MeshIO allows: on reading, the array named by PointDataArrayName /
 * CellDataArrayName if set, else the first numeric array; on writing, an array of that name ("PointData" /
 * "CellData" by default) of the mesh's pixel component type. Files are binary, so values survive a round
 * trip bit for bit. For every attribute of a BiomechanicalModel use BiomechanicalModelFileReader/Writer.
 *
 * The factory (VTKUnstructuredGridMeshIOFactory) registers in front of ITK's VTKPolyDataMeshIO, so it also
 * writes .vtk files, as unstructured grids (which VTK and ParaView read like polydata); on reading, a
 * legacy .vtk file that is not an unstructured grid is left to ITK's own MeshIOs.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT VTKUnstructuredGridMeshIO : public MeshIOBase
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VTKUnstructuredGridMeshIO);

  using Self = VTKUnstructuredGridMeshIO;
  using Superclass = MeshIOBase;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(VTKUnstructuredGridMeshIO, MeshIOBase);

  itkSetStringMacro(PointDataArrayName);
  itkGetStringMacro(PointDataArrayName);
  itkSetStringMacro(CellDataArrayName);
  itkGetStringMacro(CellDataArrayName);

  bool
  CanReadFile(const char * fileName) override;
  void
  ReadMeshInformation() override;
  void
  ReadPoints(void * buffer) override;
  void
  ReadCells(void * buffer) override;
  void
  ReadPointData(void * buffer) override;
  void
  ReadCellData(void * buffer) override;

  bool
  CanWriteFile(const char * fileName) override;
  void
  WriteMeshInformation() override;
  void
  WritePoints(void * buffer) override;
  void
  WriteCells(void * buffer) override;
  void
  WritePointData(void * buffer) override;
  void
  WriteCellData(void * buffer) override;
  void
  Write() override;

protected:
  VTKUnstructuredGridMeshIO();
  ~VTKUnstructuredGridMeshIO() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  struct Internals; // holds the VTK objects, so that VTK stays out of this header
  std::unique_ptr<Internals> m_Internals;
  std::string                m_PointDataArrayName;
  std::string                m_CellDataArrayName;
};
} // namespace itk

#endif
