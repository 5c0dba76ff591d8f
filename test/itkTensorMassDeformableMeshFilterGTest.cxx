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
#include "dbmRegistrationHelpers.h"
#include "dbmTestHelpers.h"
#include "itkCommand.h"
#include "itkLeftVentricleModelSource.h"
#include "itkMeshToImageRasterizer.h"
#include "itkMyocardialStrainFilter.h"
#include "itkTensorMassDeformableMeshFilter.h"
#include "itkTetrahedronGeometry.h"
#include "itkStreamingImageFilter.h"
#include "itkVentricularFunction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace
{
using namespace dbm_registration;
using FilterType = itk::TensorMassDeformableMeshFilter<ImageType>;
using Vector3 = Eigen::Vector3d;
using Forces = FilterType::ForceContainerType;
const FilterType::ForceType NoForce(0.0);

struct Loaded
{
  itk::LeftVentricleModelSource::Pointer source;
  std::vector<itk::IdentifierType>       base;
  Forces                                 pressure;
};

// The generic model with its base fixed and a pressure p on the endocardium (consistent nodal loads).
Loaded
Load(double p)
{
  Loaded l;
  l.source = itk::LeftVentricleModelSource::New();
  l.source->SetNumberOfLongitudinalLayers(12);
  l.source->SetNumberOfCircumferentialSectors(16);
  l.source->SetNumberOfTransmuralLayers(2);
  l.source->Update();
  const ModelType *                  model = l.source->GetOutput();
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         x = itk::TetrahedralMeshTopology::GetPositions(model);
  l.pressure.assign(x.size(), NoForce);
  const int endo = static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV);
  for (const auto & tri : topology.GetBoundaryTriangles())
  {
    if ((model->GetSurfaceTag(tri[0]) & endo) && (model->GetSurfaceTag(tri[1]) & endo) &&
        (model->GetSurfaceTag(tri[2]) & endo))
    {
      Vector3 q[3];
      for (unsigned int k = 0; k < 3; ++k)
        q[k] = Vector3(x[tri[k]][0], x[tri[k]][1], x[tri[k]][2]);
      const Vector3 n2 = (q[1] - q[0]).cross(q[2] - q[0]);
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int d = 0; d < 3; ++d)
          l.pressure[tri[k]][d] -= p * n2[d] / 6.0;
    }
  }
  for (itk::IdentifierType v = 0; v < x.size(); ++v)
    if (model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::Base))
      l.base.push_back(v);
  return l;
}

FilterType::Pointer
Deform(const Loaded & l, FilterType::SolverModeType mode, bool preconditioning, double youngModulus, double forceScale)
{
  auto filter = FilterType::New();
  filter->SetInput(l.source->GetOutput());
  filter->SetFixedVertices(l.base);
  Forces forces = l.pressure;
  for (auto & f : forces)
    f *= forceScale;
  filter->SetExternalForces(forces);
  filter->SetMaterials({ FilterType::Material::Isotropic(youngModulus, 0.3) });
  filter->SetSolverMode(mode);
  filter->SetPreconditioning(preconditioning);
  filter->SetMaximumNumberOfIterations(200000);
  filter->SetConvergenceTolerance(1e-9);
  filter->Update();
  return filter;
}

// A 20 mm block of 2 x 2 x 2 cubes: its one inner vertex (the centre) and the others (its boundary).
struct Block
{
  ModelType::Pointer                Model;
  itk::IdentifierType               Centre{ 0 };
  std::vector<itk::IdentifierType>  Boundary;
  std::vector<ModelType::PointType> Rest;
};
Block
CentredBlock()
{
  Block b;
  b.Model = dbm_test::CubeBlock(2, 10.0, false);
  for (itk::IdentifierType v = 0; v < b.Model->GetNumberOfPoints(); ++v)
  {
    const auto p = b.Model->GetPoint(v);
    if (p[0] == 10.0 && p[1] == 10.0 && p[2] == 10.0)
      b.Centre = v;
    else
      b.Boundary.push_back(v);
  }
  b.Rest = itk::TetrahedralMeshTopology::GetPositions(b.Model);
  return b;
}

// The smallest ratio of a tetrahedron's volume in the model to its volume at the rest positions.
double
SmallestVolumeRatio(const ModelType * model, const std::vector<ModelType::PointType> & rest)
{
  double ratio = std::numeric_limits<double>::max();
  for (const auto & t : model->GetTetrahedra())
    ratio = std::min(ratio,
                     itk::TetrahedronGeometry::SignedVolume(
                       model->GetPoint(t[0]), model->GetPoint(t[1]), model->GetPoint(t[2]), model->GetPoint(t[3])) /
                       itk::TetrahedronGeometry::SignedVolume(rest[t[0]], rest[t[1]], rest[t[2]], rest[t[3]]));
  return ratio;
}

double
MaxDifference(const ModelType * a, const ModelType * b)
{
  double worst = 0.0;
  for (itk::IdentifierType v = 0; v < a->GetNumberOfPoints(); ++v)
    worst = std::max(worst, a->GetPoint(v).EuclideanDistanceTo(b->GetPoint(v)));
  return worst;
}
} // namespace

TEST(TensorMassDeformableMeshFilter, ExplicitSchemeConvergesToTheStaticSolution)
{
  const auto   l = Load(0.002);
  auto         exact = Deform(l, FilterType::SolverModeType::Static, true, 1.0, 1.0);
  auto         preconditioned = Deform(l, FilterType::SolverModeType::Explicit, true, 1.0, 1.0);
  auto         plain = Deform(l, FilterType::SolverModeType::Explicit, false, 1.0, 1.0);
  double       scale = 0.0;
  const auto & d = exact->GetOutput()->GetPointArray("Displacement");
  for (const double x : d.Values)
    scale = std::max(scale, std::abs(x));
  EXPECT_GT(scale, 0.1); // mm: a real deformation
  EXPECT_LT(MaxDifference(exact->GetOutput(), preconditioned->GetOutput()), 1e-4 * scale);
  EXPECT_LT(MaxDifference(exact->GetOutput(), plain->GetOutput()), 1e-4 * scale);
  std::cout << "max displacement " << scale << " mm; explicit iterations: preconditioned "
            << preconditioned->GetNumberOfIterations() << ", plain " << plain->GetNumberOfIterations() << std::endl;
}

TEST(TensorMassDeformableMeshFilter, QuenchAndWindowStopNearTheStaticSolutionAtAPracticalTolerance)
{
  // At the tolerance the fits use, a heavy damping stops while the smooth modes still crawl; a light damping with the
  // quench settles them. Both against the static solution (conjugate gradient), the independent reference.
  const auto   l = Load(0.002);
  auto         exact = Deform(l, FilterType::SolverModeType::Static, true, 1.0, 1.0);
  double       scale = 0.0;
  const auto & d = exact->GetOutput()->GetPointArray("Displacement");
  for (const double x : d.Values)
    scale = std::max(scale, std::abs(x));
  const auto run = [&](double damping, bool quench, unsigned int window) {
    auto filter = FilterType::New();
    filter->SetInput(l.source->GetOutput());
    filter->SetFixedVertices(l.base);
    filter->SetExternalForces(l.pressure);
    filter->SetDamping(damping);
    filter->SetVelocityQuench(quench);
    filter->SetConvergenceWindow(window);
    filter->SetMaximumNumberOfIterations(100000);
    filter->SetConvergenceTolerance(1e-4 * scale);
    filter->Update();
    EXPECT_FALSE(filter->GetReachedIterationLimit());
    std::cout << "damping " << damping << (quench ? ", quench" : "") << ", window " << window << ": "
              << filter->GetNumberOfIterations() << " steps, " << filter->GetNumberOfQuenches() << " quenched, error "
              << MaxDifference(exact->GetOutput(), filter->GetOutput()) / scale << " of the largest displacement"
              << std::endl;
    return std::make_pair(MaxDifference(exact->GetOutput(), filter->GetOutput()), filter->GetNumberOfQuenches());
  };
  const auto heavy = run(1.0, false, 1);
  const auto quenched = run(0.1, true, 1);
  const auto windowed = run(0.1, true, 10);
  EXPECT_EQ(heavy.second, 0u);
  EXPECT_GT(quenched.second, 0u);
  EXPECT_LT(quenched.first, 0.01 * scale);
  EXPECT_LT(windowed.first, 0.01 * scale);
  EXPECT_GT(heavy.first, 3.0 * quenched.first);
  // The window is a number of steps.
  auto filter = FilterType::New();
  filter->SetInput(l.source->GetOutput());
  filter->SetExternalForces(l.pressure);
  filter->SetConvergenceWindow(0);
  const std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("convergence window 0"), std::string::npos) << text;
}

TEST(TensorMassDeformableMeshFilter, StaticSolutionEqualsAnIndependentFiniteElementSolve)
{
  // The reference is built without the module's stiffness or solver: linear tetrahedra, K_e = V B^T D B with the
  // isotropic Voigt elasticity D, assembled into a sparse matrix, fixed vertices eliminated, and solved with
  // Eigen's sparse Cholesky (LDL^T).
  const double                E = 1.0, nu = 0.3;
  const auto                  l = Load(0.002);
  auto                        solved = Deform(l, FilterType::SolverModeType::Static, true, E, 1.0);
  const ModelType *           model = l.source->GetOutput();
  const auto                  x = itk::TetrahedralMeshTopology::GetPositions(model);
  const auto                  tets = model->GetTetrahedra();
  const double                lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Zero();
  D.topLeftCorner<3, 3>().setConstant(lambda);
  for (int i = 0; i < 3; ++i)
  {
    D(i, i) += 2 * mu;
    D(i + 3, i + 3) = mu;
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto & t : tets)
  {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k)
      p[k] = Eigen::Vector3d(x[t[k]][0], x[t[k]][1], x[t[k]][2]);
    Eigen::Matrix3d J;
    J << p[1] - p[0], p[2] - p[0], p[3] - p[0];
    const double          volume = std::abs(J.determinant()) / 6.0;
    const Eigen::Matrix3d G = J.inverse(); // row k: gradient of the shape function of vertex k + 1
    Eigen::Vector3d       g[4];
    for (int k = 1; k < 4; ++k)
      g[k] = G.row(k - 1).transpose();
    g[0] = -(g[1] + g[2] + g[3]);
    Eigen::Matrix<double, 6, 12> B = Eigen::Matrix<double, 6, 12>::Zero();
    for (int k = 0; k < 4; ++k)
    {
      B(0, 3 * k) = g[k].x();
      B(1, 3 * k + 1) = g[k].y();
      B(2, 3 * k + 2) = g[k].z();
      B(3, 3 * k) = g[k].y(); // engineering shear strains xy, yz, zx
      B(3, 3 * k + 1) = g[k].x();
      B(4, 3 * k + 1) = g[k].z();
      B(4, 3 * k + 2) = g[k].y();
      B(5, 3 * k) = g[k].z();
      B(5, 3 * k + 2) = g[k].x();
    }
    const Eigen::Matrix<double, 12, 12> Ke = volume * B.transpose() * D * B;
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b)
        entries.emplace_back(3 * t[a / 3] + a % 3, 3 * t[b / 3] + b % 3, Ke(a, b));
  }
  // Free degrees of freedom: all but the fixed (base) vertices'.
  std::vector<int>  freeIndex(3 * x.size(), -1);
  std::vector<char> fixed(x.size(), 0);
  for (const auto v : l.base)
    fixed[v] = 1;
  int unknowns = 0;
  for (itk::IdentifierType v = 0; v < x.size(); ++v)
    for (int d = 0; d < 3 && !fixed[v]; ++d)
      freeIndex[3 * v + d] = unknowns++;
  std::vector<Eigen::Triplet<double>> reduced;
  for (const auto & e : entries)
    if (freeIndex[e.row()] >= 0 && freeIndex[e.col()] >= 0)
      reduced.emplace_back(freeIndex[e.row()], freeIndex[e.col()], e.value());
  Eigen::SparseMatrix<double> K(unknowns, unknowns);
  K.setFromTriplets(reduced.begin(), reduced.end());
  Eigen::VectorXd f(unknowns);
  for (itk::IdentifierType v = 0; v < x.size(); ++v)
    for (int d = 0; d < 3; ++d)
      if (freeIndex[3 * v + d] >= 0)
        f(freeIndex[3 * v + d]) = l.pressure[v][d];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky(K);
  ASSERT_EQ(cholesky.info(), Eigen::Success);
  const Eigen::VectorXd u = cholesky.solve(f);
  const auto &          displacement = solved->GetOutput()->GetPointArray("Displacement");
  double                worst = 0.0, scale = u.cwiseAbs().maxCoeff();
  for (itk::IdentifierType v = 0; v < x.size(); ++v)
    for (int d = 0; d < 3; ++d)
    {
      const double reference = freeIndex[3 * v + d] >= 0 ? u(freeIndex[3 * v + d]) : 0.0;
      worst = std::max(worst, std::abs(displacement(v, d) - reference));
    }
  std::cout << "static solve against sparse Cholesky: max displacement " << scale << " mm, max difference " << worst
            << " mm over " << unknowns << " unknowns" << std::endl;
  EXPECT_GT(scale, 0.1);
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST(TensorMassDeformableMeshFilter, AbortStopsTheIterationsAndProgressRises)
{
  const auto l = Load(0.002);
  auto       filter = FilterType::New();
  filter->SetInput(l.source->GetOutput());
  filter->SetFixedVertices(l.base);
  filter->SetExternalForces(l.pressure);
  filter->SetMaximumNumberOfIterations(40);
  filter->SetConvergenceTolerance(0.0); // never converged: the loop runs to its end unless aborted
  const dbm_test::ProgressRecorder recorder(filter);
  const auto &                     progress = recorder.Values();
  auto                             abortAt = itk::CStyleCommand::New();
  abortAt->SetCallback([](itk::Object * caller, const itk::EventObject &, void *) {
    auto * f = static_cast<FilterType *>(caller);
    if (f->GetNumberOfIterations() == 10)
      f->AbortGenerateDataOn();
  });
  const unsigned long abortTag = filter->AddObserver(itk::IterationEvent(), abortAt);
  const std::string   where = dbm_test::ExceptionText<itk::ProcessAborted>([&] { filter->Update(); });
  EXPECT_NE(where.find("aborted at step 10"), std::string::npos) << where;
  EXPECT_EQ(filter->GetNumberOfIterations(), 10u);
  ASSERT_FALSE(progress.empty());
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_NEAR(progress.back(), 10.0f / 40.0f, 1e-6f);
  // Without the abort the next update runs the whole loop.
  filter->RemoveObserver(abortTag);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfIterations(), 40u);
  EXPECT_NEAR(progress.back(), 1.0f, 1e-6f);
}

TEST(TensorMassDeformableMeshFilter, PreconditioningMakesConvergenceIndependentOfStiffness)
{
  // The same deformation with a 100 times stiffer material (forces scaled alike). Preconditioned, the stable
  // step and the number of iterations do not change; without preconditioning the stable step is the Courant
  // limit, which shrinks as 1 / sqrt(E): 10 times here.
  const auto   l = Load(0.002);
  unsigned int iterations[2];
  double       step[2][2];
  for (const int pre : { 0, 1 })
    for (const int stiff : { 0, 1 })
    {
      const double E = stiff ? 100.0 : 1.0;
      auto         filter = Deform(l, FilterType::SolverModeType::Explicit, pre == 1, E, E);
      step[pre][stiff] = filter->GetStableTimeStep();
      if (pre == 1)
        iterations[stiff] = filter->GetNumberOfIterations();
    }
  std::cout << "stable step, E = 1 / 100: preconditioned " << step[1][0] << " / " << step[1][1] << ", plain "
            << step[0][0] << " / " << step[0][1] << "; preconditioned iterations " << iterations[0] << " / "
            << iterations[1] << std::endl;
  EXPECT_NEAR(step[1][1] / step[1][0], 1.0, 1e-6);
  EXPECT_NEAR(step[0][0] / step[0][1], 10.0, 0.5);
  // The exact bound of the plain scheme and the paper's Courant estimate l sqrt(rho / (lambda + 2 mu)) agree
  // to within the estimate's constant factor.
  auto plain = Deform(l, FilterType::SolverModeType::Explicit, false, 1.0, 1.0);
  EXPECT_GT(plain->GetStableTimeStep(), 0.2 * plain->GetCourantTimeStep());
  EXPECT_LT(plain->GetStableTimeStep(), 5.0 * plain->GetCourantTimeStep());
  EXPECT_LT(static_cast<double>(std::max(iterations[0], iterations[1])), 1.5 * std::min(iterations[0], iterations[1]));
}

namespace
{
// A phantom frame and the generic model registered to it (affine, from a pose 10 degrees and 5 mm off); Fit sets
// up a filter that fits that model to the frame with the modality's boundary criteria.
struct Registered
{
  SourceType::Pointer                    Frame;
  itk::LeftVentricleModelSource::Pointer Source;
  RegistrationType::Pointer              Registration;
  const itk::CardiacPhantom *            Phantom{ nullptr };
};
Registered
AfterTheAffine(Modality modality)
{
  Registered r;
  r.Frame = Frame(modality);
  r.Source = itk::LeftVentricleModelSource::New();
  r.Source->Update();
  r.Phantom = r.Frame->GetModifiablePhantom();
  r.Registration = Register(
    r.Source->GetOutput(), r.Frame->GetOutput(), modality, StartPose(r.Source->GetOutput(), r.Phantom, 10.0, 5.0, 1.0));
  return r;
}
FilterType::Pointer
Fit(const Registered & r, Modality modality, double poisson)
{
  auto filter = FilterType::New();
  filter->SetInput(r.Registration->GetOutput());
  filter->SetImage(r.Frame->GetOutput());
  filter->SetMaterials({ FilterType::Material::Isotropic(1.0, poisson) });
  Configure(filter->GetModifiableBoundarySearch(), modality, modality == Modality::SPECT ? 12.0 : 8.0);
  return filter;
}

// The fit with the analyzer's dynamics (CardiacMotionAnalyzer::Initialize), stopped at 400 steps.
FilterType::Pointer
FitWithTheAnalyzersDynamics(const Registered & r, Modality modality)
{
  auto filter = Fit(r, modality, 0.45);
  filter->SetExternalWeight(0.2);
  filter->SetDamping(0.1);
  filter->VelocityQuenchOn();
  filter->SetConvergenceWindow(10);
  filter->SetNumberOfRestShapeUpdates(2);
  filter->SetMaximumNumberOfIterations(400);
  return filter;
}
} // namespace

TEST(TensorMassDeformableMeshFilter, FitsThePhantomAfterTheAffineRegistration)
{
  for (const Modality modality : { Modality::BrightBlood, Modality::BlackBlood, Modality::SPECT })
  {
    const auto                  r = AfterTheAffine(modality);
    const itk::CardiacPhantom * phantom = r.Phantom;
    const auto &                frame = r.Frame;
    const auto &                registration = r.Registration;
    auto                        filter = Fit(r, modality, 0.3);
    filter->SetExternalWeight(0.03);
    filter->SetDamping(1.0);
    filter->SetMaximumNumberOfIterations(400);
    filter->SetConvergenceTolerance(1e-3);
    filter->Update();
    const double before = MeanSurfaceDistance(registration->GetOutput(), phantom, 0.0);
    const double after = MeanSurfaceDistance(filter->GetOutput(), phantom, 0.0);
    const double volume =
      itk::VentricularFunction::CavityVolume(filter->GetOutput(), itk::TetrahedralMeshTopology(filter->GetOutput()));
    const double exact = phantom->GetCavityVolume(0.0);
    std::cout << "modality " << static_cast<int>(modality) << ": mean surface distance " << before
              << " mm after the affine, " << after << " mm after " << filter->GetNumberOfIterations()
              << " steps; cavity " << volume / 1000 << " mL (exact " << exact / 1000 << ")" << std::endl;
    EXPECT_LT(after, frame->GetSpacing()[0]);
    EXPECT_NEAR(volume / exact, 1.0, 0.05);
  }
}

// The match flip damping slows only the vertices whose match jumps across them, and leaves the fit as near the true
// surfaces: on the phantom frames, stopped at 400 steps (flips count from step 200, once the extent is final), a few
// vertices are slowed, at most 1 % of the surface; a fit in which no match flips is the same to the last bit.
TEST(TensorMassDeformableMeshFilter, MatchFlipDampingSlowsOnlyTheVerticesWhoseMatchFlips)
{
  itk::SizeValueType slowed = 0;
  for (const Modality modality : { Modality::BrightBlood, Modality::BlackBlood, Modality::SPECT })
  {
    const auto          r = AfterTheAffine(modality);
    FilterType::Pointer fits[2];
    for (const bool damping : { false, true })
    {
      auto filter = FitWithTheAnalyzersDynamics(r, modality);
      filter->SetMatchFlipDamping(damping);
      filter->Update();
      fits[damping] = filter;
    }
    const auto   surface = itk::TetrahedralMeshTopology(r.Source->GetOutput()).GetSurfaceVertices().size();
    const double off = MeanSurfaceDistance(fits[0]->GetOutput(), r.Phantom, 0.0);
    const double on = MeanSurfaceDistance(fits[1]->GetOutput(), r.Phantom, 0.0);
    std::cout << "modality " << static_cast<int>(modality) << ": " << fits[1]->GetNumberOfMatchFlips()
              << " match flips at " << fits[1]->GetNumberOfVerticesSlowed() << " of " << surface
              << " surface vertices; mean surface distance " << off << " mm without, " << on << " mm with" << std::endl;
    EXPECT_EQ(fits[0]->GetNumberOfMatchFlips(), 0u);
    EXPECT_LE(fits[1]->GetNumberOfVerticesSlowed(), surface / 100);
    EXPECT_EQ(fits[1]->GetNumberOfMatchFlips() > 0, fits[1]->GetNumberOfVerticesSlowed() > 0);
    EXPECT_NEAR(on, off, 0.01);
    slowed += fits[1]->GetNumberOfVerticesSlowed();
    if (fits[1]->GetNumberOfMatchFlips() == 0)
    {
      for (itk::IdentifierType v = 0; v < fits[0]->GetOutput()->GetNumberOfPoints(); ++v)
      {
        ASSERT_EQ(fits[0]->GetOutput()->GetPoint(v), fits[1]->GetOutput()->GetPoint(v)) << "vertex " << v;
      }
    }
  }
  EXPECT_GT(slowed, 0u);
}

// Kept matches (MatchReuseDistance) leave the fit as near the true surfaces while fewer vertices are searched: on the
// phantom frames with the analyzer's dynamics, stopped at 400 steps (every vertex searched again from step 200, once
// the extent is final). Without the option every surface vertex is searched at every step.
TEST(TensorMassDeformableMeshFilter, MatchReuseKeepsTheFitAndSearchesFewerVertices)
{
  for (const Modality modality : { Modality::BrightBlood, Modality::BlackBlood, Modality::SPECT })
  {
    const auto          r = AfterTheAffine(modality);
    FilterType::Pointer fits[2];
    for (const bool reuse : { false, true })
    {
      auto filter = FitWithTheAnalyzersDynamics(r, modality);
      filter->SetMatchReuseDistance(reuse ? 0.05 : 0.0);
      filter->Update();
      fits[reuse] = filter;
    }
    const auto   surface = itk::TetrahedralMeshTopology(r.Source->GetOutput()).GetSurfaceVertices().size();
    const double off = MeanSurfaceDistance(fits[0]->GetOutput(), r.Phantom, 0.0);
    const double on = MeanSurfaceDistance(fits[1]->GetOutput(), r.Phantom, 0.0);
    const double share = static_cast<double>(fits[1]->GetNumberOfVertexSearches()) /
                         (static_cast<double>(fits[1]->GetNumberOfIterations()) * surface);
    std::cout << "modality " << static_cast<int>(modality) << ": " << fits[0]->GetNumberOfIterations()
              << " steps without, " << fits[1]->GetNumberOfIterations() << " with; vertex searches per step and "
              << "surface vertex " << share << ", " << fits[1]->GetNumberOfReusedMatches()
              << " matches kept; mean surface distance " << off << " mm without, " << on << " mm with" << std::endl;
    EXPECT_EQ(fits[0]->GetNumberOfVertexSearches(), fits[0]->GetNumberOfIterations() * surface);
    EXPECT_EQ(fits[0]->GetNumberOfReusedMatches(), 0u);
    EXPECT_GT(fits[1]->GetNumberOfReusedMatches(), 0u);
    EXPECT_LT(share, 0.75);
    EXPECT_NEAR(on, off, 0.02);
    if (modality == Modality::BrightBlood)
    {
      auto filter = Fit(r, modality, 0.45);
      for (const double bad : { -0.01, std::numeric_limits<double>::quiet_NaN() })
      {
        filter->SetMatchReuseDistance(bad);
        std::ostringstream expected;
        expected << "match reuse distance " << bad << " mm must be non-negative and finite";
        EXPECT_NE(dbm_test::ExceptionText([&] { filter->Update(); }).find(expected.str()), std::string::npos);
      }
    }
  }
}

TEST(TensorMassDeformableMeshFilter, RegionsThatDoNotSeeTheImageGetNoForce)
{
  auto frame = Frame(Modality::BrightBlood);
  auto source = itk::LeftVentricleModelSource::New();
  source->Update();
  auto              registration = Register(source->GetOutput(),
                               frame->GetOutput(),
                               Modality::BrightBlood,
                               StartPose(source->GetOutput(), frame->GetModifiablePhantom(), 0.0, 0.0, 1.0));
  const ModelType * model = registration->GetOutput();
  auto              filter = FilterType::New();
  filter->SetInput(model);
  filter->SetImage(frame->GetOutput());
  Configure(filter->GetModifiableBoundarySearch(), Modality::BrightBlood, 8.0);
  filter->SetMaximumNumberOfIterations(30);
  // Region 17 (the apex) does not see the image: its vertices move only through elasticity.
  filter->GetModifiableBoundarySearch()->SetRegionParameters(17, SearchType::RegionParameters{ 0.0, 1.0 });
  filter->Update();
  const auto & forces = filter->GetLastExternalForces();
  const auto   target =
    filter->GetModifiableBoundarySearch()->Bind(frame->GetOutput(), model, itk::TetrahedralMeshTopology(model));
  const auto & surface = target.SurfaceVertices;
  const auto & regions = target.VertexRegion;
  unsigned int apex = 0, pushed = 0;
  for (itk::SizeValueType s = 0; s < surface.size(); ++s)
  {
    if (regions[s] == 17)
    {
      EXPECT_EQ(forces[surface[s]].GetNorm(), 0.0);
      ++apex;
    }
    pushed += forces[surface[s]].GetNorm() > 0.0;
  }
  EXPECT_GT(apex, 0u);
  EXPECT_GT(pushed, 100u);
  // No region sees the image: nothing moves at all.
  for (int r = 0; r <= 17; ++r)
    filter->GetModifiableBoundarySearch()->SetRegionParameters(r, SearchType::RegionParameters{ 0.0, 1.0 });
  filter->Modified();
  filter->Update();
  EXPECT_EQ(MaxDifference(filter->GetOutput(), model), 0.0);
}


TEST(TensorMassDeformableMeshFilter, BadInputAndDivergenceGiveClearErrors)
{
  const auto l = Load(0.002);
  auto       filter = FilterType::New();
  filter->SetInput(l.source->GetOutput());
  filter->SetExternalForces(l.pressure);
  filter->SetTimeStep(100.0);
  std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("time step 100 exceeds the stable step"), std::string::npos) << text;
  filter->SetTimeStep(0.0);
  filter->SetSolverMode(FilterType::SolverModeType::Static);
  text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("needs fixed vertices"), std::string::npos) << text;
  // Forces far beyond what the material can take: a tetrahedron inverts, which is reported, not returned.
  filter->SetSolverMode(FilterType::SolverModeType::Explicit);
  Forces huge = l.pressure;
  for (auto & f : huge)
    f *= 1e5;
  filter->SetExternalForces(huge);
  filter->SetMaximumNumberOfIterations(2000);
  text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("diverged at step"), std::string::npos) << text;
  EXPECT_NE(text.find("inverted"), std::string::npos) << text;
  Forces notFinite = l.pressure;
  notFinite[7][1] = std::numeric_limits<double>::quiet_NaN();
  filter->SetExternalForces(notFinite);
  text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("external force on vertex 7 is not finite"), std::string::npos) << text;
  // A plain itk::Mesh where the model belongs is named with the class that got it.
  auto anyInput = dbm_test::AnyInput<FilterType>::New();
  anyInput->SetExternalForces(l.pressure);
  anyInput->SetAnyInput(itk::Mesh<double, 3>::New());
  text = dbm_test::ExceptionText([&] { anyInput->Update(); });
  EXPECT_NE(text.find("AnyInput's input model is an itk::Mesh, not an itk::BiomechanicalModel"), std::string::npos)
    << text;
  FilterType::VectorType notFiniteNormal(0.0);
  notFiniteNormal[0] = std::numeric_limits<double>::infinity();
  text = dbm_test::ExceptionText([&] { filter->SetBasePlane(ModelType::PointType(0.0), notFiniteNormal); });
  EXPECT_NE(text.find("normal [inf, 0, 0] must be finite, the normal non-zero"), std::string::npos) << text;
  auto noImage = FilterType::New();
  noImage->SetInput(l.source->GetOutput());
  text = dbm_test::ExceptionText([&] { noImage->Update(); });
  EXPECT_NE(text.find("an image (or fixed external forces) is needed"), std::string::npos) << text;
}

namespace
{
// A cube of half-width 15 mm (n^3 cells) centred at 0, all its surface tagged epicardium, in an image with a
// rising step at |x|_inf = edge (mm).
struct CubeInStep
{
  ModelType::Pointer model;
  ImageType::Pointer image;
};

CubeInStep
MakeCubeInStep(unsigned int n, double edge)
{
  CubeInStep c;
  c.model = dbm_test::CubeBlock(n, 30.0 / n, false, -15.0);
  const itk::TetrahedralMeshTopology topology(c.model);
  for (const auto v : topology.GetSurfaceVertices())
    c.model->SetSurfaceTag(v, static_cast<int>(itk::SurfaceTagFlag::Epicardium));
  c.image = ImageType::New();
  c.image->SetRegions(itk::Size<3>{ { 60, 60, 60 } });
  ImageType::PointType origin;
  origin.Fill(-29.5);
  c.image->SetOrigin(origin);
  c.image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(c.image, c.image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    ImageType::PointType p;
    c.image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const double r = std::max({ std::abs(p[0]), std::abs(p[1]), std::abs(p[2]) });
    it.Set(static_cast<float>(100.0 + 700.0 / (1.0 + std::exp(-(r - edge) / 0.7))));
  }
  return c;
}

void
ConfigureStep(FilterType * filter)
{
  SearchType::SurfaceParameters p;
  p.Extent = 6.0;
  p.GradientSign = +1;
  p.InsideMaximum = 450;
  p.GradientThreshold = 100;
  filter->GetModifiableBoundarySearch()->SetSurfaceParameters(Surface::Epicardium, p);
}

// Mean |distance| to the planes |x|_inf = edge of the vertices that start inside a face of the cube (their
// normals are axis-aligned; at edges and corners the profile runs diagonally).
double
FaceResidual(const ModelType * input, const ModelType * model, double edge)
{
  double       total = 0.0;
  unsigned int count = 0;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto q = input->GetPoint(v);
    int        onFace = 0, inside = 0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      onFace += std::abs(std::abs(q[d]) - 15.0) < 1e-9;
      inside += std::abs(q[d]) < 10.0;
    }
    if (onFace == 1 && inside == 2)
    {
      const auto p = model->GetPoint(v);
      total += std::abs(std::max({ std::abs(p[0]), std::abs(p[1]), std::abs(p[2]) }) - edge);
      ++count;
    }
  }
  return total / count;
}
} // namespace

TEST(TensorMassDeformableMeshFilter, RestShapeUpdatesCloseTheGapToTheBoundary)
{
  // The cube must grow by 3 mm on every side: the elastic energy of that dilation from the rest shape holds the
  // paper's fit short of the boundary; resetting the rest shape at convergence lets it reach the boundary.
  const auto cube = MakeCubeInStep(6, 18.0);
  double     residual[2];
  for (const unsigned int updates : { 0u, 6u })
  {
    auto filter = FilterType::New();
    filter->SetInput(cube.model);
    filter->SetImage(cube.image);
    ConfigureStep(filter);
    filter->SetExternalWeight(0.5);
    filter->SetDamping(1.0);
    filter->SetMaximumNumberOfIterations(5000);
    // A vertex or two at the cube's edges flip between two matches; the mean motion sees through them.
    filter->SetConvergenceTolerance(1e-3);
    filter->SetNumberOfRestShapeUpdates(updates);
    filter->Update();
    residual[updates ? 1 : 0] = FaceResidual(cube.model, filter->GetOutput(), 18.0);
    EXPECT_FALSE(filter->GetReachedIterationLimit());
    EXPECT_EQ(filter->GetRestShapeUpdatesDone(), updates);
    // The displacement stays relative to the original rest shape.
    const auto & d = filter->GetOutput()->GetPointArray("Displacement");
    for (itk::IdentifierType v = 0; v < cube.model->GetNumberOfPoints(); v += 37)
      for (unsigned int i = 0; i < 3; ++i)
        EXPECT_NEAR(d(v, i), filter->GetOutput()->GetPoint(v)[i] - cube.model->GetPoint(v)[i], 1e-12);
    std::cout << updates << " rest-shape updates: mean distance to the boundary " << residual[updates ? 1 : 0]
              << " mm after " << filter->GetNumberOfIterations() << " steps" << std::endl;
  }
  EXPECT_GT(residual[0], 0.5);
  EXPECT_LT(residual[1], 0.1 * residual[0]);
}

TEST(TensorMassDeformableMeshFilter, TheStableStepIncludesTheExternalSprings)
{
  // Preconditioned, a match is a spring of stiffness w: the stable step is 2 / sqrt(lambda_max + w), so even a
  // weight far above the stiffness converges without inverting anything.
  const auto cube = MakeCubeInStep(4, 17.0);
  double     step[2];
  for (const int heavy : { 0, 1 })
  {
    auto filter = FilterType::New();
    filter->SetInput(cube.model);
    filter->SetImage(cube.image);
    ConfigureStep(filter);
    filter->SetExternalWeight(heavy ? 20.0 : 0.0);
    filter->SetMaximumNumberOfIterations(2000);
    filter->SetDamping(2.0);
    filter->Update();
    step[heavy] = filter->GetStableTimeStep();
    if (heavy)
    {
      EXPECT_EQ(filter->GetNumberOfBacktrackedSteps(), 0u);
      EXPECT_LT(FaceResidual(cube.model, filter->GetOutput(), 17.0), 0.1);
    }
  }
  const double lambda = 4.0 / (step[0] * step[0]);
  EXPECT_NEAR(step[1], 2.0 / std::sqrt(lambda + 20.0), 1e-9);
}

TEST(TensorMassDeformableMeshFilter, BasePlaneHoldsTheBase)
{
  // With no other force, the base plane z = 22 moves the generic model (base at z = 30) down rigidly: every
  // base vertex ends on the plane and the apex 8 mm lower.
  auto source = itk::LeftVentricleModelSource::New();
  source->SetNumberOfLongitudinalLayers(12);
  source->SetNumberOfCircumferentialSectors(12);
  source->Update();
  const ModelType * model = source->GetOutput();
  auto              filter = FilterType::New();
  filter->SetInput(model);
  filter->SetExternalForces(Forces(model->GetNumberOfPoints(), NoForce));
  ModelType::PointType   point;
  itk::Vector<double, 3> normal;
  point.Fill(0.0);
  point[2] = 22.0;
  normal.Fill(0.0);
  normal[2] = -3.0; // normalised; the side does not matter
  filter->SetBasePlane(point, normal);
  // Only the base is pulled: the rigid mode's stiffness is small, so damp it near critically.
  filter->SetDamping(0.3);
  filter->SetMaximumNumberOfIterations(20000);
  filter->SetConvergenceTolerance(1e-8);
  filter->Update();
  double worst = 0.0;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    if (model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::Base))
      worst = std::max(worst, std::abs(filter->GetOutput()->GetPoint(v)[2] - 22.0));
    EXPECT_NEAR(filter->GetOutput()->GetPoint(v)[2] - model->GetPoint(v)[2], -8.0, 1e-3);
  }
  EXPECT_LT(worst, 1e-3) << filter->GetNumberOfIterations() << " steps, mean motion " << filter->GetLastMeanMotion();
  // A model without base vertices cannot be held.
  auto untagged = ModelType::New();
  untagged->DeepCopy(model);
  untagged->RemovePointArray(ModelType::SurfaceTagName);
  filter->SetInput(untagged);
  const std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("no vertex of the model is tagged Base"), std::string::npos) << text;
}

TEST(TensorMassDeformableMeshFilter, ApexPlaneBoundsTheCavityOnOneSide)
{
  // The generic model's cavity tip is its lowest EndocardiumLV vertex. With no other force, an apex plane 4 mm
  // above the tip lifts the model rigidly until no endocardial vertex is below it: by exactly 4 mm. A plane
  // below the tip exerts nothing: the model does not move at all.
  auto source = itk::LeftVentricleModelSource::New();
  source->SetNumberOfLongitudinalLayers(12);
  source->SetNumberOfCircumferentialSectors(12);
  source->Update();
  const ModelType * model = source->GetOutput();
  double            tip = 1e300;
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
    if (model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV))
      tip = std::min(tip, model->GetPoint(v)[2]);
  for (const double lift : { 4.0, -3.0 })
  {
    auto filter = FilterType::New();
    filter->SetInput(model);
    filter->SetExternalForces(Forces(model->GetNumberOfPoints(), NoForce));
    ModelType::PointType   point;
    itk::Vector<double, 3> normal(0.0);
    point.Fill(5.0); // any point of the plane
    point[2] = tip + lift;
    normal[2] = 2.0; // from apex to base; normalised
    filter->SetApexPlane(point, normal);
    EXPECT_TRUE(filter->GetHasApexPlane());
    filter->SetDamping(0.3);
    filter->SetMaximumNumberOfIterations(20000);
    filter->SetConvergenceTolerance(1e-6);
    filter->Update();
    // The pull fades as the tip nears the plane, so the lift is approached, not reached: within 0.03 mm (the
    // cap, pushed alone, also lags the rest of the model by as much). Nothing holds the rotation about the axis,
    // which the plane leaves free and which the mesh's small asymmetry starts: each vertex keeps its distance
    // to the axis instead of its position. An inactive plane moves nothing.
    const double expected = std::max(lift, 0.0), tolerance = lift > 0.0 ? 0.03 : 1e-12;
    double       lowest = 1e300;
    for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
    {
      const auto p = filter->GetOutput()->GetPoint(v);
      EXPECT_NEAR(p[2] - model->GetPoint(v)[2], expected, tolerance) << lift << " vertex " << v;
      const auto q = model->GetPoint(v);
      EXPECT_NEAR(std::hypot(p[0], p[1]), std::hypot(q[0], q[1]), tolerance) << lift << " vertex " << v;
      if (model->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV))
        lowest = std::min(lowest, p[2]);
    }
    EXPECT_NEAR(lowest, tip + expected, tolerance) << lift;
    EXPECT_FALSE(filter->GetReachedIterationLimit()) << filter->GetNumberOfIterations();
  }
  // A model without endocardial vertices cannot be bounded, and a refused plane names itself.
  auto filter = FilterType::New();
  auto untagged = ModelType::New();
  untagged->DeepCopy(model);
  untagged->RemovePointArray(ModelType::SurfaceTagName);
  filter->SetInput(untagged);
  filter->SetExternalForces(Forces(model->GetNumberOfPoints(), NoForce));
  ModelType::PointType below(0.0);
  below[2] = tip - 1.0;
  itk::Vector<double, 3> up(0.0);
  up[2] = 1.0;
  filter->SetApexPlane(below, up);
  std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("an apex plane is set but no vertex of the model is tagged EndocardiumLV"), std::string::npos)
    << text;
  filter->RemoveApexPlane();
  itk::Vector<double, 3> zero(0.0);
  text = dbm_test::ExceptionText([&] { filter->SetApexPlane(ModelType::PointType(0.0), zero); });
  EXPECT_NE(text.find("apex plane: point [0, 0, 0] and normal [0, 0, 0]"), std::string::npos) << text;
  EXPECT_FALSE(filter->GetHasApexPlane());
}

TEST(TensorMassDeformableMeshFilter, RunsExactlyWhenItsInputOrItsSearchChanged)
{
  // source -> fit -> strain (the fit as both the deformed and the reference model): a second Update of the
  // strain after only the strain changed must not run the fit or the source again (their outputs are buffered).
  auto source = itk::LeftVentricleModelSource::New();
  source->SetNumberOfLongitudinalLayers(6);
  source->SetNumberOfCircumferentialSectors(8);
  auto filter = FilterType::New();
  filter->SetInput(source->GetOutput());
  filter->SetMaximumNumberOfIterations(5);
  auto strain = itk::MyocardialStrainFilter::New();
  strain->SetInput(filter->GetOutput());
  strain->SetReference(filter->GetOutput());
  dbm_test::RunCounter sourceRuns(source), fitRuns(filter);
  source->Update();
  filter->SetExternalForces(Forces(source->GetOutput()->GetNumberOfPoints(), NoForce));
  strain->Update();
  EXPECT_EQ(sourceRuns.Runs(), 1u);
  EXPECT_EQ(fitRuns.Runs(), 1u);
  strain->Modified();
  strain->Update();
  EXPECT_EQ(sourceRuns.Runs(), 1u);
  EXPECT_EQ(fitRuns.Runs(), 1u);
  // Rest strain is zero: the strain filter read the fit's output, not an empty model.
  EXPECT_NEAR(strain->GetGlobalMeans().Radial, 0.0, 1e-12);
  EXPECT_EQ(strain->GetOutput()->GetNumberOfCells(), source->GetOutput()->GetNumberOfCells());

  // The boundary search is owned by the filter and the model's arrays live in the data object: a change of
  // either, and nothing else, re-runs the fit, and only the fit.
  filter->Update();
  EXPECT_EQ(fitRuns.Runs(), 1u);
  filter->GetModifiableBoundarySearch()->SetProfileStep(0.25);
  filter->Update();
  EXPECT_EQ(fitRuns.Runs(), 2u);
  source->GetOutput()->SetRegionLabel(0, 5);
  filter->Update();
  EXPECT_EQ(fitRuns.Runs(), 3u);
  EXPECT_EQ(filter->GetOutput()->GetRegionLabel(0), 5);
  source->GetOutput()->GetCellArray(itk::BiomechanicalModel::RegionLabelName)(1) = 7;
  filter->Update();
  EXPECT_EQ(fitRuns.Runs(), 4u);
  EXPECT_EQ(filter->GetOutput()->GetRegionLabel(1), 7);
  filter->Update();
  EXPECT_EQ(fitRuns.Runs(), 4u);
  EXPECT_EQ(sourceRuns.Runs(), 1u);
}

TEST(TensorMassDeformableMeshFilter, RebuildsItsTopologyWhenTheConnectivityChanges)
{
  // The filter keeps its input's topology for the next fit (a tracker fits one connectivity frame after frame). The
  // six- and five-tetrahedron splits of one block (the same vertices, other tetrahedra) and a finer block, sheared
  // (bottom fixed, top pulled along x) one after the other through one filter, must each give what a new filter
  // gives, to the last bit.
  const auto shear = [](FilterType * filter, ModelType * model) {
    const auto                       x = itk::TetrahedralMeshTopology::GetPositions(model);
    Forces                           forces(x.size(), NoForce);
    std::vector<itk::IdentifierType> fixed;
    for (itk::IdentifierType v = 0; v < x.size(); ++v)
    {
      if (x[v][2] == 0.0)
        fixed.push_back(v);
      else if (x[v][2] == 20.0)
        forces[v][0] = 0.01;
    }
    filter->SetInput(model);
    filter->SetFixedVertices(fixed);
    filter->SetExternalForces(forces);
    filter->SetMaterials({ FilterType::Material::Isotropic(1.0, 0.3) });
    filter->SetSolverMode(FilterType::SolverModeType::Static);
    filter->Update();
    ModelType::Pointer result = ModelType::New();
    result->DeepCopy(filter->GetOutput());
    return result;
  };
  const std::vector<ModelType::Pointer> models = { dbm_test::CubeBlock(2, 10.0, false),
                                                   dbm_test::CubeBlock(2, 10.0, true),
                                                   dbm_test::CubeBlock(4, 5.0, false),
                                                   dbm_test::CubeBlock(2, 10.0, false) };
  auto                                  reused = FilterType::New();
  for (const auto & model : models)
  {
    const auto again = shear(reused, model);
    const auto fresh = shear(FilterType::New(), model);
    ASSERT_EQ(again->GetNumberOfPoints(), fresh->GetNumberOfPoints());
    EXPECT_EQ(MaxDifference(again, fresh), 0.0);
  }
  // The splits deform differently, so a topology kept from the other split would show.
  EXPECT_GT(MaxDifference(shear(FilterType::New(), models[0]), shear(FilterType::New(), models[1])), 1e-3);
}

TEST(TensorMassDeformableMeshFilter, BacktrackingKeepsEveryTetrahedronPositive)
{
  // The centre vertex of a block starts 9.5 of its 10 mm towards the top face and springs back; near the stable
  // limit the first steps overshoot past the bottom face, which would invert the tetrahedra there. Halved steps
  // keep every tetrahedron positive and the run still ends at rest.
  const auto b = CentredBlock();
  auto       start = ModelType::New();
  start->DeepCopy(b.Model);
  auto p = b.Model->GetPoint(b.Centre);
  p[2] += 9.5;
  start->SetPoint(b.Centre, p);
  start->CheckTetrahedra();
  auto filter = FilterType::New();
  filter->SetInput(start);
  filter->SetRestPositions(b.Rest);
  filter->SetFixedVertices(b.Boundary);
  filter->SetExternalForces(Forces(b.Model->GetNumberOfPoints(), NoForce));
  filter->SetMaximumNumberOfIterations(1);
  filter->Update();
  filter->SetTimeStep(0.95 * filter->GetStableTimeStep());
  filter->SetDamping(0.01);
  filter->SetMaximumNumberOfIterations(20000);
  filter->SetConvergenceTolerance(1e-9);
  filter->Update();
  EXPECT_GT(filter->GetNumberOfBacktrackedSteps(), 0u);
  EXPECT_FALSE(filter->GetReachedIterationLimit());
  EXPECT_LT(filter->GetOutput()->GetPoint(b.Centre).EuclideanDistanceTo(b.Model->GetPoint(b.Centre)), 1e-3);
  filter->GetOutput()->CheckTetrahedra();
}

TEST(TensorMassDeformableMeshFilter, CollapseReferenceSetsTheBacktrackingFloor)
{
  // A force far beyond what the block can take drives its centre vertex into the bottom face: the backtracking holds
  // every tetrahedron at a tenth of its reference volume, the rest shape's unless a reference shape is given (here
  // the block scaled by 2 about its centre, 8 times the volumes: the floor is then 0.8 of the rest volume).
  const auto b = CentredBlock();
  auto       reference = b.Rest;
  for (auto & q : reference)
    for (unsigned int d = 0; d < 3; ++d)
      q[d] = 10.0 + 2.0 * (q[d] - 10.0);
  Forces forces(b.Model->GetNumberOfPoints(), NoForce);
  forces[b.Centre][2] = -1e3;
  const auto smallest = [&](bool withReference) {
    auto filter = FilterType::New();
    filter->SetInput(b.Model);
    filter->SetFixedVertices(b.Boundary);
    filter->SetExternalForces(forces);
    // Held at the floor for 50 steps, the fit would take the force for true divergence: a shorter run.
    filter->SetMaximumNumberOfIterations(40);
    if (withReference)
      filter->SetCollapseReferencePositions(reference);
    filter->Update();
    filter->GetOutput()->CheckTetrahedra();
    EXPECT_GT(filter->GetNumberOfBacktrackedSteps(), 0u);
    return SmallestVolumeRatio(filter->GetOutput(), b.Rest);
  };
  const double plain = smallest(false), referenced = smallest(true);
  std::cout << "smallest volume / rest volume: " << plain << " (floor 0.1), with the reference " << referenced
            << " (floor 0.8)" << std::endl;
  EXPECT_GE(plain, 0.1 * (1.0 - 1e-9));
  EXPECT_LT(plain, 0.8);
  EXPECT_GE(referenced, 0.8 * (1.0 - 1e-9));
  // A reference must fit the model and have positive volumes.
  auto filter = FilterType::New();
  filter->SetInput(b.Model);
  filter->SetExternalForces(forces);
  filter->SetFixedVertices(b.Boundary);
  filter->SetCollapseReferencePositions(std::vector<ModelType::PointType>(3));
  std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("collapse reference positions: 3 given for a model of"), std::string::npos) << text;
  auto flat = b.Rest;
  for (auto & q : flat)
    q[2] = 0.0;
  filter->SetCollapseReferencePositions(flat);
  text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("has volume 0 (it must be positive)"), std::string::npos) << text;
}

TEST(TensorMassDeformableMeshFilter, ConvergesWithAFewVerticesHeldAtTheCollapseFloor)
{
  // The pressure load plus a force on one endocardial vertex far beyond what its tetrahedra can take: they sit at the
  // collapse floor and the backtracking holds their vertices at every step, while the rest of the ventricle settles.
  // A step that held a few vertices still measures convergence (it was never taken for it: the fit ran to its cap).
  const auto l = Load(0.002);
  Forces     forces = l.pressure;
  const auto x = itk::TetrahedralMeshTopology::GetPositions(l.source->GetOutput());
  // The endocardial vertex nearest the middle of the long axis (z), pushed 100 times harder than the whole pressure.
  double low = std::numeric_limits<double>::max(), high = -low;
  for (const auto & q : x)
  {
    low = std::min(low, q[2]);
    high = std::max(high, q[2]);
  }
  itk::IdentifierType pushed = 0;
  double              best = std::numeric_limits<double>::max();
  for (itk::IdentifierType v = 0; v < x.size(); ++v)
    if ((l.source->GetOutput()->GetSurfaceTag(v) & static_cast<int>(itk::SurfaceTagFlag::EndocardiumLV)) &&
        std::abs(x[v][2] - 0.5 * (low + high)) < best)
    {
      best = std::abs(x[v][2] - 0.5 * (low + high));
      pushed = v;
    }
  double total = 0.0;
  for (const auto & f : l.pressure)
    total += f.GetNorm();
  forces[pushed] = forces[pushed] * (100.0 * total / forces[pushed].GetNorm());
  auto filter = FilterType::New();
  filter->SetInput(l.source->GetOutput());
  filter->SetFixedVertices(l.base);
  filter->SetExternalForces(forces);
  filter->SetMaximumNumberOfIterations(20000);
  filter->SetConvergenceTolerance(1e-6);
  filter->Update();
  filter->GetOutput()->CheckTetrahedra();
  const double ratio = SmallestVolumeRatio(filter->GetOutput(), x);
  std::cout << filter->GetNumberOfIterations() << " steps, " << filter->GetNumberOfBacktrackedSteps()
            << " of them held back; smallest volume / rest volume " << ratio << std::endl;
  EXPECT_FALSE(filter->GetReachedIterationLimit());
  EXPECT_GE(ratio, 0.1 * (1.0 - 1e-9));
  EXPECT_LT(ratio, 0.2); // at the floor
  // Held at the floor from early on to the end.
  EXPECT_GT(filter->GetNumberOfBacktrackedSteps(), filter->GetNumberOfIterations() / 2);
}

TEST(TensorMassDeformableMeshFilter, InvalidMaterialsAndMeshesAreErrors)
{
  const auto l = Load(0.002);
  auto       filter = FilterType::New();
  filter->SetInput(l.source->GetOutput());
  filter->SetExternalForces(l.pressure);
  // E <= 0 or nu outside (-1, 0.5) cannot even be made; constants set by hand are checked by the filter.
  EXPECT_NE(dbm_test::ExceptionText([] { FilterType::Material::Isotropic(1.0, -1.5); }).find("Poisson's ratio -1.5"),
            std::string::npos);
  auto negativeBulk = FilterType::Material::Isotropic(1.0, 0.3);
  negativeBulk.Lambda = -2.0 * negativeBulk.MuTransverse; // lambda + 2 mu / 3 < 0
  auto negativeShear = FilterType::Material::Isotropic(1.0, 0.3);
  negativeShear.MuTransverse = negativeShear.MuLongitudinal = -0.1;
  for (const auto & bad : { negativeBulk, negativeShear })
  {
    filter->SetMaterials({ bad });
    const std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
    EXPECT_NE(text.find("is not positive definite"), std::string::npos) << text;
  }
  filter->SetMaterials({ FilterType::Material::Isotropic(1.0, 0.3) });
  filter->SetDamping(-1.0);
  std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("damping -1"), std::string::npos) << text;
  filter->SetDamping(0.5);
  // A vertex that no tetrahedron uses has no mass.
  auto model = ModelType::New();
  model->DeepCopy(l.source->GetOutput());
  ModelType::PointType lonely;
  lonely.Fill(500.0);
  model->SetPoint(model->GetNumberOfPoints(), lonely);
  for (const auto & a : l.source->GetOutput()->GetPointArrays())
  {
    auto & array = model->GetPointArray(a.first); // one more tuple for the new vertex, or the arrays are refused
    array.Values.resize(array.Values.size() + array.NumberOfComponents, 0.0);
  }
  auto forces = l.pressure;
  forces.push_back(NoForce);
  filter->SetInput(model);
  filter->SetExternalForces(forces);
  text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("vertex " + std::to_string(model->GetNumberOfPoints() - 1) + " belongs to no tetrahedron"),
            std::string::npos)
    << text;
}

TEST(TensorMassDeformableMeshFilter, ComposesWithTheOtherStagesInOneStreamedPipeline)
{
  // image source and model source -> registration -> fit -> rasterizer (reference grid: the image source's output,
  // never updated by hand) -> streamer of 6 pieces, one Update. Each mesh stage runs once, the rasterizer once
  // per piece, and each later change re-runs exactly the stages that depend on it.
  using PhantomType = itk::CardiacPhantomImageSource<ImageType>;
  using LabelImageType = itk::Image<int, 3>;
  auto image = PhantomType::New();
  image->SetGridPreset(PhantomType::GridPresetType::SPECT64);
  auto model = itk::LeftVentricleModelSource::New();
  model->Update(); // for the start pose only
  auto start = StartPose(model->GetOutput(), image->GetModifiablePhantom(), 5.0, 3.0, 1.0);
  auto registration = RegistrationType::New();
  registration->SetInput(model->GetOutput());
  registration->SetImage(image->GetOutput());
  registration->SetInitialTransform(start);
  registration->SetMaximumIterationsPerStage(3);
  Configure(registration->GetModifiableBoundarySearch(), Modality::SPECT, 24.0);
  auto fit = FilterType::New();
  fit->SetInput(registration->GetOutput());
  fit->SetImage(image->GetOutput());
  Configure(fit->GetModifiableBoundarySearch(), Modality::SPECT, 8.0);
  fit->SetMaximumNumberOfIterations(5);
  auto rasterizer = itk::MeshToImageRasterizer<LabelImageType>::New();
  rasterizer->SetInput(fit->GetOutput());
  rasterizer->SetReferenceImage(image->GetOutput());
  auto streamer = itk::StreamingImageFilter<LabelImageType, LabelImageType>::New();
  streamer->SetInput(rasterizer->GetOutput());
  streamer->SetNumberOfStreamDivisions(6);
  dbm_test::RunCounter imageRuns(image), modelRuns(model), registrationRuns(registration), fitRuns(fit),
    rasterizerRuns(rasterizer);
  const auto expect =
    [&](unsigned int images, unsigned int registrations, unsigned int fits, unsigned int pieces, const char * after) {
      EXPECT_EQ(imageRuns.Runs(), images) << after;
      EXPECT_EQ(modelRuns.Runs(), 0u) << after;
      EXPECT_EQ(registrationRuns.Runs(), registrations) << after;
      EXPECT_EQ(fitRuns.Runs(), fits) << after;
      EXPECT_EQ(rasterizerRuns.Runs(), pieces) << after;
    };
  const auto searchMTime = fit->GetModifiableBoundarySearch()->GetMTime();
  streamer->Update();
  expect(1, 1, 1, 6, "the first update");
  EXPECT_EQ(fit->GetModifiableBoundarySearch()->GetMTime(), searchMTime) << "a run changed the search's state";
  EXPECT_EQ(streamer->GetOutput()->GetLargestPossibleRegion(), image->GetOutput()->GetLargestPossibleRegion());
  streamer->Update();
  expect(1, 1, 1, 6, "an update with nothing changed");

  // The streamed labels are those of the fit rasterized whole, voxel for voxel.
  auto whole = itk::MeshToImageRasterizer<LabelImageType>::New();
  whole->SetInput(fit->GetOutput());
  whole->SetReferenceImage(image->GetOutput());
  whole->Update();
  expect(1, 1, 1, 6, "a second consumer of the fit");
  const auto &       streamedBuffer = *streamer->GetOutput()->GetPixelContainer();
  const auto &       wholeBuffer = *whole->GetOutput()->GetPixelContainer();
  itk::SizeValueType inside = 0, differ = 0;
  for (itk::SizeValueType i = 0; i < wholeBuffer.Size(); ++i)
  {
    inside += wholeBuffer[i] >= 0;
    differ += wholeBuffer[i] != streamedBuffer[i];
  }
  EXPECT_GT(inside, 1000u);
  EXPECT_EQ(differ, 0u);

  rasterizer->SetOutsideValue(-2);
  streamer->Update();
  expect(1, 1, 1, 12, "a change of the rasterizer only");
  fit->GetModifiableBoundarySearch()->SetProfileStep(0.25);
  streamer->Update();
  expect(1, 1, 2, 18, "a change of the fit's search");
  RegistrationType::TransformType::OutputVectorType shift;
  shift.Fill(1.0);
  start->Translate(shift);
  streamer->Update();
  expect(1, 2, 3, 24, "a change of the initial transform's parameters");
  model->GetOutput()->SetRegionLabel(0, 5);
  streamer->Update();
  expect(1, 3, 4, 30, "an edit of the model's arrays");
  EXPECT_EQ(fit->GetOutput()->GetRegionLabel(0), 5);
  image->SetShadingAmplitude(0.1);
  streamer->Update();
  expect(2, 4, 5, 36, "a change of the image");
}

namespace
{
// The printed parameters of an object: its text from each marker to the next (or to the end), without the lines
// that differ between objects by nature (addresses, times, inputs, results).
std::string
PrintedParameters(const itk::Object * object, const std::vector<std::pair<std::string, std::string>> & sections)
{
  std::ostringstream printed;
  object->Print(printed);
  const std::string text = printed.str();
  std::string       kept;
  for (const auto & section : sections)
  {
    const auto from = text.find(section.first);
    EXPECT_NE(from, std::string::npos) << section.first;
    const auto to = section.second.empty() ? text.size() : text.find(section.second, from);
    EXPECT_NE(to, std::string::npos) << section.second;
    if (from != std::string::npos && to != std::string::npos)
      kept += text.substr(from, to - from);
  }
  return kept;
}
} // namespace

TEST(TensorMassDeformableMeshFilter, CloneKeepsEveryParameter)
{
  using Surface = FilterType::SearchType::SurfaceClass;
  auto filter = FilterType::New();
  filter->SetMaterials({ FilterType::Material::Isotropic(2.0, 0.4), FilterType::Material::Isotropic(3.0, 0.2) });
  filter->SetRegionScale(3, { 0.5, 2.0 });
  filter->SetRestPositions(std::vector<itk::BiomechanicalModel::PointType>(5));
  filter->SetCollapseReferencePositions(std::vector<itk::BiomechanicalModel::PointType>(6));
  filter->SetFixedVertices({ 1, 2, 3 });
  filter->SetExternalForces(Forces(7));
  itk::BiomechanicalModel::PointType point;
  point[0] = 1.5;
  point[1] = -2.0;
  point[2] = 3.25;
  itk::Vector<double, 3> normal;
  normal[0] = 0.0;
  normal[1] = 0.6;
  normal[2] = 0.8;
  filter->SetBasePlane(point, normal);
  filter->SetBasePlaneWeight(0.7);
  filter->SetApexPlane(point + normal, normal);
  filter->SetApexPlaneWeight(0.3);
  filter->SetSolverMode(FilterType::SolverModeType::Static);
  filter->SetPreconditioning(false);
  filter->SetDensity(1.7);
  filter->SetDamping(0.2);
  filter->SetTimeStep(0.05);
  filter->SetExternalWeight(0.12);
  filter->SetFinalExtentScale(0.4);
  filter->SetMaximumNumberOfIterations(123);
  filter->SetConvergenceTolerance(2e-3);
  filter->SetConvergenceWindow(4);
  filter->SetVelocityQuench(true);
  filter->SetMatchFlipDamping(true);
  filter->SetMaximumMotionTolerance(0.01);
  filter->SetNumberOfRestShapeUpdates(3);
  filter->SetSearchInterval(2);
  filter->SetMatchReuseDistance(0.05);
  filter->SetNumberOfWorkUnits(1);
  auto * search = filter->GetModifiableBoundarySearch();
  auto   endocardium = search->GetSurfaceParameters(Surface::EndocardiumLV);
  endocardium.Extent = 7.0;
  endocardium.InsideMinimum = 10.0;
  endocardium.InsideMaximum = 90.0;
  endocardium.GradientThreshold = 4.0;
  endocardium.GradientSign = -1;
  endocardium.Weight = 0.8;
  endocardium.NeighbourhoodTolerance = 2.5;
  endocardium.SlabBeyondLevel = 200.0;
  endocardium.SlabInsideLevel = 80.0;
  search->SetSurfaceParameters(Surface::EndocardiumLV, endocardium);
  search->SetRegionParameters(17, { 0.0, 0.5 });
  search->SetExtentScale(0.9);
  search->SetProfileStep(0.25);
  search->SetProfileSmoothing(0.75);
  search->SetAnisotropyWeighting(false);
  search->SetMinimumWallThickness(3.0);
  search->SetSlabMinimumCosine(0.5);
  search->SetSlabWeight(0.25);
  search->SetInsideOffset(2.0);

  const std::vector<std::pair<std::string, std::string>> sections{ { "SolverMode:", "Last run:" },
                                                                   { "EndocardiumLV:", "" } };
  const auto                                             clone = filter->Clone();
  const auto                                             expected = PrintedParameters(filter, sections);
  EXPECT_EQ(PrintedParameters(clone, sections), expected);
  // The printout shows every changed parameter: a default filter prints differently.
  EXPECT_NE(PrintedParameters(FilterType::New(), sections), expected);
  EXPECT_EQ(clone->GetNumberOfWorkUnits(), 1u);
  // Its own search: changing the clone's leaves the original's.
  EXPECT_NE(clone->GetModifiableBoundarySearch(), filter->GetModifiableBoundarySearch());
  clone->GetModifiableBoundarySearch()->SetSlabWeight(1.0);
  EXPECT_EQ(filter->GetModifiableBoundarySearch()->GetSlabWeight(), 0.25);
  // The registration likewise.
  auto registration = RegistrationType::New();
  registration->SetCriterion(RegistrationType::CriterionType::LeastSquares);
  registration->SetFinalStage(RegistrationType::StageType::Similarity);
  registration->SetMaximumIterationsPerStage(17);
  registration->SetConvergenceTolerance(0.01);
  registration->SetStageExtentScale(RegistrationType::StageType::Similarity, 0.7);
  registration->SetBasePlane(point, normal);
  registration->SetBasePlaneWeight(0.4);
  registration->SetApexPlane(point + normal, normal);
  registration->SetApexPlaneWeight(0.6);
  registration->GetModifiableBoundarySearch()->SetMinimumWallThickness(2.5);
  const std::vector<std::pair<std::string, std::string>> registrationSections{ { "Criterion:", "InitialTransform:" },
                                                                               { "StageExtentScale:", "Last run:" },
                                                                               { "EndocardiumLV:", "" } };
  const auto registrationExpected = PrintedParameters(registration, registrationSections);
  EXPECT_EQ(PrintedParameters(registration->Clone(), registrationSections), registrationExpected);
  EXPECT_NE(PrintedParameters(RegistrationType::New(), registrationSections), registrationExpected);
}
