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
#ifndef itkCardiacPhantom_h
#define itkCardiacPhantom_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkMatrix.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkPoint.h"
#include "itkVector.h"

namespace itk
{
/** \class CardiacPhantom
 * \brief Analytic beating left ventricle (with a right-ventricular cavity, papillary muscles and a chest wall
 * beside it) with exact ground truth: the test object for every stage of the module (Sermesant et al. 2003,
 * sections 3 to 6), independent of the stages (it shares no code with them).
 *
 * Shape, in the phantom's own frame (mm): the LV cavity is the inside of the spheroid
 * (x^2 + y^2 / e^2) / rs^2 + z^2 / rl^2 < 1 below the base plane z = BaseHeight, the myocardium the shell
 * out to the epicardial spheroid; e = Ellipticity gives an elliptical short-axis section. The frame is
 * placed in the world with its origin at Center and its z axis along LongAxis (apex to base), so the
 * long axis is tilted and off the grid centre: fitting the generic model to it is a real task. Defaults:
 * endocardium 27 / 52 mm, epicardium 37 / 61 mm, base z = 28 mm, e = 0.88 (end-diastolic cavity 120.8 mL,
 * myocardium 131.6 mL), EF 0.55, 13 % longitudinal shortening, 12 degrees twist, end-systole at phase 0.35;
 * the generic model (LeftVentricleModelSource) is deliberately another shape.
 *
 * Motion at cycle phase p in [0, 1) (end-diastole at 0, end-systole at EndSystolicPhase), in the frame scaled
 * back to circular sections (y / e), with cylindrical radius r, activation s(p) rising smoothly from 0 to 1
 * at end-systole and back:
 * - longitudinal shortening towards the epicardial apex z_a = -rl_epi: z' = z_a + lambda (z - z_a);
 * - radial motion per slice: r' = alpha r in the cavity (r < R_endo(z)); r'^2 = alpha^2 R_endo^2 +
 *   (r^2 - R_endo^2) / lambda in the myocardium, which keeps its volume exactly (incompressible, so the wall
 *   thickens); outside the epicardium r'^2 = r_epi'^2 + r^2 - R_epi^2;
 * - twist: a rotation about the long axis by s Twist (z - z_a) / (BaseHeight - z_a).
 * with lambda = 1 - s (1 - lambda_ES), alpha^2 = 1 - s (1 - alpha_ES^2), lambda_ES = 1 - LongitudinalShortening
 * and alpha_ES^2 = (1 - EjectionFraction) / lambda_ES. The map is smooth inside each tissue, continuous
 * across the surfaces, and invertible in closed form. Hence, exactly: cavity volume V(p) = alpha^2 lambda V(0)
 * (papillary muscles counted in the cavity, as expert contours do), EF = EjectionFraction, constant
 * myocardial volume, and the deformation gradient (by forward-mode automatic differentiation of the map, so
 * exact to rounding) and Green-Lagrange strain E = (F^T F - I) / 2 at any point and phase.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT CardiacPhantom : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CardiacPhantom);

  using Self = CardiacPhantom;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CardiacPhantom, Object);

  using PointType = Point<double, 3>;
  using VectorType = Vector<double, 3>;
  using MatrixType = Matrix<double, 3, 3>;

  /** Tissue classes of TissueAt(); also the values of the label modality of CardiacPhantomImageSource. */
  enum class Tissue : int
  {
    Background = 0,
    LVCavity = 1,
    LVMyocardium = 2,
    RVCavity = 3,
    RVMyocardium = 4,
    ChestWall = 5,
    PapillaryMuscle = 6
  };

  itkSetMacro(EndocardialShortRadius, double);
  itkGetConstMacro(EndocardialShortRadius, double);
  itkSetMacro(EndocardialLongRadius, double);
  itkGetConstMacro(EndocardialLongRadius, double);
  itkSetMacro(EpicardialShortRadius, double);
  itkGetConstMacro(EpicardialShortRadius, double);
  itkSetMacro(EpicardialLongRadius, double);
  itkGetConstMacro(EpicardialLongRadius, double);
  itkSetMacro(BaseHeight, double);
  itkGetConstMacro(BaseHeight, double);
  /** Short-axis ratio y / x of the sections (1: circular). */
  itkSetMacro(Ellipticity, double);
  itkGetConstMacro(Ellipticity, double);
  itkSetMacro(Center, PointType);
  itkGetConstMacro(Center, PointType);
  /** Direction of the long axis, apex to base (normalised when set). */
  void
  SetLongAxis(const VectorType & axis);
  itkGetConstMacro(LongAxis, VectorType);
  itkSetMacro(RightVentricle, bool);
  itkGetConstMacro(RightVentricle, bool);
  itkBooleanMacro(RightVentricle);
  itkSetMacro(PapillaryMuscles, bool);
  itkGetConstMacro(PapillaryMuscles, bool);
  itkBooleanMacro(PapillaryMuscles);
  itkSetMacro(ChestWall, bool);
  itkGetConstMacro(ChestWall, bool);
  itkBooleanMacro(ChestWall);

  itkSetMacro(EjectionFraction, double);
  itkGetConstMacro(EjectionFraction, double);
  /** Fraction of the long-axis length lost at end-systole. */
  itkSetMacro(LongitudinalShortening, double);
  itkGetConstMacro(LongitudinalShortening, double);
  /** Rotation of the base relative to the apex at end-systole, degrees. */
  itkSetMacro(Twist, double);
  itkGetConstMacro(Twist, double);
  itkSetMacro(EndSystolicPhase, double);
  itkGetConstMacro(EndSystolicPhase, double);
  /** Duration of the cycle in ms (the time step of a 4D sequence is CycleDuration / frames). */
  itkSetMacro(CycleDuration, double);
  itkGetConstMacro(CycleDuration, double);

  /** Throws if a parameter is out of range (radii, base plane, EF, shortening, phases). */
  void
  Validate() const;

  /** Activation s(p) in [0, 1]: 0 at end-diastole (p = 0), 1 at end-systole. */
  double
  GetActivation(double phase) const;

  /** Where the material point at reference (end-diastolic) position x is at the given phase, and back. */
  PointType
  MapToPhase(const PointType & reference, double phase) const;
  PointType
  MapToReference(const PointType & current, double phase) const;
  VectorType
  GetDisplacement(const PointType & reference, double phase) const;
  /** d MapToPhase / d reference, world coordinates. */
  MatrixType
  GetDeformationGradient(const PointType & reference, double phase) const;
  MatrixType
  GetGreenLagrangeStrain(const PointType & reference, double phase) const;

  /** Exact volumes (mm^3). */
  double
  GetCavityVolume(double phase) const;
  double
  GetMyocardiumVolume() const;
  /** (V(0) - V(ES)) / V(0) of the volume curve. */
  double
  GetTrueEjectionFraction() const;

  /** A point of the true LV endocardial (or epicardial) surface at the given phase: u in [0, 1] runs from the
   * apex (0) to the base plane (1) along the spheroid's meridian, v in [0, 2 pi) around the long axis. For
   * scoring segmentations and fits against the exact boundary. */
  PointType
  GetSurfacePoint(bool epicardium, double u, double v, double phase) const;

  /** Tissue at a world point at the given phase. */
  Tissue
  TissueAt(const PointType & current, double phase) const;
  /** Position along the long axis of a world point, 0 at the epicardial apex and 1 at the base plane. */
  double
  GetLongAxisPosition(const PointType & world) const;

protected:
  CardiacPhantom();
  ~CardiacPhantom() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  struct Motion
  {
    double alpha2;
    double lambda;
    double twist; // radians at the base
  };
  Motion
  MotionAt(double phase) const;
  Tissue
  ReferenceTissue(const PointType & q) const;
  void
  GetFrame(VectorType & ex, VectorType & ey) const;
  /** World -> circular frame (y / e) and back. */
  PointType
  ToCircular(const PointType & world) const;
  PointType
  FromCircular(const PointType & q) const;

  double     m_EndocardialShortRadius{ 27.0 };
  double     m_EndocardialLongRadius{ 52.0 };
  double     m_EpicardialShortRadius{ 37.0 };
  double     m_EpicardialLongRadius{ 61.0 };
  double     m_BaseHeight{ 28.0 };
  double     m_Ellipticity{ 0.88 };
  PointType  m_Center;
  VectorType m_LongAxis;
  bool       m_RightVentricle{ true };
  bool       m_PapillaryMuscles{ true };
  bool       m_ChestWall{ true };
  double     m_EjectionFraction{ 0.55 };
  double     m_LongitudinalShortening{ 0.13 };
  double     m_Twist{ 12.0 };
  double     m_EndSystolicPhase{ 0.35 };
  double     m_CycleDuration{ 800.0 };
};
} // namespace itk

#endif
