// A downstream program: builds a unit cube of 6 tetrahedra, writes it through the installed module,
// reads it back through a reader in a pipeline, and checks what it gets against the known cube. It also
// writes and reads a PNG through ITK's factories, which finding the module must leave registered.
#include "itkBiomechanicalModelFileReader.h"
#include "itkBiomechanicalModelFileWriter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkTetrahedralMeshTopology.h"

#include <cmath>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: DownstreamClient out.vtu" << std::endl;
    return 2;
  }
  std::vector<itk::BiomechanicalModel::PointType> points;
  for (unsigned int i = 0; i < 8; ++i)
  {
    itk::BiomechanicalModel::PointType p;
    p[0] = i & 1;
    p[1] = (i >> 1) & 1;
    p[2] = (i >> 2) & 1;
    points.push_back(p);
  }
  // Kuhn subdivision along the diagonal 0-7: six positively oriented tetrahedra.
  const std::vector<itk::BiomechanicalModel::TetrahedronConnectivity> tets = { { 0, 1, 3, 7 }, { 0, 3, 2, 7 },
                                                                               { 0, 2, 6, 7 }, { 0, 6, 4, 7 },
                                                                               { 0, 4, 5, 7 }, { 0, 5, 1, 7 } };
  auto                                                                model = itk::BiomechanicalModel::New();
  model->SetGeometry(points, tets);
  model->InitializeStandardAttributes();
  model->SetRegionLabel(3, 17);
  try
  {
    auto writer = itk::BiomechanicalModelFileWriter::New();
    writer->SetInput(model);
    writer->SetFileName(argv[1]);
    writer->Write();
    auto reader = itk::BiomechanicalModelFileReader::New();
    reader->SetFileName(argv[1]);
    reader->Update();
    itk::TetrahedralMeshTopology topology(reader->GetOutput());
    const bool ok = topology.GetBoundaryTriangles().size() == 12 && topology.GetEdges().size() == 19 &&
                    reader->GetOutput()->GetRegionLabel(3) == 17;
    std::cout << "boundary triangles " << topology.GetBoundaryTriangles().size() << ", edges "
              << topology.GetEdges().size() << ", label " << reader->GetOutput()->GetRegionLabel(3) << std::endl;
    using SliceType = itk::Image<unsigned char, 2>;
    auto                slice = SliceType::New();
    SliceType::SizeType size = { { 5, 3 } };
    slice->SetRegions(size);
    slice->Allocate();
    slice->FillBuffer(17);
    const std::string png = std::string(argv[1]) + ".png";
    itk::WriteImage(slice, png);
    const bool pngOk = itk::ReadImage<SliceType>(png)->GetPixel({ { 4, 2 } }) == 17;
    std::cout << "PNG through ITK's factories: " << (pngOk ? "read back" : "wrong") << std::endl;
    return ok && pngOk ? 0 : 1;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << e << std::endl;
    return 1;
  }
}
