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
// VentricularFunction (cavity, sections, slabs, long axis, volume curve) and MyocardialStrainFilter (per
// tetrahedron F, E, local-frame components, stress, segment means).

#include "dbmStrainHelpers.h"
#include "dbmTestHelpers.h"
#include "itkCardiacPhantom.h"
#include "itkLeftVentricleModelSource.h"
#include "itkModelSliceOverlay.h"
#include "itkMyocardialStrainFilter.h"
#include "itkVentricularFunction.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>

namespace
{
using ModelType = itk::BiomechanicalModel;
using VF = itk::VentricularFunction;
using Vector3 = itk::TensorMassStiffness::Vector3;
using Matrix3 = itk::TensorMassStiffness::Matrix3;

ModelType::Pointer
GenericModel(unsigned int layers = 24, unsigned int sectors = 24)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->SetNumberOfLongitudinalLayers(layers);
  source->SetNumberOfCircumferentialSectors(sectors);
  source->Update();
  ModelType::Pointer model = source->GetOutput();
  model->DisconnectPipeline();
  return model;
}

// The model moved by x -> M x + t (a copy).
ModelType::Pointer
Transformed(const ModelType * model, const Matrix3 & M, const Vector3 & t)
{
  auto out = ModelType::New();
  out->DeepCopy(model);
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    const auto    p = model->GetPoint(v);
    const Vector3 q = M * Vector3(p[0], p[1], p[2]) + t;
    out->SetPoint(v, ModelType::PointType(q.data()));
  }
  return out;
}

VF::VectorType
Unit(double x, double y, double z)
{
  VF::VectorType v;
  v[0] = x;
  v[1] = y;
  v[2] = z;
  v.Normalize();
  return v;
}

VF::PointType
Point(double x, double y, double z)
{
  VF::PointType p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}
} // namespace

TEST(VentricularFunction, SectionsIntegrateToTheCavityVolume)
{
  // Cavalieri: the integral of the section areas along any direction is the volume computed by the divergence
  // theorem; and the volume below a plane grows with the section area as its derivative.
  const auto                         model = GenericModel();
  const itk::TetrahedralMeshTopology topology(model);
  const double                       volume = VF::CavityVolume(model, topology);
  for (const auto & normal : { Unit(0, 0, 1), Unit(0.3, -0.2, 1.0) })
  {
    const auto   surface = VF::ClosedCavitySurface(model, topology);
    const double lo = -60.0, hi = 40.0;
    const int    n = 4000;
    double       integral = 0.0;
    for (int i = 0; i < n; ++i)
    {
      const double h = lo + (hi - lo) * (i + 0.5) / n;
      integral += VF::SectionArea(surface, Point(0, 0, 0) + normal * h, normal) * (hi - lo) / n;
    }
    EXPECT_NEAR(integral / volume, 1.0, 2e-4) << normal;
    EXPECT_NEAR(VF::VolumeBelowPlane(surface, Point(0, 0, 0) + normal * hi, normal) / volume, 1.0, 1e-12);
    EXPECT_NEAR(VF::VolumeBelowPlane(surface, Point(0, 0, 0) + normal * lo, normal), 0.0, 1e-9);
    const double h = -12.3, dh = 1e-3;
    const double derivative = (VF::VolumeBelowPlane(surface, Point(0, 0, 0) + normal * (h + dh), normal) -
                               VF::VolumeBelowPlane(surface, Point(0, 0, 0) + normal * (h - dh), normal)) /
                              (2 * dh);
    EXPECT_NEAR(derivative, VF::SectionArea(surface, Point(0, 0, 0) + normal * h, normal), 1e-4 * derivative);
    // The slab between two planes is the difference of the two half-spaces and the integral of the sections.
    double slabIntegral = 0.0;
    for (int i = 0; i < n; ++i)
    {
      const double z = -20.0 + 30.0 * (i + 0.5) / n;
      slabIntegral += VF::SectionArea(surface, Point(0, 0, 0) + normal * z, normal) * 30.0 / n;
    }
    EXPECT_NEAR(VF::CavityVolumeInSlab(model, topology, Point(0, 0, 0), normal, -20.0, 10.0) / slabIntegral, 1.0, 2e-4);
  }
}

TEST(VentricularFunction, SectionAreaIsThatOfTheInscribedPolygonOfTheSpheroid)
{
  // A plane z = h crosses the endocardium, a spheroid (rs, rl) between two rings of vertices; at a ring's
  // height the section is the regular polygon of 24 sides inscribed in the circle of radius
  // rs sqrt(1 - h^2 / rl^2): area (n / 2) r^2 sin(2 pi / n).
  const auto                         model = GenericModel();
  const itk::TetrahedralMeshTopology topology(model);
  auto                               source = itk::LeftVentricleModelSource::New();
  const double                       rs = source->GetEndocardialShortRadius(), rl = source->GetEndocardialLongRadius();
  const double                       base = source->GetBaseHeight();
  const double                       thetaBase = std::acos(-base / rl);
  for (const unsigned int ring : { 6u, 12u, 18u })
  {
    const double theta = thetaBase * ring / 24.0;
    const double h = -rl * std::cos(theta);
    const double r = rs * std::sin(theta);
    const double polygon = 12.0 * r * r * std::sin(2.0 * M_PI / 24.0);
    EXPECT_NEAR(VF::CavitySectionArea(model, topology, Point(0, 0, h), Unit(0, 0, 1)) / polygon, 1.0, 1e-9);
  }
  // A rigid motion of the model and of the plane changes nothing; the section's orientation does not matter.
  const Matrix3 R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3 t(40, -25, 110);
  const auto    moved = Transformed(model, R, t);
  const Vector3 n = R * Vector3(0.1, 0.2, 1.0).normalized();
  const Vector3 o = R * Vector3(0, 0, -5) + t;
  const double  a = VF::CavitySectionArea(model, topology, Point(0, 0, -5), Unit(0.1, 0.2, 1.0));
  EXPECT_NEAR(VF::CavitySectionArea(moved, topology, Point(o[0], o[1], o[2]), Unit(n[0], n[1], n[2])) / a, 1.0, 1e-12);
  EXPECT_NEAR(
    VF::CavitySectionArea(moved, topology, Point(o[0], o[1], o[2]), Unit(-n[0], -n[1], -n[2])) / a, 1.0, 1e-12);
}

TEST(ModelSliceOverlay, DrawsTheModelsSectionsOnTheSlice)
{
  // Slices z = -10 + 2k of a 1 mm grid (80 x 80 x 20, origin (-39.5, -39.5, -10)) under the generic model:
  // at slice 10 (z = 10) the endocardium is a ring of radius about rs and the epicardium one of about
  // rs + wall. Every red pixel must lie within a magnified pixel of the exact endocardial section (brute force
  // over its segments), and the red pixels must cover the ring (at least its perimeter in pixels).
  const auto model = GenericModel();
  using FrameType = itk::ModelSliceOverlay::FrameType;
  auto                   frame = FrameType::New();
  FrameType::SpacingType spacing;
  spacing[0] = spacing[1] = 1.0;
  spacing[2] = 2.0;
  FrameType::PointType origin;
  origin[0] = origin[1] = -39.5;
  origin[2] = -10.0;
  frame->SetRegions(itk::Size<3>{ { 80, 80, 20 } });
  frame->SetSpacing(spacing);
  frame->SetOrigin(origin);
  frame->Allocate();
  frame->FillBuffer(10.0f);
  const unsigned int zoom = 3;
  const auto         overlay = itk::ModelSliceOverlay::Render(frame, 10, model, zoom);
  ASSERT_EQ(overlay->GetLargestPossibleRegion().GetSize(0), 240u);
  const itk::TetrahedralMeshTopology topology(model);
  const auto                         endo = VF::SectionSegments(
    VF::SurfaceTriangles(model, topology, itk::SurfaceTagFlag::EndocardiumLV), Point(0, 0, 10), Unit(0, 0, 1));
  ASSERT_GT(endo.size(), 10u);
  double perimeter = 0.0;
  for (const auto & e : endo)
    perimeter += e[0].EuclideanDistanceTo(e[1]);
  unsigned int red = 0, green = 0;
  double       worst = 0.0;
  for (itk::ImageRegionConstIteratorWithIndex<itk::ModelSliceOverlay::OverlayImageType> it(
         overlay, overlay->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    const auto p = it.Get();
    if (p[0] == 255 && p[1] == 40)
    {
      ++red;
      // The magnified pixel's centre in physical (x, y).
      const double x = -39.5 + (it.GetIndex()[0] + 0.5) / zoom - 0.5, y = -39.5 + (it.GetIndex()[1] + 0.5) / zoom - 0.5;
      double       best = 1e9;
      for (const auto & e : endo)
      {
        const double dx = e[1][0] - e[0][0], dy = e[1][1] - e[0][1];
        const double w = std::min(1.0, std::max(0.0, ((x - e[0][0]) * dx + (y - e[0][1]) * dy) / (dx * dx + dy * dy)));
        best = std::min(best, std::hypot(x - e[0][0] - w * dx, y - e[0][1] - w * dy));
      }
      worst = std::max(worst, best);
    }
    else if (p[1] == 255 && p[0] == 40)
      ++green;
    else
      EXPECT_EQ(p[0], p[1]); // grey elsewhere
  }
  EXPECT_LE(worst, 1.0 / zoom);
  EXPECT_GE(red, perimeter * zoom);
  EXPECT_GT(green, red); // the epicardial ring is longer
  // Beyond the base (z = 100, 102) there is no section: nothing is drawn.
  auto high = FrameType::New();
  origin[2] = 100.0;
  high->SetRegions(itk::Size<3>{ { 80, 80, 2 } });
  high->SetSpacing(spacing);
  high->SetOrigin(origin);
  high->Allocate();
  high->FillBuffer(10.0f);
  const auto empty = itk::ModelSliceOverlay::Render(high, 1, model, 1);
  for (itk::ImageRegionConstIteratorWithIndex<itk::ModelSliceOverlay::OverlayImageType> it(
         empty, empty->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
    ASSERT_EQ(it.Get()[0], it.Get()[1]);
  EXPECT_NE(dbm_test::ExceptionText([&] { itk::ModelSliceOverlay::Render(frame, 20, model); }).find("slice 20"),
            std::string::npos);
}

TEST(VentricularFunction, LongAxisIsTheAxisOfTheSpheroidFromApexToBase)
{
  // The generic cavity is a truncated spheroid about +z: its inertia axis is z, oriented to the base, through
  // the centroid z = integral z A(z) dz / V, A(z) = pi rs^2 (1 - z^2 / rl^2) (here on the 48-layer model,
  // whose cavity is within 0.33 % of the smooth one).
  const auto                         model = GenericModel(48, 48);
  const itk::TetrahedralMeshTopology topology(model);
  const double                       rl = 50.0, zb = 30.0;
  const auto                         moment = [&](double z, int k) {
    return std::pow(z, k + 1) / (k + 1) - std::pow(z, k + 3) / ((k + 3) * rl * rl);
  };
  const double centroid = (moment(zb, 1) - moment(-rl, 1)) / (moment(zb, 0) - moment(-rl, 0));
  auto         axis = VF::ComputeLongAxis(model, topology);
  EXPECT_GT(axis.Direction[2], 1.0 - 1e-9);
  EXPECT_NEAR(axis.Centre[0], 0.0, 1e-6);
  EXPECT_NEAR(axis.Centre[1], 0.0, 1e-6);
  EXPECT_NEAR(axis.Centre[2], centroid, 0.1);
  EXPECT_LT(axis.PrincipalMoments[1], 0.8 * axis.PrincipalMoments[2]);
  // Moved rigidly, the axis moves with it.
  const Matrix3 R = Eigen::AngleAxisd(2.0, Vector3(-1, 0.5, 0.2).normalized()).toRotationMatrix();
  const Vector3 t(-7, 3, 90);
  const auto    moved = VF::ComputeLongAxis(Transformed(model, R, t), topology);
  const Vector3 d = R * Vector3(0, 0, 1), c = R * Vector3(axis.Centre[0], axis.Centre[1], axis.Centre[2]) + t;
  for (unsigned int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(moved.Direction[i], d[i], 1e-9);
    EXPECT_NEAR(moved.Centre[i], c[i], 1e-9);
  }
}

TEST(VentricularFunction, MassAndVolumeCurve)
{
  const auto model = GenericModel();
  auto       source = itk::LeftVentricleModelSource::New();
  EXPECT_NEAR(VF::MyocardiumVolume(model) / source->GetAnalyticMyocardiumVolume(), 1.0, 0.013);
  EXPECT_DOUBLE_EQ(VF::MyocardialMass(model), VF::MyocardiumVolume(model) * 1.05 / 1000.0);
  const auto s = VF::SummarizeVolumeCurve({ 100.0, 120.0, 90.0, 50.0, 60.0, 110.0 });
  EXPECT_EQ(s.EndDiastolicFrame, 1u);
  EXPECT_EQ(s.EndSystolicFrame, 3u);
  EXPECT_DOUBLE_EQ(s.EndDiastolicVolume, 120.0);
  EXPECT_DOUBLE_EQ(s.EndSystolicVolume, 50.0);
  EXPECT_DOUBLE_EQ(s.StrokeVolume, 70.0);
  EXPECT_DOUBLE_EQ(s.EjectionFraction, 70.0 / 120.0);
  std::string text = dbm_test::ExceptionText([] { VF::SummarizeVolumeCurve({ 100.0 }); });
  EXPECT_NE(text.find("1 frame(s)"), std::string::npos) << text;
  text = dbm_test::ExceptionText([] { VF::SummarizeVolumeCurve({ 100.0, std::nan("") }); });
  EXPECT_NE(text.find("frame 1 has volume nan"), std::string::npos) << text;
  auto untagged = ModelType::New();
  untagged->DeepCopy(model);
  untagged->RemovePointArray(ModelType::SurfaceTagName);
  text = dbm_test::ExceptionText([&] { VF::CavityVolume(untagged, itk::TetrahedralMeshTopology(untagged)); });
  EXPECT_NE(text.find("no vertex tagged both EndocardiumLV and Base"), std::string::npos) << text;
  text = dbm_test::ExceptionText(
    [&] { VF::CavitySectionArea(model, itk::TetrahedralMeshTopology(model), Point(0, 0, 0), Unit(0, 0, 1) * 2.0); });
  EXPECT_NE(text.find("must be a unit vector"), std::string::npos) << text;
}

TEST(MyocardialStrainFilter, HomogeneousDeformationIsExactInEveryTetrahedron)
{
  const auto model = GenericModel(12, 16);
  Matrix3    F0;
  F0 << 1.1, 0.05, -0.02, 0.03, 0.92, 0.04, -0.01, 0.06, 1.04;
  const Vector3 shift(3, -2, 5);
  auto          filter = itk::MyocardialStrainFilter::New();
  filter->SetInput(Transformed(model, F0, shift));
  filter->SetReference(model);
  itk::MyocardialStrainFilter::Material m = itk::MyocardialStrainFilter::Material::Isotropic(10.0, 0.4);
  filter->SetMaterials({ m });
  itk::MyocardialStrainFilter::VectorType direction;
  direction[0] = 0.0;
  direction[1] = 2.0;
  direction[2] = 0.0;
  filter->SetDirection(direction);
  filter->Update();
  const ModelType * out = filter->GetOutput();
  const Matrix3     E = 0.5 * (F0.transpose() * F0 - Matrix3::Identity());
  const Matrix3     sigma0 =
    itk::TensorMassStiffness::Stress(m, Vector3::Zero(), 0.5 * (F0 + F0.transpose()) - Matrix3::Identity());
  const auto axis = filter->GetLongAxis();
  EXPECT_GT(axis.Direction[2], 1.0 - 1e-9);
  const auto & gradient = out->GetCellArray("DeformationGradient");
  const auto & strain = out->GetCellArray("GreenLagrangeStrain");
  const auto & stress = out->GetCellArray("Stress");
  double       worst = 0.0;
  for (itk::IdentifierType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
      {
        worst = std::max(worst, std::abs(gradient(c, 3 * i + j) - F0(i, j)));
        worst = std::max(worst, std::abs(strain(c, 3 * i + j) - E(i, j)));
        worst = std::max(worst, std::abs(stress(c, 3 * i + j) - sigma0(i, j)) / 10.0);
      }
    // Local frame at the barycentre of the reference tetrahedron: e_l = z, e_r horizontal from the axis.
    const auto tet = model->GetTetrahedra()[c];
    Vector3    b = Vector3::Zero();
    for (const auto v : tet)
      b += 0.25 * Vector3(model->GetPoint(v)[0], model->GetPoint(v)[1], model->GetPoint(v)[2]);
    const Vector3 er = Vector3(b[0], b[1], 0).normalized(), el(0, 0, 1), ec = el.cross(er);
    if (Vector3(b[0], b[1], 0).norm() > 1e-6)
    {
      EXPECT_NEAR(out->GetCellArray("RadialStrain")(c), er.dot(E * er), 1e-9);
      EXPECT_NEAR(out->GetCellArray("CircumferentialStrain")(c), ec.dot(E * ec), 1e-9);
    }
    EXPECT_NEAR(out->GetCellArray("LongitudinalStrain")(c), E(2, 2), 1e-9);
    EXPECT_NEAR(out->GetCellArray("DirectionalStrain")(c), E(1, 1), 1e-12);
    const auto    f = model->GetFibreDirection(c);
    const Vector3 a = Vector3(f[0], f[1], f[2]).normalized();
    EXPECT_NEAR(out->GetCellArray("FibreStrain")(c), a.dot(E * a), 1e-9);
    EXPECT_NEAR(out->GetCellArray("FibreStress")(c), a.dot(sigma0 * a), 1e-8);
  }
  EXPECT_LT(worst, 1e-10);
  // The global means of a homogeneous longitudinal strain are that strain; every AHA segment is there.
  EXPECT_NEAR(filter->GetGlobalMeans().Longitudinal, E(2, 2), 1e-9);
  EXPECT_EQ(filter->GetSegmentMeans().size(), 17u);
  EXPECT_NEAR(filter->GetGlobalMeans().Volume, VF::MyocardiumVolume(model), 1e-6);
  // Other meshes are errors.
  filter->SetReference(GenericModel(12, 12));
  std::string text = dbm_test::ExceptionText([&] { filter->Update(); });
  EXPECT_NE(text.find("is not the reference mesh"), std::string::npos) << text;
  auto plain = dbm_test::AnyInput<itk::MyocardialStrainFilter>::New();
  plain->SetAnyInput(itk::Mesh<double, 3>::New());
  plain->SetReference(model);
  text = dbm_test::ExceptionText([&] { plain->Update(); });
  EXPECT_NE(text.find("strain filter's deformed model is an itk::Mesh, not an itk::BiomechanicalModel"),
            std::string::npos)
    << text;
}

namespace
{
// A model of the phantom's own end-diastolic myocardium: circular sections (the phantom's ellipticity must be 1),
// its radii, placed on its axis; 24 x 24 x 3 cells times refine.
ModelType::Pointer
PhantomReferenceModel(const itk::CardiacPhantom * phantom, unsigned int refine)
{
  auto source = itk::LeftVentricleModelSource::New();
  source->SetEndocardialShortRadius(phantom->GetEndocardialShortRadius());
  source->SetEndocardialLongRadius(phantom->GetEndocardialLongRadius());
  source->SetEpicardialShortRadius(phantom->GetEpicardialShortRadius());
  source->SetEpicardialLongRadius(phantom->GetEpicardialLongRadius());
  source->SetBaseHeight(phantom->GetBaseHeight());
  source->SetNumberOfLongitudinalLayers(24 * refine);
  source->SetNumberOfCircumferentialSectors(24 * refine);
  source->SetNumberOfTransmuralLayers(3 * refine);
  source->Update();
  // Frame of the phantom: its axis is z, and the model's x axis is the frame's (any, by symmetry).
  const auto axis = phantom->GetLongAxis();
  Vector3    ez(axis[0], axis[1], axis[2]);
  Vector3    ex = (Vector3::UnitX() - ez * ez.x()).normalized();
  Vector3    ey = ez.cross(ex);
  Matrix3    R;
  R.col(0) = ex;
  R.col(1) = ey;
  R.col(2) = ez;
  const Vector3 centre(phantom->GetCenter()[0], phantom->GetCenter()[1], phantom->GetCenter()[2]);
  return Transformed(source->GetOutput(), R, centre);
}

// A copy of the model with its vertices at x.
ModelType::Pointer
WithPositions(const ModelType * model, const std::vector<itk::Point<double, 3>> & x)
{
  auto out = ModelType::New();
  out->DeepCopy(model);
  for (itk::IdentifierType v = 0; v < x.size(); ++v)
    out->SetPoint(v, x[v]);
  return out;
}

// The largest difference between the strain filter's per-segment means of Err, Ecc, Ell (the deformed model
// against the reference, averaged as averageDeformation says) and the phantom's exact ones averaged the same way
// (dbm_strain::ExactSegmentStrain): over segments 1-16, and at the apical cap (17), where the radial and
// circumferential directions turn about the axis within a tetrahedron.
std::array<double, 2>
WorstSegmentMeanError(const ModelType * reference, const ModelType * deformed, const itk::CardiacPhantom * phantom,
                      double phase, bool averageDeformation = false)
{
  auto filter = itk::MyocardialStrainFilter::New();
  filter->SetInput(deformed);
  filter->SetReference(reference);
  filter->SetAverageDeformationGradient(averageDeformation);
  filter->Update();
  const auto            exact = dbm_strain::ExactSegmentStrain(reference, phantom, phase, averageDeformation);
  std::array<double, 2> worst{ { 0.0, 0.0 } };
  for (const auto & s : filter->GetSegmentMeans())
  {
    const auto & e = exact.at(s.first);
    const double d[3] = { s.second.Radial - e[0], s.second.Circumferential - e[1], s.second.Longitudinal - e[2] };
    for (const double x : d)
      worst[s.first == 17] = std::max(worst[s.first == 17], std::abs(x));
  }
  return worst;
}
} // namespace

TEST(MyocardialStrainFilter, ExactPhantomMotionGivesTheExactStrainToTheDiscretisationError)
{
  // The phantom's model, each vertex moved by the phantom's exact map to end-systole: the piecewise-constant
  // strain of the linear tetrahedra against the exact Green-Lagrange strain at the barycentres, as the mean of the
  // strain and as the strain of the mean deformation gradient.
  auto phantom = itk::CardiacPhantom::New();
  phantom->SetEllipticity(1.0);
  phantom->SetPapillaryMuscles(false);
  const double phase = phantom->GetEndSystolicPhase();
  for (const bool averageDeformation : { false, true })
  {
    double worstMean[2] = { 0.0, 0.0 };
    for (const unsigned int refine : { 1u, 2u })
    {
      const auto reference = PhantomReferenceModel(phantom, refine);
      auto       x = itk::TetrahedralMeshTopology::GetPositions(reference);
      for (auto & p : x)
        p = phantom->MapToPhase(p, phase);
      const auto worst =
        WorstSegmentMeanError(reference, WithPositions(reference, x), phantom, phase, averageDeformation);
      worstMean[refine - 1] = std::max(worst[0], worst[1]);
      std::cout << (averageDeformation ? "mean deformation" : "mean strain") << ", refinement " << refine << ": "
                << reference->GetNumberOfCells() << " tetrahedra, largest segment-mean error " << worstMean[refine - 1]
                << std::endl;
    }
    EXPECT_LT(worstMean[0], 0.02);
    EXPECT_LT(worstMean[1], 0.75 * worstMean[0]); // first order: halving the size about halves the error
  }
}

TEST(MyocardialStrainFilter, TheMeanDeformationIsNotBiasedByRipples)
{
  // The generic model contracted about its axis (x -> c + lambda P (x - c) + (1 - P)(x - c), P the projection
  // off the axis): a homogeneous strain, Err = Ecc = (lambda^2 - 1) / 2 and Ell = 0 in every tetrahedron and
  // segment. Then rippled, each vertex moved radially by a (r / R) sin(12 theta + 0.3): no net motion over any whole
  // number of ripples, and every AHA segment but the cap spans a whole number (2 or 3). The strain of the mean
  // deformation stays at the contraction's; the mean of the strain gains about half the variance of the ripple's
  // gradient (a k / R)^2 / 2 / 2, here 0.02-0.04, as stretch.
  auto          model = GenericModel(24, 48);
  const double  lambda = 0.9, a = 1.0, R = 30.0;
  const double  exact = 0.5 * (lambda * lambda - 1.0);
  const auto    axis = VF::ComputeLongAxis(model, itk::TetrahedralMeshTopology(model)); // the filter's frame
  const Vector3 el(axis.Direction[0], axis.Direction[1], axis.Direction[2]);
  const Vector3 c(axis.Centre[0], axis.Centre[1], axis.Centre[2]);
  const Vector3 e1 = el.unitOrthogonal(), e2 = el.cross(e1);
  const auto    contracted = [&](double amplitude) {
    auto deformed = ModelType::New();
    deformed->DeepCopy(model);
    for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
    {
      const auto    p = model->GetPoint(v);
      const Vector3 d = Vector3(p[0], p[1], p[2]) - c;
      const Vector3 off = d - el * el.dot(d);
      const double  r = off.norm(), theta = std::atan2(off.dot(e2), off.dot(e1));
      Vector3       q = c + el * el.dot(d) + lambda * off;
      if (r > 1e-9)
        q += (amplitude * r / R * std::sin(12.0 * theta + 0.3)) * off / r;
      deformed->SetPoint(v, ModelType::PointType(q.data()));
    }
    return deformed;
  };
  auto filter = itk::MyocardialStrainFilter::New();
  filter->SetReference(model);
  // Without the ripples every tetrahedron has the same local F, and the two averages agree, the fibre's too.
  filter->SetInput(contracted(0.0));
  filter->Update();
  const auto meanStrain = filter->GetSegmentMeans();
  filter->AverageDeformationGradientOn();
  filter->Update();
  for (const auto & s : filter->GetSegmentMeans())
  {
    const auto & m = meanStrain.at(s.first);
    EXPECT_NEAR(s.second.Circumferential, m.Circumferential, 1e-12) << "segment " << s.first;
    EXPECT_NEAR(s.second.Fibre, m.Fibre, 1e-12) << "segment " << s.first;
    EXPECT_LT(s.second.Fibre, 0.5 * exact) << "segment " << s.first; // fibres run mostly round the wall
  }
  filter->SetInput(contracted(a));
  double worst[2] = { 0.0, 0.0 }, leastBias = 1.0;
  for (const bool averageDeformation : { false, true })
  {
    filter->SetAverageDeformationGradient(averageDeformation);
    filter->Update();
    for (const auto & s : filter->GetSegmentMeans())
    {
      if (s.first == 17)
        continue;
      const double errors[3] = { s.second.Radial - exact, s.second.Circumferential - exact, s.second.Longitudinal };
      for (const double e : errors)
        worst[averageDeformation] = std::max(worst[averageDeformation], std::abs(e));
      if (!averageDeformation)
        leastBias = std::min(leastBias, s.second.Circumferential - exact);
    }
    std::cout << (averageDeformation ? "mean deformation" : "mean strain") << ": worst segment error "
              << worst[averageDeformation] << " (exact Err = Ecc = " << exact << ", Ell = 0), GCS "
              << filter->GetGlobalMeans().Circumferential << std::endl;
  }
  EXPECT_GT(leastBias, 0.01); // every segment's mean of the strain reads the ripples as stretch
  EXPECT_LT(worst[1], 0.005);
  EXPECT_NEAR(filter->GetGlobalMeans().Circumferential, exact, 0.005);
}

TEST(TensorMassStiffness, ElasticWallBetweenExactSurfacesGivesTheExactSegmentStrain)
{
  // What the tracker's strain can reach: the phantom's exact motion imposed on the model's surfaces only, and the
  // wall in between placed by the tracker's elasticity (isotropic, nu = 0.45, rest shape the previous frame's, as
  // TemporalMeshTracker's PreviousFrame mode: one static solve per frame from end-diastole to end-systole). The
  // segment means stay within the discretisation error of the exact ones, so a tracked strain further off comes
  // from where the fit puts the surfaces, not from the elastic model of the wall.
  auto phantom = itk::CardiacPhantom::New();
  phantom->SetEllipticity(1.0);
  phantom->SetPapillaryMuscles(false);
  const double                       endSystole = phantom->GetEndSystolicPhase();
  const auto                         reference = PhantomReferenceModel(phantom, 1);
  const auto                         X0 = itk::TetrahedralMeshTopology::GetPositions(reference);
  const itk::TetrahedralMeshTopology topology(reference);
  using Stiffness = itk::TensorMassStiffness;
  const std::vector<Stiffness::Vector3>  fibres(reference->GetNumberOfCells(), Stiffness::Vector3::Zero());
  const std::vector<Stiffness::Material> materials(reference->GetNumberOfCells(),
                                                   Stiffness::Material::Isotropic(1.0, 0.45));
  const auto                             axis = phantom->GetLongAxis();
  std::array<double, 2> worst[2]; // segments 1-16 and the apical cap: the elastic wall, and with the epicardium off
  for (const unsigned int off : { 0u, 1u })
  {
    const double offset = 0.25 * off; // mm
    auto         x = X0;
    for (unsigned int frame = 1; frame <= 5; ++frame)
    {
      const double                    phase = endSystole * frame / 5.0;
      const auto                      K = Stiffness::Assemble(topology, x, fibres, materials);
      std::vector<char>               fixed(3 * x.size(), 0);
      std::vector<Stiffness::Vector3> u(x.size(), Stiffness::Vector3::Zero()), f(x.size(), Stiffness::Vector3::Zero());
      unsigned int                    surface = 0;
      for (itk::IdentifierType v = 0; v < x.size(); ++v)
      {
        const int tag = reference->GetSurfaceTag(v);
        if (tag == 0)
        {
          continue;
        }
        auto y = phantom->MapToPhase(X0[v], phase);
        if (frame == 5 && (tag & static_cast<int>(itk::SurfaceTagFlag::Epicardium)) &&
            !(tag & static_cast<int>(itk::SurfaceTagFlag::Base)))
        {
          // The epicardium placed offset further out, radially from the axis, at end-systole.
          auto r = y - phantom->GetCenter();
          r -= axis * (r * axis);
          if (r.GetNorm() > 1e-9)
          {
            y += r * (offset / r.GetNorm());
          }
        }
        for (unsigned int d = 0; d < 3; ++d)
        {
          u[v][d] = y[d] - x[v][d];
          fixed[3 * v + d] = 1;
        }
        ++surface;
      }
      ASSERT_GT(surface, 0u);
      ASSERT_LT(surface, x.size()); // an interior to solve for
      Stiffness::SolveStatic(topology, K, f, fixed, u);
      for (itk::IdentifierType v = 0; v < x.size(); ++v)
        for (unsigned int d = 0; d < 3; ++d)
          x[v][d] += u[v][d];
    }
    const auto deformed = WithPositions(reference, x);
    EXPECT_NO_THROW(deformed->CheckTetrahedra());
    worst[off] = WorstSegmentMeanError(reference, deformed, phantom, endSystole);
    std::cout << "surfaces exact" << (off ? ", epicardium 0.25 mm out at end-systole" : "")
              << ": largest segment-mean error " << worst[off][0] << " (segments 1-16), " << worst[off][1]
              << " (apical cap)" << std::endl;
  }
  // The exact motion on every vertex gives 0.0075 on segments 1-16 and 0.016 on the cap at this size.
  EXPECT_LT(worst[0][0], 0.015);
  EXPECT_LT(worst[0][1], 0.035);
  // A quarter of a millimetre on one surface is most of the 0.03 the tracker is asked for: the budget of the
  // fit's surfaces.
  EXPECT_GT(worst[1][0], 0.025);
}
