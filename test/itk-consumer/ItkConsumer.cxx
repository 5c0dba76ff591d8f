// A consumer of the module through ITK: writes a unit cube of 6 tetrahedra as .vtu with itk::MeshFileWriter,
// reads it back with itk::MeshFileReader (the module's MeshIO, registered by ITK's factory manager, not by
// this program) and with the module's own reader, and checks both against the known cube.
#include "itkBiomechanicalModelFileReader.h"
#include "itkMesh.h"
#include "itkTetrahedronGeometry.h"
#include "itkMeshFileReader.h"
#include "itkMeshFileWriter.h"
#include "itkTetrahedronCell.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

int
main(int argc, char * argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: ItkConsumer out.vtu" << std::endl;
    return 2;
  }
  using MeshType = itk::Mesh<float, 3>;
  auto mesh = MeshType::New();
  for (unsigned int i = 0; i < 8; ++i)
  {
    MeshType::PointType p;
    p[0] = i & 1;
    p[1] = (i >> 1) & 1;
    p[2] = (i >> 2) & 1;
    mesh->SetPoint(i, p);
  }
  // Kuhn subdivision along the diagonal 0-7: six positively oriented tetrahedra of volume 1/6.
  const unsigned int tets[6][4] = { { 0, 1, 3, 7 }, { 0, 3, 2, 7 }, { 0, 2, 6, 7 },
                                    { 0, 6, 4, 7 }, { 0, 4, 5, 7 }, { 0, 5, 1, 7 } };
  for (unsigned int c = 0; c < 6; ++c)
  {
    MeshType::CellAutoPointer cell;
    auto *                    tet = new itk::TetrahedronCell<MeshType::CellType>;
    for (unsigned int k = 0; k < 4; ++k)
    {
      tet->SetPointId(k, tets[c][k]);
    }
    cell.TakeOwnership(tet);
    mesh->SetCell(c, cell);
    mesh->SetCellData(c, 10.0f + c);
  }
  try
  {
    auto writer = itk::MeshFileWriter<MeshType>::New();
    writer->SetInput(mesh);
    writer->SetFileName(argv[1]);
    writer->Update();
    auto reader = itk::MeshFileReader<MeshType>::New();
    reader->SetFileName(argv[1]);
    reader->Update();
    const MeshType * back = reader->GetOutput();
    bool             ok = std::string(reader->GetModifiableMeshIO()->GetNameOfClass()) == "VTKUnstructuredGridMeshIO" &&
              back->GetNumberOfPoints() == 8 && back->GetNumberOfCells() == 6;
    for (unsigned int c = 0; ok && c < 6; ++c)
    {
      MeshType::CellAutoPointer cell;
      float                     data = 0;
      ok = back->GetCell(c, cell) && std::equal(cell->PointIdsBegin(), cell->PointIdsEnd(), tets[c]) &&
           back->GetCellData(c, &data) && data == 10.0f + c;
    }
    auto model = itk::BiomechanicalModelFileReader::New();
    model->SetFileName(argv[1]);
    model->Update();
    double volume = 0;
    for (const auto & t : model->GetOutput()->GetCheckedTetrahedra())
    {
      const auto p = [&](unsigned int k) { return model->GetOutput()->GetPoint(t[k]); };
      volume += itk::TetrahedronGeometry::SignedVolume(p(0), p(1), p(2), p(3));
    }
    ok = ok && std::abs(volume - 1.0) < 1e-6;
    std::cout << "MeshIO " << reader->GetModifiableMeshIO()->GetNameOfClass() << ", " << back->GetNumberOfPoints()
              << " points, " << back->GetNumberOfCells() << " cells, model volume " << volume << std::endl;
    return ok ? 0 : 1;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << e << std::endl;
    return 1;
  }
}
