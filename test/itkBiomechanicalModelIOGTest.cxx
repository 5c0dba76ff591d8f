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
#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkBiomechanicalModelSeriesWriter.h"
#include "itkImageFileIntegrity.h"
#include "itkImageFileWriter.h"
#include "itkMeshFileReader.h"
#include "itkMeshFileWriter.h"
#include "itkNiftiImageIOFactory.h"
#include "itkTetrahedralMeshTopology.h"
#include "itkVTKUnstructuredGridMeshIO.h"
#include "itkVTKUnstructuredGridMeshIOFactory.h"
#include "itksys/Directory.hxx"

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

namespace
{
using dbm_test::ExceptionText;
using dbm_test::ModelType;
using dbm_test::PointType;

// A cube of 6 tetrahedra with random (non-decimal) coordinates perturbation and every kind of array.
ModelType::Pointer
MakeAttributedModel()
{
  auto                                   model = dbm_test::MakeCube(10.0 / 3.0, 0.1);
  std::mt19937                           rng(42);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (unsigned int i = 0; i < model->GetNumberOfPoints(); ++i)
  {
    PointType p = model->GetPoint(i);
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] += u(rng);
    }
    model->SetPoint(i, p);
  }
  model->InitializeStandardAttributes();
  for (unsigned int c = 0; c < 6; ++c)
  {
    model->SetRegionLabel(c, static_cast<int>(c % 17) + 1);
    model->SetMaterialId(c, static_cast<int>(c % 2));
    itk::Vector<double, 3> f;
    f[0] = std::cos(0.3 * c);
    f[1] = std::sin(0.3 * c);
    f[2] = 0.0;
    model->SetFibreDirection(c, f);
  }
  for (unsigned int v = 0; v < 8; ++v)
  {
    model->SetSurfaceTag(v, static_cast<int>(v));
  }
  auto & tensor = model->AddCellArray("GreenLagrangeStrain", 9, itk::ModelDataArray::ValueKind::Real);
  for (double & x : tensor.Values)
  {
    x = u(rng) / 3.0;
  }
  auto & scalar = model->AddPointArray("Displacement", 3, itk::ModelDataArray::ValueKind::Real);
  for (double & x : scalar.Values)
  {
    x = u(rng) * 1e-7;
  }
  model->AddCellArray("VoxelCount", 1, itk::ModelDataArray::ValueKind::Integer, 3000000000.0); // beyond int32
  return model;
}

void
WriteModel(const ModelType * model, const std::string & path)
{
  auto writer = itk::BiomechanicalModelFileWriter::New();
  writer->SetInput(model);
  writer->SetFileName(path);
  writer->Write();
}

ModelType::Pointer
ReadModel(const std::string & path)
{
  auto reader = itk::BiomechanicalModelFileReader::New();
  reader->SetFileName(path);
  reader->Update();
  return reader->GetOutput();
}

void
WriteText(const std::string & path, const std::string & text)
{
  std::ofstream out(path.c_str(), std::ios::binary);
  out << text;
}

// A legacy ASCII unstructured grid: 4 points, the given cells section.
std::string
LegacyGrid(const std::string & points, const std::string & cells)
{
  return "# vtk DataFile Version 4.2\ntest\nASCII\nDATASET UNSTRUCTURED_GRID\n" + points + cells;
}
const std::string fourPoints = "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n";
} // namespace

class BiomechanicalModelFileReaderRoundTrip : public ::testing::TestWithParam<const char *>
{};

TEST_P(BiomechanicalModelFileReaderRoundTrip, EveryAttributeIsBitExact)
{
  auto              model = MakeAttributedModel();
  const std::string path = dbm_test::ScratchPath(std::string("roundtrip") + GetParam());
  WriteModel(model, path);
  auto back = ReadModel(path);
  ASSERT_EQ(back->GetNumberOfPoints(), model->GetNumberOfPoints());
  for (unsigned int i = 0; i < model->GetNumberOfPoints(); ++i)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(back->GetPoint(i)[d], model->GetPoint(i)[d]); // bit-exact, not near
    }
  }
  EXPECT_EQ(back->GetTetrahedra(), model->GetTetrahedra());
  ASSERT_EQ(back->GetCellArrays().size(), model->GetCellArrays().size());
  ASSERT_EQ(back->GetPointArrays().size(), model->GetPointArrays().size());
  for (const auto & a : model->GetCellArrays())
  {
    EXPECT_EQ(back->GetCellArray(a.first), a.second) << a.first;
  }
  for (const auto & a : model->GetPointArrays())
  {
    EXPECT_EQ(back->GetPointArray(a.first), a.second) << a.first;
  }
}

INSTANTIATE_TEST_SUITE_P(XMLAndLegacy, BiomechanicalModelFileReaderRoundTrip, ::testing::Values(".vtu", ".vtk"));

TEST(BiomechanicalModelFileWriter, VTKsOwnReaderSeesTheNamedArrays)
{
  auto              model = MakeAttributedModel();
  const std::string path = dbm_test::ScratchPath("vtkreader.vtu");
  WriteModel(model, path);
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid * grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfCells(), 6);
  EXPECT_EQ(grid->GetCellType(0), 10); // VTK_TETRA
  vtkDataArray * labels = grid->GetCellData()->GetArray("RegionLabel");
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(labels->GetComponent(5, 0), 6.0);
  vtkDataArray * fibres = grid->GetCellData()->GetArray("FibreDirection");
  ASSERT_NE(fibres, nullptr);
  EXPECT_EQ(fibres->GetNumberOfComponents(), 3);
  EXPECT_EQ(fibres->GetComponent(2, 1), std::sin(0.6));
  ASSERT_NE(grid->GetCellData()->GetArray("MaterialId"), nullptr);
  ASSERT_NE(grid->GetCellData()->GetArray("GreenLagrangeStrain"), nullptr);
  EXPECT_EQ(grid->GetCellData()->GetArray("GreenLagrangeStrain")->GetNumberOfComponents(), 9);
  ASSERT_NE(grid->GetPointData()->GetArray("SurfaceTag"), nullptr);
  EXPECT_EQ(grid->GetPointData()->GetArray("SurfaceTag")->GetComponent(6, 0), 6.0);
  ASSERT_NE(grid->GetPointData()->GetArray("Displacement"), nullptr);
}

TEST(BiomechanicalModelFileWriter, BadModelsAreRefusedBeforeWriting)
{
  auto model = dbm_test::MakeCube();
  auto tets = model->GetTetrahedra();
  std::swap(tets[2][0], tets[2][1]);
  model->SetGeometry(itk::TetrahedralMeshTopology::GetPositions(model), tets);
  const std::string path = dbm_test::ScratchPath("inverted.vtu");
  itksys::SystemTools::RemoveFile(path);
  const std::string text = ExceptionText([&] { WriteModel(model, path); });
  EXPECT_NE(text.find("tetrahedron 2"), std::string::npos) << text;
  EXPECT_NE(text.find("inverted"), std::string::npos) << text;
  EXPECT_FALSE(itksys::SystemTools::FileExists(path));
  EXPECT_NE(ExceptionText([&] { WriteModel(dbm_test::MakeCube(), dbm_test::ScratchPath("cube.obj")); }).find(".obj"),
            std::string::npos);
}

TEST(BiomechanicalModelFileReader, BadFilesGiveClearErrors)
{
  // Inverted tetrahedron in a file.
  const std::string inverted = dbm_test::ScratchPath("inverted.vtk");
  WriteText(inverted, LegacyGrid(fourPoints, "CELLS 1 5\n4 0 2 1 3\nCELL_TYPES 1\n10\n"));
  std::string text = ExceptionText([&] { ReadModel(inverted); });
  EXPECT_NE(text.find("inverted"), std::string::npos) << text;
  EXPECT_NE(text.find("inverted.vtk"), std::string::npos) << text;

  // Zero-volume tetrahedron.
  const std::string flat = dbm_test::ScratchPath("flat.vtk");
  WriteText(flat, LegacyGrid("POINTS 4 double\n0 0 0 1 0 0 0 1 0 1 1 0\n", "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n"));
  text = ExceptionText([&] { ReadModel(flat); });
  EXPECT_NE(text.find("degenerate"), std::string::npos) << text;

  // A cell that refers to a point the file does not have.
  const std::string missing = dbm_test::ScratchPath("missingpoint.vtk");
  WriteText(missing, LegacyGrid(fourPoints, "CELLS 1 5\n4 0 1 2 7\nCELL_TYPES 1\n10\n"));
  text = ExceptionText([&] { ReadModel(missing); });
  EXPECT_NE(text.find("point 7"), std::string::npos) << text;

  // Fewer points than declared.
  const std::string shortPoints = dbm_test::ScratchPath("shortpoints.vtk");
  WriteText(shortPoints,
            LegacyGrid("POINTS 4 double\n0 0 0 1 0 0 0 1 0\n", "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n"));
  text = ExceptionText([&] { ReadModel(shortPoints); });
  EXPECT_NE(text.find("POINTS value 9 is 'CELLS', not a finite number"), std::string::npos) << text;

  // A triangle where tetrahedra are expected.
  const std::string triangle = dbm_test::ScratchPath("triangle.vtk");
  WriteText(triangle, LegacyGrid(fourPoints, "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n"));
  text = ExceptionText([&] { ReadModel(triangle); });
  EXPECT_NE(text.find("cell 0 is a triangle"), std::string::npos) << text;

  // A truncated binary .vtu.
  const std::string full = dbm_test::ScratchPath("full.vtu");
  WriteModel(MakeAttributedModel(), full);
  std::ifstream     in(full.c_str(), std::ios::binary);
  std::string       bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = dbm_test::ScratchPath("truncated.vtu");
  WriteText(truncated, bytes.substr(0, bytes.size() / 2)); // inside the XML
  text = ExceptionText([&] { ReadModel(truncated); });
  EXPECT_NE(text.find("the file ends inside"), std::string::npos) << text;
  EXPECT_NE(text.find("truncated.vtu"), std::string::npos) << text;
  WriteText(truncated, bytes.substr(0, bytes.size() - 40)); // inside the appended data
  text = ExceptionText([&] { ReadModel(truncated); });
  EXPECT_NE(text.find("truncated.vtu"), std::string::npos) << text;
  EXPECT_NE(text.find("end"), std::string::npos) << text;

  // A truncated legacy file (cells cut off).
  const std::string truncatedLegacy = dbm_test::ScratchPath("truncated.vtk");
  WriteText(truncatedLegacy, LegacyGrid(fourPoints, "CELLS 2 10\n4 0 1 2 3\n4 0"));
  text = ExceptionText([&] { ReadModel(truncatedLegacy); });
  EXPECT_NE(text.find("truncated.vtk"), std::string::npos) << text;

  text = ExceptionText([&] { ReadModel(dbm_test::ScratchPath("does-not-exist.vtu")); });
  EXPECT_NE(text.find("no such file"), std::string::npos) << text;
}

// VTK reads an array's METADATA block line by line with rules of its own (a line starting with a NUL byte is
// blank, a METADATA indented by a space is not one, a run of 256 spaces is never left); the screening must read
// the same lines or refuse, because otherwise it checks one file and VTK reads another.
TEST(BiomechanicalModelFileReader, MetadataIsReadAsVTKReadsItOrRefused)
{
  const std::string cells = "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
  const std::string range = "NAME L2_NORM_RANGE LOCATION vtkDataArray\n";
  // Metadata after POINTS, and the message expected ("" when the file is a valid model).
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "METADATA\nCOMPONENT_NAMES\nx\n\n\n\n", "" }, // VTK writes unnamed components as empty lines
    { "METADATA\nINFORMATION 1\n" + range + "DATA 2 0 1.7\n\n", "" },
    { "METADATA\nCOMPONENT_NAMES\nx\ny\nz\nINFORMATION 1\n" + range + "DATA 2 0 1.7\n\n", "" },
    { "METADATA\nINFORMATION 1\nNAME NO_SUCH_KEY LOCATION vtkDataArray\nDATA 1\n\n",
      "is vtkDataArray::NO_SUCH_KEY, not a key VTK knows" },
    { "METADATA\nINFORMATION 1\n" + range + "DATA 2 0 0x1\n\n", "is not followed by a DATA line that VTK reads" },
    { "METADATA\nINFORMATION 1\n" + range + "DATA 0\n\n", "is not followed by a DATA line that VTK reads" },
    { "METADATA\nINFORMATION 1\nL2_NORM_RANGE\n\n", "is not a 'NAME <name> LOCATION <location>' line" },
    { " METADATA\nINFORMATION 0\n\n", "does not start its line" },
    { "\tMETADATA\nINFORMATION 0\n\n", "or follows a tab" },
    { "METADATA extra\nINFORMATION 0\n\n", "holds more than METADATA" },
    { "METADATA\nINFORMATION 0\r\n\n", "holds a carriage return" },
    { "METADATA\n" + std::string(1, '\0') + "\nINFORMATION 0\n\n", "holds a NUL byte" },
    { "METADATA\nCOMPONENT_NAMES\n" + std::string(300, 'x') + "\n\n\n\n", "is 300 bytes long" },
    { "METADATA\nINFORMATION x\n\n", "is 'INFORMATION x', neither COMPONENT_NAMES nor INFORMATION" },
    { "METADATA\nCOMPONENT_NAMES\nx\n\n", "is '4 0 1 2 3', neither COMPONENT_NAMES" }, // 3 names: x, "", CELLS
    { std::string(256, ' ') + "\n", "a run of 256 spaces follows POINTS" },
    { std::string(255, ' ') + "\n", "" },
  };
  const std::string path = dbm_test::ScratchPath("metadata.vtk");
  for (const auto & c : cases)
  {
    SCOPED_TRACE(c.first.substr(0, 60));
    WriteText(path, LegacyGrid(fourPoints + c.first, cells));
    const std::string text = ExceptionText([&] { ReadModel(path); });
    if (c.second.empty())
    {
      EXPECT_EQ(text, "");
      EXPECT_EQ(ReadModel(path)->GetNumberOfCells(), 1u);
    }
    else
    {
      EXPECT_NE(text.find(c.second), std::string::npos) << text;
      EXPECT_NE(text.find("POINTS"), std::string::npos) << text;
    }
  }
  // Where VTK does not look for METADATA (after CELL_TYPES), and a file ending among the names.
  WriteText(path, LegacyGrid(fourPoints, cells + "METADATA\nINFORMATION 0\n\n"));
  std::string text = ExceptionText([&] { ReadModel(path); });
  EXPECT_NE(text.find("unknown section 'metadata'"), std::string::npos) << text;
  WriteText(path,
            LegacyGrid(fourPoints,
                       cells + "POINT_DATA 4\nSCALARS s double 1\nLOOKUP_TABLE default\n0 0 0 0\n"
                               "METADATA\nCOMPONENT_NAMES\n"));
  text = ExceptionText([&] { ReadModel(path); });
  EXPECT_NE(text.find("the file ends in the COMPONENT_NAMES of SCALARS 's', after 0 of its 1 names"), std::string::npos)
    << text;
}

// test/fuzz/corpus: the seeds of the fuzzers (good-*: one 2-tetrahedron model in every format VTK writes),
// the reproducers of the defects a hostile review found (bad-*: before the file screening, VTK crashed, hung,
// allocated 96 GB or returned a corrupt model on them) and what the fuzzers found (crash-*). Under the
// sanitizer build this is also the memory check of every one of them.
TEST(BiomechanicalModelFileReader, FuzzCorpusGoodFilesReadBadFilesFailClearly)
{
  // The expected message, and whether ITK's MeshIO refuses the file too: the file-structure errors are found
  // before VTK reads the file; the model's own rules (4 ids per tetrahedron, finite shape, the standard arrays)
  // do not apply to a plain itk::Mesh, which may hold any cell and any 64-bit integer exactly.
  struct Expected
  {
    const char * Text;
    bool         MeshIORefuses;
  };
  const std::map<std::string, Expected> expected = {
    { "bad-cells-size-too-small.vtk", { "CELLS declares 3 cells in 10 values", true } },
    { "bad-cell-count-400.vtk", { "cell 0 declares 400 points", true } },
    { "bad-cell-count-100000.vtk", { "CELLS declares 100001 values", true } },
    { "bad-offsets-decreasing.vtk", { "OFFSETS goes from 4 to 2", true } },
    { "bad-offsets-not-from-0.vtk", { "OFFSETS starts at 2", true } },
    { "bad-tetra-with-3-ids.vtk", { "tetrahedron with 3 point ids", false } },
    { "bad-tetra-with-5-ids.vtk", { "tetrahedron with 5 point ids", false } },
    { "bad-scaled-1e150.vtk", { "no finite shape measure", false } },
    { "bad-scaled-1e-120.vtk", { "no finite shape measure", false } },
    { "bad-fibre-one-component.vtk", { "'FibreDirection' has 1 components", false } },
    { "bad-uint64-max.vtk", { "'Big' holds 1.84467e+19", false } },
    { "bad-material-1e300.vtk", { "'MaterialId' holds 1e+300", false } },
    { "bad-material-nan.vtu", { "'MaterialId' holds the non-finite value nan", false } },
    { "bad-two-region-labels.vtk", { "two arrays named 'RegionLabel'", true } },
    { "bad-two-region-labels.vtu", { "two arrays named 'RegionLabel'", true } },
    { "bad-number-of-cells-negative.vtu", { "NumberOfCells=\"-5\"", true } },
    { "bad-4e9-points.vtu", { "declares 4000000000 points", true } },
    { "bad-components-negative.vtu", { "NumberOfComponents=\"-3\"", true } },
    { "bad-metadata-nul-line.vtk", { "a METADATA line of POINTS holds a NUL byte", true } },
    { "bad-spaces-after-points.vtk", { "a run of 300 spaces follows POINTS", true } },
    { "bad-component-names-short.vtk", { "is 'OFFSETS vtktypeint64', neither COMPONENT_NAMES nor INFORMATION", true } },
    // Found by fuzz_BiomechanicalModelFileReader: LZ4 connectivity with no blocks; VTK 9.1 dereferenced a null
    // block table reading the 8 ids the offsets use.
    { "bad-xml-connectivity-zero-blocks.vtu", { "the connectivity holds 0 point ids; the cell offsets use 8", true } },
  };
  itk::VTKUnstructuredGridMeshIOFactory::RegisterOneFactory();
  itksys::Directory directory;
  ASSERT_TRUE(directory.Load(DBM_FUZZ_CORPUS_DIR)) << DBM_FUZZ_CORPUS_DIR;
  unsigned int good = 0;
  unsigned int bad = 0;
  for (unsigned long i = 0; i < directory.GetNumberOfFiles(); ++i)
  {
    const std::string name = directory.GetFile(i);
    if (name == "." || name == "..")
    {
      continue;
    }
    SCOPED_TRACE(name);
    const std::string path = std::string(DBM_FUZZ_CORPUS_DIR) + "/" + name;
    auto              meshReader = itk::MeshFileReader<itk::Mesh<double, 3>>::New();
    meshReader->SetFileName(path);
    if (name.compare(0, 5, "good-") == 0)
    {
      ++good;
      ModelType::Pointer model;
      EXPECT_NO_THROW(model = ReadModel(path));
      ASSERT_NE(model, nullptr);
      ASSERT_EQ(model->GetNumberOfPoints(), 5u);
      ASSERT_EQ(model->GetNumberOfCells(), 2u);
      EXPECT_NEAR(model->GetPoint(4)[1], 1.25, 1e-7); // float32 points hold 1.25 exactly; 1e-7 for the others
      EXPECT_EQ(model->GetRegionLabel(1), 7);
      EXPECT_EQ(model->GetSurfaceTag(3), 8);
      EXPECT_NEAR(model->GetFibreDirection(1)[2], 0.8, 1e-15);
      EXPECT_NO_THROW(meshReader->Update());
      EXPECT_EQ(meshReader->GetOutput()->GetNumberOfCells(), 2u);
      continue;
    }
    const std::string modelText = ExceptionText([&] { ReadModel(path); });
    const std::string meshText = ExceptionText([&] { meshReader->Update(); });
    if (name.compare(0, 6, "crash-") == 0)
    {
      continue; // found by a fuzzer: reading it must not crash; either answer is fine
    }
    ++bad;
    const auto it = expected.find(name);
    ASSERT_NE(it, expected.end()) << "a bad-* file without its expected message in this test";
    EXPECT_NE(modelText.find(name), std::string::npos) << modelText;
    EXPECT_NE(modelText.find(it->second.Text), std::string::npos) << modelText;
    if (it->second.MeshIORefuses)
    {
      EXPECT_NE(meshText.find(it->second.Text), std::string::npos) << meshText;
    }
  }
  EXPECT_EQ(good, 16u);
  EXPECT_EQ(bad, expected.size());
}

TEST(BiomechanicalModelSeriesWriter, WritesACollectionOfFrames)
{
  auto writer = itk::BiomechanicalModelSeriesWriter::New();
  writer->SetFileName(dbm_test::ScratchPath("series.pvd"));
  for (unsigned int f = 0; f < 3; ++f)
  {
    writer->AddFrame(dbm_test::MakeCube(1.0 + 0.1 * f), 0.25 * f);
  }
  ASSERT_EQ(writer->GetFrameFileNames().size(), 3u);
  std::ifstream     in(dbm_test::ScratchPath("series.pvd").c_str());
  const std::string pvd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(pvd.find("timestep=\"0.5\" part=\"0\" file=\"series_0002.vtu\""), std::string::npos) << pvd;
  auto last = ReadModel(writer->GetFrameFileNames()[2]);
  EXPECT_DOUBLE_EQ(last->GetPoint(7)[0], 1.2);
  writer->SetFileName(dbm_test::ScratchPath("series.txt"));
  EXPECT_NE(ExceptionText([&] { writer->AddFrame(dbm_test::MakeCube(), 1.0); }).find(".pvd"), std::string::npos);
}

// Plain ITK pipelines: itk::MeshFileReader/Writer through the registered factory.
class VTKUnstructuredGridMeshIORoundTrip : public ::testing::TestWithParam<const char *>
{};

TEST_P(VTKUnstructuredGridMeshIORoundTrip, MeshFileWriterAndReaderKeepPointsCellsAndData)
{
  itk::VTKUnstructuredGridMeshIOFactory::RegisterOneFactory();
  using MeshType = itk::Mesh<float, 3>;
  auto                                   mesh = MeshType::New();
  auto                                   cube = dbm_test::MakeCube(2.5);
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (unsigned int i = 0; i < 8; ++i)
  {
    MeshType::PointType p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = cube->GetPoint(i)[d] + u(rng);
    }
    mesh->SetPoint(i, p);
    mesh->SetPointData(i, static_cast<float>(u(rng)));
  }
  const auto tets = cube->GetTetrahedra();
  for (unsigned int c = 0; c < tets.size(); ++c)
  {
    MeshType::CellAutoPointer cell;
    auto *                    tet = new itk::TetrahedronCell<MeshType::CellType>;
    for (unsigned int k = 0; k < 4; ++k)
    {
      tet->SetPointId(k, tets[c][k]);
    }
    cell.TakeOwnership(tet);
    mesh->SetCell(c, cell);
    mesh->SetCellData(c, 0.5f * c);
  }
  const std::string path = dbm_test::ScratchPath(std::string("itkmesh") + GetParam());
  auto              writer = itk::MeshFileWriter<MeshType>::New();
  writer->SetInput(mesh);
  writer->SetFileName(path);
  writer->Update();
  EXPECT_STREQ(writer->GetModifiableMeshIO()->GetNameOfClass(), "VTKUnstructuredGridMeshIO");

  auto reader = itk::MeshFileReader<MeshType>::New();
  reader->SetFileName(path);
  reader->Update();
  EXPECT_STREQ(reader->GetModifiableMeshIO()->GetNameOfClass(), "VTKUnstructuredGridMeshIO");
  MeshType * back = reader->GetOutput();
  ASSERT_EQ(back->GetNumberOfPoints(), 8u);
  ASSERT_EQ(back->GetNumberOfCells(), 6u);
  for (unsigned int i = 0; i < 8; ++i)
  {
    EXPECT_EQ(back->GetPoint(i), mesh->GetPoint(i));
    float a = 0, b = 0;
    back->GetPointData(i, &a);
    mesh->GetPointData(i, &b);
    EXPECT_EQ(a, b);
  }
  for (unsigned int c = 0; c < 6; ++c)
  {
    MeshType::CellAutoPointer cell;
    ASSERT_TRUE(back->GetCell(c, cell));
    EXPECT_EQ(cell->GetType(), itk::CellGeometryEnum::TETRAHEDRON_CELL);
    EXPECT_TRUE(std::equal(cell->PointIdsBegin(), cell->PointIdsEnd(), tets[c].begin()));
    float d = -1;
    back->GetCellData(c, &d);
    EXPECT_EQ(d, 0.5f * c);
  }
  // The model reader sees the same file, with the arrays under their default names.
  auto model = ReadModel(path);
  EXPECT_TRUE(model->HasPointArray("PointData"));
  EXPECT_TRUE(model->HasCellArray("CellData"));
}

INSTANTIATE_TEST_SUITE_P(XMLAndLegacy, VTKUnstructuredGridMeshIORoundTrip, ::testing::Values(".vtu", ".vtk"));

TEST(VTKUnstructuredGridMeshIO, CanReadOnlyUnstructuredGrids)
{
  auto              io = itk::VTKUnstructuredGridMeshIO::New();
  const std::string grid = dbm_test::ScratchPath("canread.vtk");
  WriteText(grid, LegacyGrid(fourPoints, "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n"));
  EXPECT_TRUE(io->CanReadFile(grid.c_str()));
  const std::string poly = dbm_test::ScratchPath("polydata.vtk");
  WriteText(poly, "# vtk DataFile Version 4.2\ntest\nASCII\nDATASET POLYDATA\n" + fourPoints);
  EXPECT_FALSE(io->CanReadFile(poly.c_str()));
  EXPECT_FALSE(io->CanReadFile(dbm_test::ScratchPath("none.vtu").c_str()));
  EXPECT_TRUE(io->CanWriteFile("x.vtu"));
  EXPECT_FALSE(io->CanWriteFile("x.stl"));
  io->SetFileName(grid);
  io->SetCellDataArrayName("NoSuchArray");
  EXPECT_NE(ExceptionText([&] { io->ReadMeshInformation(); }).find("NoSuchArray"), std::string::npos);
}

// ITK 5.2's NIfTI reader fills a cut-off file with zeros and its writer reports no failure to write: the
// checks see both, and a header that declares 4 GB of pixels is refused before anything is allocated.
TEST(ImageFileIntegrity, CutShortFilesAndFailedWritesAreErrors)
{
  // Inside ITK's tree a GoogleTest driver gets no IO factories (ITK's own test drivers register them).
  itk::NiftiImageIOFactory::RegisterOneFactory();
  using ImageType = itk::Image<float, 3>;
  auto                image = ImageType::New();
  ImageType::SizeType size;
  size.Fill(10);
  image->SetRegions(size);
  image->Allocate();
  image->FillBuffer(7.0f);
  const std::string nii = dbm_test::ScratchPath("integrity.nii");
  const std::string gz = dbm_test::ScratchPath("integrity.nii.gz");
  for (const std::string & file : { nii, gz })
  {
    auto writer = itk::ImageFileWriter<ImageType>::New();
    writer->SetInput(image);
    writer->SetFileName(file);
    EXPECT_NO_THROW(itk::ImageFileIntegrity::Write(writer.GetPointer()));
    EXPECT_NO_THROW(itk::ImageFileIntegrity::CheckReadable(file));
  }
  std::ifstream     in(nii.c_str(), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 352u + 4000u); // NIfTI-1: 348-byte header and 4 bytes of extension flags

  const std::string cut = dbm_test::ScratchPath("cut.nii");
  WriteText(cut, bytes.substr(0, bytes.size() - 4)); // one voxel short
  std::string text = ExceptionText([&] { itk::ImageFileIntegrity::CheckReadable(cut); });
  EXPECT_NE(text.find("is cut short: it holds 4348 bytes"), std::string::npos) << text;
  EXPECT_NE(text.find("declares 4000 bytes of pixel data (1000 pixels)"), std::string::npos) << text;

  // The header alone, declaring 1024^3 voxels (dim[1..3], int16 at bytes 42-47; little-endian file).
  std::string huge = bytes.substr(0, 352);
  for (unsigned int d = 0; d < 3; ++d)
  {
    huge[42 + 2 * d] = 0;
    huge[43 + 2 * d] = 4;
  }
  const std::string header = dbm_test::ScratchPath("huge.nii");
  WriteText(header, huge);
  text = ExceptionText([&] { itk::ImageFileIntegrity::CheckReadable(header); });
  EXPECT_NE(text.find("declares 4294967296 bytes"), std::string::npos) << text;

  // A zero voxel size (pixdim[2], float at bytes 84-87), and an sform with a zero column (srow_x[1], srow_y[1],
  // srow_z[1] at bytes 284, 300, 316; sform_code at 254 set).
  std::string flat = bytes;
  const float zero = 0.0f, one = 1.0f;
  std::memcpy(&flat[84], &zero, 4);
  const std::string flatFile = dbm_test::ScratchPath("flat.nii");
  WriteText(flatFile, flat);
  text = ExceptionText([&] { itk::ImageFileIntegrity::CheckReadable(flatFile); });
  EXPECT_NE(text.find("flat.nii' declares a voxel size of 0 mm along axis 1 (pixdim[2])"), std::string::npos) << text;
  std::string   sheared = bytes;
  const int16_t sform = 1;
  std::memcpy(&sheared[254], &sform, 2);
  for (unsigned int row = 0; row < 3; ++row)
  {
    std::memcpy(&sheared[280 + 16 * row], &one, 4);
    std::memcpy(&sheared[284 + 16 * row], &zero, 4);
  }
  const std::string shearedFile = dbm_test::ScratchPath("sheared.nii");
  WriteText(shearedFile, sheared);
  text = ExceptionText([&] { itk::ImageFileIntegrity::CheckReadable(shearedFile); });
  EXPECT_NE(text.find("has an sform whose column 1 (the voxel axis 1 in millimetres) has length 0"), std::string::npos)
    << text;

  // A .nii.gz cut in half: the gzip stream ends early.
  std::ifstream     gin(gz.c_str(), std::ios::binary);
  const std::string gzBytes((std::istreambuf_iterator<char>(gin)), std::istreambuf_iterator<char>());
  const std::string cutGz = dbm_test::ScratchPath("cut.nii.gz");
  WriteText(cutGz, gzBytes.substr(0, gzBytes.size() / 2));
  text = ExceptionText([&] { itk::ImageFileIntegrity::CheckReadable(cutGz); });
  EXPECT_NE(text.find("cut.nii.gz"), std::string::npos) << text;
  EXPECT_FALSE(text.empty());

  // Writing onto a directory, or where nothing can be created.
  auto writer = itk::ImageFileWriter<ImageType>::New();
  writer->SetInput(image);
  writer->SetFileName(dbm_test::ScratchPath(""));
  text = ExceptionText([&] { itk::ImageFileIntegrity::Write(writer.GetPointer()); });
  EXPECT_NE(text.find("it is a directory"), std::string::npos) << text;
  writer->SetFileName("/proc/dbm-integrity-test.nii.gz");
  text = ExceptionText([&] { itk::ImageFileIntegrity::Write(writer.GetPointer()); });
  EXPECT_NE(text.find("/proc/dbm-integrity-test.nii.gz"), std::string::npos) << text;
  EXPECT_NE(ExceptionText([&] {
              itk::ImageFileIntegrity::CheckReadable(dbm_test::ScratchPath("none.nii"));
            }).find("no such file"),
            std::string::npos);
}
