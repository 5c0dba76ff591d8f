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
#include "itkCardiacPhantom.h"

#include <array>
#include <cmath>

namespace itk
{
namespace
{
constexpr double Pi = 3.14159265358979323846;

// Forward-mode automatic differentiation with three partials: the phantom's deformation gradient is the
// derivative of its closed-form map, exact to rounding (no finite differences).
struct Dual
{
  double                v{ 0.0 };
  std::array<double, 3> d{ { 0.0, 0.0, 0.0 } };
  Dual() = default;
  Dual(double value)
    : v(value)
  {}
};
Dual
operator+(const Dual & a, const Dual & b)
{
  Dual r(a.v + b.v);
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = a.d[k] + b.d[k];
  return r;
}
Dual
operator-(const Dual & a, const Dual & b)
{
  Dual r(a.v - b.v);
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = a.d[k] - b.d[k];
  return r;
}
Dual
operator*(const Dual & a, const Dual & b)
{
  Dual r(a.v * b.v);
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
Dual
operator/(const Dual & a, const Dual & b)
{
  Dual r(a.v / b.v);
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = (a.d[k] * b.v - a.v * b.d[k]) / (b.v * b.v);
  return r;
}
Dual
sqrt(const Dual & a)
{
  Dual r(std::sqrt(a.v));
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = a.d[k] / (2.0 * r.v);
  return r;
}
Dual
sin(const Dual & a)
{
  Dual r(std::sin(a.v));
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = std::cos(a.v) * a.d[k];
  return r;
}
Dual
cos(const Dual & a)
{
  Dual r(std::cos(a.v));
  for (unsigned int k = 0; k < 3; ++k)
    r.d[k] = -std::sin(a.v) * a.d[k];
  return r;
}
double
value(double x)
{
  return x;
}
double
value(const Dual & x)
{
  return x.v;
}

struct Shape
{
  double rsEndo, rlEndo, rsEpi, rlEpi, base;
};

Shape
ShapeOf(const CardiacPhantom & p)
{
  return { p.GetEndocardialShortRadius(),
           p.GetEndocardialLongRadius(),
           p.GetEpicardialShortRadius(),
           p.GetEpicardialLongRadius(),
           p.GetBaseHeight() };
}

// Squared section radius of a spheroid at height z (0 outside its extent).
template <typename T>
T
SectionRadius2(double rs, double rl, const T & z)
{
  const T r2 = T(rs * rs) * (T(1.0) - z * z / T(rl * rl));
  return value(r2) > 0.0 ? r2 : T(0.0);
}

// The motion in the circular frame (see the class documentation).
template <typename T>
std::array<T, 3>
Forward(const std::array<T, 3> & q, const Shape & s, double alpha2, double lambda, double twist)
{
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T &    x = q[0];
  const T &    y = q[1];
  const T &    z = q[2];
  const double za = -s.rlEpi;
  const T      r2 = x * x + y * y;
  const T      ren2 = SectionRadius2(s.rsEndo, s.rlEndo, z);
  const T      rep2 = SectionRadius2(s.rsEpi, s.rlEpi, z);
  T            ratio2;
  if (value(r2) <= value(ren2))
  {
    ratio2 = T(alpha2);
  }
  else if (value(r2) <= value(rep2))
  {
    // r'^2 = alpha^2 R_en^2 + (r^2 - R_en^2) / lambda, divided by r^2 (r^2 > R_en^2 >= 0 here).
    ratio2 = T(1.0 / lambda) + (T(alpha2) - T(1.0 / lambda)) * ren2 / r2;
  }
  else
  {
    const T repNew2 = T(alpha2) * ren2 + (rep2 - ren2) / T(lambda);
    ratio2 = value(r2) > 0.0 ? T(1.0) + (repNew2 - rep2) / r2 : T(1.0);
  }
  const T ratio = sqrt(ratio2);
  const T theta = T(twist) * (z - T(za)) / T(s.base - za);
  const T c = cos(theta);
  const T sn = sin(theta);
  return { ratio * (x * c - y * sn), ratio * (x * sn + y * c), T(za) + T(lambda) * (z - T(za)) };
}

std::array<double, 3>
Inverse(const std::array<double, 3> & q, const Shape & s, double alpha2, double lambda, double twist)
{
  const double za = -s.rlEpi;
  const double z = za + (q[2] - za) / lambda;
  const double theta = twist * (z - za) / (s.base - za);
  const double x1 = q[0] * std::cos(theta) + q[1] * std::sin(theta);
  const double y1 = -q[0] * std::sin(theta) + q[1] * std::cos(theta);
  const double r2New = x1 * x1 + y1 * y1;
  const double ren2 = SectionRadius2(s.rsEndo, s.rlEndo, z);
  const double rep2 = SectionRadius2(s.rsEpi, s.rlEpi, z);
  const double renNew2 = alpha2 * ren2;
  const double repNew2 = alpha2 * ren2 + (rep2 - ren2) / lambda;
  double       r2;
  if (r2New <= renNew2)
  {
    r2 = r2New / alpha2;
  }
  else if (r2New <= repNew2)
  {
    r2 = ren2 + (r2New - renNew2) * lambda;
  }
  else
  {
    r2 = rep2 + r2New - repNew2;
  }
  const double scale = r2New > 0.0 ? std::sqrt(r2 / r2New) : 1.0 / std::sqrt(alpha2);
  return { scale * x1, scale * y1, z };
}

double
TruncatedSpheroidVolume(double rs, double rl, double zb)
{
  return Pi * rs * rs * ((zb + rl) - (zb * zb * zb + rl * rl * rl) / (3.0 * rl * rl));
}
} // namespace

CardiacPhantom::CardiacPhantom()
{
  m_Center[0] = 6.0;
  m_Center[1] = -8.0;
  m_Center[2] = 5.0;
  VectorType axis;
  axis[0] = 0.25;
  axis[1] = -0.3;
  axis[2] = 1.0;
  this->SetLongAxis(axis);
}

void
CardiacPhantom::SetLongAxis(const VectorType & axis)
{
  const double norm = axis.GetNorm();
  if (!(norm > 0.0) || !std::isfinite(norm))
  {
    itkExceptionMacro("the long axis must be a non-zero finite vector, got " << axis);
  }
  m_LongAxis = axis / norm;
  this->Modified();
}

void
CardiacPhantom::Validate() const
{
  if (!(m_EndocardialShortRadius > 0.0 && m_EndocardialLongRadius > 0.0 &&
        m_EpicardialShortRadius > m_EndocardialShortRadius && m_EpicardialLongRadius > m_EndocardialLongRadius))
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
  if (!(m_Ellipticity > 0.2 && m_Ellipticity <= 5.0))
  {
    itkExceptionMacro("ellipticity " << m_Ellipticity << " is outside (0.2, 5]");
  }
  if (!(m_EjectionFraction >= 0.0 && m_EjectionFraction < 0.95))
  {
    itkExceptionMacro("ejection fraction " << m_EjectionFraction << " is outside [0, 0.95)");
  }
  if (!(m_LongitudinalShortening >= 0.0 && m_LongitudinalShortening <= 0.5))
  {
    itkExceptionMacro("longitudinal shortening " << m_LongitudinalShortening << " is outside [0, 0.5]");
  }
  if (!(m_EndSystolicPhase > 0.0 && m_EndSystolicPhase < 1.0))
  {
    itkExceptionMacro("end-systolic phase " << m_EndSystolicPhase << " is outside (0, 1)");
  }
  if (!(m_CycleDuration > 0.0))
  {
    itkExceptionMacro("cycle duration " << m_CycleDuration << " ms must be positive");
  }
}

double
CardiacPhantom::GetActivation(double phase) const
{
  const double p = phase - std::floor(phase);
  if (p <= m_EndSystolicPhase)
  {
    return 0.5 * (1.0 - std::cos(Pi * p / m_EndSystolicPhase));
  }
  return 0.5 * (1.0 + std::cos(Pi * (p - m_EndSystolicPhase) / (1.0 - m_EndSystolicPhase)));
}

CardiacPhantom::Motion
CardiacPhantom::MotionAt(double phase) const
{
  const double s = this->GetActivation(phase);
  const double lambdaES = 1.0 - m_LongitudinalShortening;
  const double alpha2ES = (1.0 - m_EjectionFraction) / lambdaES;
  return { 1.0 - s * (1.0 - alpha2ES), 1.0 - s * (1.0 - lambdaES), s * m_Twist * Pi / 180.0 };
}

void
CardiacPhantom::GetFrame(VectorType & ex, VectorType & ey) const
{
  // Frame axes: z along the long axis, x the world x axis made orthogonal to it (or world y if parallel).
  ex.Fill(0.0);
  ex[std::abs(m_LongAxis[0]) < 0.9 ? 0 : 1] = 1.0;
  ex -= m_LongAxis * (ex * m_LongAxis);
  ex /= ex.GetNorm();
  ey[0] = m_LongAxis[1] * ex[2] - m_LongAxis[2] * ex[1];
  ey[1] = m_LongAxis[2] * ex[0] - m_LongAxis[0] * ex[2];
  ey[2] = m_LongAxis[0] * ex[1] - m_LongAxis[1] * ex[0];
}

CardiacPhantom::PointType
CardiacPhantom::ToCircular(const PointType & world) const
{
  VectorType ex, ey;
  this->GetFrame(ex, ey);
  const VectorType d = world - m_Center;
  PointType        q;
  q[0] = d * ex;
  q[1] = (d * ey) / m_Ellipticity;
  q[2] = d * m_LongAxis;
  return q;
}

CardiacPhantom::PointType
CardiacPhantom::FromCircular(const PointType & q) const
{
  VectorType ex, ey;
  this->GetFrame(ex, ey);
  return m_Center + ex * q[0] + ey * (q[1] * m_Ellipticity) + m_LongAxis * q[2];
}

CardiacPhantom::PointType
CardiacPhantom::MapToPhase(const PointType & reference, double phase) const
{
  const Motion    m = this->MotionAt(phase);
  const Shape     s = ShapeOf(*this);
  const PointType q = this->ToCircular(reference);
  const auto      out = Forward<double>({ q[0], q[1], q[2] }, s, m.alpha2, m.lambda, m.twist);
  PointType       qNew;
  for (unsigned int k = 0; k < 3; ++k)
  {
    qNew[k] = out[k];
  }
  return this->FromCircular(qNew);
}

CardiacPhantom::PointType
CardiacPhantom::MapToReference(const PointType & current, double phase) const
{
  const Motion    m = this->MotionAt(phase);
  const Shape     s = ShapeOf(*this);
  const PointType q = this->ToCircular(current);
  const auto      out = Inverse({ q[0], q[1], q[2] }, s, m.alpha2, m.lambda, m.twist);
  PointType       q0;
  for (unsigned int k = 0; k < 3; ++k)
  {
    q0[k] = out[k];
  }
  return this->FromCircular(q0);
}

CardiacPhantom::VectorType
CardiacPhantom::GetDisplacement(const PointType & reference, double phase) const
{
  return this->MapToPhase(reference, phase) - reference;
}

CardiacPhantom::MatrixType
CardiacPhantom::GetDeformationGradient(const PointType & reference, double phase) const
{
  const Motion        m = this->MotionAt(phase);
  const Shape         s = ShapeOf(*this);
  const PointType     q = this->ToCircular(reference);
  std::array<Dual, 3> qd;
  for (unsigned int k = 0; k < 3; ++k)
  {
    qd[k] = Dual(q[k]);
    qd[k].d[k] = 1.0;
  }
  const auto out = Forward<Dual>(qd, s, m.alpha2, m.lambda, m.twist);
  // World map = A o Forward o A^-1 with A the affine world <- circular frame: F = L Fq L^-1, L = [ex, e ey, ez].
  MatrixType fq;
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
    {
      fq(i, j) = out[i].d[j];
    }
  }
  MatrixType l;
  PointType  origin;
  origin.Fill(0.0);
  const PointType o = this->FromCircular(origin);
  for (unsigned int j = 0; j < 3; ++j)
  {
    PointType unit;
    unit.Fill(0.0);
    unit[j] = 1.0;
    const VectorType column = this->FromCircular(unit) - o;
    for (unsigned int i = 0; i < 3; ++i)
    {
      l(i, j) = column[i];
    }
  }
  return l * fq * MatrixType(l.GetInverse());
}

CardiacPhantom::MatrixType
CardiacPhantom::GetGreenLagrangeStrain(const PointType & reference, double phase) const
{
  const MatrixType f = this->GetDeformationGradient(reference, phase);
  MatrixType       e = MatrixType(f.GetTranspose()) * f;
  for (unsigned int i = 0; i < 3; ++i)
  {
    e(i, i) -= 1.0;
  }
  return e * 0.5;
}

double
CardiacPhantom::GetCavityVolume(double phase) const
{
  const Motion m = this->MotionAt(phase);
  return m.alpha2 * m.lambda * m_Ellipticity *
         TruncatedSpheroidVolume(m_EndocardialShortRadius, m_EndocardialLongRadius, m_BaseHeight);
}

double
CardiacPhantom::GetMyocardiumVolume() const
{
  return m_Ellipticity * (TruncatedSpheroidVolume(m_EpicardialShortRadius, m_EpicardialLongRadius, m_BaseHeight) -
                          TruncatedSpheroidVolume(m_EndocardialShortRadius, m_EndocardialLongRadius, m_BaseHeight));
}

double
CardiacPhantom::GetTrueEjectionFraction() const
{
  const double ed = this->GetCavityVolume(0.0);
  return (ed - this->GetCavityVolume(m_EndSystolicPhase)) / ed;
}

CardiacPhantom::Tissue
CardiacPhantom::ReferenceTissue(const PointType & q) const
{
  const double x = q[0], y = q[1], z = q[2];
  const double r2 = x * x + y * y;
  if (z <= m_BaseHeight)
  {
    const double endo = r2 / (m_EndocardialShortRadius * m_EndocardialShortRadius) +
                        z * z / (m_EndocardialLongRadius * m_EndocardialLongRadius);
    if (endo < 1.0)
    {
      if (m_PapillaryMuscles)
      {
        // Two muscles (anterolateral, posteromedial) near the wall at mid-cavity, elongated along the axis.
        const double zp = -10.0;
        const double rp = 0.8 * std::sqrt(SectionRadius2(m_EndocardialShortRadius, m_EndocardialLongRadius, zp));
        for (const double angle : { 0.25 * Pi, -0.55 * Pi })
        {
          const double dx = x - rp * std::cos(angle);
          const double dy = y - rp * std::sin(angle);
          const double dz = z - zp;
          if ((dx * dx + dy * dy) / 16.0 + dz * dz / 144.0 < 1.0)
          {
            return Tissue::PapillaryMuscle;
          }
        }
      }
      return Tissue::LVCavity;
    }
    const double epi = r2 / (m_EpicardialShortRadius * m_EpicardialShortRadius) +
                       z * z / (m_EpicardialLongRadius * m_EpicardialLongRadius);
    if (epi < 1.0)
    {
      return Tissue::LVMyocardium;
    }
    if (m_RightVentricle)
    {
      // A crescent beside the septum (-x): an ellipsoid outside the LV epicardium, with a 3 mm free wall.
      const double cx = -(m_EpicardialShortRadius + 6.0);
      const double a = 0.65 * m_EpicardialShortRadius, b = m_EpicardialShortRadius, c = 0.85 * m_EpicardialLongRadius;
      const double dx = x - cx, dz = z + 5.0;
      if (dx * dx / (a * a) + y * y / (b * b) + dz * dz / (c * c) < 1.0)
      {
        return Tissue::RVCavity;
      }
      if (dx * dx / ((a + 3) * (a + 3)) + y * y / ((b + 3) * (b + 3)) + dz * dz / ((c + 3) * (c + 3)) < 1.0)
      {
        return Tissue::RVMyocardium;
      }
    }
  }
  return Tissue::Background;
}

CardiacPhantom::PointType
CardiacPhantom::GetSurfacePoint(bool epicardium, double u, double v, double phase) const
{
  const double rs = epicardium ? m_EpicardialShortRadius : m_EndocardialShortRadius;
  const double rl = epicardium ? m_EpicardialLongRadius : m_EndocardialLongRadius;
  const double theta = u * std::acos(-m_BaseHeight / rl);
  PointType    q;
  q[0] = rs * std::sin(theta) * std::cos(v);
  q[1] = rs * std::sin(theta) * std::sin(v);
  q[2] = -rl * std::cos(theta);
  return this->MapToPhase(this->FromCircular(q), phase);
}

CardiacPhantom::Tissue
CardiacPhantom::TissueAt(const PointType & current, double phase) const
{
  if (m_ChestWall)
  {
    // Static anterior chest wall: a 15 mm slab starting 10 mm in front of the epicardium (frame +y).
    const PointType q = this->ToCircular(current);
    const double    depth = q[1] * m_Ellipticity - (m_Ellipticity * m_EpicardialShortRadius + 10.0);
    if (depth > 0.0 && depth < 15.0)
    {
      return Tissue::ChestWall;
    }
  }
  return this->ReferenceTissue(this->ToCircular(this->MapToReference(current, phase)));
}

double
CardiacPhantom::GetLongAxisPosition(const PointType & world) const
{
  const double z = (world - m_Center) * m_LongAxis;
  return (z + m_EpicardialLongRadius) / (m_BaseHeight + m_EpicardialLongRadius);
}

void
CardiacPhantom::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Endocardium (short, long): " << m_EndocardialShortRadius << ", " << m_EndocardialLongRadius
     << std::endl;
  os << indent << "Epicardium (short, long): " << m_EpicardialShortRadius << ", " << m_EpicardialLongRadius
     << std::endl;
  os << indent << "BaseHeight: " << m_BaseHeight << ", Ellipticity: " << m_Ellipticity << std::endl;
  os << indent << "Center: " << m_Center << ", LongAxis: " << m_LongAxis << std::endl;
  os << indent << "EjectionFraction: " << m_EjectionFraction << ", LongitudinalShortening: " << m_LongitudinalShortening
     << ", Twist: " << m_Twist << " deg" << std::endl;
  os << indent << "EndSystolicPhase: " << m_EndSystolicPhase << ", CycleDuration: " << m_CycleDuration << " ms"
     << std::endl;
  os << indent << "RightVentricle: " << m_RightVentricle << ", PapillaryMuscles: " << m_PapillaryMuscles
     << ", ChestWall: " << m_ChestWall << std::endl;
}
} // namespace itk
