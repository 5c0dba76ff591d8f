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
#include "itkVentricularFunction.h"
#include "itkTetrahedronGeometry.h"

#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <cmath>
#include <map>

namespace itk
{
namespace
{
constexpr int EndoTag = static_cast<int>(SurfaceTagFlag::EndocardiumLV);
constexpr int BaseTag = static_cast<int>(SurfaceTagFlag::Base);

void
CheckNormal(const VentricularFunction::VectorType & normal)
{
  const double norm = normal.GetNorm();
  if (!(std::abs(norm - 1.0) < 1e-6))
  {
    itkGenericExceptionMacro("the plane normal " << normal << " must be a unit vector (norm " << norm << ")");
  }
}

double
Dot(const VentricularFunction::VectorType & a, const VentricularFunction::VectorType & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

VentricularFunction::PointType
VentricularFunction::BasalRimCentroid(const BiomechanicalModel * model)
{
  PointType c;
  c.Fill(0.0);
  unsigned int rim = 0;
  for (auto it = model->GetPoints()->Begin(); it != model->GetPoints()->End(); ++it)
  {
    const int tag = model->GetSurfaceTag(it.Index());
    if ((tag & EndoTag) && (tag & BaseTag))
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        c[d] += it.Value()[d];
      }
      ++rim;
    }
  }
  if (rim == 0)
  {
    itkGenericExceptionMacro("cavity: the model has no vertex tagged both EndocardiumLV and Base (the basal rim)");
  }
  for (unsigned int d = 0; d < 3; ++d)
  {
    c[d] /= rim;
  }
  return c;
}

std::vector<VentricularFunction::TriangleType>
VentricularFunction::ClosedCavitySurface(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology)
{
  const auto                p = TetrahedralMeshTopology::GetPositions(model);
  const PointType           c = BasalRimCentroid(model);
  std::vector<TriangleType> surface;
  // Directed edges of the cavity-oriented endocardial triangles; an edge without its reverse is on the rim.
  std::map<std::pair<IdentifierType, IdentifierType>, int> directed;
  for (const auto & tri : topology.GetBoundaryTriangles())
  {
    if ((model->GetSurfaceTag(tri[0]) & EndoTag) && (model->GetSurfaceTag(tri[1]) & EndoTag) &&
        (model->GetSurfaceTag(tri[2]) & EndoTag))
    {
      // The boundary triangle faces out of the myocardium, into the cavity: reversed, it faces out of the cavity.
      const IdentifierType a = tri[0], b = tri[2], d = tri[1];
      surface.push_back({ { p[a], p[b], p[d] } });
      ++directed[{ a, b }];
      ++directed[{ b, d }];
      ++directed[{ d, a }];
    }
  }
  if (surface.empty())
  {
    itkGenericExceptionMacro("cavity: the model has no endocardial boundary triangle (SurfaceTag EndocardiumLV)");
  }
  for (const auto & e : directed)
  {
    if (directed.find({ e.first.second, e.first.first }) == directed.end())
    {
      // Rim edge u -> v of the endocardium: the cap runs it the other way, v -> u -> c.
      surface.push_back({ { p[e.first.second], p[e.first.first], c } });
    }
  }
  return surface;
}

double
VentricularFunction::CavityVolume(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology)
{
  const PointType c = BasalRimCentroid(model);
  double          volume = 0.0;
  for (const auto & t : ClosedCavitySurface(model, topology))
  {
    volume += TetrahedronGeometry::SignedVolume(c, t[0], t[1], t[2]);
  }
  return volume;
}

double
VentricularFunction::MyocardiumVolume(const BiomechanicalModel * model)
{
  const auto p = TetrahedralMeshTopology::GetPositions(model);
  double     volume = 0.0;
  for (const auto & t : model->GetTetrahedra())
  {
    volume += TetrahedronGeometry::SignedVolume(p[t[0]], p[t[1]], p[t[2]], p[t[3]]);
  }
  return volume;
}

double
VentricularFunction::MyocardialMass(const BiomechanicalModel * model)
{
  return MyocardiumVolume(model) / 1000.0 * MyocardialDensity;
}

auto
VentricularFunction::SectionSegments(const std::vector<TriangleType> & triangles, const PointType & point,
                                     const VectorType & normal) -> std::vector<SegmentType>
{
  CheckNormal(normal);
  std::vector<SegmentType> segments;
  for (const auto & t : triangles)
  {
    double s[3];
    for (unsigned int k = 0; k < 3; ++k)
    {
      s[k] = Dot(t[k] - point, normal);
    }
    // Half-open classification (s >= 0 is above) keeps the segments of neighbouring triangles consistent.
    SegmentType  ends;
    unsigned int count = 0;
    for (unsigned int k = 0; k < 3 && count < 2; ++k)
    {
      const unsigned int l = (k + 1) % 3;
      if ((s[k] >= 0.0) != (s[l] >= 0.0))
      {
        const double w = s[k] / (s[k] - s[l]);
        ends[count++] = t[k] + (t[l] - t[k]) * w;
      }
    }
    if (count != 2)
    {
      continue;
    }
    const VectorType outward = TetrahedronGeometry::Cross(t[1] - t[0], t[2] - t[0]);
    const VectorType along = TetrahedronGeometry::Cross(normal, outward);
    if (Dot(ends[1] - ends[0], along) < 0.0)
    {
      std::swap(ends[0], ends[1]);
    }
    segments.push_back(ends);
  }
  return segments;
}

double
VentricularFunction::SectionArea(const std::vector<TriangleType> & closedSurface, const PointType & point,
                                 const VectorType & normal)
{
  // The section lies on the left of its oriented boundary segments: the area is the sum of the signed
  // triangles (point, p, q).
  double area = 0.0;
  for (const auto & e : SectionSegments(closedSurface, point, normal))
  {
    area += 0.5 * Dot(TetrahedronGeometry::Cross(e[0] - point, e[1] - point), normal);
  }
  return area;
}

auto
VentricularFunction::SurfaceTriangles(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology,
                                      SurfaceTagFlag flag) -> std::vector<TriangleType>
{
  const auto                p = TetrahedralMeshTopology::GetPositions(model);
  const int                 bit = static_cast<int>(flag);
  std::vector<TriangleType> triangles;
  for (const auto & tri : topology.GetBoundaryTriangles())
  {
    if ((model->GetSurfaceTag(tri[0]) & bit) && (model->GetSurfaceTag(tri[1]) & bit) &&
        (model->GetSurfaceTag(tri[2]) & bit))
    {
      triangles.push_back({ { p[tri[0]], p[tri[1]], p[tri[2]] } });
    }
  }
  return triangles;
}

double
VentricularFunction::CavitySectionArea(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology,
                                       const PointType & point, const VectorType & normal)
{
  return SectionArea(ClosedCavitySurface(model, topology), point, normal);
}

double
VentricularFunction::VolumeBelowPlane(const std::vector<TriangleType> & closedSurface, const PointType & point,
                                      const VectorType & normal)
{
  CheckNormal(normal);
  // Clip every triangle to the half-space and sum the cones from the plane's point: the cut face lies in the
  // plane, so its cone is flat and the sum is the clipped solid's volume.
  double volume = 0.0;
  for (const auto & t : closedSurface)
  {
    double s[3];
    for (unsigned int k = 0; k < 3; ++k)
    {
      s[k] = Dot(t[k] - point, normal);
    }
    PointType    polygon[4];
    unsigned int n = 0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      const unsigned int l = (k + 1) % 3;
      if (s[k] <= 0.0)
      {
        polygon[n++] = t[k];
      }
      if ((s[k] <= 0.0) != (s[l] <= 0.0))
      {
        polygon[n++] = t[k] + (t[l] - t[k]) * (s[k] / (s[k] - s[l]));
      }
    }
    for (unsigned int k = 1; k + 1 < n; ++k)
    {
      volume += TetrahedronGeometry::SignedVolume(point, polygon[0], polygon[k], polygon[k + 1]);
    }
  }
  return volume;
}

double
VentricularFunction::CavityVolumeBelowPlane(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology,
                                            const PointType & point, const VectorType & normal)
{
  return VolumeBelowPlane(ClosedCavitySurface(model, topology), point, normal);
}

double
VentricularFunction::CavityVolumeInSlab(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology,
                                        const PointType & point, const VectorType & normal, double lower, double upper)
{
  if (!(lower < upper))
  {
    itkGenericExceptionMacro("cavity slab: lower plane " << lower << " must be below the upper plane " << upper);
  }
  const auto surface = ClosedCavitySurface(model, topology);
  return VolumeBelowPlane(surface, point + normal * upper, normal) -
         VolumeBelowPlane(surface, point + normal * lower, normal);
}

VentricularFunction::LongAxis
VentricularFunction::ComputeLongAxis(const BiomechanicalModel * model, const TetrahedralMeshTopology & topology)
{
  // Volume, first and second moments of the cavity solid, summed over the signed tetrahedra (c, a, b, d) of the
  // cones from the rim centroid: for a tetrahedron of volume V and vertices q_i, the integral of x x^T is
  // V / 20 (sum q_i q_i^T + (sum q_i)(sum q_i)^T).
  const PointType c = BasalRimCentroid(model);
  double          volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto & t : ClosedCavitySurface(model, topology))
  {
    const double    v = TetrahedronGeometry::SignedVolume(c, t[0], t[1], t[2]);
    Eigen::Vector3d q[4], sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    // Coordinates relative to c keep the moments well conditioned far from the origin.
    q[0] = Eigen::Vector3d::Zero();
    for (unsigned int k = 0; k < 3; ++k)
    {
      q[k + 1] = Eigen::Vector3d(t[k][0] - c[0], t[k][1] - c[1], t[k][2] - c[2]);
    }
    for (const auto & x : q)
    {
      sum += x;
      outer += x * x.transpose();
    }
    volume += v;
    first += v * sum / 4.0;
    second += v / 20.0 * (outer + sum * sum.transpose());
  }
  if (!(volume > 0.0))
  {
    itkGenericExceptionMacro("long axis: the cavity volume " << volume << " is not positive");
  }
  const Eigen::Vector3d                          centroid = first / volume;
  const Eigen::Matrix3d                          covariance = second - volume * centroid * centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Vector3d                                axis = eigen.eigenvectors().col(2);
  // Towards the base: the rim centroid is the origin of these coordinates.
  if (axis.dot(-centroid) < 0.0)
  {
    axis = -axis;
  }
  LongAxis result;
  for (unsigned int d = 0; d < 3; ++d)
  {
    result.Centre[d] = c[d] + centroid[d];
    result.Direction[d] = axis[d];
    result.PrincipalMoments[d] = eigen.eigenvalues()[d];
  }
  return result;
}

VentricularFunction::VolumeCurveSummary
VentricularFunction::SummarizeVolumeCurve(const std::vector<double> & volumes)
{
  if (volumes.size() < 2)
  {
    itkGenericExceptionMacro("volume curve: " << volumes.size() << " frame(s); at least 2 are needed");
  }
  VolumeCurveSummary s;
  for (unsigned int f = 0; f < volumes.size(); ++f)
  {
    if (!std::isfinite(volumes[f]) || !(volumes[f] > 0.0))
    {
      itkGenericExceptionMacro("volume curve: frame " << f << " has volume " << volumes[f]);
    }
    if (volumes[f] > volumes[s.EndDiastolicFrame])
    {
      s.EndDiastolicFrame = f;
    }
    if (volumes[f] < volumes[s.EndSystolicFrame])
    {
      s.EndSystolicFrame = f;
    }
  }
  s.EndDiastolicVolume = volumes[s.EndDiastolicFrame];
  s.EndSystolicVolume = volumes[s.EndSystolicFrame];
  s.StrokeVolume = s.EndDiastolicVolume - s.EndSystolicVolume;
  s.EjectionFraction = s.StrokeVolume / s.EndDiastolicVolume;
  return s;
}
} // namespace itk
