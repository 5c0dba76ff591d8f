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
#include "itkVTKUnstructuredGridConversion.h"
#include "itkVTKFileScreening.h"

#include "itksys/SystemTools.hxx"

#include <vtkCellArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkLongLongArray.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <limits>
#include <mutex>

namespace
{
// Captures VTK's error and warning text while a file is read or written, so that it becomes the message of
// an itk::ExceptionObject instead of text on the console.
class CapturingOutputWindow : public vtkOutputWindow
{
public:
  static CapturingOutputWindow *
  New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow);
  // Overriding every channel keeps VTK's default from sending the text to its logger (stderr) instead.
  void
  DisplayText(const char * text) override
  {
    this->Append("", text);
  }
  void
  DisplayErrorText(const char * text) override
  {
    this->Append("ERROR: ", text);
  }
  void
  DisplayWarningText(const char * text) override
  {
    this->Append("WARNING: ", text);
  }
  void
  DisplayGenericWarningText(const char * text) override
  {
    this->Append("WARNING: ", text);
  }
  void
  DisplayDebugText(const char *) override
  {}
  const std::string &
  GetText() const
  {
    return m_Text;
  }

private:
  void
  Append(const char * prefix, const char * text)
  {
    if (text != nullptr)
    {
      m_Text += prefix;
      m_Text += text;
    }
  }
  std::string m_Text;
};
vtkStandardNewMacro(CapturingOutputWindow);

// vtkOutputWindow is a process-wide singleton: serialise the capture.
std::mutex g_CaptureMutex;

class OutputCapture
{
public:
  OutputCapture()
    : m_Lock(g_CaptureMutex)
    , m_Previous(vtkOutputWindow::GetInstance())
    , m_StderrVerbosity(vtkLogger::GetCurrentVerbosityCutoff())
  {
    m_Window = vtkSmartPointer<CapturingOutputWindow>::New();
    vtkOutputWindow::SetInstance(m_Window);
    // VTK 9 also logs each error to stderr through vtkLogger; the text goes into the exception instead.
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~OutputCapture()
  {
    vtkLogger::SetStderrVerbosity(m_StderrVerbosity);
    vtkOutputWindow::SetInstance(m_Previous);
  }
  OutputCapture(const OutputCapture &) = delete;
  OutputCapture &
  operator=(const OutputCapture &) = delete;
  bool
  HasError() const
  {
    return m_Window->GetText().find("ERROR: ") != std::string::npos;
  }
  bool
  HasWarning() const
  {
    return m_Window->GetText().find("WARNING: ") != std::string::npos;
  }
  std::string
  Text() const
  {
    return m_Window->GetText();
  }

private:
  std::lock_guard<std::mutex>            m_Lock;
  vtkSmartPointer<vtkOutputWindow>       m_Previous;
  vtkLogger::Verbosity                   m_StderrVerbosity;
  vtkSmartPointer<CapturingOutputWindow> m_Window;
};

const char *
CellTypeName(int type)
{
  switch (type)
  {
    case VTK_VERTEX:
      return "vertex";
    case VTK_LINE:
      return "line";
    case VTK_TRIANGLE:
      return "triangle";
    case VTK_QUAD:
      return "quad";
    case VTK_TETRA:
      return "tetrahedron";
    case VTK_HEXAHEDRON:
      return "hexahedron";
    case VTK_WEDGE:
      return "wedge";
    case VTK_PYRAMID:
      return "pyramid";
    case VTK_QUADRATIC_TETRA:
      return "quadratic tetrahedron";
    default:
      return "other";
  }
}
} // namespace

namespace itk
{
namespace VTKUnstructuredGridConversion
{

bool
HasSupportedExtension(const std::string & fileName)
{
  const std::string ext = itksys::SystemTools::LowerCase(itksys::SystemTools::GetFilenameLastExtension(fileName));
  return ext == ".vtu" || ext == ".vtk";
}

FileFormat
FormatFromFileName(const std::string & fileName)
{
  const std::string ext = itksys::SystemTools::LowerCase(itksys::SystemTools::GetFilenameLastExtension(fileName));
  if (ext == ".vtu")
  {
    return FileFormat::XML;
  }
  if (ext == ".vtk")
  {
    return FileFormat::Legacy;
  }
  itkGenericExceptionMacro("'" << fileName << "': unknown extension '" << ext
                               << "'; use .vtu (VTK XML) or .vtk (legacy VTK) for unstructured grids");
}

vtkSmartPointer<vtkUnstructuredGrid>
ReadGrid(const std::string & fileName)
{
  const FileFormat format = FormatFromFileName(fileName);
  if (!itksys::SystemTools::FileExists(fileName, true))
  {
    itkGenericExceptionMacro("cannot read '" << fileName << "': no such file");
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid;
  {
    OutputCapture capture;
    unsigned long errorCode = 0;
    try
    {
      // VTK's readers trust the file's counts; they are checked before VTK sees the file.
      VTKFileScreening::ScreenFile(fileName, format == FileFormat::XML);
      if (format == FileFormat::XML)
      {
        auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
        reader->SetFileName(fileName.c_str());
        reader->Update();
        errorCode = reader->GetErrorCode();
        grid = reader->GetOutput();
      }
      else
      {
        auto reader = vtkSmartPointer<vtkUnstructuredGridReader>::New();
        reader->SetFileName(fileName.c_str());
        // Without these the legacy reader keeps only the first array of each attribute kind.
        reader->ReadAllScalarsOn();
        reader->ReadAllVectorsOn();
        reader->ReadAllTensorsOn();
        reader->ReadAllNormalsOn();
        reader->ReadAllFieldsOn();
        reader->ReadAllColorScalarsOn();
        reader->ReadAllTCoordsOn();
        if (!reader->IsFileUnstructuredGrid())
        {
          itkGenericExceptionMacro("'" << fileName << "' is not a legacy VTK unstructured grid file");
        }
        reader->Update();
        errorCode = reader->GetErrorCode();
        grid = reader->GetOutput();
      }
    }
    catch (const ExceptionObject &)
    {
      throw;
    }
    catch (const std::exception & e)
    {
      // No standard exception may leave the screening or a reader: it becomes an ITK one that names the file.
      itkGenericExceptionMacro("cannot read '" << fileName << "': " << e.what());
    }
    // A warning while reading means the data did not match its declaration (e.g. fewer points than
    // declared): the legacy reader then keeps uninitialised values, so it is a failure here.
    if (errorCode != 0 || capture.HasError() || capture.HasWarning() || grid == nullptr)
    {
      itkGenericExceptionMacro("cannot read '" << fileName << "' (VTK error code " << errorCode
                                               << "): " << capture.Text());
    }
  }
  CheckGrid(grid, fileName);
  return grid;
}

void
WriteGrid(vtkUnstructuredGrid * grid, const std::string & fileName)
{
  const FileFormat format = FormatFromFileName(fileName);
  OutputCapture    capture;
  int              ok = 0;
  unsigned long    errorCode = 0;
  if (format == FileFormat::XML)
  {
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetFileName(fileName.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended(); // binary, so that doubles are kept bit for bit
    ok = writer->Write();
    errorCode = writer->GetErrorCode();
  }
  else
  {
    auto writer = vtkSmartPointer<vtkUnstructuredGridWriter>::New();
    writer->SetFileName(fileName.c_str());
    writer->SetInputData(grid);
    writer->SetFileTypeToBinary();
    ok = writer->Write();
    errorCode = writer->GetErrorCode();
  }
  if (ok != 1 || errorCode != 0 || capture.HasError())
  {
    itkGenericExceptionMacro("cannot write '" << fileName << "' (VTK error code " << errorCode
                                              << "): " << capture.Text());
  }
}

void
CheckGrid(vtkUnstructuredGrid * grid, const std::string & fileName)
{
  const vtkIdType numberOfPoints = grid->GetNumberOfPoints();
  // The cell layout first: every later access to a cell goes through these offsets.
  vtkCellArray * cells = grid->GetCells();
  if (cells != nullptr && grid->GetNumberOfCells() > 0)
  {
    vtkDataArray * offsets = cells->GetOffsetsArray();
    const double   connectivitySize = static_cast<double>(cells->GetNumberOfConnectivityIds());
    double         previous = 0.0;
    for (vtkIdType c = 0; c <= cells->GetNumberOfCells(); ++c)
    {
      const double offset = offsets->GetComponent(c, 0);
      if ((c == 0 && offset != 0.0) || offset < previous || offset > connectivitySize)
      {
        itkGenericExceptionMacro("'" << fileName << "': the offset of cell " << c << " is " << offset
                                     << " (offsets must start at 0, never decrease and end at the " << connectivitySize
                                     << " connectivity entries)");
      }
      previous = offset;
    }
    if (previous != connectivitySize)
    {
      itkGenericExceptionMacro("'" << fileName << "': the cells use " << previous << " of the " << connectivitySize
                                   << " connectivity entries");
    }
    if (grid->GetCellTypesArray() == nullptr ||
        grid->GetCellTypesArray()->GetNumberOfTuples() != cells->GetNumberOfCells())
    {
      itkGenericExceptionMacro("'" << fileName << "': " << cells->GetNumberOfCells() << " cells but "
                                   << (grid->GetCellTypesArray() ? grid->GetCellTypesArray()->GetNumberOfTuples() : 0)
                                   << " cell types");
    }
  }
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    double p[3];
    grid->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      itkGenericExceptionMacro("'" << fileName << "': point " << i << " has a non-finite coordinate (" << p[0] << ", "
                                   << p[1] << ", " << p[2] << ")");
    }
  }
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      if (ids->GetId(k) < 0 || ids->GetId(k) >= numberOfPoints)
      {
        itkGenericExceptionMacro("'" << fileName << "': cell " << c << " refers to point " << ids->GetId(k)
                                     << ", but the file has " << numberOfPoints << " points");
      }
    }
  }
  for (vtkDataSetAttributes * attributes : { static_cast<vtkDataSetAttributes *>(grid->GetPointData()),
                                             static_cast<vtkDataSetAttributes *>(grid->GetCellData()) })
  {
    const vtkIdType expected = attributes == grid->GetPointData() ? numberOfPoints : grid->GetNumberOfCells();
    for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray * array = attributes->GetAbstractArray(a);
      if (array != nullptr && array->GetNumberOfTuples() != expected)
      {
        itkGenericExceptionMacro("'" << fileName << "': array '" << (array->GetName() ? array->GetName() : "")
                                     << "' has " << array->GetNumberOfTuples() << " tuples, expected " << expected);
      }
    }
  }
}

vtkSmartPointer<vtkDataArray>
ToVTKArray(const ModelDataArray & array)
{
  vtkSmartPointer<vtkDataArray> out;
  if (array.Kind == ModelDataArray::ValueKind::Integer)
  {
    bool fitsInt32 = true;
    for (const double v : array.Values)
    {
      if (v != std::floor(v) || !std::isfinite(v))
      {
        itkGenericExceptionMacro("integer array '" << array.Name << "' holds the non-integer value " << v);
      }
      fitsInt32 = fitsInt32 && v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
    }
    if (fitsInt32)
    {
      out = vtkSmartPointer<vtkIntArray>::New();
    }
    else
    {
      out = vtkSmartPointer<vtkLongLongArray>::New();
    }
  }
  else
  {
    out = vtkSmartPointer<vtkDoubleArray>::New();
  }
  out->SetName(array.Name.c_str());
  out->SetNumberOfComponents(static_cast<int>(array.NumberOfComponents));
  out->SetNumberOfTuples(static_cast<vtkIdType>(array.GetNumberOfTuples()));
  for (SizeValueType t = 0; t < array.GetNumberOfTuples(); ++t)
  {
    for (unsigned int c = 0; c < array.NumberOfComponents; ++c)
    {
      out->SetComponent(static_cast<vtkIdType>(t), static_cast<int>(c), array(t, c));
    }
  }
  return out;
}

ModelDataArray
FromVTKArray(vtkDataArray * array)
{
  ModelDataArray out;
  out.Name = array->GetName() ? array->GetName() : "";
  out.NumberOfComponents = static_cast<unsigned int>(array->GetNumberOfComponents());
  const int type = array->GetDataType();
  out.Kind =
    (type == VTK_FLOAT || type == VTK_DOUBLE) ? ModelDataArray::ValueKind::Real : ModelDataArray::ValueKind::Integer;
  out.Values.resize(static_cast<SizeValueType>(array->GetNumberOfTuples()) * out.NumberOfComponents);
  for (vtkIdType t = 0; t < array->GetNumberOfTuples(); ++t)
  {
    for (int c = 0; c < array->GetNumberOfComponents(); ++c)
    {
      out.Values[static_cast<SizeValueType>(t) * out.NumberOfComponents + c] = array->GetComponent(t, c);
    }
  }
  return out;
}

vtkSmartPointer<vtkUnstructuredGrid>
ModelToGrid(const BiomechanicalModel * model)
{
  model->CheckArrays();
  const std::vector<BiomechanicalModel::PointType> positions = [model]() {
    std::vector<BiomechanicalModel::PointType> p(model->GetNumberOfPoints());
    for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
    {
      p.at(it.Index()) = it.Value();
    }
    return p;
  }();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(positions.size()));
  for (SizeValueType i = 0; i < positions.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), positions[i][0], positions[i][1], positions[i][2]);
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  const auto tets = model->GetTetrahedra();
  grid->Allocate(static_cast<vtkIdType>(tets.size()));
  for (const auto & t : tets)
  {
    const vtkIdType ids[4] = { static_cast<vtkIdType>(t[0]),
                               static_cast<vtkIdType>(t[1]),
                               static_cast<vtkIdType>(t[2]),
                               static_cast<vtkIdType>(t[3]) };
    grid->InsertNextCell(VTK_TETRA, 4, ids);
  }
  for (const auto & a : model->GetPointArrays())
  {
    grid->GetPointData()->AddArray(ToVTKArray(a.second));
  }
  for (const auto & a : model->GetCellArrays())
  {
    grid->GetCellData()->AddArray(ToVTKArray(a.second));
  }
  return grid;
}

void
GridToModel(vtkUnstructuredGrid * grid, BiomechanicalModel * model, const std::string & fileName)
{
  std::vector<BiomechanicalModel::PointType> points(static_cast<SizeValueType>(grid->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
  {
    double p[3];
    grid->GetPoint(i, p);
    points[i] = BiomechanicalModel::PointType(p);
  }
  if (grid->GetNumberOfCells() == 0)
  {
    // Also what VTK's legacy reader returns for a file cut off inside its CELLS section.
    itkGenericExceptionMacro("'" << fileName << "' holds " << grid->GetNumberOfPoints()
                                 << " points and no cells; a biomechanical model needs tetrahedra");
  }
  std::vector<BiomechanicalModel::TetrahedronConnectivity> tets(static_cast<SizeValueType>(grid->GetNumberOfCells()));
  auto                                                     ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const int type = grid->GetCellType(c);
    if (type != VTK_TETRA)
    {
      itkGenericExceptionMacro(
        "'" << fileName << "': cell " << c << " is a " << CellTypeName(type) << " (VTK cell type " << type
            << "); a biomechanical model holds linear tetrahedra (VTK type " << VTK_TETRA << ") only");
    }
    grid->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 4)
    {
      itkGenericExceptionMacro("'" << fileName << "': cell " << c << " is a tetrahedron with " << ids->GetNumberOfIds()
                                   << " point ids; a linear tetrahedron has 4");
    }
    for (unsigned int k = 0; k < 4; ++k)
    {
      tets[c][k] = static_cast<IdentifierType>(ids->GetId(k));
    }
  }
  model->SetGeometry(points, tets);
  for (int pass = 0; pass < 2; ++pass)
  {
    vtkDataSetAttributes * attributes = pass == 0 ? static_cast<vtkDataSetAttributes *>(grid->GetPointData())
                                                  : static_cast<vtkDataSetAttributes *>(grid->GetCellData());
    for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
    {
      vtkDataArray * array = attributes->GetArray(a);
      if (array == nullptr || array->GetName() == nullptr)
      {
        continue; // string arrays and unnamed arrays carry nothing the model can hold
      }
      if (pass == 0)
      {
        model->SetPointArray(FromVTKArray(array));
      }
      else
      {
        model->SetCellArray(FromVTKArray(array));
      }
    }
  }
  try
  {
    model->CheckTetrahedra();
    model->CheckArrays();
  }
  catch (const ExceptionObject & e)
  {
    itkGenericExceptionMacro("'" << fileName << "': " << e.GetDescription());
  }
}

} // namespace VTKUnstructuredGridConversion
} // namespace itk
