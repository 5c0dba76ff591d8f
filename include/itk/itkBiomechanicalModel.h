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
#ifndef itkBiomechanicalModel_h
#define itkBiomechanicalModel_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkDefaultStaticMeshTraits.h"
#include "itkMesh.h"
#include "itkTetrahedronCell.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace itk
{

/** \class ModelDataArray
 * \brief A named array of per-vertex or per-tetrahedron values carried by a BiomechanicalModel.
 *
 * Values are stored as double whatever the kind, so that integer labels up to 2^53 and real values both
 * survive file round trips exactly; the kind decides the VTK array type on disk (int32 or float64).
 * A tuple of 9 components is a 3x3 tensor in row-major order (ParaView shows it as a tensor).
 *
 * \ingroup DeformableBiomechanicalModels
 */
struct ModelDataArray
{
  enum class ValueKind : uint8_t
  {
    Integer,
    Real
  };
  std::string         Name;
  unsigned int        NumberOfComponents{ 1 };
  ValueKind           Kind{ ValueKind::Real };
  std::vector<double> Values;

  SizeValueType
  GetNumberOfTuples() const
  {
    return NumberOfComponents == 0 ? 0 : Values.size() / NumberOfComponents;
  }
  double &
  operator()(SizeValueType tuple, unsigned int component = 0)
  {
    return Values[tuple * NumberOfComponents + component];
  }
  double
  operator()(SizeValueType tuple, unsigned int component = 0) const
  {
    return Values[tuple * NumberOfComponents + component];
  }
  bool
  operator==(const ModelDataArray & other) const
  {
    return Name == other.Name && NumberOfComponents == other.NumberOfComponents && Kind == other.Kind &&
           Values == other.Values;
  }
};

/** Bit flags of the per-vertex "SurfaceTag" array: a vertex on the basal rim is both Base and
 * Epicardium (or EndocardiumLV), hence flags rather than one value. */
enum class SurfaceTagFlag : int
{
  None = 0,
  EndocardiumLV = 1,
  EndocardiumRV = 2,
  Epicardium = 4,
  Base = 8
};

/** \class BiomechanicalModel
 * \brief The volumetric biomechanical model: an itk::Mesh of linear tetrahedra with anatomical and
 * mechanical attributes (Sermesant et al. 2003, sections 2 and 4).
 *
 * Every stage of the module takes and gives this one type. Besides points and tetrahedral cells it
 * carries named per-vertex ("point") and per-tetrahedron ("cell") arrays, so that what one stage
 * computes (region labels read from an atlas, fibre directions from DTI, image statistics, strain,
 * stress) travels with the model through the pipeline (Graft and DeepCopy copy them) and through the
 * module's `.vtu`/`.vtk` files, where each is a VTK array of the same name.
 *
 * Standard attributes (created by InitializeStandardAttributes()):
 * - cell "RegionLabel" (integer): anatomical zone, e.g. an AHA segment 1-17;
 * - cell "FibreDirection" (3 reals): unit fibre direction; the zero vector means isotropic;
 * - cell "MaterialId" (integer): row of the material table of the deformable-model filter;
 * - point "SurfaceTag" (integer): SurfaceTagFlag bits.
 *
 * Point coordinates are double; the mesh's own PointData/CellData containers are left to users and
 * to ITK's MeshFileReader/Writer, which see one array each.
 *
 * Every mutator of the model's arrays and geometry, including the non-const GetPointArray/GetCellArray,
 * calls Modified(), so that a pipeline re-runs the stages downstream of an edited model. (Points moved through
 * the inherited itk::Mesh interface need a Modified() of their own, as for any itk::Mesh.)
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT BiomechanicalModel
  : public Mesh<double, 3, DefaultStaticMeshTraits<double, 3, 3, double, double, double>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BiomechanicalModel);

  using Self = BiomechanicalModel;
  using Superclass = Mesh<double, 3, DefaultStaticMeshTraits<double, 3, 3, double, double, double>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(BiomechanicalModel, Mesh);

  using TetrahedronType = TetrahedronCell<CellType>;
  using TetrahedronConnectivity = std::array<PointIdentifier, 4>;
  using ArrayMap = std::map<std::string, ModelDataArray>;
  using ValueKind = ModelDataArray::ValueKind;

  static constexpr const char * RegionLabelName = "RegionLabel";
  static constexpr const char * FibreDirectionName = "FibreDirection";
  static constexpr const char * MaterialIdName = "MaterialId";
  static constexpr const char * SurfaceTagName = "SurfaceTag";

  /** Append a tetrahedron with the given vertex ids; returns its cell id. */
  CellIdentifier
  AddTetrahedron(const TetrahedronConnectivity & ids);

  /** The vertex ids of every cell, in cell-id order. Throws if a cell is not a tetrahedron or a cell id
   * is missing (the module's stages need cells numbered 0..N-1). */
  std::vector<TetrahedronConnectivity>
  GetTetrahedra() const;

  /** Replace points and cells by the given ones (point i gets id i, tetrahedron j gets id j). Existing
   * arrays are removed, since their sizes no longer match. */
  void
  SetGeometry(const std::vector<PointType> & points, const std::vector<TetrahedronConnectivity> & tets);

  /** Throws an itk::ExceptionObject naming the first vertex with a non-finite coordinate, the first cell that
   * is not a tetrahedron or refers to a missing vertex, and the first tetrahedron whose signed volume is
   * not positive (inverted) or negligible against its longest edge cubed (degenerate). */
  void
  CheckTetrahedra() const;

  /** The model behind a pipeline input: nullptr when there is none, an itk::ExceptionObject naming its class
   * when the input is another data object (a plain itk::Mesh has none of the model's arrays; a static cast
   * would read past it). The stages call it on their model inputs. */
  static const BiomechanicalModel *
  FromInput(const DataObject * input, const std::string & inputName);

  /** CheckTetrahedra(), CheckArrays() and GetTetrahedra() in one pass over the cells. */
  std::vector<TetrahedronConnectivity>
  GetCheckedTetrahedra() const;

  /** Create the standard arrays (see the class comment) sized to the current points and cells, keeping
   * those that already exist. */
  void
  InitializeStandardAttributes();

  /** Named arrays. Add* creates (or resets) an array sized to the current number of points or cells,
   * filled with the given value, and returns it. Get* throws if the array does not exist. */
  ModelDataArray &
  AddPointArray(const std::string & name, unsigned int components, ValueKind kind, double fill = 0.0);
  ModelDataArray &
  AddCellArray(const std::string & name, unsigned int components, ValueKind kind, double fill = 0.0);
  void
  SetPointArray(const ModelDataArray & array);
  void
  SetCellArray(const ModelDataArray & array);
  bool
  HasPointArray(const std::string & name) const;
  bool
  HasCellArray(const std::string & name) const;
  ModelDataArray &
  GetPointArray(const std::string & name);
  const ModelDataArray &
  GetPointArray(const std::string & name) const;
  ModelDataArray &
  GetCellArray(const std::string & name);
  const ModelDataArray &
  GetCellArray(const std::string & name) const;
  void
  RemovePointArray(const std::string & name);
  void
  RemoveCellArray(const std::string & name);
  const ArrayMap &
  GetPointArrays() const
  {
    return m_PointArrays;
  }
  const ArrayMap &
  GetCellArrays() const
  {
    return m_CellArrays;
  }

  /** Throws if an array's tuple count differs from the number of points/cells it belongs to, if a standard
   * array (RegionLabel, MaterialId, SurfaceTag, FibreDirection) has the wrong number of components or
   * non-finite values, if a standard integer array holds a value that is not an int, or if any integer array
   * holds a value that a double cannot represent exactly (beyond 2^53). */
  void
  CheckArrays() const;

  /** Standard attributes; 0 / the zero vector when the array is absent. */
  int
  GetRegionLabel(CellIdentifier cell) const;
  void
  SetRegionLabel(CellIdentifier cell, int label);
  Vector<double, 3>
  GetFibreDirection(CellIdentifier cell) const;
  void
  SetFibreDirection(CellIdentifier cell, const Vector<double, 3> & direction);
  int
  GetMaterialId(CellIdentifier cell) const;
  void
  SetMaterialId(CellIdentifier cell, int id);
  int
  GetSurfaceTag(PointIdentifier point) const;
  void
  SetSurfaceTag(PointIdentifier point, int flags);

  /** Copy points, cells and arrays of another model into this one (cells are copied, not shared). */
  void
  DeepCopy(const Self * other);

  /** Copy points, cells, arrays (shallow for points and cells, as itk::Mesh::Graft does). */
  void
  Graft(const DataObject * data) override;

  void
  Initialize() override;

  /** Mark the whole model as generated: the single region is both requested and buffered. A mesh stage
   * calls this at the end of GenerateData so that a later Update() downstream, asking for the same region,
   * does not re-run it (ITK's pipeline compares requested and buffered regions, as for images). */
  void
  SetBufferedRegionToLargestPossibleRegion();

protected:
  BiomechanicalModel() = default;
  ~BiomechanicalModel() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  static ModelDataArray &
  AddArray(ArrayMap & map, const std::string & name, unsigned int components, ValueKind kind, double fill,
           SizeValueType tuples);
  static void
  SetArray(ArrayMap & map, const ModelDataArray & array, SizeValueType tuples, const char * association);

  ArrayMap m_PointArrays;
  ArrayMap m_CellArrays;
};

} // end namespace itk

#endif
