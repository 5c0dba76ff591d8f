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
#ifndef itkPointSetTransformEstimation_h
#define itkPointSetTransformEstimation_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkMacro.h"
#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <cmath>
#include <ostream>
#include <vector>

namespace itk
{
/** \class PointSetTransformEstimationEnums
 * \brief The enumerations of PointSetTransformEstimation, outside the class template so that they print by name.
 * \ingroup DeformableBiomechanicalModels
 */
class PointSetTransformEstimationEnums
{
public:
  enum class Criterion
  {
    LeastSquares,
    Symmetric
  };
};
/** Prints the enumerator as itk::PointSetTransformEstimationEnums::Criterion::Name (as ITK prints its enumerations). */
extern DeformableBiomechanicalModels_EXPORT std::ostream &
operator<<(std::ostream & out, const PointSetTransformEstimationEnums::Criterion value);

/** \class PointSetTransformEstimation
 * \brief Closed-form estimation of the transform x -> A x + t that maps matched model points m_i onto image
 * points d_i (weights w_i): the estimators of the ICP loop of Sermesant et al. 2003, section 3.2.
 *
 * - Rigid: weighted Procrustes (Kabsch, with the reflection corrected).
 * - Similarity A = s R: R from Procrustes; s by least squares, s = sum d~^T R m~ / sum |m~|^2, or by the
 *   symmetric criterion below restricted to similarities, s = ((Sd - Sm) + sqrt((Sd - Sm)^2 + 4 K^2)) / (2K)
 *   with K = sum d~^T R m~, Sm = sum |m~|^2, Sd = sum |d~|^2 (centred, weighted coordinates).
 * - Affine: least squares, A = (sum d~ m~^T)(sum m~ m~^T)^-1, or the symmetric criterion
 *   C(A, t) = sum r_i^T (I + A A^T)^-1 r_i, r_i = A m_i + t - d_i (the residual covariance when model and image
 *   points are equally noisy; Pennec 2003), minimised in closed form: the eigenvectors of the three smallest
 *   eigenvalues of the 6x6 scatter of eta_i = [m~_i; d~_i] form [U1; U2], A = -U2^-T U1^T, t = dbar - A mbar.
 *   It exists iff U2 is invertible and is unique iff lambda3 < lambda4.
 * Least squares shrinks A towards zero when the model points are noisy (its determinant is biased low and, in
 * an ICP loop, can collapse to a singular transform); the symmetric criterion does not.
 *
 * Degenerate input is an itk::ExceptionObject that says why: fewer than 4 matches (3 for rigid), collinear or
 * coplanar model points where an affine is asked, a singular U2, equal lambda3 and lambda4.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class PointSetTransformEstimation
{
public:
  using Vector3 = Eigen::Vector3d;
  using Matrix3 = Eigen::Matrix3d;

  struct Result
  {
    Matrix3 A{ Matrix3::Identity() };
    Vector3 t{ Vector3::Zero() };
  };

  using CriterionType = PointSetTransformEstimationEnums::Criterion;

  static Result
  Rigid(const std::vector<Vector3> & m, const std::vector<Vector3> & d, const std::vector<double> & w)
  {
    Centred c(m, d, w, 3);
    Result  r;
    r.A = c.Rotation();
    r.t = c.dbar - r.A * c.mbar;
    return r;
  }

  static Result
  Similarity(const std::vector<Vector3> & m, const std::vector<Vector3> & d, const std::vector<double> & w,
             CriterionType criterion)
  {
    Centred       c(m, d, w, 3);
    const Matrix3 R = c.Rotation();
    double        K = 0.0, Sm = 0.0, Sd = 0.0;
    for (size_t i = 0; i < c.mt.size(); ++i)
    {
      K += c.w[i] * c.dt[i].dot(R * c.mt[i]);
      Sm += c.w[i] * c.mt[i].squaredNorm();
      Sd += c.w[i] * c.dt[i].squaredNorm();
    }
    if (!(Sm > 0.0))
    {
      itkGenericExceptionMacro("similarity: the model points coincide (zero spread)");
    }
    double s;
    if (criterion == CriterionType::LeastSquares)
    {
      s = K / Sm;
    }
    else
    {
      if (!(K > 0.0))
      {
        itkGenericExceptionMacro("similarity: the matched points are not positively correlated (K = " << K << ")");
      }
      s = ((Sd - Sm) + std::sqrt((Sd - Sm) * (Sd - Sm) + 4.0 * K * K)) / (2.0 * K);
    }
    Result r;
    r.A = s * R;
    r.t = c.dbar - r.A * c.mbar;
    return r;
  }

  static Result
  Affine(const std::vector<Vector3> & m, const std::vector<Vector3> & d, const std::vector<double> & w,
         CriterionType criterion)
  {
    Centred c(m, d, w, 4);
    Matrix3 mm = Matrix3::Zero(), dm = Matrix3::Zero(), dd = Matrix3::Zero();
    for (size_t i = 0; i < c.mt.size(); ++i)
    {
      mm += c.w[i] * c.mt[i] * c.mt[i].transpose();
      dm += c.w[i] * c.dt[i] * c.mt[i].transpose();
      dd += c.w[i] * c.dt[i] * c.dt[i].transpose();
    }
    // Collinear or coplanar model points leave the affine undetermined.
    Eigen::SelfAdjointEigenSolver<Matrix3> spread(mm);
    if (!(spread.eigenvalues()(0) > 1e-10 * spread.eigenvalues()(2)))
    {
      itkGenericExceptionMacro("affine: the model points are collinear or coplanar (scatter eigenvalues "
                               << spread.eigenvalues().transpose() << ")");
    }
    Result r;
    if (criterion == CriterionType::LeastSquares)
    {
      r.A = dm * mm.inverse();
    }
    else
    {
      Eigen::Matrix<double, 6, 6> S;
      S.topLeftCorner<3, 3>() = mm;
      S.topRightCorner<3, 3>() = dm.transpose();
      S.bottomLeftCorner<3, 3>() = dm;
      S.bottomRightCorner<3, 3>() = dd;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(S);
      const auto &                                               lambda = eigen.eigenvalues(); // ascending
      if (!(lambda(3) - lambda(2) > 1e-12 * std::max(1.0, std::abs(lambda(5)))))
      {
        itkGenericExceptionMacro("symmetric affine: lambda3 = lambda4 = " << lambda(2)
                                                                          << ", the minimiser is not unique");
      }
      const Eigen::Matrix<double, 6, 3> U = eigen.eigenvectors().leftCols<3>();
      const Matrix3                     U1 = U.topRows<3>();
      const Matrix3                     U2 = U.bottomRows<3>();
      const double                      det = U2.determinant();
      if (!(std::abs(det) > 1e-12))
      {
        itkGenericExceptionMacro("symmetric affine: U2 is singular (det " << det << "), no finite minimiser");
      }
      r.A = -U2.transpose().inverse() * U1.transpose();
    }
    r.t = c.dbar - r.A * c.mbar;
    return r;
  }

  /** C(A, t) = sum w_i r_i^T (I + A A^T)^-1 r_i. */
  static double
  SymmetricCriterion(const Result & r, const std::vector<Vector3> & m, const std::vector<Vector3> & d,
                     const std::vector<double> & w)
  {
    const Matrix3 inverse = (Matrix3::Identity() + r.A * r.A.transpose()).inverse();
    double        c = 0.0;
    for (size_t i = 0; i < m.size(); ++i)
    {
      const Vector3 res = r.A * m[i] + r.t - d[i];
      c += (w.empty() ? 1.0 : w[i]) * res.dot(inverse * res);
    }
    return c;
  }

private:
  // Weighted centroids and centred coordinates, with the count checks shared by the estimators.
  struct Centred
  {
    Vector3              mbar{ Vector3::Zero() }, dbar{ Vector3::Zero() };
    std::vector<Vector3> mt, dt;
    std::vector<double>  w;
    Centred(const std::vector<Vector3> & m, const std::vector<Vector3> & d, const std::vector<double> & weights,
            size_t minimum)
    {
      if (m.size() != d.size() || (!weights.empty() && weights.size() != m.size()))
      {
        itkGenericExceptionMacro("mismatched inputs: " << m.size() << " model points, " << d.size() << " image points, "
                                                       << weights.size() << " weights");
      }
      if (m.size() < minimum)
      {
        itkGenericExceptionMacro("only " << m.size() << " matches; at least " << minimum << " are needed");
      }
      w = weights.empty() ? std::vector<double>(m.size(), 1.0) : weights;
      double total = 0.0;
      for (size_t i = 0; i < m.size(); ++i)
      {
        total += w[i];
        mbar += w[i] * m[i];
        dbar += w[i] * d[i];
      }
      if (!(total > 0.0))
      {
        itkGenericExceptionMacro("the match weights sum to " << total);
      }
      mbar /= total;
      dbar /= total;
      for (size_t i = 0; i < m.size(); ++i)
      {
        mt.push_back(m[i] - mbar);
        dt.push_back(d[i] - dbar);
      }
    }
    // Weighted Procrustes rotation taking m~ onto d~ (a proper rotation).
    Matrix3
    Rotation() const
    {
      Matrix3 H = Matrix3::Zero();
      for (size_t i = 0; i < mt.size(); ++i)
      {
        H += w[i] * mt[i] * dt[i].transpose();
      }
      Eigen::JacobiSVD<Matrix3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Matrix3                   D = Matrix3::Identity();
      D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
      return svd.matrixV() * D * svd.matrixU().transpose();
    }
  };
};
} // namespace itk

#endif
