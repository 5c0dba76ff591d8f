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
#include "itkLeftVentricleModelSource.h"
#include "itkTetrahedronGeometry.h"

#include <cmath>

namespace itk
{
namespace
{
constexpr double Pi = 3.14159265358979323846;
} // namespace

double
LeftVentricleModelSource::TruncatedSpheroidVolume(double rs, double rl, double zb)
{
  // Integral of the cross-section pi rs^2 (1 - z^2 / rl^2) from the apex z = -rl to zb.
  return Pi * rs * rs * ((zb + rl) - (zb * zb * zb + rl * rl * rl) / (3.0 * rl * rl));
}

double
LeftVentricleModelSource::GetAnalyticCavityVolume() const
{
  return TruncatedSpheroidVolume(m_EndocardialShortRadius, m_EndocardialLongRadius, m_BaseHeight);
}

double
LeftVentricleModelSource::GetAnalyticMyocardiumVolume() const
{
  return TruncatedSpheroidVolume(m_EpicardialShortRadius, m_EpicardialLongRadius, m_BaseHeight) -
         this->GetAnalyticCavityVolume();
}

void
LeftVentricleModelSource::GenerateData()
{
  if (!(m_EndocardialShortRadius > 0.0) || !(m_EndocardialLongRadius > 0.0) ||
      !(m_EpicardialShortRadius > m_EndocardialShortRadius) || !(m_EpicardialLongRadius > m_EndocardialLongRadius))
  {
    itkExceptionMacro("radii must be positive with the epicardium outside the endocardium; got endocardium "
                      << m_EndocardialShortRadius << " / " << m_EndocardialLongRadius << " mm, epicardium "
                      << m_EpicardialShortRadius << " / " << m_EpicardialLongRadius << " mm");
  }
  if (!(std::abs(m_BaseHeight) < m_EndocardialLongRadius))
  {
    itkExceptionMacro("the base plane z = " << m_BaseHeight << " mm must cut the endocardium (|z| < "
                                            << m_EndocardialLongRadius << " mm)");
  }
  if (m_NumberOfLongitudinalLayers < 2 || m_NumberOfCircumferentialSectors < 3 || m_NumberOfTransmuralLayers < 1)
  {
    itkExceptionMacro("resolution " << m_NumberOfLongitudinalLayers << " x " << m_NumberOfCircumferentialSectors
                                    << " x " << m_NumberOfTransmuralLayers
                                    << " is too coarse (at least 2 x 3 x 1 cells)");
  }
  // An enumerator cast from an integer is not one of the values: say so rather than treat it as a default.
  if (m_Zoning != ZoningType::AHA17 && m_Zoning != ZoningType::Levels)
  {
    itkExceptionMacro("zoning " << static_cast<int>(m_Zoning) << " is not AHA17 or Levels");
  }
  if (m_Subdivision != SubdivisionType::Kuhn && m_Subdivision != SubdivisionType::Reflected)
  {
    itkExceptionMacro("subdivision " << static_cast<int>(m_Subdivision) << " is not Kuhn or Reflected");
  }
  const unsigned int nTheta = m_NumberOfLongitudinalLayers;
  const unsigned int nPhi = m_NumberOfCircumferentialSectors;
  const unsigned int nWall = m_NumberOfTransmuralLayers;

  // Surface parameters at wall depth t in [0, 1] (0 endocardium).
  const auto shortRadius = [&](double t) {
    return m_EndocardialShortRadius + t * (m_EpicardialShortRadius - m_EndocardialShortRadius);
  };
  const auto longRadius = [&](double t) {
    return m_EndocardialLongRadius + t * (m_EpicardialLongRadius - m_EndocardialLongRadius);
  };
  // Grid nodes (i, j, k) = (theta, phi, depth); i = 0 is the apex, one node per depth.
  const auto nodeId = [&](unsigned int i, unsigned int j, unsigned int k) -> IdentifierType {
    const IdentifierType perDepth = 1 + static_cast<IdentifierType>(nTheta) * nPhi;
    return k * perDepth + (i == 0 ? 0 : 1 + (i - 1) * nPhi + (j % nPhi));
  };
  std::vector<BiomechanicalModel::PointType> points((1 + nTheta * nPhi) * (nWall + 1));
  std::vector<double>                        depthOfNode(points.size());
  for (unsigned int k = 0; k <= nWall; ++k)
  {
    const double t = static_cast<double>(k) / nWall;
    const double rs = shortRadius(t);
    const double rl = longRadius(t);
    const double thetaBase = std::acos(-m_BaseHeight / rl);
    for (unsigned int i = 0; i <= nTheta; ++i)
    {
      for (unsigned int j = 0; j < (i == 0 ? 1u : nPhi); ++j)
      {
        const double                  theta = thetaBase * i / nTheta;
        const double                  phi = 2.0 * Pi * j / nPhi;
        BiomechanicalModel::PointType p;
        p[0] = rs * std::sin(theta) * std::cos(phi);
        p[1] = rs * std::sin(theta) * std::sin(phi);
        p[2] = i == nTheta ? m_BaseHeight : -rl * std::cos(theta); // the base plane exactly
        points[nodeId(i, j, k)] = p;
        depthOfNode[nodeId(i, j, k)] = t;
      }
    }
  }

  // Kuhn subdivision of every cell in index space: the six monotone paths from corner 000 to 111. Cells at the
  // apex lose the tetrahedra in which two corners became the same node.
  static constexpr unsigned int kuhn[6][4] = { { 0, 1, 3, 7 }, { 0, 3, 2, 7 }, { 0, 2, 6, 7 },
                                               { 0, 6, 4, 7 }, { 0, 4, 5, 7 }, { 0, 5, 1, 7 } };
  std::vector<BiomechanicalModel::TetrahedronConnectivity> tets;
  tets.reserve(6 * nTheta * nPhi * nWall);
  for (unsigned int k = 0; k < nWall; ++k)
  {
    for (unsigned int i = 0; i < nTheta; ++i)
    {
      for (unsigned int j = 0; j < nPhi; ++j)
      {
        // Reflected: the cell's phi axis reversed in odd sectors, so that the split mirrors its neighbours'.
        const unsigned int mirror = m_Subdivision == SubdivisionType::Reflected ? (j & 1u) : 0u;
        IdentifierType     corner[8];
        for (unsigned int c = 0; c < 8; ++c)
        {
          corner[c] = nodeId(i + (c & 1), j + (((c >> 1) & 1) ^ mirror), k + ((c >> 2) & 1));
        }
        for (const auto & path : kuhn)
        {
          BiomechanicalModel::TetrahedronConnectivity t{
            corner[path[0]], corner[path[1]], corner[path[2]], corner[path[3]]
          };
          if (t[0] == t[1] || t[0] == t[2] || t[0] == t[3] || t[1] == t[2] || t[1] == t[3] || t[2] == t[3])
          {
            continue;
          }
          if (TetrahedronGeometry::SignedVolume(points[t[0]], points[t[1]], points[t[2]], points[t[3]]) < 0.0)
          {
            std::swap(t[1], t[2]); // (theta, phi, depth) is a left-handed frame
          }
          tets.push_back(t);
        }
      }
    }
  }

  auto model = BiomechanicalModel::New();
  model->SetGeometry(points, tets);
  model->InitializeStandardAttributes();

  // Fibre with helix angle alpha at a point of wall depth t: cos(alpha) e_circ + sin(alpha) e_long, with
  // e_long the meridian tangent (towards the base) of the spheroid of that depth through the point.
  const auto fibreAt = [&](const BiomechanicalModel::PointType & p, double t) {
    Vector<double, 3> fibre;
    fibre.Fill(0.0);
    const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
    const double alpha =
      (m_EndocardialHelixAngle + t * (m_EpicardialHelixAngle - m_EndocardialHelixAngle)) * Pi / 180.0;
    Vector<double, 3> circ;
    Vector<double, 3> along;
    if (rho < 1e-9)
    {
      // On the axis (apex) the frame is undefined: the fibre lies in the horizontal plane.
      fibre[0] = 1.0;
      return fibre;
    }
    circ[0] = -p[1] / rho;
    circ[1] = p[0] / rho;
    circ[2] = 0.0;
    const double      rs = shortRadius(t);
    const double      rl = longRadius(t);
    Vector<double, 3> normal;
    normal[0] = p[0] / (rs * rs);
    normal[1] = p[1] / (rs * rs);
    normal[2] = p[2] / (rl * rl);
    along = TetrahedronGeometry::Cross(normal, circ);
    along /= along.GetNorm();
    if (along[2] < 0.0)
    {
      along = -along;
    }
    fibre = circ * std::cos(alpha) + along * std::sin(alpha);
    return fibre;
  };

  const double   cavityLength = m_BaseHeight + m_EndocardialLongRadius;
  const double   angleOffset = Pi / 2.0; // segment 1 centred on +y
  ModelDataArray vertexFibres;
  vertexFibres.Name = "VertexFibreDirection";
  vertexFibres.NumberOfComponents = 3;
  vertexFibres.Values.resize(3 * points.size());
  for (IdentifierType v = 0; v < points.size(); ++v)
  {
    const auto f = fibreAt(points[v], depthOfNode[v]);
    for (unsigned int d = 0; d < 3; ++d)
    {
      vertexFibres.Values[3 * v + d] = f[d];
    }
  }
  model->SetPointArray(vertexFibres);

  for (IdentifierType c = 0; c < tets.size(); ++c)
  {
    BiomechanicalModel::PointType centre;
    centre.Fill(0.0);
    double t = 0.0;
    for (const auto v : tets[c])
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        centre[d] += 0.25 * points[v][d];
      }
      t += 0.25 * depthOfNode[v];
    }
    model->SetFibreDirection(c, fibreAt(centre, t));

    // Region: the level from the height along the cavity, the sector from the angle about +z.
    const double h = (m_BaseHeight - centre[2]) / cavityLength; // 0 at the base, 1 at the cavity tip
    double       angle = std::atan2(centre[1], centre[0]) - angleOffset;
    while (angle < 0.0)
    {
      angle += 2.0 * Pi;
    }
    int label = 0;
    if (h >= 1.0)
    {
      label = m_Zoning == ZoningType::AHA17 ? 17 : 4;
    }
    else
    {
      const int level = std::min(2, static_cast<int>(h * 3.0));
      if (m_Zoning == ZoningType::Levels)
      {
        label = level + 1;
      }
      else if (level < 2)
      {
        // Six sectors of 60 degrees, segment centred on the offset direction.
        const int sector = static_cast<int>(std::fmod(angle + Pi / 6.0, 2.0 * Pi) / (Pi / 3.0)) % 6;
        label = 1 + 6 * level + sector;
      }
      else
      {
        const int sector = static_cast<int>(std::fmod(angle + Pi / 4.0, 2.0 * Pi) / (Pi / 2.0)) % 4;
        label = 13 + sector;
      }
    }
    model->SetRegionLabel(c, label);
  }

  for (IdentifierType v = 0; v < points.size(); ++v)
  {
    int flags = 0;
    if (depthOfNode[v] == 0.0)
    {
      flags |= static_cast<int>(SurfaceTagFlag::EndocardiumLV);
    }
    if (depthOfNode[v] == 1.0)
    {
      flags |= static_cast<int>(SurfaceTagFlag::Epicardium);
    }
    if (points[v][2] == m_BaseHeight)
    {
      flags |= static_cast<int>(SurfaceTagFlag::Base);
    }
    model->SetSurfaceTag(v, flags);
  }
  this->GetOutput()->Graft(model);
  this->GetOutput()->SetBufferedRegionToLargestPossibleRegion();
}

void
LeftVentricleModelSource::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Endocardium (short, long): " << m_EndocardialShortRadius << ", " << m_EndocardialLongRadius
     << std::endl;
  os << indent << "Epicardium (short, long): " << m_EpicardialShortRadius << ", " << m_EpicardialLongRadius
     << std::endl;
  os << indent << "BaseHeight: " << m_BaseHeight << std::endl;
  os << indent << "Resolution: " << m_NumberOfLongitudinalLayers << " x " << m_NumberOfCircumferentialSectors << " x "
     << m_NumberOfTransmuralLayers << std::endl;
  os << indent << "Helix angles (endo, epi): " << m_EndocardialHelixAngle << ", " << m_EpicardialHelixAngle
     << std::endl;
  os << indent << "Zoning: " << m_Zoning << std::endl;
  os << indent << "Subdivision: " << m_Subdivision << std::endl;
}

std::ostream &
operator<<(std::ostream & out, const LeftVentricleModelSourceEnums::Zoning value)
{
  return out << [value] {
    switch (value)
    {
      case LeftVentricleModelSourceEnums::Zoning::AHA17:
        return "itk::LeftVentricleModelSourceEnums::Zoning::AHA17";
      case LeftVentricleModelSourceEnums::Zoning::Levels:
        return "itk::LeftVentricleModelSourceEnums::Zoning::Levels";
      default:
        return "INVALID VALUE FOR itk::LeftVentricleModelSourceEnums::Zoning";
    }
  }();
}

std::ostream &
operator<<(std::ostream & out, const LeftVentricleModelSourceEnums::Subdivision value)
{
  return out << [value] {
    switch (value)
    {
      case LeftVentricleModelSourceEnums::Subdivision::Kuhn:
        return "itk::LeftVentricleModelSourceEnums::Subdivision::Kuhn";
      case LeftVentricleModelSourceEnums::Subdivision::Reflected:
        return "itk::LeftVentricleModelSourceEnums::Subdivision::Reflected";
      default:
        return "INVALID VALUE FOR itk::LeftVentricleModelSourceEnums::Subdivision";
    }
  }();
}
} // namespace itk
