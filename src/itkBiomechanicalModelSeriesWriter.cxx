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
#include "itkBiomechanicalModelSeriesWriter.h"
#include "itkBiomechanicalModelFileWriter.h"

#include "itksys/SystemTools.hxx"

#include <fstream>
#include <iomanip>
#include <sstream>

namespace itk
{
std::string
BiomechanicalModelSeriesWriter::AddFrame(const BiomechanicalModel * model, double time)
{
  const std::string ext = itksys::SystemTools::LowerCase(itksys::SystemTools::GetFilenameLastExtension(m_FileName));
  if (ext != ".pvd")
  {
    itkExceptionMacro("series file name '" << m_FileName << "' must end in .pvd");
  }
  const std::string  directory = itksys::SystemTools::GetFilenamePath(m_FileName);
  const std::string  stem = itksys::SystemTools::GetFilenameWithoutLastExtension(m_FileName);
  std::ostringstream frameName;
  frameName << stem << "_" << std::setw(4) << std::setfill('0') << m_FrameFileNames.size() << ".vtu";
  const std::string framePath = directory.empty() ? frameName.str() : directory + "/" + frameName.str();

  auto writer = BiomechanicalModelFileWriter::New();
  writer->SetInput(model);
  writer->SetFileName(framePath);
  writer->Write();
  m_FrameFileNames.push_back(framePath);
  m_Times.push_back(time);

  std::ofstream pvd(m_FileName.c_str());
  if (!pvd)
  {
    itkExceptionMacro("cannot open '" << m_FileName << "' for writing");
  }
  pvd << std::setprecision(17);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (SizeValueType i = 0; i < m_FrameFileNames.size(); ++i)
  {
    // Frame paths are relative to the collection so the series can be moved as a folder.
    pvd << "    <DataSet timestep=\"" << m_Times[i] << "\" part=\"0\" file=\""
        << itksys::SystemTools::GetFilenameName(m_FrameFileNames[i]) << "\"/>\n";
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  if (!pvd)
  {
    itkExceptionMacro("failed writing '" << m_FileName << "'");
  }
  return framePath;
}

void
BiomechanicalModelSeriesWriter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << m_FileName << std::endl;
  os << indent << "Frames written: " << m_FrameFileNames.size() << std::endl;
}
} // namespace itk
