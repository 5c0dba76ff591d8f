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
#include "itkMyocardialStrainFilter.h"
#include "itkTetrahedralMeshTopology.h"

namespace itk
{
MyocardialStrainFilter::MyocardialStrainFilter()
{
  this->AddRequiredInputName("Reference");
  m_Direction.Fill(0.0);
}

void
MyocardialStrainFilter::SetMaterials(const std::vector<Material> & materials)
{
  if (materials.empty())
  {
    itkExceptionMacro("the material table is empty");
  }
  m_Materials = materials;
  this->Modified();
}

void
MyocardialStrainFilter::SetDirection(const VectorType & direction)
{
  const double norm = direction.GetNorm();
  if (!std::isfinite(norm))
  {
    itkExceptionMacro("strain direction " << direction << " is not finite");
  }
  m_Direction = norm > 0.0 ? VectorType(direction / norm) : direction;
  this->Modified();
}

void
MyocardialStrainFilter::GenerateOutputInformation()
{
  ModelType::FromInput(this->ProcessObject::GetInput(0), "strain filter's deformed model");
  Superclass::GenerateOutputInformation();
}

void
MyocardialStrainFilter::GenerateData()
{
  using Matrix3 = TensorMassStiffness::Matrix3;
  using Vector3 = TensorMassStiffness::Vector3;
  const ModelType * deformed = ModelType::FromInput(this->ProcessObject::GetInput(0), "strain filter's deformed model");
  const ModelType * reference =
    ModelType::FromInput(this->ProcessObject::GetInput("Reference"), "strain filter's reference");
  if (deformed == nullptr || reference == nullptr)
  {
    itkExceptionMacro("a deformed model (input 0) and a reference model are needed");
  }
  const auto tets = reference->GetCheckedTetrahedra();
  const auto current = deformed->GetTetrahedra();
  if (deformed->GetNumberOfPoints() != reference->GetNumberOfPoints() || current.size() != tets.size())
  {
    itkExceptionMacro("the deformed model (" << deformed->GetNumberOfPoints() << " vertices, " << current.size()
                                             << " tetrahedra) is not the reference mesh ("
                                             << reference->GetNumberOfPoints() << " vertices, " << tets.size()
                                             << " tetrahedra)");
  }
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    if (current[c] != tets[c])
    {
      itkExceptionMacro("tetrahedron " << c << " has other vertices in the deformed model than in the reference");
    }
  }
  const TetrahedralMeshTopology topology(reference);
  m_LongAxis = VentricularFunction::ComputeLongAxis(reference, topology);
  const auto    X = TetrahedralMeshTopology::GetPositions(reference);
  const auto    x = TetrahedralMeshTopology::GetPositions(deformed);
  const Vector3 axis(m_LongAxis.Direction[0], m_LongAxis.Direction[1], m_LongAxis.Direction[2]);
  const Vector3 centre(m_LongAxis.Centre[0], m_LongAxis.Centre[1], m_LongAxis.Centre[2]);
  const Vector3 user(m_Direction[0], m_Direction[1], m_Direction[2]);
  const bool    directional = user.squaredNorm() > 0.0;

  ModelType * output = this->GetOutput();
  output->DeepCopy(deformed);
  output->SetBufferedRegionToLargestPossibleRegion();
  const auto       real = ModelDataArray::ValueKind::Real;
  auto &           gradient = output->AddCellArray(DeformationGradientName, 9, real);
  auto &           strain = output->AddCellArray(GreenLagrangeStrainName, 9, real);
  auto &           radial = output->AddCellArray(RadialStrainName, 1, real);
  auto &           circumferential = output->AddCellArray(CircumferentialStrainName, 1, real);
  auto &           longitudinal = output->AddCellArray(LongitudinalStrainName, 1, real);
  auto &           fibreStrain = output->AddCellArray(FibreStrainName, 1, real);
  auto &           stress = output->AddCellArray(StressName, 9, real);
  auto &           fibreStress = output->AddCellArray(FibreStressName, 1, real);
  ModelDataArray * along = directional ? &output->AddCellArray(DirectionalStrainName, 1, real) : nullptr;
  if (!directional && output->HasCellArray(DirectionalStrainName))
  {
    output->RemoveCellArray(DirectionalStrainName);
  }

  const auto toVector = [](const BiomechanicalModel::PointType & p) { return Vector3(p[0], p[1], p[2]); };
  m_SegmentMeans.clear();
  m_GlobalMeans = StrainMeans();
  // Per segment and over all: the volume-weighted sums of the averaged local quantity, Q^T E Q (the mean of the
  // strain) or Q^T F Q (AverageDeformationGradient), and of the fibre strain over the tetrahedra with a fibre. With
  // AverageDeformationGradient the fibre value needs the segment's strain first: each fibred tetrahedron's segment,
  // volume and fibre in its local frame are kept for it.
  struct Sum
  {
    Matrix3 Local{ Matrix3::Zero() };
    double  Fibre{ 0.0 };
    double  FibreVolume{ 0.0 };
  };
  std::map<int, Sum> sums;
  Sum                all;
  struct LocalFibre
  {
    int     Segment;
    double  Volume;
    Vector3 Direction;
  };
  std::vector<LocalFibre> localFibres;
  for (SizeValueType c = 0; c < tets.size(); ++c)
  {
    const auto & t = tets[c];
    Matrix3      D0, D;
    for (unsigned int k = 0; k < 3; ++k)
    {
      D0.col(k) = toVector(X[t[k + 1]]) - toVector(X[t[0]]);
      D.col(k) = toVector(x[t[k + 1]]) - toVector(x[t[0]]);
    }
    const double  volume = D0.determinant() / 6.0;
    const Matrix3 F = D * D0.inverse();
    const Matrix3 E = 0.5 * (F.transpose() * F - Matrix3::Identity());
    // Local frame at the barycentre of the reference tetrahedron.
    const Vector3 b = 0.25 * (toVector(X[t[0]]) + toVector(X[t[1]]) + toVector(X[t[2]]) + toVector(X[t[3]]));
    Vector3       er = (b - centre) - axis * axis.dot(b - centre);
    if (er.norm() < 1e-9)
    {
      er = axis.unitOrthogonal(); // on the axis (the apex): any direction orthogonal to it
    }
    er.normalize();
    const Vector3 ec = axis.cross(er);
    const int     id = output->GetMaterialId(c);
    if (id < 0 || static_cast<SizeValueType>(id) >= m_Materials.size())
    {
      itkExceptionMacro("tetrahedron " << c << " has MaterialId " << id << " but the table has " << m_Materials.size()
                                       << " materials");
    }
    const auto    f = reference->GetFibreDirection(c);
    const double  fibreNorm = f.GetNorm();
    const Vector3 a = fibreNorm > 0.0 ? Vector3(Vector3(f[0], f[1], f[2]) / fibreNorm) : Vector3(Vector3::Zero());
    const Matrix3 small = 0.5 * (F + F.transpose()) - Matrix3::Identity();
    const Matrix3 sigma = TensorMassStiffness::Stress(m_Materials[id], a, small);
    for (unsigned int i = 0; i < 3; ++i)
    {
      for (unsigned int j = 0; j < 3; ++j)
      {
        gradient(c, 3 * i + j) = F(i, j);
        strain(c, 3 * i + j) = E(i, j);
        stress(c, 3 * i + j) = sigma(i, j);
      }
    }
    radial(c) = er.dot(E * er);
    circumferential(c) = ec.dot(E * ec);
    longitudinal(c) = axis.dot(E * axis);
    fibreStrain(c) = a.dot(E * a);
    fibreStress(c) = a.dot(sigma * a);
    if (along)
    {
      (*along)(c) = user.dot(E * user);
    }

    const int label = output->GetRegionLabel(c);
    Matrix3   Q;
    Q.col(0) = er;
    Q.col(1) = ec;
    Q.col(2) = axis;
    const Matrix3 local = Q.transpose() * (m_AverageDeformationGradient ? F : E) * Q;
    for (Sum * sum : { &sums[label], &all })
    {
      sum->Local += volume * local;
      if (fibreNorm > 0.0)
      {
        sum->Fibre += m_AverageDeformationGradient ? 0.0 : volume * fibreStrain(c);
        sum->FibreVolume += volume;
      }
    }
    if (fibreNorm > 0.0 && m_AverageDeformationGradient)
    {
      localFibres.push_back({ label, volume, Q.transpose() * a });
    }
    for (StrainMeans * m : { &m_SegmentMeans[label], &m_GlobalMeans })
    {
      m->Volume += volume;
      ++m->Tetrahedra;
    }
  }
  // Each segment's strain in its local frame: the mean, or the strain of the mean deformation.
  const auto strainOf = [this](const StrainMeans & m, const Sum & sum) {
    const Matrix3 mean = sum.Local / m.Volume;
    return m_AverageDeformationGradient ? Matrix3(0.5 * (mean.transpose() * mean - Matrix3::Identity())) : mean;
  };
  std::map<int, Matrix3> segmentStrain;
  for (const auto & s : m_SegmentMeans)
  {
    segmentStrain[s.first] = strainOf(s.second, sums[s.first]);
  }
  const Matrix3 globalStrain = strainOf(m_GlobalMeans, all);
  for (const auto & f : localFibres) // AverageDeformationGradient: a^T E a with the segment's strain
  {
    sums[f.Segment].Fibre += f.Volume * f.Direction.dot(segmentStrain[f.Segment] * f.Direction);
    all.Fibre += f.Volume * f.Direction.dot(globalStrain * f.Direction);
  }
  const auto finish = [](StrainMeans & m, const Matrix3 & strainOfSegment, const Sum & sum) {
    m.Radial = strainOfSegment(0, 0);
    m.Circumferential = strainOfSegment(1, 1);
    m.Longitudinal = strainOfSegment(2, 2);
    m.Fibre = sum.FibreVolume > 0.0 ? sum.Fibre / sum.FibreVolume : 0.0;
  };
  for (auto & s : m_SegmentMeans)
  {
    finish(s.second, segmentStrain[s.first], sums[s.first]);
  }
  finish(m_GlobalMeans, globalStrain, all);
}

void
MyocardialStrainFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Materials: " << m_Materials.size() << std::endl;
  os << indent << "Direction: " << m_Direction << std::endl;
  os << indent << "AverageDeformationGradient: " << m_AverageDeformationGradient << std::endl;
  os << indent << "Segments: " << m_SegmentMeans.size() << std::endl;
}
} // namespace itk
