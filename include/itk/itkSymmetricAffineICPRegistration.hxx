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
#ifndef itkSymmetricAffineICPRegistration_hxx
#define itkSymmetricAffineICPRegistration_hxx

#include "itkSymmetricAffineICPRegistration.h"

#include "itkTetrahedralMeshTopology.h"

#include <algorithm>
#include <cmath>

namespace itk
{
template <typename TImage>
SymmetricAffineICPRegistration<TImage>::SymmetricAffineICPRegistration()
  : m_BoundarySearch(SearchType::New())
{
  this->AddOptionalInputName("InitialTransform");
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
  m_BasePlanePoint.Fill(0.0);
  m_BasePlaneNormal.Fill(0.0);
  m_BasePlaneNormal[2] = 1.0;
  m_ApexPlanePoint.Fill(0.0);
  m_ApexPlaneNormal.Fill(0.0);
  m_ApexPlaneNormal[2] = 1.0;
}

template <typename TImage>
DataObject::Pointer
SymmetricAffineICPRegistration<TImage>::MakeOutput(DataObjectPointerArraySizeType idx)
{
  if (idx == 1)
  {
    auto decorated = DecoratedTransformType::New();
    decorated->Set(TransformType::New());
    return decorated.GetPointer();
  }
  return Superclass::MakeOutput(idx);
}

template <typename TImage>
auto
SymmetricAffineICPRegistration<TImage>::GetTransformOutput() const -> const DecoratedTransformType *
{
  return dynamic_cast<const DecoratedTransformType *>(this->ProcessObject::GetOutput(1));
}

template <typename TImage>
void
SymmetricAffineICPRegistration<TImage>::SetBasePlane(const Point<double, 3> & point, const Vector<double, 3> & normal)
{
  m_BasePlaneNormal = this->CheckedUnitNormal("base", point, normal);
  m_BasePlanePoint = point;
  m_HasBasePlane = true;
  this->Modified();
}

template <typename TImage>
void
SymmetricAffineICPRegistration<TImage>::SetApexPlane(const Point<double, 3> & point, const Vector<double, 3> & normal)
{
  m_ApexPlaneNormal = this->CheckedUnitNormal("apex", point, normal);
  m_ApexPlanePoint = point;
  m_HasApexPlane = true;
  this->Modified();
}

namespace SymmetricAffineICPRegistrationDetail
{
// x -> A x + t as an itk::AffineTransform.
inline AffineTransform<double, 3>::Pointer
ToTransform(const Eigen::Matrix3d & A, const Eigen::Vector3d & t)
{
  auto                                         transform = AffineTransform<double, 3>::New();
  AffineTransform<double, 3>::MatrixType       matrix;
  AffineTransform<double, 3>::OutputVectorType offset;
  for (unsigned int i = 0; i < 3; ++i)
  {
    for (unsigned int j = 0; j < 3; ++j)
    {
      matrix(i, j) = A(i, j);
    }
    offset[i] = t(i);
  }
  transform->SetMatrix(matrix);
  transform->SetOffset(offset);
  return transform;
}
} // namespace SymmetricAffineICPRegistrationDetail

template <typename TImage>
auto
SymmetricAffineICPRegistration<TImage>::ComputeAxisAlignment(const ModelType * model, const Point<double, 3> & centre,
                                                             const Vector<double, 3> & axis) ->
  typename TransformType::Pointer
{
  using Vector3 = Eigen::Vector3d;
  const auto positions = TetrahedralMeshTopology::GetPositions(model);
  if (positions.empty() || !(axis.GetNorm() > 0.0))
  {
    itkGenericExceptionMacro("axis alignment needs a model with vertices and a non-zero axis");
  }
  Vector3 mean = Vector3::Zero(), baseMean = Vector3::Zero();
  double  bases = 0.0;
  for (IdentifierType v = 0; v < positions.size(); ++v)
  {
    const Vector3 p(positions[v][0], positions[v][1], positions[v][2]);
    mean += p;
    if (model->GetSurfaceTag(v) & static_cast<int>(SurfaceTagFlag::Base))
    {
      baseMean += p;
      bases += 1.0;
    }
  }
  mean /= static_cast<double>(positions.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto & q : positions)
  {
    const Vector3 d = Vector3(q[0], q[1], q[2]) - mean;
    scatter += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Vector3                                        from = eigen.eigenvectors().col(2);
  if (bases > 0.0 && from.dot(baseMean / bases - mean) < 0.0)
  {
    from = -from; // apex to base
  }
  Vector3 to(axis[0], axis[1], axis[2]);
  to.normalize();
  // Smallest rotation taking from onto to.
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
  return SymmetricAffineICPRegistrationDetail::ToTransform(R, Vector3(centre[0], centre[1], centre[2]) - R * mean);
}

template <typename TImage>
void
SymmetricAffineICPRegistration<TImage>::GenerateData()
{
  using Estimation = PointSetTransformEstimation;
  using Vector3 = Estimation::Vector3;
  const ModelType * input = this->GetInput();
  const ImageType * image = this->GetImage();
  if (input == nullptr || image == nullptr)
  {
    itkExceptionMacro("a model (input 0) and an image are needed");
  }
  input->CheckTetrahedra();
  const TetrahedralMeshTopology topology(input);
  if (topology.GetSurfaceVertices().size() < 4)
  {
    itkExceptionMacro("the model has " << topology.GetSurfaceVertices().size()
                                       << " surface vertices; at least 4 needed");
  }
  const auto original = TetrahedralMeshTopology::GetPositions(input);
  const auto target = m_BoundarySearch->Bind(image, input, topology);
  // The search runs on this filter's threader, with its number of work units.
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  const auto & surface = target.SurfaceVertices;

  Estimation::Result current;
  if (const TransformType * initial = this->GetInitialTransform())
  {
    for (unsigned int i = 0; i < 3; ++i)
    {
      for (unsigned int j = 0; j < 3; ++j)
      {
        current.A(i, j) = initial->GetMatrix()(i, j);
      }
      current.t(i) = initial->GetOffset()[i];
    }
  }
  const auto apply = [&original](const Estimation::Result & r) {
    std::vector<ModelType::PointType> moved(original.size());
    for (SizeValueType v = 0; v < original.size(); ++v)
    {
      const Vector3 p = r.A * Vector3(original[v][0], original[v][1], original[v][2]) + r.t;
      moved[v] = ModelType::PointType(p.data());
    }
    return moved;
  };
  std::vector<ModelType::PointType> positions = apply(current);
  m_TotalIterations = 0;
  m_ReachedIterationLimit = false;
  for (unsigned int stage = 0; stage <= static_cast<unsigned int>(m_FinalStage); ++stage)
  {
    m_CurrentStage = static_cast<StageType>(stage);
    for (m_CurrentIteration = 0; m_CurrentIteration < m_MaximumIterationsPerStage; ++m_CurrentIteration)
    {
      if (this->GetAbortGenerateData())
      {
        ProcessAborted e(__FILE__, __LINE__);
        e.SetDescription("SymmetricAffineICPRegistration aborted at stage " + std::to_string(stage) + ", iteration " +
                         std::to_string(m_CurrentIteration));
        throw e;
      }
      const auto normals = topology.ComputeVertexNormals(positions);
      const auto matches =
        m_BoundarySearch->Search(target, positions, normals, m_StageExtentScale[stage], this->GetMultiThreader());
      std::vector<Vector3> m, d;
      std::vector<double>  w;
      double               distance = 0.0;
      for (SizeValueType s = 0; s < surface.size(); ++s)
      {
        if (matches[s].Found)
        {
          const auto & p = original[surface[s]];
          m.emplace_back(p[0], p[1], p[2]);
          d.emplace_back(matches[s].Point[0], matches[s].Point[1], matches[s].Point[2]);
          w.push_back(matches[s].Weight);
          distance += std::abs(matches[s].Distance);
        }
      }
      // The planes as matches: each tagged vertex to its projection (the apex plane only pulls a vertex back).
      const auto planeMatches = [&](SurfaceTagFlag            tag,
                                    const Point<double, 3> &  point,
                                    const Vector<double, 3> & normal,
                                    double                    weight,
                                    bool                      oneSided) {
        for (IdentifierType v = 0; v < original.size(); ++v)
        {
          const auto & p = positions[v];
          const double height = (p - point) * normal;
          if ((input->GetSurfaceTag(v) & static_cast<int>(tag)) && (!oneSided || height < 0.0))
          {
            const auto q = p - normal * height;
            m.emplace_back(original[v][0], original[v][1], original[v][2]);
            d.emplace_back(q[0], q[1], q[2]);
            w.push_back(weight);
          }
        }
      };
      if (m_HasBasePlane)
      {
        planeMatches(SurfaceTagFlag::Base, m_BasePlanePoint, m_BasePlaneNormal, m_BasePlaneWeight, false);
      }
      if (m_HasApexPlane)
      {
        planeMatches(SurfaceTagFlag::EndocardiumLV, m_ApexPlanePoint, m_ApexPlaneNormal, m_ApexPlaneWeight, true);
      }
      m_NumberOfMatches = m.size();
      m_MeanMatchDistance = m.empty() ? 0.0 : distance / m.size();
      Estimation::Result next;
      try
      {
        if (stage == 0)
        {
          next = Estimation::Rigid(m, d, w);
        }
        else if (stage == 1)
        {
          next = Estimation::Similarity(m, d, w, m_Criterion);
        }
        else
        {
          next = Estimation::Affine(m, d, w, m_Criterion);
        }
      }
      catch (const ExceptionObject & e)
      {
        // Keep the estimator's own sentence, without its "ITK ERROR: " prefix.
        std::string reason = e.GetDescription();
        const auto  prefix = reason.find("ITK ERROR: ");
        if (prefix == 0)
        {
          reason = reason.substr(11);
        }
        itkExceptionMacro("stage " << (stage == 0   ? "rigid"
                                       : stage == 1 ? "similarity"
                                                    : "affine")
                                   << ", iteration " << m_CurrentIteration << ": " << reason);
      }
      const double det = next.A.determinant();
      if (!(det > 1e-6) || !next.A.allFinite() || !next.t.allFinite())
      {
        itkExceptionMacro("stage " << (stage == 0   ? "rigid"
                                       : stage == 1 ? "similarity"
                                                    : "affine")
                                   << ", iteration " << m_CurrentIteration
                                   << ": the estimated transform collapses or inverts the model (det " << det << ")");
      }
      const auto moved = apply(next);
      double     change = 0.0;
      for (SizeValueType v = 0; v < moved.size(); ++v)
      {
        change = std::max(change, moved[v].EuclideanDistanceTo(positions[v]));
      }
      current = next;
      positions = moved;
      ++m_TotalIterations;
      // Progress by the iteration budget: a stage that converges early jumps to the next stage's start.
      this->UpdateProgress(static_cast<float>((stage + (m_CurrentIteration + 1.0) / m_MaximumIterationsPerStage) /
                                              (static_cast<double>(m_FinalStage) + 1.0)));
      this->InvokeEvent(IterationEvent());
      if (change < m_ConvergenceTolerance)
      {
        break;
      }
      if (m_CurrentIteration + 1 == m_MaximumIterationsPerStage)
      {
        m_ReachedIterationLimit = true;
      }
    }
  }
  this->UpdateProgress(1.0f);
  ModelType * output = this->GetOutput();
  output->DeepCopy(input);
  output->SetBufferedRegionToLargestPossibleRegion();
  for (SizeValueType v = 0; v < positions.size(); ++v)
  {
    output->SetPoint(v, positions[v]);
  }
  auto transform = SymmetricAffineICPRegistrationDetail::ToTransform(current.A, current.t);
  static_cast<DecoratedTransformType *>(this->ProcessObject::GetOutput(1))->Set(transform);
}

template <typename TImage>
ModifiedTimeType
SymmetricAffineICPRegistration<TImage>::GetMTime() const
{
  ModifiedTimeType t = Superclass::GetMTime();
  return std::max(t, m_BoundarySearch->GetMTime());
}

template <typename TImage>
LightObject::Pointer
SymmetricAffineICPRegistration<TImage>::InternalClone() const
{
  LightObject::Pointer created = Superclass::InternalClone();
  auto *               clone = dynamic_cast<Self *>(created.GetPointer());
  if (clone == nullptr)
  {
    itkExceptionMacro("the clone is not a " << this->GetNameOfClass());
  }
  clone->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  clone->m_BoundarySearch = m_BoundarySearch->Clone();
  clone->m_Criterion = m_Criterion;
  clone->m_FinalStage = m_FinalStage;
  clone->m_MaximumIterationsPerStage = m_MaximumIterationsPerStage;
  clone->m_ConvergenceTolerance = m_ConvergenceTolerance;
  clone->m_StageExtentScale = m_StageExtentScale;
  clone->m_HasBasePlane = m_HasBasePlane;
  clone->m_BasePlanePoint = m_BasePlanePoint;
  clone->m_BasePlaneNormal = m_BasePlaneNormal;
  clone->m_BasePlaneWeight = m_BasePlaneWeight;
  clone->m_HasApexPlane = m_HasApexPlane;
  clone->m_ApexPlanePoint = m_ApexPlanePoint;
  clone->m_ApexPlaneNormal = m_ApexPlaneNormal;
  clone->m_ApexPlaneWeight = m_ApexPlaneWeight;
  return created;
}

template <typename TImage>
void
SymmetricAffineICPRegistration<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Criterion: " << m_Criterion << std::endl;
  os << indent << "FinalStage: " << m_FinalStage << std::endl;
  os << indent << "MaximumIterationsPerStage: " << m_MaximumIterationsPerStage << std::endl;
  os << indent << "ConvergenceTolerance: " << m_ConvergenceTolerance << std::endl;
  os << indent << "BasePlane: " << (m_HasBasePlane ? "set" : "none") << " (point " << m_BasePlanePoint << ", normal "
     << m_BasePlaneNormal << ", weight " << m_BasePlaneWeight << ")" << std::endl;
  os << indent << "ApexPlane: " << (m_HasApexPlane ? "set" : "none") << " (point " << m_ApexPlanePoint << ", normal "
     << m_ApexPlaneNormal << ", weight " << m_ApexPlaneWeight << ")" << std::endl;
  os << indent << "InitialTransform: " << (this->GetInitialTransform() ? "set" : "none (identity)") << std::endl;
  os << indent << "StageExtentScale: " << m_StageExtentScale[0] << ", " << m_StageExtentScale[1] << ", "
     << m_StageExtentScale[2] << std::endl;
  os << indent << "Last run: " << m_TotalIterations << " iterations, " << m_NumberOfMatches << " matches at "
     << m_MeanMatchDistance << " mm" << (m_ReachedIterationLimit ? ", a stage at its iteration limit" : "")
     << std::endl;
  m_BoundarySearch->Print(os, indent.GetNextIndent());
}
} // namespace itk

#endif
