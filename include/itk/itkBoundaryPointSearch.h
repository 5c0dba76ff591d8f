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
#ifndef itkBoundaryPointSearch_h
#define itkBoundaryPointSearch_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkImage.h"
#include "itkMultiThreaderBase.h"
#include "itkObject.h"
#include "itkTetrahedralMeshTopology.h"

#include <map>
#include <ostream>
#include <vector>

namespace itk
{
/** \class BoundaryPointSearchEnums
 * \brief The enumerations of BoundaryPointSearch, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class BoundaryPointSearchEnums
{
public:
  enum class SurfaceClass : unsigned int
  {
    EndocardiumLV = 0,
    EndocardiumRV = 1,
    Epicardium = 2,
    Base = 3,
    Untagged = 4
  };
};
/** Prints the enumerator as itk::BoundaryPointSearchEnums::SurfaceClass::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const BoundaryPointSearchEnums::SurfaceClass value);

/** \class BoundaryPointSearch
 * \brief For each surface vertex of a model, the matched image boundary point along the vertex normal
 * (Sermesant et al. 2003, sections 3.1 and 3.3.2), shared by SymmetricAffineICPRegistration and
 * TensorMassDeformableMeshFilter.
 *
 * The intensity profile is sampled (trilinear interpolation, physical units, step ProfileStep) along the
 * outward normal n of the model's surface, from -extent to +extent around the vertex. A sample at signed
 * distance s is a boundary candidate when the profile's derivative along n is a local extremum of the
 * expected sign whose magnitude reaches the gradient threshold, and the intensity on the model's side of it
 * (at s - InsideOffset) lies in the expected range: the "region" criterion of the paper, which tells the
 * endocardium (myocardium inside, blood beyond) from other edges. The match is the candidate nearest to the
 * vertex, located between samples at the vertex of the parabola through the derivative around it (so that
 * distances are not quantised to ProfileStep and the forces they drive vary continuously). Samples outside the
 * image end the profile; a vertex without a candidate contributes nothing.
 *
 * A match does not lie across the wall (an addition to the paper): with MinimumWallThickness set, the scan into the
 * wall (against n) stops that far short of the wall's other side, the first boundary crossing of the ray from the
 * vertex along -n (the epicardium seen from the endocardium and the other way round, found at Bind and followed as
 * the model deforms). Otherwise an endocardium whose myocardium is thin next to bright fat takes the fat's outer
 * edge, which has the endocardium's polarity, and the wall collapses onto the epicardium.
 *
 * A match can be checked against its surface neighbours' (an addition to the paper; per surface,
 * SurfaceParameters::NeighbourhoodTolerance, off by default): it is dropped when it lies farther along the vertex
 * normal from the mean of its neighbours' matches (the vertices sharing a boundary triangle with it, on the same
 * kind of surface, at least two of them matched) than that many times the image's spacing along the normal. That
 * is a lone edge beyond the surface the neighbours see, which pulls one vertex into a spike the elasticity does
 * not hold (measured on the bFFE phantom: with one seed of its noise an epicardial vertex rose 11 mm over
 * systole). A smooth surface sampled at the mesh's resolution departs from its neighbours' mean by much less than
 * a few spacings; at a sharp corner of the model it does not, so matches there may be dropped.
 *
 * A surface that crosses thick slices can be placed by their partial volume (an addition to the paper; per surface,
 * SurfaceParameters::SlabBeyondLevel and SlabInsideLevel, off by default). On an image whose largest spacing is at
 * least twice its smallest, a slice's value at a pixel is the mean over its slab of the column through the pixel,
 * which the profile's gradient does not resolve: across 10 mm slices it follows the cavity's widest section in the
 * slab. For a vertex whose normal lies within acos(SlabMinimumCosine) of the slice axis, the pair of slabs along its
 * column whose fractions f = (value - inside) / (beyond - inside) cross one half holds the surface, at
 * top + h (1 - f_j - f_j+1) between their centres, read from the one slab it lies in; the match is that height's
 * distance along n (parallel planes), with weight SlabWeight times the surface's. The slab's part on the model's side
 * of the surface must be the model's wall (the wall's other side, as for MinimumWallThickness), or the slab may hold
 * what lies behind it, and the gradient match stays. The levels are the tissues' as the image shows them there.
 *
 * Parameters depend on the kind of surface, read from the model's SurfaceTag (LV endocardium, RV
 * endocardium, epicardium, base, untagged), since the profile across the endocardium and across the
 * epicardium differ; a vertex on the basal rim counts as base. Per anatomical region (the RegionLabel of
 * the tetrahedra at the vertex) an extent scale and a weight can be set: scale 0 means the region does not
 * see the image (the paper's occluded or noisy parts). ExtentScale shrinks all extents coarse-to-fine.
 * Defaults: base and untagged vertices do not search; other surfaces search 10 mm with any gradient sign, no
 * range check and threshold 0 (set them for a modality; see the tests and examples for MR and SPECT).
 *
 * The object holds parameters only. A run binds it to an image and a model (Bind), and searches that Target with
 * the caller's threader, so that a filter using the search changes none of its state while it runs (and the
 * search's MTime says only when a parameter changed).
 *
 * Threaded over vertices.
 *
 * \ingroup DeformableBiomechanicalModels
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT BoundaryPointSearch : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BoundaryPointSearch);

  using Self = BoundaryPointSearch;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(BoundaryPointSearch, Object);

  using ImageType = TImage;
  static_assert(ImageType::ImageDimension == 3, "the profiles are sampled in a 3D image (the model's space)");
  using PointType = BiomechanicalModel::PointType;
  using VectorType = Vector<double, 3>;

  using SurfaceClass = BoundaryPointSearchEnums::SurfaceClass;
  static constexpr unsigned int NumberOfSurfaceClasses = 5;

  struct SurfaceParameters
  {
    double Extent{ 10.0 };          // mm on each side; 0: no search
    double InsideMinimum{ -1e300 }; // intensity range on the model's side of the boundary
    double InsideMaximum{ 1e300 };
    double GradientThreshold{ 0.0 }; // |dI/ds| in intensity per mm
    int    GradientSign{ 0 };        // +1: intensity rises going outward along n, -1: falls, 0: either
    double Weight{ 1.0 };
    // A match is dropped when it lies farther along the vertex normal from the mean of its neighbours' matches
    // than this many times the image's spacing along the normal; 0: no check (see the class comment).
    double NeighbourhoodTolerance{ 0.0 };
    // Partial-volume matches across thick slices (see the class comment): the intensity of the tissue beyond the
    // surface (blood, for the endocardium) and on the model's side (myocardium); equal (default): none.
    double SlabBeyondLevel{ 0.0 };
    double SlabInsideLevel{ 0.0 };
  };
  struct RegionParameters
  {
    double ExtentScale{ 1.0 };
    double Weight{ 1.0 };
  };
  struct Match
  {
    bool      Found{ false };
    PointType Point;           // the boundary point (world)
    double    Distance{ 0.0 }; // signed, along the outward normal
    double    Weight{ 0.0 };
  };

  void
  SetSurfaceParameters(SurfaceClass surface, const SurfaceParameters & parameters)
  {
    m_Surface[static_cast<unsigned int>(surface)] = parameters;
    this->Modified();
  }
  const SurfaceParameters &
  GetSurfaceParameters(SurfaceClass surface) const
  {
    return m_Surface[static_cast<unsigned int>(surface)];
  }
  void
  SetRegionParameters(int regionLabel, const RegionParameters & parameters)
  {
    m_Regions[regionLabel] = parameters;
    this->Modified();
  }
  itkSetMacro(ExtentScale, double);
  itkGetConstMacro(ExtentScale, double);
  /** Sampling step along the profile, mm (default 0.5). */
  itkSetMacro(ProfileStep, double);
  itkGetConstMacro(ProfileStep, double);
  /** Standard deviation (mm) of the Gaussian that smooths each profile before its derivative is taken, so that
   * image noise does not make edges; negative (default) means automatic: half the image's smallest spacing
   * (the interpolated profile is already smooth at that scale, noise is not), 0 means none. */
  itkSetMacro(ProfileSmoothing, double);
  itkGetConstMacro(ProfileSmoothing, double);
  /** The smoothing used on this image (mm). */
  double
  GetEffectiveProfileSmoothing(const ImageType * image) const;
  /** Weight each match by how well the image resolves its profile: (smallest spacing / spacing along the normal)^2,
   * so that profiles across thick slices (the apex and base of a short-axis stack) hardly pull (default on). */
  itkSetMacro(AnisotropyWeighting, bool);
  itkGetConstMacro(AnisotropyWeighting, bool);
  itkBooleanMacro(AnisotropyWeighting);
  /** The least myocardium (mm) a match leaves between itself and the wall's other side along the normal; negative
   * (default): matches may lie across the wall. */
  itkSetMacro(MinimumWallThickness, double);
  itkGetConstMacro(MinimumWallThickness, double);
  /** Partial-volume matches: the least |n . slice normal| of a vertex that takes one (default 0.7), and their weight
   * relative to an in-plane match (default 1). */
  itkSetMacro(SlabMinimumCosine, double);
  itkGetConstMacro(SlabMinimumCosine, double);
  itkSetMacro(SlabWeight, double);
  itkGetConstMacro(SlabWeight, double);
  /** Distance from a candidate at which the model-side intensity is read, mm (default 1.5). */
  itkSetMacro(InsideOffset, double);
  itkGetConstMacro(InsideOffset, double);

  /** What one run searches: the image, and per surface vertex of the model (TetrahedralMeshTopology::
   * GetSurfaceVertices order) its surface class and region, from the model's SurfaceTag and RegionLabel. */
  struct Target
  {
    typename ImageType::ConstPointer Image;
    std::vector<IdentifierType>      SurfaceVertices;
    std::vector<SurfaceClass>        VertexSurface;
    std::vector<int>                 VertexRegion; // the smallest RegionLabel of the vertex's tetrahedra
    // Per surface vertex, where the ray along -n leaves the model (searched within the largest extent, at the
    // positions given to Bind): the wall's other side.
    std::vector<TetrahedralMeshTopology::WallCrossing> Wall;
    // Per surface vertex, its neighbours on the same kind of surface (indices into SurfaceVertices).
    std::vector<std::vector<SizeValueType>> Neighbours;
  };

  /** Bind the search to an image (non-empty, with a finite value) and a model. */
  Target
  Bind(const ImageType * image, const BiomechanicalModel * model, const TetrahedralMeshTopology & topology) const;

  /** Matches for the target's surface vertices at the given positions (indexed by vertex id) with the given
   * outward normals; the result is indexed like Target::SurfaceVertices. extentScale multiplies ExtentScale for
   * this call (the coarse-to-fine schedule of a stage). Threaded over vertices with threader (a filter passes its
   * own, with its number of work units); nullptr: a new default threader. */
  std::vector<Match>
  Search(const Target & target, const std::vector<PointType> & positions, const std::vector<VectorType> & normals,
         double extentScale = 1.0, MultiThreaderBase * threader = nullptr) const;

  /** Search() in two parts, for a caller that keeps matches from one call to the next (TensorMassDeformableMeshFilter::
   * SetMatchReuseDistance). SearchVertices searches the surface vertices s whose which[s] is set and writes their
   * matches[s]; the other entries are left as they are. Both vectors have one entry per surface vertex. */
  void
  SearchVertices(const Target & target, const std::vector<PointType> & positions,
                 const std::vector<VectorType> & normals, double extentScale, const std::vector<char> & which,
                 std::vector<Match> & matches, MultiThreaderBase * threader = nullptr) const;
  /** The neighbourhood check of Search() (SurfaceParameters::NeighbourhoodTolerance): drops the matches that lie too
   * far from their neighbours'. */
  void
  CheckNeighbourhoods(const Target & target, const std::vector<VectorType> & normals,
                      std::vector<Match> & matches) const;
  /** How far a search of surface vertex s reaches on each side (mm) with the call's extentScale. A match found within
   * it is the nearest candidate, so it is also what a search with a smaller extent that still holds it finds. */
  double
  GetExtent(const Target & target, SizeValueType s, double extentScale = 1.0) const;

  /** The largest weight a match of the target can have (surface and region weights of the surfaces and
   * regions that search): a bound for the stiffness of the external forces. */
  double
  GetMaximumWeight(const Target & target) const;

protected:
  BoundaryPointSearch();
  ~BoundaryPointSearch() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Clone(): a new search with the same parameters. */
  LightObject::Pointer
  InternalClone() const override;

private:
  // n . the image's axis (a column of its direction): the one place the search projects a normal on the grid.
  static double
  AlongAxis(const typename ImageType::DirectionType & direction, const VectorType & n, unsigned int axis)
  {
    double along = 0.0;
    for (unsigned int j = 0; j < 3; ++j)
    {
      along += n[j] * direction(j, axis);
    }
    return along;
  }
  // A surface vertex's search extent (mm, with the call's extent scale) and match weight: its surface's parameters
  // times its region's scales.
  struct VertexReach
  {
    double Extent;
    double Weight;
  };
  VertexReach
  GetVertexReach(const Target & target, SizeValueType s, double callExtentScale) const;
  // The square of the image's sampling spacing along n, sum_i (n . d_i)^2 h_i^2.
  static double
  SquaredSpacingAlong(const ImageType * image, const VectorType & n)
  {
    double along = 0.0;
    for (unsigned int i = 0; i < ImageType::ImageDimension; ++i)
    {
      const double c = AlongAxis(image->GetDirection(), n, i);
      along += c * c * image->GetSpacing()[i] * image->GetSpacing()[i];
    }
    return along;
  }
  // The partial-volume match of surface vertex s, if its normal crosses the slices along the image's thick axis;
  // sample(index, value) reads the image at a continuous index.
  template <typename TSample>
  void
  MatchAcrossSlabs(const Target & target, const std::vector<PointType> & positions,
                   const std::vector<VectorType> & normals, SizeValueType s, unsigned int axis, double weight,
                   double extent, const TSample & sample, Match & match) const;

  std::array<SurfaceParameters, NumberOfSurfaceClasses> m_Surface;
  std::map<int, RegionParameters>                       m_Regions;
  double                                                m_ExtentScale{ 1.0 };
  double                                                m_ProfileStep{ 0.5 };
  double                                                m_ProfileSmoothing{ -1.0 };
  bool                                                  m_AnisotropyWeighting{ true };
  double                                                m_AutomaticSmoothingFactor{ 0.5 };
  double                                                m_InsideOffset{ 1.5 };
  double                                                m_MinimumWallThickness{ -1.0 };
  double                                                m_SlabMinimumCosine{ 0.7 };
  double                                                m_SlabWeight{ 1.0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBoundaryPointSearch.hxx"
#endif

#endif
