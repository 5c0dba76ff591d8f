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
// libFuzzer target for the model file readers: every input is written to a file (.vtu when it holds a
// <VTKFile element, .vtk otherwise) and read. An itk::ExceptionObject is the expected outcome of a bad file;
// any other exception, a crash, a sanitizer report or a hang is a defect. Built twice: the model reader
// (BiomechanicalModelFileReader) and ITK's MeshFileReader through VTKUnstructuredGridMeshIO
// (DBM_FUZZ_MESH_IO).
#include "itkBiomechanicalModelFileReader.h"
#include "itkMesh.h"
#include "itkMeshFileReader.h"
#include "itkVTKUnstructuredGridMeshIO.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

namespace
{
std::string
WriteInput(const std::uint8_t * data, std::size_t size)
{
  const char * marker = "<VTKFile";
  const bool   isXML = std::search(data, data + size, marker, marker + std::strlen(marker)) != data + size;
  const char * directory = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  // A fixed name: the name reaches the readers' comparisons, and a varying one would vary the fuzzer's path.
#ifdef DBM_FUZZ_MESH_IO
  const std::string path = std::string(directory) + "/dbm-fuzz-meshio" + (isXML ? ".vtu" : ".vtk");
#else
  const std::string path = std::string(directory) + "/dbm-fuzz-model" + (isXML ? ".vtu" : ".vtk");
#endif
  std::ofstream out(path.c_str(), std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
  return path;
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string path = WriteInput(data, size);
  try
  {
#ifdef DBM_FUZZ_MESH_IO
    using MeshType = itk::Mesh<double, 3>;
    auto reader = itk::MeshFileReader<MeshType>::New();
    reader->SetMeshIO(itk::VTKUnstructuredGridMeshIO::New());
#else
    auto reader = itk::BiomechanicalModelFileReader::New();
#endif
    reader->SetFileName(path);
    reader->Update();
  }
  catch (const itk::ExceptionObject &)
  {
    // a clear error is the right answer to a bad file
  }
  return 0;
}
