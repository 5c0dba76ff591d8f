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
// ITK's basic object checks for every itk::Object of the module: the class and superclass names of
// itkTypeMacro (ITK_EXERCISE_BASIC_OBJECT_METHODS), and Print on a default-constructed object, which must run
// and list the object's parameters (a few named per class).
#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkBiomechanicalModelSeriesWriter.h"
#include "itkBoundaryPointSearch.h"
#include "itkCardiacMotionAnalyzer.h"
#include "itkCardiacPhantomImageSource.h"
#include "itkCineImageSeriesReader.h"
#include "itkImageToModelDataFilter.h"
#include "itkLeftVentricleInitializer.h"
#include "itkLeftVentricleModelSource.h"
#include "itkMeshToImageRasterizer.h"
#include "itkMyocardialStrainFilter.h"
#include "itkPointSetTransformEstimation.h"
#include "itkSliceIntensityNormalizationImageFilter.h"
#include "itkSymmetricAffineICPRegistration.h"
#include "itkTemporalMeshTracker.h"
#include "itkTensorMassDeformableMeshFilter.h"
#include "itkTestingMacros.h"
#include "itkVTKUnstructuredGridMeshIO.h"
#include "itkVoronoiLabelFill.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace
{
using ImageType = itk::Image<float, 3>;
using SequenceType = itk::Image<float, 4>;

template <typename TObject>
std::string
PrintOf(const TObject * object)
{
  std::ostringstream out;
  object->Print(out);
  return out.str();
}

// Runs ITK's macro (which returns EXIT_FAILURE from the enclosing function) and checks the printed parameters.
#define DBM_EXERCISE(object, ClassName, SuperclassName, ...)                                                           \
  {                                                                                                                    \
    const auto exercise = [&]() -> int {                                                                               \
      ITK_EXERCISE_BASIC_OBJECT_METHODS(object, ClassName, SuperclassName);                                            \
      return EXIT_SUCCESS;                                                                                             \
    };                                                                                                                 \
    EXPECT_EQ(exercise(), EXIT_SUCCESS);                                                                               \
    const std::string printed = PrintOf(object.GetPointer());                                                          \
    for (const char * name : { __VA_ARGS__ })                                                                          \
    {                                                                                                                  \
      EXPECT_NE(printed.find(std::string(name) + ":"), std::string::npos) << name << " not in\n" << printed;           \
    }                                                                                                                  \
  }                                                                                                                    \
  ITK_MACROEND_NOOP_STATEMENT
} // namespace

TEST(BiomechanicalModel, BasicObjectMethods)
{
  auto object = itk::BiomechanicalModel::New();
  DBM_EXERCISE(object, BiomechanicalModel, Mesh, "Number Of Points");
}

TEST(BiomechanicalModelFileReader, BasicObjectMethods)
{
  auto object = itk::BiomechanicalModelFileReader::New();
  DBM_EXERCISE(object, BiomechanicalModelFileReader, MeshSource, "FileName");
}

TEST(BiomechanicalModelFileWriter, BasicObjectMethods)
{
  auto object = itk::BiomechanicalModelFileWriter::New();
  DBM_EXERCISE(object, BiomechanicalModelFileWriter, ProcessObject, "FileName");
}

TEST(BiomechanicalModelSeriesWriter, BasicObjectMethods)
{
  auto object = itk::BiomechanicalModelSeriesWriter::New();
  DBM_EXERCISE(object, BiomechanicalModelSeriesWriter, Object, "FileName", "Frames written");
}

TEST(BoundaryPointSearch, BasicObjectMethods)
{
  auto object = itk::BoundaryPointSearch<ImageType>::New();
  DBM_EXERCISE(object, BoundaryPointSearch, Object, "AnisotropyWeighting", "ProfileSmoothing", "ExtentScale");
}

TEST(CardiacMotionAnalyzer, BasicObjectMethods)
{
  auto object = itk::CardiacMotionAnalyzer<SequenceType>::New();
  DBM_EXERCISE(object, CardiacMotionAnalyzer, Object, "SearchExtent", "StartFrame", "NormalizeSliceIntensities");
}

TEST(CardiacPhantom, BasicObjectMethods)
{
  auto object = itk::CardiacPhantom::New();
  DBM_EXERCISE(object, CardiacPhantom, Object, "Endocardium (short, long)", "EjectionFraction", "BaseHeight");
}

TEST(CardiacPhantomImageSource, BasicObjectMethods)
{
  auto object = itk::CardiacPhantomImageSource<ImageType>::New();
  DBM_EXERCISE(object, CardiacPhantomImageSource, ImageSource, "Modality", "Size", "Phase");
}

TEST(CineImageSeriesReader, BasicObjectMethods)
{
  auto object = itk::CineImageSeriesReader<SequenceType>::New();
  DBM_EXERCISE(object, CineImageSeriesReader, ImageSource, "Directory", "SeriesInstanceUID", "SliceSpacingTolerance");
}

TEST(ImageToModelDataFilter, BasicObjectMethods)
{
  auto object = itk::ImageToModelDataFilter<ImageType>::New();
  DBM_EXERCISE(
    object, ImageToModelDataFilter, ModelAndImageToModelFilter, "Statistic", "VolumeWeighted", "OutputArrayName");
}

TEST(LeftVentricleInitializer, BasicObjectMethods)
{
  auto object = itk::LeftVentricleInitializer<SequenceType>::New();
  DBM_EXERCISE(object, LeftVentricleInitializer, Object, "Modality");
}

TEST(LeftVentricleModelSource, BasicObjectMethods)
{
  auto object = itk::LeftVentricleModelSource::New();
  DBM_EXERCISE(object, LeftVentricleModelSource, MeshSource, "Endocardium (short, long)", "BaseHeight", "Zoning");
}

TEST(MeshToImageRasterizer, BasicObjectMethods)
{
  auto object = itk::MeshToImageRasterizer<itk::Image<int, 3>>::New();
  DBM_EXERCISE(
    object, MeshToImageRasterizer, ImageSource, "OutputMode", "CellArrayName", "OutsideValue", "ReferenceImage");
}

TEST(MyocardialStrainFilter, BasicObjectMethods)
{
  auto object = itk::MyocardialStrainFilter::New();
  DBM_EXERCISE(object, MyocardialStrainFilter, MeshToMeshFilter, "Materials");
}

TEST(SliceIntensityNormalizationImageFilter, BasicObjectMethods)
{
  auto object = itk::SliceIntensityNormalizationImageFilter<SequenceType>::New();
  DBM_EXERCISE(object, SliceIntensityNormalizationImageFilter, ImageToImageFilter, "SliceDimension", "Scales");
}

TEST(SymmetricAffineICPRegistration, BasicObjectMethods)
{
  auto object = itk::SymmetricAffineICPRegistration<ImageType>::New();
  DBM_EXERCISE(object,
               SymmetricAffineICPRegistration,
               ModelAndImageToModelFilter,
               "Criterion",
               "FinalStage",
               "MaximumIterationsPerStage",
               "ConvergenceTolerance",
               "InitialTransform");
}

TEST(TemporalMeshTracker, BasicObjectMethods)
{
  auto object = itk::TemporalMeshTracker<SequenceType>::New();
  DBM_EXERCISE(object, TemporalMeshTracker, ProcessObject, "StartFrame", "GlobalRegistration", "BidirectionalTracking");
}

TEST(TensorMassDeformableMeshFilter, BasicObjectMethods)
{
  auto object = itk::TensorMassDeformableMeshFilter<ImageType>::New();
  DBM_EXERCISE(object,
               TensorMassDeformableMeshFilter,
               ModelAndImageToModelFilter,
               "SolverMode",
               "Preconditioning",
               "ExternalWeight",
               "MaximumNumberOfIterations");
}

TEST(VTKUnstructuredGridMeshIO, BasicObjectMethods)
{
  auto object = itk::VTKUnstructuredGridMeshIO::New();
  DBM_EXERCISE(object, VTKUnstructuredGridMeshIO, MeshIOBase, "PointDataArrayName", "CellDataArrayName");
}

TEST(VoronoiLabelFill, BasicObjectMethods)
{
  auto object = itk::VoronoiLabelFill<itk::Image<unsigned short, 3>>::New();
  DBM_EXERCISE(object, VoronoiLabelFill, ImageToImageFilter, "BackgroundValue", "MaximumDistance");
}

// Every enumerator prints its qualified name (ITK's convention for enumerations), so PrintSelf shows names.
template <typename TEnum>
void
ExpectNames(const std::vector<std::pair<TEnum, std::string>> & expected)
{
  for (const auto & e : expected)
  {
    std::ostringstream out;
    out << e.first;
    EXPECT_EQ(out.str(), e.second);
  }
  std::ostringstream out;
  out << static_cast<TEnum>(99);
  EXPECT_EQ(out.str().compare(0, 17, "INVALID VALUE FOR"), 0) << out.str();
}

TEST(MeshToImageRasterizer, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::MeshToImageRasterizerEnums::OutputMode>(
    { { itk::MeshToImageRasterizerEnums::OutputMode::TetrahedronId,
        "itk::MeshToImageRasterizerEnums::OutputMode::TetrahedronId" },
      { itk::MeshToImageRasterizerEnums::OutputMode::CellValue,
        "itk::MeshToImageRasterizerEnums::OutputMode::CellValue" },
      { itk::MeshToImageRasterizerEnums::OutputMode::Coverage,
        "itk::MeshToImageRasterizerEnums::OutputMode::Coverage" } });
}

TEST(CardiacPhantomImageSource, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::CardiacPhantomImageSourceEnums::Modality>(
    { { itk::CardiacPhantomImageSourceEnums::Modality::BrightBloodMR,
        "itk::CardiacPhantomImageSourceEnums::Modality::BrightBloodMR" },
      { itk::CardiacPhantomImageSourceEnums::Modality::BlackBloodMR,
        "itk::CardiacPhantomImageSourceEnums::Modality::BlackBloodMR" },
      { itk::CardiacPhantomImageSourceEnums::Modality::SPECT, "itk::CardiacPhantomImageSourceEnums::Modality::SPECT" },
      { itk::CardiacPhantomImageSourceEnums::Modality::TissueLabels,
        "itk::CardiacPhantomImageSourceEnums::Modality::TissueLabels" } });
  ExpectNames<itk::CardiacPhantomImageSourceEnums::GridPreset>(
    { { itk::CardiacPhantomImageSourceEnums::GridPreset::SPECT64,
        "itk::CardiacPhantomImageSourceEnums::GridPreset::SPECT64" },
      { itk::CardiacPhantomImageSourceEnums::GridPreset::BlackBlood256x256x9,
        "itk::CardiacPhantomImageSourceEnums::GridPreset::BlackBlood256x256x9" },
      { itk::CardiacPhantomImageSourceEnums::GridPreset::BFFE256x256x18,
        "itk::CardiacPhantomImageSourceEnums::GridPreset::BFFE256x256x18" } });
  ExpectNames<itk::CardiacPhantomImageSourceEnums::Noise>(
    { { itk::CardiacPhantomImageSourceEnums::Noise::None, "itk::CardiacPhantomImageSourceEnums::Noise::None" },
      { itk::CardiacPhantomImageSourceEnums::Noise::Gaussian, "itk::CardiacPhantomImageSourceEnums::Noise::Gaussian" },
      { itk::CardiacPhantomImageSourceEnums::Noise::Rician, "itk::CardiacPhantomImageSourceEnums::Noise::Rician" } });
}

TEST(ImageToModelDataFilter, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::ImageToModelDataFilterEnums::Statistic>(
    { { itk::ImageToModelDataFilterEnums::Statistic::Mean, "itk::ImageToModelDataFilterEnums::Statistic::Mean" },
      { itk::ImageToModelDataFilterEnums::Statistic::Median, "itk::ImageToModelDataFilterEnums::Statistic::Median" },
      { itk::ImageToModelDataFilterEnums::Statistic::MajorityLabel,
        "itk::ImageToModelDataFilterEnums::Statistic::MajorityLabel" },
      { itk::ImageToModelDataFilterEnums::Statistic::Count, "itk::ImageToModelDataFilterEnums::Statistic::Count" },
      { itk::ImageToModelDataFilterEnums::Statistic::PrincipalDirection,
        "itk::ImageToModelDataFilterEnums::Statistic::PrincipalDirection" },
      { itk::ImageToModelDataFilterEnums::Statistic::VertexLinear,
        "itk::ImageToModelDataFilterEnums::Statistic::VertexLinear" },
      { itk::ImageToModelDataFilterEnums::Statistic::VertexNearest,
        "itk::ImageToModelDataFilterEnums::Statistic::VertexNearest" } });
}

TEST(SymmetricAffineICPRegistration, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::SymmetricAffineICPRegistrationEnums::Stage>(
    { { itk::SymmetricAffineICPRegistrationEnums::Stage::Rigid,
        "itk::SymmetricAffineICPRegistrationEnums::Stage::Rigid" },
      { itk::SymmetricAffineICPRegistrationEnums::Stage::Similarity,
        "itk::SymmetricAffineICPRegistrationEnums::Stage::Similarity" },
      { itk::SymmetricAffineICPRegistrationEnums::Stage::Affine,
        "itk::SymmetricAffineICPRegistrationEnums::Stage::Affine" } });
}

TEST(TensorMassDeformableMeshFilter, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::TensorMassDeformableMeshFilterEnums::SolverMode>(
    { { itk::TensorMassDeformableMeshFilterEnums::SolverMode::Explicit,
        "itk::TensorMassDeformableMeshFilterEnums::SolverMode::Explicit" },
      { itk::TensorMassDeformableMeshFilterEnums::SolverMode::Static,
        "itk::TensorMassDeformableMeshFilterEnums::SolverMode::Static" } });
}

TEST(TemporalMeshTracker, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::TemporalMeshTrackerEnums::RestShapeMode>(
    { { itk::TemporalMeshTrackerEnums::RestShapeMode::PreviousFrame,
        "itk::TemporalMeshTrackerEnums::RestShapeMode::PreviousFrame" },
      { itk::TemporalMeshTrackerEnums::RestShapeMode::StartFrame,
        "itk::TemporalMeshTrackerEnums::RestShapeMode::StartFrame" } });
  ExpectNames<itk::TemporalMeshTrackerEnums::Pass>(
    { { itk::TemporalMeshTrackerEnums::Pass::StartFrameFit, "itk::TemporalMeshTrackerEnums::Pass::StartFrameFit" },
      { itk::TemporalMeshTrackerEnums::Pass::Forward, "itk::TemporalMeshTrackerEnums::Pass::Forward" },
      { itk::TemporalMeshTrackerEnums::Pass::Backward, "itk::TemporalMeshTrackerEnums::Pass::Backward" } });
}

TEST(LeftVentricleInitializer, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::LeftVentricleInitializerEnums::Modality>(
    { { itk::LeftVentricleInitializerEnums::Modality::BrightBloodMR,
        "itk::LeftVentricleInitializerEnums::Modality::BrightBloodMR" },
      { itk::LeftVentricleInitializerEnums::Modality::BlackBloodMR,
        "itk::LeftVentricleInitializerEnums::Modality::BlackBloodMR" },
      { itk::LeftVentricleInitializerEnums::Modality::SPECT, "itk::LeftVentricleInitializerEnums::Modality::SPECT" } });
}

TEST(LeftVentricleModelSource, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::LeftVentricleModelSourceEnums::Zoning>(
    { { itk::LeftVentricleModelSourceEnums::Zoning::AHA17, "itk::LeftVentricleModelSourceEnums::Zoning::AHA17" },
      { itk::LeftVentricleModelSourceEnums::Zoning::Levels, "itk::LeftVentricleModelSourceEnums::Zoning::Levels" } });
  ExpectNames<itk::LeftVentricleModelSourceEnums::Subdivision>(
    { { itk::LeftVentricleModelSourceEnums::Subdivision::Kuhn,
        "itk::LeftVentricleModelSourceEnums::Subdivision::Kuhn" },
      { itk::LeftVentricleModelSourceEnums::Subdivision::Reflected,
        "itk::LeftVentricleModelSourceEnums::Subdivision::Reflected" } });
}

TEST(PointSetTransformEstimation, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::PointSetTransformEstimationEnums::Criterion>(
    { { itk::PointSetTransformEstimationEnums::Criterion::LeastSquares,
        "itk::PointSetTransformEstimationEnums::Criterion::LeastSquares" },
      { itk::PointSetTransformEstimationEnums::Criterion::Symmetric,
        "itk::PointSetTransformEstimationEnums::Criterion::Symmetric" } });
}

TEST(BoundaryPointSearch, EnumerationsPrintTheirNames)
{
  ExpectNames<itk::BoundaryPointSearchEnums::SurfaceClass>(
    { { itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumLV,
        "itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumLV" },
      { itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumRV,
        "itk::BoundaryPointSearchEnums::SurfaceClass::EndocardiumRV" },
      { itk::BoundaryPointSearchEnums::SurfaceClass::Epicardium,
        "itk::BoundaryPointSearchEnums::SurfaceClass::Epicardium" },
      { itk::BoundaryPointSearchEnums::SurfaceClass::Base, "itk::BoundaryPointSearchEnums::SurfaceClass::Base" },
      { itk::BoundaryPointSearchEnums::SurfaceClass::Untagged,
        "itk::BoundaryPointSearchEnums::SurfaceClass::Untagged" } });
}

TEST(MeshToImageRasterizer, PrintSelfNamesTheOutputMode)
{
  auto rasterizer = itk::MeshToImageRasterizer<itk::Image<float, 3>>::New();
  rasterizer->SetOutputMode(itk::MeshToImageRasterizerEnums::OutputMode::Coverage);
  EXPECT_NE(PrintOf(rasterizer.GetPointer()).find("OutputMode: itk::MeshToImageRasterizerEnums::OutputMode::Coverage"),
            std::string::npos);
}
