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
#include "dbmTestHelpers.h"
#include "itkPointSetTransformEstimation.h"

#include "vnl/algo/vnl_amoeba.h"
#include "vnl/vnl_cost_function.h"

#include <gtest/gtest.h>

#include <random>

namespace
{
using Estimation = itk::PointSetTransformEstimation;
using Vector3 = Estimation::Vector3;
using Matrix3 = Estimation::Matrix3;
using Criterion = Estimation::CriterionType;

struct Pairs
{
  std::vector<Vector3> m, d;
  std::vector<double>  w;
};

Matrix3
RandomRotation(std::mt19937 & rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond               q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// Points e_i spread over an ellipsoidal cloud; m = e + noise, d = A e + t + noise (the paper's model).
Pairs
MakePairs(const Matrix3 & A, const Vector3 & t, unsigned int count, double sigma, unsigned int seed,
          bool weighted = false)
{
  std::mt19937                           rng(seed);
  std::normal_distribution<double>       n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  Pairs                                  p;
  for (unsigned int i = 0; i < count; ++i)
  {
    const Vector3 e(20.0 * n(rng), 15.0 * n(rng), 30.0 * n(rng));
    p.m.push_back(e + sigma * Vector3(n(rng), n(rng), n(rng)));
    p.d.push_back(A * e + t + sigma * Vector3(n(rng), n(rng), n(rng)));
    p.w.push_back(weighted ? u(rng) : 1.0);
  }
  return p;
}

class SymmetricCost : public vnl_cost_function
{
public:
  explicit SymmetricCost(const Pairs & p)
    : vnl_cost_function(12)
    , m_Pairs(p)
  {}
  static Estimation::Result
  Unpack(const vnl_vector<double> & x)
  {
    Estimation::Result r;
    for (unsigned int i = 0; i < 9; ++i)
      r.A(i / 3, i % 3) = x[i];
    for (unsigned int i = 0; i < 3; ++i)
      r.t(i) = x[9 + i];
    return r;
  }
  double
  f(const vnl_vector<double> & x) override
  {
    return Estimation::SymmetricCriterion(Unpack(x), m_Pairs.m, m_Pairs.d, m_Pairs.w);
  }

private:
  const Pairs & m_Pairs;
};
} // namespace

TEST(PointSetTransformEstimation, ExactTransformsAreRecoveredWithoutNoise)
{
  std::mt19937  rng(1);
  const Matrix3 R = RandomRotation(rng);
  const Vector3 t(3.0, -7.0, 12.0);
  Matrix3       A = R * Eigen::Vector3d(1.2, 0.8, 1.05).asDiagonal() * RandomRotation(rng);
  const auto    rigid = MakePairs(R, t, 50, 0.0, 2);
  const auto    similar = MakePairs(1.3 * R, t, 50, 0.0, 3, true);
  const auto    affine = MakePairs(A, t, 50, 0.0, 4, true);
  auto          r = Estimation::Rigid(rigid.m, rigid.d, rigid.w);
  EXPECT_LT((r.A - R).norm(), 1e-10);
  EXPECT_LT((r.t - t).norm(), 1e-9);
  for (const auto criterion : { Criterion::LeastSquares, Criterion::Symmetric })
  {
    r = Estimation::Similarity(similar.m, similar.d, similar.w, criterion);
    EXPECT_LT((r.A - 1.3 * R).norm(), 1e-10);
    EXPECT_LT((r.t - t).norm(), 1e-9);
    r = Estimation::Affine(affine.m, affine.d, affine.w, criterion);
    EXPECT_LT((r.A - A).norm(), 1e-9);
    EXPECT_LT((r.t - t).norm(), 1e-8);
  }
}

TEST(PointSetTransformEstimation, SymmetricAffineMinimisesTheCriterion)
{
  std::mt19937  rng(5);
  const Matrix3 A = 0.9 * RandomRotation(rng) * Eigen::Vector3d(1.1, 0.9, 1.0).asDiagonal();
  for (unsigned int seed = 0; seed < 5; ++seed)
  {
    const auto   p = MakePairs(A, Vector3(1, 2, 3), 60, 2.0, 10 + seed, seed % 2 == 1);
    const auto   best = Estimation::Affine(p.m, p.d, p.w, Criterion::Symmetric);
    const double c = Estimation::SymmetricCriterion(best, p.m, p.d, p.w);
    // Random perturbations of A and t never do better.
    std::normal_distribution<double> n(0.0, 1.0);
    for (int k = 0; k < 200; ++k)
    {
      auto other = best;
      for (unsigned int i = 0; i < 3; ++i)
      {
        for (unsigned int j = 0; j < 3; ++j)
          other.A(i, j) += 1e-3 * n(rng);
        other.t(i) += 1e-2 * n(rng);
      }
      EXPECT_GE(Estimation::SymmetricCriterion(other, p.m, p.d, p.w), c * (1 - 1e-12));
    }
    // A numerical minimiser (Nelder-Mead over the 12 parameters) started from least squares ends no lower.
    const auto         ls = Estimation::Affine(p.m, p.d, p.w, Criterion::LeastSquares);
    vnl_vector<double> x(12);
    for (unsigned int i = 0; i < 9; ++i)
      x[i] = ls.A(i / 3, i % 3);
    for (unsigned int i = 0; i < 3; ++i)
      x[9 + i] = ls.t(i);
    SymmetricCost cost(p);
    for (int restart = 0; restart < 4; ++restart)
    {
      vnl_amoeba amoeba(cost);
      amoeba.set_max_iterations(40000);
      amoeba.set_x_tolerance(1e-12);
      amoeba.set_f_tolerance(1e-15);
      amoeba.minimize(x);
    }
    const double numerical = cost.f(x);
    EXPECT_LE(c, numerical * (1 + 1e-9)) << "seed " << seed;
    EXPECT_NEAR(c, numerical, 1e-4 * c) << "seed " << seed;
    EXPECT_LT((SymmetricCost::Unpack(x).A - best.A).norm(), 1e-2) << "seed " << seed;
  }
}

TEST(PointSetTransformEstimation, SymmetricSimilarityScaleMatchesAOneDimensionalMinimisation)
{
  std::mt19937 rng(7);
  for (unsigned int seed = 0; seed < 5; ++seed)
  {
    const Matrix3 R = RandomRotation(rng);
    const auto    p = MakePairs(0.85 * R, Vector3(-4, 0, 9), 80, 3.0, 20 + seed);
    const auto    est = Estimation::Similarity(p.m, p.d, p.w, Criterion::Symmetric);
    const double  s = std::cbrt(est.A.determinant());
    const Matrix3 rotation = est.A / s;
    // C(s) = sum |s R m~ - d~|^2 / (1 + s^2) with R and the centroids fixed: golden-section search.
    Vector3 mbar = Vector3::Zero(), dbar = Vector3::Zero();
    for (size_t i = 0; i < p.m.size(); ++i)
    {
      mbar += p.m[i] / p.m.size();
      dbar += p.d[i] / p.d.size();
    }
    const auto C = [&](double scale) {
      double c = 0.0;
      for (size_t i = 0; i < p.m.size(); ++i)
        c += (scale * rotation * (p.m[i] - mbar) - (p.d[i] - dbar)).squaredNorm();
      return c / (1 + scale * scale);
    };
    double       a = 0.1, b = 10.0;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int k = 0; k < 200; ++k)
    {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      (C(x1) < C(x2) ? b : a) = C(x1) < C(x2) ? x2 : x1;
    }
    EXPECT_NEAR(s, 0.5 * (a + b), 1e-8) << "seed " << seed;
  }
}

TEST(PointSetTransformEstimation, LeastSquaresShrinksWithNoisyModelPointsSymmetricDoesNot)
{
  // Equal noise sigma on model and image points, true A = I: least squares is biased by the factor
  // var / (var + sigma^2) per axis (regression dilution), so det A_LS ~ prod_k v_k / (v_k + sigma^2); the
  // symmetric estimate is consistent. Cloud standard deviations 20, 15, 30; sigma = 8.
  const double sigma = 8.0;
  double       expected = 1.0;
  for (const double sd : { 20.0, 15.0, 30.0 })
    expected *= sd * sd / (sd * sd + sigma * sigma);
  double             ls = 0.0, sym = 0.0;
  const unsigned int seeds = 60;
  for (unsigned int seed = 0; seed < seeds; ++seed)
  {
    const auto p = MakePairs(Matrix3::Identity(), Vector3::Zero(), 400, sigma, 100 + seed);
    ls += Estimation::Affine(p.m, p.d, p.w, Criterion::LeastSquares).A.determinant() / seeds;
    sym += Estimation::Affine(p.m, p.d, p.w, Criterion::Symmetric).A.determinant() / seeds;
  }
  // expected = 0.725: least squares within 0.03 of it, symmetric within 0.03 of 1.
  EXPECT_NEAR(ls, expected, 0.03);
  EXPECT_NEAR(sym, 1.0, 0.03);
  EXPECT_LT(ls, sym - 0.2);
}

TEST(PointSetTransformEstimation, DegenerateMatchesAreReported)
{
  Pairs few = MakePairs(Matrix3::Identity(), Vector3::Zero(), 3, 0.0, 1);
  EXPECT_NE(dbm_test::ExceptionText([&] {
              Estimation::Affine(few.m, few.d, few.w, Criterion::Symmetric);
            }).find("only 3 matches"),
            std::string::npos);
  Pairs line;
  for (int i = 0; i < 10; ++i)
  {
    line.m.emplace_back(i, 2.0 * i, -i);
    line.d.emplace_back(i + 1.0, 2.0 * i, -i);
  }
  EXPECT_NE(dbm_test::ExceptionText([&] {
              Estimation::Affine(line.m, line.d, line.w, Criterion::LeastSquares);
            }).find("collinear"),
            std::string::npos);
  // Uncorrelated, isotropic clouds: the 6x6 scatter is 4 I, all eigenvalues equal (lambda3 = lambda4).
  Pairs         flat;
  const Vector3 e[3] = { Vector3::UnitX(), Vector3::UnitY(), Vector3::UnitZ() };
  for (unsigned int k = 0; k < 3; ++k)
    for (const double sm : { 1.0, -1.0 })
      for (const double sd : { 1.0, -1.0 })
      {
        flat.m.push_back(sm * e[k]);
        flat.d.push_back(sd * e[(k + 1) % 3]);
      }
  EXPECT_NE(dbm_test::ExceptionText([&] {
              Estimation::Affine(flat.m, flat.d, flat.w, Criterion::Symmetric);
            }).find("lambda3 = lambda4"),
            std::string::npos);
  // Model points thin along z and image points exactly uncorrelated with them along z (quadruples with
  // m_z = +-a, d_z = +-b): an eigenvector of the three smallest eigenvalues is [e_z; 0], so U2 is singular
  // and no finite affine minimises the criterion.
  Pairs                            thin;
  std::mt19937                     rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 50; ++i)
  {
    const double x = 10 * n(rng), y = 10 * n(rng);
    for (const double a : { 0.5, -0.5 })
      for (const double b : { 10.0, -10.0 })
      {
        thin.m.emplace_back(x, y, a);
        thin.d.emplace_back(x, y, b);
      }
  }
  EXPECT_NE(dbm_test::ExceptionText([&] {
              Estimation::Affine(thin.m, thin.d, thin.w, Criterion::Symmetric);
            }).find("U2 is singular"),
            std::string::npos);
}

TEST(PointSetTransformEstimation, IncrementalLeastSquaresIcpCollapses)
{
  // The collapse of section 3.2: an ICP loop that composes each iteration's estimate with the current
  // transform, where matching noise acts as noise on the model side (m = e + eps, d = T e + nu with eps, nu
  // ~ N(0, sigma^2), drawn afresh at each matching). Least squares multiplies the scale by the dilution
  // factor var / (var + sigma^2) at every iteration and drives det(A) to 0; the symmetric criterion keeps it
  // at the true value (1).
  std::mt19937                     rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vector3>             e;
  for (int i = 0; i < 300; ++i)
    e.emplace_back(20.0 * n(rng), 15.0 * n(rng), 30.0 * n(rng));
  const double sigma = 8.0;
  for (const auto criterion : { Criterion::LeastSquares, Criterion::Symmetric })
  {
    Estimation::Result T; // current model -> image transform
    for (int iteration = 0; iteration < 30; ++iteration)
    {
      std::vector<Vector3> m, d;
      for (const auto & p : e)
      {
        // The current model point of e (moved by T), matched with noise on both sides to the true point.
        m.push_back(T.A * p + T.t + sigma * Vector3(n(rng), n(rng), n(rng)));
        d.push_back(p + sigma * Vector3(n(rng), n(rng), n(rng)));
      }
      const auto step = Estimation::Affine(m, d, {}, criterion);
      T.A = step.A * T.A;
      T.t = step.A * T.t + step.t;
    }
    const double det = T.A.determinant();
    if (criterion == Criterion::LeastSquares)
    {
      EXPECT_LT(det, 1e-3) << "least squares after 30 iterations";
    }
    else
    {
      EXPECT_NEAR(det, 1.0, 0.25) << "symmetric after 30 iterations";
    }
  }
}
