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
#include "itkBiomechanicalModel.h"
#include "itkTetrahedronGeometry.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace itk
{

BiomechanicalModel::CellIdentifier
BiomechanicalModel::AddTetrahedron(const TetrahedronConnectivity & ids)
{
  this->Modified();
  CellAutoPointer cell;
  auto *          tet = new TetrahedronType;
  for (unsigned int k = 0; k < 4; ++k)
  {
    tet->SetPointId(k, ids[k]);
  }
  cell.TakeOwnership(tet);
  const CellIdentifier id = this->GetNumberOfCells();
  this->SetCell(id, cell);
  return id;
}

std::vector<BiomechanicalModel::TetrahedronConnectivity>
BiomechanicalModel::GetTetrahedra() const
{
  std::vector<TetrahedronConnectivity> tets;
  const CellsContainer *               cells = this->GetCells();
  if (cells == nullptr)
  {
    return tets;
  }
  tets.resize(cells->Size());
  for (auto it = cells->Begin(); it != cells->End(); ++it)
  {
    const CellType * cell = it.Value();
    if (it.Index() >= tets.size())
    {
      itkExceptionMacro("cell ids must run from 0 to " << tets.size() - 1 << ", found cell id " << it.Index());
    }
    if (cell->GetType() != CellGeometryEnum::TETRAHEDRON_CELL || cell->GetNumberOfPoints() != 4)
    {
      itkExceptionMacro("cell " << it.Index() << " is not a tetrahedron (ITK cell type "
                                << static_cast<int>(cell->GetType()) << ", " << cell->GetNumberOfPoints()
                                << " points); the model holds linear tetrahedra only");
    }
    std::copy(cell->PointIdsBegin(), cell->PointIdsEnd(), tets[it.Index()].begin());
  }
  return tets;
}

void
BiomechanicalModel::SetGeometry(const std::vector<PointType> &               points,
                                const std::vector<TetrahedronConnectivity> & tets)
{
  this->Modified();
  auto container = PointsContainer::New();
  container->Reserve(points.size());
  for (SizeValueType i = 0; i < points.size(); ++i)
  {
    container->SetElement(i, points[i]);
  }
  this->SetPoints(container);
  this->SetCells(CellsContainer::New());
  this->SetCellData(nullptr);
  this->SetPointData(nullptr);
  for (const auto & t : tets)
  {
    this->AddTetrahedron(t);
  }
  m_PointArrays.clear();
  m_CellArrays.clear();
}

const BiomechanicalModel *
BiomechanicalModel::FromInput(const DataObject * input, const std::string & inputName)
{
  if (input == nullptr)
  {
    return nullptr;
  }
  const auto * model = dynamic_cast<const BiomechanicalModel *>(input);
  if (model == nullptr)
  {
    itkGenericExceptionMacro("the " << inputName << " is an itk::" << input->GetNameOfClass()
                                    << ", not an itk::BiomechanicalModel: read it with BiomechanicalModelFileReader or "
                                       "copy its points and tetrahedra into a model (SetGeometry)");
  }
  return model;
}

void
BiomechanicalModel::CheckTetrahedra() const
{
  (void)this->GetCheckedTetrahedra();
}

std::vector<BiomechanicalModel::TetrahedronConnectivity>
BiomechanicalModel::GetCheckedTetrahedra() const
{
  this->CheckArrays(); // a stage that checks its input reads the standard arrays too
  const SizeValueType numberOfPoints = this->GetNumberOfPoints();
  for (auto it = this->GetPoints()->Begin(); it != this->GetPoints()->End(); ++it)
  {
    const PointType & p = it.Value();
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      itkExceptionMacro("vertex " << it.Index() << " has a non-finite coordinate (" << p[0] << ", " << p[1] << ", "
                                  << p[2] << ")");
    }
  }
  const std::vector<TetrahedronConnectivity> tets = this->GetTetrahedra();
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    for (const auto id : tets[c])
    {
      if (id >= numberOfPoints || !this->GetPoints()->IndexExists(id))
      {
        itkExceptionMacro("tetrahedron " << c << " refers to vertex " << id << ", but the model has " << numberOfPoints
                                         << " vertices");
      }
    }
    const PointType & p0 = this->GetPoints()->ElementAt(tets[c][0]);
    const PointType & p1 = this->GetPoints()->ElementAt(tets[c][1]);
    const PointType & p2 = this->GetPoints()->ElementAt(tets[c][2]);
    const PointType & p3 = this->GetPoints()->ElementAt(tets[c][3]);
    const double      relative = TetrahedronGeometry::RelativeVolume(p0, p1, p2, p3);
    if (!std::isfinite(relative))
    {
      itkExceptionMacro("tetrahedron " << c << " (vertices " << tets[c][0] << ", " << tets[c][1] << ", " << tets[c][2]
                                       << ", " << tets[c][3] << ") has no finite shape measure (6V/L^3 = " << relative
                                       << "): its coordinates are too large or too small for double precision");
    }
    if (relative < 0.0)
    {
      itkExceptionMacro("tetrahedron " << c << " (vertices " << tets[c][0] << ", " << tets[c][1] << ", " << tets[c][2]
                                       << ", " << tets[c][3] << ") is inverted: signed volume "
                                       << TetrahedronGeometry::SignedVolume(p0, p1, p2, p3));
    }
    if (relative <= TetrahedronGeometry::DegenerateRelativeVolume)
    {
      itkExceptionMacro("tetrahedron " << c << " (vertices " << tets[c][0] << ", " << tets[c][1] << ", " << tets[c][2]
                                       << ", " << tets[c][3] << ") is degenerate: volume "
                                       << TetrahedronGeometry::SignedVolume(p0, p1, p2, p3)
                                       << ", 6V/L^3 = " << relative);
    }
  }
  return tets;
}

void
BiomechanicalModel::InitializeStandardAttributes()
{
  this->Modified();
  if (!this->HasCellArray(RegionLabelName))
  {
    this->AddCellArray(RegionLabelName, 1, ValueKind::Integer);
  }
  if (!this->HasCellArray(FibreDirectionName))
  {
    this->AddCellArray(FibreDirectionName, 3, ValueKind::Real);
  }
  if (!this->HasCellArray(MaterialIdName))
  {
    this->AddCellArray(MaterialIdName, 1, ValueKind::Integer);
  }
  if (!this->HasPointArray(SurfaceTagName))
  {
    this->AddPointArray(SurfaceTagName, 1, ValueKind::Integer);
  }
}

ModelDataArray &
BiomechanicalModel::AddArray(ArrayMap & map, const std::string & name, unsigned int components, ValueKind kind,
                             double fill, SizeValueType tuples)
{
  if (name.empty() || components == 0)
  {
    itkGenericExceptionMacro("a model array needs a name and at least one component (name '"
                             << name << "', " << components << " components)");
  }
  ModelDataArray & array = map[name];
  array.Name = name;
  array.NumberOfComponents = components;
  array.Kind = kind;
  array.Values.assign(tuples * components, fill);
  return array;
}

void
BiomechanicalModel::SetArray(ArrayMap & map, const ModelDataArray & array, SizeValueType tuples,
                             const char * association)
{
  if (array.Name.empty() || array.NumberOfComponents == 0 || array.Values.size() != tuples * array.NumberOfComponents)
  {
    itkGenericExceptionMacro("array '" << array.Name << "' has " << array.Values.size() << " values, "
                                       << array.NumberOfComponents << " components per tuple, but the model has "
                                       << tuples << " " << association);
  }
  map[array.Name] = array;
}

ModelDataArray &
BiomechanicalModel::AddPointArray(const std::string & name, unsigned int components, ValueKind kind, double fill)
{
  this->Modified();
  return AddArray(m_PointArrays, name, components, kind, fill, this->GetNumberOfPoints());
}

ModelDataArray &
BiomechanicalModel::AddCellArray(const std::string & name, unsigned int components, ValueKind kind, double fill)
{
  this->Modified();
  return AddArray(m_CellArrays, name, components, kind, fill, this->GetNumberOfCells());
}

void
BiomechanicalModel::SetPointArray(const ModelDataArray & array)
{
  this->Modified();
  SetArray(m_PointArrays, array, this->GetNumberOfPoints(), "vertices");
}

void
BiomechanicalModel::SetCellArray(const ModelDataArray & array)
{
  this->Modified();
  SetArray(m_CellArrays, array, this->GetNumberOfCells(), "tetrahedra");
}

bool
BiomechanicalModel::HasPointArray(const std::string & name) const
{
  return m_PointArrays.count(name) > 0;
}

bool
BiomechanicalModel::HasCellArray(const std::string & name) const
{
  return m_CellArrays.count(name) > 0;
}

namespace
{
template <typename TMap>
auto
FindArray(TMap & map, const std::string & name, const char * association) -> decltype((map.begin()->second))
{
  auto it = map.find(name);
  if (it == map.end())
  {
    itkGenericExceptionMacro("the model has no " << association << " array named '" << name << "'");
  }
  return it->second;
}
} // namespace

ModelDataArray &
BiomechanicalModel::GetPointArray(const std::string & name)
{
  this->Modified();
  return FindArray(m_PointArrays, name, "point");
}

const ModelDataArray &
BiomechanicalModel::GetPointArray(const std::string & name) const
{
  return FindArray(m_PointArrays, name, "point");
}

ModelDataArray &
BiomechanicalModel::GetCellArray(const std::string & name)
{
  this->Modified();
  return FindArray(m_CellArrays, name, "cell");
}

const ModelDataArray &
BiomechanicalModel::GetCellArray(const std::string & name) const
{
  return FindArray(m_CellArrays, name, "cell");
}

void
BiomechanicalModel::RemovePointArray(const std::string & name)
{
  this->Modified();
  m_PointArrays.erase(name);
}

void
BiomechanicalModel::RemoveCellArray(const std::string & name)
{
  this->Modified();
  m_CellArrays.erase(name);
}

void
BiomechanicalModel::CheckArrays() const
{
  // Integers are stored as doubles: beyond 2^53 they are no longer exact, and the standard ones are read as int.
  constexpr double exactIntegerLimit = 9007199254740992.0;
  const struct
  {
    const char * Name;
    unsigned int Components;
    bool         IsInt;
  } standard[] = { { RegionLabelName, 1, true },
                   { MaterialIdName, 1, true },
                   { SurfaceTagName, 1, true },
                   { FibreDirectionName, 3, false } };
  for (const auto * map : { &m_PointArrays, &m_CellArrays })
  {
    const bool          isPoint = map == &m_PointArrays;
    const SizeValueType tuples = isPoint ? this->GetNumberOfPoints() : this->GetNumberOfCells();
    const char *        kind = isPoint ? "point" : "cell";
    for (const auto & a : *map)
    {
      const ModelDataArray & array = a.second;
      if (array.NumberOfComponents == 0 || array.Values.size() != tuples * array.NumberOfComponents)
      {
        itkExceptionMacro(<< kind << " array '" << a.first << "' has " << array.Values.size() << " values in "
                          << array.NumberOfComponents << " components, but the model has " << tuples
                          << (isPoint ? " vertices" : " tetrahedra"));
      }
      const auto * spec =
        std::find_if(std::begin(standard), std::end(standard), [&a](const auto & s) { return a.first == s.Name; });
      if (spec != std::end(standard) && array.NumberOfComponents != spec->Components)
      {
        itkExceptionMacro(<< kind << " array '" << a.first << "' has " << array.NumberOfComponents
                          << " components; the standard array has " << spec->Components);
      }
      const bool mustBeInt = spec != std::end(standard) && spec->IsInt;
      for (SizeValueType i = 0; i < array.Values.size(); ++i)
      {
        const double v = array.Values[i];
        const bool   isStandard = spec != std::end(standard);
        if ((isStandard || array.Kind == ValueKind::Integer) && !std::isfinite(v))
        {
          itkExceptionMacro(<< kind << " array '" << a.first << "' holds the non-finite value " << v << " at tuple "
                            << i / array.NumberOfComponents);
        }
        if (array.Kind == ValueKind::Integer && (v != std::floor(v) || std::abs(v) > exactIntegerLimit))
        {
          itkExceptionMacro(<< kind << " integer array '" << a.first << "' holds " << v << " at tuple "
                            << i / array.NumberOfComponents
                            << ", which is not an integer a double holds exactly (|v| <= 2^53)");
        }
        if (mustBeInt &&
            (v != std::floor(v) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()))
        {
          itkExceptionMacro(<< kind << " array '" << a.first << "' holds " << v << " at tuple "
                            << i / array.NumberOfComponents << "; its values are int labels");
        }
      }
    }
  }
}

int
BiomechanicalModel::GetRegionLabel(CellIdentifier cell) const
{
  return this->HasCellArray(RegionLabelName) ? static_cast<int>(this->GetCellArray(RegionLabelName)(cell)) : 0;
}

void
BiomechanicalModel::SetRegionLabel(CellIdentifier cell, int label)
{
  this->Modified();
  if (!this->HasCellArray(RegionLabelName))
  {
    this->AddCellArray(RegionLabelName, 1, ValueKind::Integer);
  }
  this->GetCellArray(RegionLabelName)(cell) = label;
}

Vector<double, 3>
BiomechanicalModel::GetFibreDirection(CellIdentifier cell) const
{
  Vector<double, 3> v;
  v.Fill(0.0);
  if (this->HasCellArray(FibreDirectionName))
  {
    const ModelDataArray & a = this->GetCellArray(FibreDirectionName);
    for (unsigned int k = 0; k < 3; ++k)
    {
      v[k] = a(cell, k);
    }
  }
  return v;
}

void
BiomechanicalModel::SetFibreDirection(CellIdentifier cell, const Vector<double, 3> & direction)
{
  this->Modified();
  if (!this->HasCellArray(FibreDirectionName))
  {
    this->AddCellArray(FibreDirectionName, 3, ValueKind::Real);
  }
  ModelDataArray & a = this->GetCellArray(FibreDirectionName);
  for (unsigned int k = 0; k < 3; ++k)
  {
    a(cell, k) = direction[k];
  }
}

int
BiomechanicalModel::GetMaterialId(CellIdentifier cell) const
{
  return this->HasCellArray(MaterialIdName) ? static_cast<int>(this->GetCellArray(MaterialIdName)(cell)) : 0;
}

void
BiomechanicalModel::SetMaterialId(CellIdentifier cell, int id)
{
  this->Modified();
  if (!this->HasCellArray(MaterialIdName))
  {
    this->AddCellArray(MaterialIdName, 1, ValueKind::Integer);
  }
  this->GetCellArray(MaterialIdName)(cell) = id;
}

int
BiomechanicalModel::GetSurfaceTag(PointIdentifier point) const
{
  return this->HasPointArray(SurfaceTagName) ? static_cast<int>(this->GetPointArray(SurfaceTagName)(point)) : 0;
}

void
BiomechanicalModel::SetSurfaceTag(PointIdentifier point, int flags)
{
  this->Modified();
  if (!this->HasPointArray(SurfaceTagName))
  {
    this->AddPointArray(SurfaceTagName, 1, ValueKind::Integer);
  }
  this->GetPointArray(SurfaceTagName)(point) = flags;
}

void
BiomechanicalModel::DeepCopy(const Self * other)
{
  if (other == nullptr)
  {
    itkExceptionMacro("DeepCopy from a null model");
  }
  std::vector<PointType> points(other->GetNumberOfPoints());
  for (auto it = other->GetPoints()->Begin(); it != other->GetPoints()->End(); ++it)
  {
    points.at(it.Index()) = it.Value();
  }
  this->SetGeometry(points, other->GetTetrahedra());
  m_PointArrays = other->m_PointArrays;
  m_CellArrays = other->m_CellArrays;
}

void
BiomechanicalModel::SetBufferedRegionToLargestPossibleRegion()
{
  this->SetRequestedRegionToLargestPossibleRegion();
  this->SetBufferedRegion(this->GetRequestedRegion());
}

void
BiomechanicalModel::Graft(const DataObject * data)
{
  Superclass::Graft(data);
  if (const auto * other = dynamic_cast<const Self *>(data))
  {
    m_PointArrays = other->m_PointArrays;
    m_CellArrays = other->m_CellArrays;
  }
}

void
BiomechanicalModel::Initialize()
{
  Superclass::Initialize();
  m_PointArrays.clear();
  m_CellArrays.clear();
}

void
BiomechanicalModel::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  for (const auto * map : { &m_PointArrays, &m_CellArrays })
  {
    for (const auto & a : *map)
    {
      os << indent << (map == &m_PointArrays ? "Point" : "Cell") << " array '" << a.first
         << "': " << a.second.NumberOfComponents << " components, "
         << (a.second.Kind == ValueKind::Integer ? "integer" : "real") << ", " << a.second.GetNumberOfTuples()
         << " tuples" << std::endl;
    }
  }
}

} // end namespace itk
