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
#include "itkVTKUnstructuredGridMeshIO.h"
#include "itkVTKUnstructuredGridConversion.h"

#include "itksys/SystemTools.hxx"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <type_traits>

namespace itk
{
namespace
{
// Calls f with a null pointer of the C++ type of an ITK IO component type.
template <typename TFunction>
void
DispatchComponent(IOComponentEnum component, TFunction && f)
{
  switch (component)
  {
    case IOComponentEnum::UCHAR:
      return f(static_cast<unsigned char *>(nullptr));
    case IOComponentEnum::CHAR:
      return f(static_cast<signed char *>(nullptr));
    case IOComponentEnum::USHORT:
      return f(static_cast<unsigned short *>(nullptr));
    case IOComponentEnum::SHORT:
      return f(static_cast<short *>(nullptr));
    case IOComponentEnum::UINT:
      return f(static_cast<unsigned int *>(nullptr));
    case IOComponentEnum::INT:
      return f(static_cast<int *>(nullptr));
    case IOComponentEnum::ULONG:
      return f(static_cast<unsigned long *>(nullptr));
    case IOComponentEnum::LONG:
      return f(static_cast<long *>(nullptr));
    case IOComponentEnum::LONGLONG:
      return f(static_cast<long long *>(nullptr));
    case IOComponentEnum::ULONGLONG:
      return f(static_cast<unsigned long long *>(nullptr));
    case IOComponentEnum::FLOAT:
      return f(static_cast<float *>(nullptr));
    case IOComponentEnum::DOUBLE:
      return f(static_cast<double *>(nullptr));
    default:
      itkGenericExceptionMacro("VTKUnstructuredGridMeshIO: unsupported component type " << static_cast<int>(component));
  }
}

int
VTKTypeOf(IOComponentEnum component)
{
  switch (component)
  {
    case IOComponentEnum::UCHAR:
      return VTK_UNSIGNED_CHAR;
    case IOComponentEnum::CHAR:
      return VTK_SIGNED_CHAR;
    case IOComponentEnum::USHORT:
      return VTK_UNSIGNED_SHORT;
    case IOComponentEnum::SHORT:
      return VTK_SHORT;
    case IOComponentEnum::UINT:
      return VTK_UNSIGNED_INT;
    case IOComponentEnum::INT:
      return VTK_INT;
    case IOComponentEnum::ULONG:
      return VTK_UNSIGNED_LONG;
    case IOComponentEnum::LONG:
      return VTK_LONG;
    case IOComponentEnum::LONGLONG:
      return VTK_LONG_LONG;
    case IOComponentEnum::ULONGLONG:
      return VTK_UNSIGNED_LONG_LONG;
    case IOComponentEnum::FLOAT:
      return VTK_FLOAT;
    case IOComponentEnum::DOUBLE:
      return VTK_DOUBLE;
    default:
      itkGenericExceptionMacro("VTKUnstructuredGridMeshIO: unsupported component type " << static_cast<int>(component));
  }
}

IOComponentEnum
ComponentOf(int vtkType)
{
  switch (vtkType)
  {
    case VTK_UNSIGNED_CHAR:
      return IOComponentEnum::UCHAR;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      return IOComponentEnum::CHAR;
    case VTK_UNSIGNED_SHORT:
      return IOComponentEnum::USHORT;
    case VTK_SHORT:
      return IOComponentEnum::SHORT;
    case VTK_UNSIGNED_INT:
      return IOComponentEnum::UINT;
    case VTK_INT:
      return IOComponentEnum::INT;
    case VTK_UNSIGNED_LONG:
      return IOComponentEnum::ULONG;
    case VTK_LONG:
      return IOComponentEnum::LONG;
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      return IOComponentEnum::LONGLONG;
    case VTK_UNSIGNED_LONG_LONG:
      return IOComponentEnum::ULONGLONG;
    case VTK_FLOAT:
      return IOComponentEnum::FLOAT;
    case VTK_DOUBLE:
      return IOComponentEnum::DOUBLE;
    default:
      itkGenericExceptionMacro("VTKUnstructuredGridMeshIO: unsupported VTK array type " << vtkType);
  }
}

CellGeometryEnum
ITKCellOf(int vtkType, vtkIdType cell)
{
  switch (vtkType)
  {
    case VTK_VERTEX:
      return CellGeometryEnum::VERTEX_CELL;
    case VTK_LINE:
      return CellGeometryEnum::LINE_CELL;
    case VTK_TRIANGLE:
      return CellGeometryEnum::TRIANGLE_CELL;
    case VTK_QUAD:
      return CellGeometryEnum::QUADRILATERAL_CELL;
    case VTK_POLYGON:
      return CellGeometryEnum::POLYGON_CELL;
    case VTK_TETRA:
      return CellGeometryEnum::TETRAHEDRON_CELL;
    case VTK_HEXAHEDRON:
      return CellGeometryEnum::HEXAHEDRON_CELL;
    default:
      itkGenericExceptionMacro("VTKUnstructuredGridMeshIO: cell " << cell << " has VTK cell type " << vtkType
                                                                  << ", which has no ITK counterpart here");
  }
}

int
VTKCellOf(CellGeometryEnum type)
{
  switch (type)
  {
    case CellGeometryEnum::VERTEX_CELL:
      return VTK_VERTEX;
    case CellGeometryEnum::LINE_CELL:
      return VTK_LINE;
    case CellGeometryEnum::TRIANGLE_CELL:
      return VTK_TRIANGLE;
    case CellGeometryEnum::QUADRILATERAL_CELL:
      return VTK_QUAD;
    case CellGeometryEnum::POLYGON_CELL:
      return VTK_POLYGON;
    case CellGeometryEnum::TETRAHEDRON_CELL:
      return VTK_TETRA;
    case CellGeometryEnum::HEXAHEDRON_CELL:
      return VTK_HEXAHEDRON;
    default:
      itkGenericExceptionMacro("VTKUnstructuredGridMeshIO: ITK cell type " << static_cast<int>(type)
                                                                           << " cannot be written");
  }
}

vtkDataArray *
SelectArray(vtkDataSetAttributes * attributes, const std::string & name)
{
  if (!name.empty())
  {
    return attributes->GetArray(name.c_str());
  }
  for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
  {
    if (attributes->GetArray(a) != nullptr)
    {
      return attributes->GetArray(a);
    }
  }
  return nullptr;
}

// Copies the array into `out` as T, or only checks that it can (out == nullptr): ReadMeshInformation checks,
// because ITK 5.2's MeshFileReader leaks its buffer when a Read...() call throws.
template <typename T>
void
CopyArrayToBuffer(vtkDataArray * array, T * out)
{
  const vtkIdType n = array->GetNumberOfTuples() * array->GetNumberOfComponents();
  const int       type = array->GetDataType();
  const bool      isReal = type == VTK_FLOAT || type == VTK_DOUBLE;
  const bool      isSigned = vtkDataArray::GetDataTypeMin(type) < 0.0;
  // The same representation: copied bit for bit (a 64-bit integer does not survive a trip through double).
  if (array->GetDataTypeSize() == static_cast<int>(sizeof(T)) && isReal == std::is_floating_point<T>::value &&
      isSigned == std::is_signed<T>::value && array->HasStandardMemoryLayout())
  {
    if (out != nullptr)
    {
      std::copy_n(static_cast<const T *>(array->GetVoidPointer(0)), n, out);
    }
    return;
  }
  const int components = array->GetNumberOfComponents();
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = array->GetComponent(i / components, static_cast<int>(i % components));
    if (!std::is_floating_point<T>::value &&
        !(std::isfinite(v) && v == std::floor(v) && v >= static_cast<double>(std::numeric_limits<T>::lowest()) &&
          v < std::ldexp(1.0, std::numeric_limits<T>::digits)))
    {
      itkGenericExceptionMacro("VTKUnstructuredGridMeshIO: array '" << (array->GetName() ? array->GetName() : "")
                                                                    << "' holds " << v << " at value " << i
                                                                    << ", which its integer pixel type cannot hold");
    }
    if (out != nullptr)
    {
      out[i] = static_cast<T>(v);
    }
  }
}

// Points per cell of the fixed-size cell types (0: any number, polygons).
vtkIdType
FixedPointCount(int vtkType)
{
  switch (vtkType)
  {
    case VTK_VERTEX:
      return 1;
    case VTK_LINE:
      return 2;
    case VTK_TRIANGLE:
      return 3;
    case VTK_QUAD:
    case VTK_TETRA:
      return 4;
    case VTK_HEXAHEDRON:
      return 8;
    default:
      return 0;
  }
}

vtkSmartPointer<vtkDataArray>
ArrayFromBuffer(const void * buffer, IOComponentEnum component, unsigned int components, SizeValueType tuples,
                const std::string & name)
{
  vtkSmartPointer<vtkDataArray> array;
  array.TakeReference(vtkDataArray::CreateDataArray(VTKTypeOf(component)));
  array->SetName(name.c_str());
  array->SetNumberOfComponents(static_cast<int>(components));
  array->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  // Copy raw bytes: the VTK array has the same C++ type as the buffer, so values are kept exactly.
  DispatchComponent(component, [&](auto tag) {
    using T = typename std::remove_pointer<decltype(tag)>::type;
    std::copy_n(static_cast<const T *>(buffer), tuples * components, static_cast<T *>(array->GetVoidPointer(0)));
  });
  return array;
}
} // namespace

struct VTKUnstructuredGridMeshIO::Internals
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkDataArray *                       PointArray{ nullptr };
  vtkDataArray *                       CellArray{ nullptr };
};

VTKUnstructuredGridMeshIO::VTKUnstructuredGridMeshIO()
  : m_Internals(new Internals)
{
  this->AddSupportedReadExtension(".vtu");
  this->AddSupportedReadExtension(".vtk");
  this->AddSupportedWriteExtension(".vtu");
  this->AddSupportedWriteExtension(".vtk");
  this->SetFileType(IOFileEnum::BINARY);
}

VTKUnstructuredGridMeshIO::~VTKUnstructuredGridMeshIO() = default;

bool
VTKUnstructuredGridMeshIO::CanReadFile(const char * fileName)
{
  if (fileName == nullptr || !VTKUnstructuredGridConversion::HasSupportedExtension(fileName) ||
      !itksys::SystemTools::FileExists(fileName, true))
  {
    return false;
  }
  // Look at the header: a .vtk file may be polydata (ITK's own VTKPolyDataMeshIO reads those).
  std::ifstream in(fileName, std::ios::binary);
  std::string   head(512, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (VTKUnstructuredGridConversion::FormatFromFileName(fileName) == VTKUnstructuredGridConversion::FileFormat::XML)
  {
    return head.find("UnstructuredGrid") != std::string::npos;
  }
  return head.find("UNSTRUCTURED_GRID") != std::string::npos;
}

void
VTKUnstructuredGridMeshIO::ReadMeshInformation()
{
  m_Internals->Grid = VTKUnstructuredGridConversion::ReadGrid(this->m_FileName);
  vtkUnstructuredGrid * grid = m_Internals->Grid;

  this->m_PointDimension = 3;
  this->SetNumberOfPoints(static_cast<SizeValueType>(grid->GetNumberOfPoints()));
  this->SetPointComponentType(IOComponentEnum::DOUBLE);
  this->SetUpdatePoints(grid->GetNumberOfPoints() > 0);

  SizeValueType bufferSize = 0;
  auto          ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    ITKCellOf(grid->GetCellType(c), c); // reject unsupported cells before any buffer is filled
    grid->GetCellPoints(c, ids);
    const vtkIdType expected = FixedPointCount(grid->GetCellType(c));
    if ((expected > 0 && ids->GetNumberOfIds() != expected) || ids->GetNumberOfIds() < 1)
    {
      itkExceptionMacro("'" << this->m_FileName << "': cell " << c << " (VTK cell type " << grid->GetCellType(c)
                            << ") has " << ids->GetNumberOfIds() << " point ids, not " << expected);
    }
    bufferSize += 2 + static_cast<SizeValueType>(ids->GetNumberOfIds());
  }
  this->SetNumberOfCells(static_cast<SizeValueType>(grid->GetNumberOfCells()));
  this->SetCellBufferSize(bufferSize);
  this->SetCellComponentType(MapComponentType<IdentifierType>::CType);
  this->SetUpdateCells(grid->GetNumberOfCells() > 0);

  const auto describe = [](vtkDataArray * array, bool isPoint, Self * self) {
    const IOComponentEnum component = ComponentOf(array->GetDataType());
    const unsigned int    components = static_cast<unsigned int>(array->GetNumberOfComponents());
    const IOPixelEnum     pixel = components == 1 ? IOPixelEnum::SCALAR : IOPixelEnum::VECTOR;
    if (isPoint)
    {
      self->SetNumberOfPointPixels(static_cast<SizeValueType>(array->GetNumberOfTuples()));
      self->SetNumberOfPointPixelComponents(components);
      self->SetPointPixelComponentType(component);
      self->SetPointPixelType(pixel);
      self->SetUpdatePointData(true);
    }
    else
    {
      self->SetNumberOfCellPixels(static_cast<SizeValueType>(array->GetNumberOfTuples()));
      self->SetNumberOfCellPixelComponents(components);
      self->SetCellPixelComponentType(component);
      self->SetCellPixelType(pixel);
      self->SetUpdateCellData(true);
    }
  };
  m_Internals->PointArray = SelectArray(grid->GetPointData(), m_PointDataArrayName);
  m_Internals->CellArray = SelectArray(grid->GetCellData(), m_CellDataArrayName);
  if (!m_PointDataArrayName.empty() && m_Internals->PointArray == nullptr)
  {
    itkExceptionMacro("'" << this->m_FileName << "' has no point array named '" << m_PointDataArrayName << "'");
  }
  if (!m_CellDataArrayName.empty() && m_Internals->CellArray == nullptr)
  {
    itkExceptionMacro("'" << this->m_FileName << "' has no cell array named '" << m_CellDataArrayName << "'");
  }
  this->SetUpdatePointData(false);
  this->SetUpdateCellData(false);
  if (m_Internals->PointArray != nullptr)
  {
    describe(m_Internals->PointArray, true, this);
    DispatchComponent(this->GetPointPixelComponentType(), [&](auto tag) {
      CopyArrayToBuffer(m_Internals->PointArray, static_cast<decltype(tag)>(nullptr));
    });
  }
  if (m_Internals->CellArray != nullptr)
  {
    describe(m_Internals->CellArray, false, this);
    DispatchComponent(this->GetCellPixelComponentType(), [&](auto tag) {
      CopyArrayToBuffer(m_Internals->CellArray, static_cast<decltype(tag)>(nullptr));
    });
  }
}

void
VTKUnstructuredGridMeshIO::ReadPoints(void * buffer)
{
  auto * out = static_cast<double *>(buffer);
  for (vtkIdType i = 0; i < m_Internals->Grid->GetNumberOfPoints(); ++i)
  {
    m_Internals->Grid->GetPoint(i, out + 3 * i);
  }
}

void
VTKUnstructuredGridMeshIO::ReadCells(void * buffer)
{
  auto *        out = static_cast<IdentifierType *>(buffer);
  SizeValueType index = 0;
  auto          ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < m_Internals->Grid->GetNumberOfCells(); ++c)
  {
    m_Internals->Grid->GetCellPoints(c, ids);
    out[index++] = static_cast<IdentifierType>(ITKCellOf(m_Internals->Grid->GetCellType(c), c));
    out[index++] = static_cast<IdentifierType>(ids->GetNumberOfIds());
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      out[index++] = static_cast<IdentifierType>(ids->GetId(k));
    }
  }
}

void
VTKUnstructuredGridMeshIO::ReadPointData(void * buffer)
{
  DispatchComponent(this->GetPointPixelComponentType(),
                    [&](auto tag) { CopyArrayToBuffer(m_Internals->PointArray, static_cast<decltype(tag)>(buffer)); });
}

void
VTKUnstructuredGridMeshIO::ReadCellData(void * buffer)
{
  DispatchComponent(this->GetCellPixelComponentType(),
                    [&](auto tag) { CopyArrayToBuffer(m_Internals->CellArray, static_cast<decltype(tag)>(buffer)); });
}

bool
VTKUnstructuredGridMeshIO::CanWriteFile(const char * fileName)
{
  return fileName != nullptr && VTKUnstructuredGridConversion::HasSupportedExtension(fileName);
}

void
VTKUnstructuredGridMeshIO::WriteMeshInformation()
{
  if (this->m_PointDimension != 3)
  {
    itkExceptionMacro("VTK unstructured grids are written from 3D meshes; point dimension is "
                      << this->m_PointDimension);
  }
  m_Internals->Grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  m_Internals->Grid->SetPoints(vtkSmartPointer<vtkPoints>::New());
}

void
VTKUnstructuredGridMeshIO::WritePoints(void * buffer)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(VTKTypeOf(this->GetPointComponentType()));
  points->SetData(ArrayFromBuffer(buffer, this->GetPointComponentType(), 3, this->GetNumberOfPoints(), "Points"));
  m_Internals->Grid->SetPoints(points);
}

void
VTKUnstructuredGridMeshIO::WriteCells(void * buffer)
{
  vtkUnstructuredGrid * grid = m_Internals->Grid;
  grid->Allocate(static_cast<vtkIdType>(this->GetNumberOfCells()));
  DispatchComponent(this->GetCellComponentType(), [&](auto tag) {
    using T = typename std::remove_pointer<decltype(tag)>::type;
    const T *              in = static_cast<const T *>(buffer);
    SizeValueType          index = 0;
    std::vector<vtkIdType> ids;
    for (SizeValueType c = 0; c < this->GetNumberOfCells(); ++c)
    {
      const auto          type = static_cast<CellGeometryEnum>(static_cast<int>(in[index++]));
      const SizeValueType n = static_cast<SizeValueType>(in[index++]);
      ids.resize(n);
      for (SizeValueType k = 0; k < n; ++k)
      {
        ids[k] = static_cast<vtkIdType>(in[index++]);
        if (ids[k] < 0 || static_cast<SizeValueType>(ids[k]) >= this->GetNumberOfPoints())
        {
          itkExceptionMacro("cell " << c << " refers to point " << ids[k] << ", but the mesh has "
                                    << this->GetNumberOfPoints() << " points");
        }
      }
      grid->InsertNextCell(VTKCellOf(type), static_cast<vtkIdType>(n), ids.data());
    }
  });
}

void
VTKUnstructuredGridMeshIO::WritePointData(void * buffer)
{
  m_Internals->Grid->GetPointData()->AddArray(
    ArrayFromBuffer(buffer,
                    this->GetPointPixelComponentType(),
                    this->GetNumberOfPointPixelComponents(),
                    this->GetNumberOfPointPixels(),
                    m_PointDataArrayName.empty() ? "PointData" : m_PointDataArrayName));
}

void
VTKUnstructuredGridMeshIO::WriteCellData(void * buffer)
{
  m_Internals->Grid->GetCellData()->AddArray(
    ArrayFromBuffer(buffer,
                    this->GetCellPixelComponentType(),
                    this->GetNumberOfCellPixelComponents(),
                    this->GetNumberOfCellPixels(),
                    m_CellDataArrayName.empty() ? "CellData" : m_CellDataArrayName));
}

void
VTKUnstructuredGridMeshIO::Write()
{
  VTKUnstructuredGridConversion::WriteGrid(m_Internals->Grid, this->m_FileName);
}

void
VTKUnstructuredGridMeshIO::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "PointDataArrayName: " << m_PointDataArrayName << std::endl;
  os << indent << "CellDataArrayName: " << m_CellDataArrayName << std::endl;
}
} // namespace itk
